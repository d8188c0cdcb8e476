"""Where the first predictions of a frame restart go: cheap rejections and root-finder calls.

Replays the restart's pair pass (``kernels.frame._predict_pair_range``) in Python on a
relaxed N = 1000 layer (Omega_z/Omega = 3.6, 40 intervals, 100 frames per orbit) at tau = 1
and 2, counting the pairs rejected by the parabolic bound, the root-finder calls, their
steps and the contacts found. Python speed (seconds); it counts, it does not time.

    python benchmarks/first_predictions_probe.py
"""

from __future__ import annotations

import math

import numpy as np

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation
from ringsim.kernels.frame import Box, Lists, _relative_reference, start_frame
from ringsim.kernels.hill import relative_acceleration_bound_sq
from ringsim.kernels.layout import N_DIAG
from ringsim.kernels.predict import contact_time, no_contact_within

OMEGAZ = 3.6


def probe(tau: float, n: int = 1000, seed: int = 1) -> dict:
    cfg = RunConfig(box=BoxConfig(omegaz=OMEGAZ, tau=tau, n=n), seed=seed, frames_per_orbit=100)
    sim = Simulation(cfg)
    sim.run_intervals(40)
    box = Box(sim.lx, sim.ly, sim.offset, OMEGAZ)
    lists = Lists(sim._nb, sim._nbimg, sim._nbcount)
    ref = sim.state.copy()
    h = cfg.frame_length
    status, _ = start_frame(ref, sim.radius, box, h, lists, sim._work, np.zeros(N_DIAG))
    if status != 0:
        raise RuntimeError(f"frame status {status}")
    rec = sim._work.build
    n_pairs = int(rec.pair_count[0])
    best = np.full(n, h)
    counts = {"pairs": n_pairs, "rejected": 0, "calls": 0, "steps": 0, "found": 0}
    for k in range(n_pairs):
        i, j, img = int(rec.pair_i[k]), int(rec.pair_j[k]), int(rec.pair_img[k])
        x, y, z, u, v, w = _relative_reference(ref, i, j, img, box)
        sigma = sim.radius[i] + sim.radius[j]
        amax2 = relative_acceleration_bound_sq(x, u, v, z, w, OMEGAZ)
        limit = max(best[i], best[j])
        if no_contact_within(x, y, z, u, v, w, amax2, sigma, limit):
            counts["rejected"] += 1
            continue
        t, steps = contact_time(x, y, z, u, v, w, x, y, z, u, v, w, sigma, 0.0, limit, OMEGAZ)
        counts["calls"] += 1
        counts["steps"] += steps
        counts["found"] += t < math.inf
        best[i] = min(best[i], t)
        best[j] = min(best[j], t)
    return counts


def main() -> int:
    for tau in (1.0, 2.0):
        c = probe(tau)
        print(
            f"tau = {tau}: {c['pairs']} listed pairs, {c['rejected']} rejected by the bound "
            f"({c['rejected'] / c['pairs']:.0%}), {c['calls']} root-finder calls "
            f"({c['steps'] / max(c['calls'], 1):.1f} steps each), {c['found']} contacts found"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
