"""Estimated CPU time of a workflow configuration, from measured costs.

    python benchmarks/workflow_cost.py config/config.yaml [config/laptop.yaml ...]

Cost model, fitted to runs on the 2-core development VM (one process, quiet machine):
seconds per orbit = N (4e-5 s + w_c pi / R) x F(N), i.e. a per-particle bookkeeping
cost plus the impacts (N w_c pi per orbit, w_c the impact frequency per particle in
units of Omega) at R = 4e5 impacts/s; F(N) is the measured growth of the per-particle
cost with N (flat to 1e4, 1.6x at 3e4, 2.3x at 1e5). It reproduces the measured 0.054,
0.139, 0.404 and 3.8 s per orbit at tau = 0.25, 1, 2 and 5 (N = 1000, Omega_z/Omega =
3.6) within 25 %, and 0.33 s at tau = 5, Omega_z/Omega = 1.0. w_c(tau) is interpolated
(log-log) from the published Table I (tau <= 2) and our tau = 5 runs (420 and 30 for
Omega_z/Omega = 3.6 and 1.0; Omega_z/Omega = 2.0 takes their geometric mean).
tderiv runs spend part of the time hotter than the steady state (up to f^2 = 4 times T):
their perturbed orbits are counted with a factor 1.5.

Self-gravitating runs (docs §6.2): the impacts as above at Omega_z/Omega = 3.6 (the
layer's own vertical frequency), times 1.5 for the 0.5-5 m size distribution, plus one
gravity evaluation per frame: 1.7 us per particle for the mesh with pairs within
lambda_cr/4 (26 ms at N = 15,000, benchmarks/gravity.py) or 15 ns per pair within
r_cut for the gravity cut (0.54 s per evaluation at N = 15,253, r_cut = lambda_cr).
"""

from __future__ import annotations

import math
import sys

import numpy as np
import yaml

WC = {
    3.6: {0.25: 1.77, 0.5: 4.53, 1.0: 14.8, 1.5: 32.3, 2.0: 55.8, 5.0: 420.0},
    1.0: {0.25: 0.71, 0.5: 1.44, 1.0: 3.07, 1.5: 5.01, 2.0: 7.30, 5.0: 30.0},
}
WC[2.0] = {t: math.sqrt(WC[3.6][t] * WC[1.0][t]) for t in WC[1.0]}
PER_PARTICLE_S = 4e-5
IMPACT_RATE = 4e5
N_FACTOR = {1e3: 1.0, 1e4: 144 / 129, 3e4: 207 / 129, 1e5: 294 / 129}
TDERIV_HOT = 1.5
SG_OMEGAZ = 3.6
SG_KICK_PER_PARTICLE_S = 1.7e-6
SG_CUT_PAIR_S = 1.5e-8
SG_SIZES_FACTOR = 1.5


def impact_frequency(tau: float, omegaz: float) -> float:
    """w_c/Omega, log-log interpolated (and extrapolated) in tau, nearest Omega_z."""
    table = WC[min(WC, key=lambda k: abs(k - omegaz))]
    lt, lw = np.log(list(table)), np.log(list(table.values()))
    x = math.log(tau)
    if x < lt[0] or x > lt[-1]:
        j = (0, 1) if x < lt[0] else (-2, -1)
        slope = (lw[j[1]] - lw[j[0]]) / (lt[j[1]] - lt[j[0]])
        return math.exp(lw[j[0]] + slope * (x - lt[j[0]]))
    return math.exp(float(np.interp(x, lt, lw)))


def orbit_cost(tau: float, n: int, omegaz: float = 3.6) -> float:
    """Seconds per orbit of an N-particle run."""
    ln = np.log(list(N_FACTOR))
    factor = float(np.interp(math.log(max(n, 1000)), ln, list(N_FACTOR.values())))
    wc = impact_frequency(tau, omegaz)
    return n * (PER_PARTICLE_S + wc * math.pi / IMPACT_RATE) * factor


def selfgravity_cost(cfg: dict, run, orbits: float) -> float:
    """CPU seconds of one self-gravity run (a ringsim.selfgravity_runs.SelfGravityRun)."""
    from ringsim.experiments.selfgravity import patch_parameters

    sg = cfg["selfgravity"]
    sd = sg["sizes"]
    sizes = (sd["r_min"], sd["r_max"], sd["q"]) if run.sizes == "powerlaw" else None
    par = patch_parameters(run.rho, run.tau, sg["r_rho"], run.lx_lambda, run.ly_lambda, sizes=sizes)
    n = par["n"]
    impacts = orbit_cost(run.tau, n, SG_OMEGAZ) * (SG_SIZES_FACTOR if sizes else 1.0)
    if run.gravity == "cut":
        rcut = sg["gravity_cut"]["rcut_lambda"] * par["lambda_cr_m"]
        pairs = 0.5 * n * n * math.pi * rcut**2 / (par["lx_m"] * par["ly_m"])
        kick = pairs * SG_CUT_PAIR_S
    else:
        kick = n * SG_KICK_PER_PARTICLE_S
    return (impacts + sg["frames_per_orbit"] * kick) * (orbits + sg["relax"])


def estimate(cfg: dict) -> dict[str, float]:
    out: dict[str, float] = {}
    st = cfg["steady"]
    orbits = st["orbits"] + st["relax"]
    out["steady"] = sum(
        orbit_cost(t, st["n"], oz) * orbits * len(st["seeds"])
        for oz in st["omegaz"]
        for t in st["tau"]
    )
    tr = cfg["transport"]
    taus = {oz: list(tr["tau"]) for oz in tr["omegaz"]}
    for extra in tr.get("extra", []):
        taus[extra["omegaz"]] += [t for t in extra["tau"] if t not in taus[extra["omegaz"]]]
    b, h, d = tr["bulk"], tr["heat"], tr["tderiv"]
    per = {
        "bulk": b["relax"] + b["orbits"],
        "heat": h["relax"] + h["orbits"],
        "tderiv": d["relax"]
        + d["steady_orbits"]
        + TDERIV_HOT * len(d["factors"]) * d["perturbations"] * d["cycle_orbits"],
    }
    for kind, orb in per.items():
        out[kind] = sum(
            orbit_cost(t, tr["n"], oz) * orb * len(tr["seeds"])
            for oz, ts in taus.items()
            for t in ts
        )
    t2 = cfg["table2"]
    extra_vc = [vc for vc in t2["vc_ratio"] if vc != st["vc_ratio"]]
    out["table2"] = len(extra_vc) * sum(
        sum(orbit_cost(t, st["n"], oz) * orbits * len(st["seeds"]) for t in t2["steady_tau"])
        + orbit_cost(t2["tau"], tr["n"], oz) * (per["bulk"] + per["heat"]) * len(tr["seeds"])
        for oz in t2["omegaz"]
    )
    os_cfg = cfg["overstability"]
    runs = {}
    for s in os_cfg["surveys"]:
        for t in s["tau"]:
            runs[(s["omegaz"], t, s["lx"])] = s["orbits"]
    for key in ("fig02c", "fig03"):
        r = os_cfg[key]
        runs[(r["omegaz"], r["tau"], r["lx"])] = r["orbits"]
    r = os_cfg["fig04b"]
    for oz in r["omegaz"]:
        runs[(oz, r["tau"], r["lx"])] = r["orbits"]
    out["overstability"] = sum(
        orbit_cost(t, round(t * lx * os_cfg["ly"] / math.pi), oz) * (orb + os_cfg["relax"])
        for (oz, t, lx), orb in runs.items()
    )
    if "selfgravity" in cfg:
        from ringsim.selfgravity_runs import selfgravity_runs

        out["selfgravity"] = sum(
            selfgravity_cost(cfg, run, orb) for run, orb in selfgravity_runs(cfg).items()
        )
    return out


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__)
        return 2
    for path in argv:
        with open(path) as fh:
            cfg = yaml.safe_load(fh)
        est = estimate(cfg)
        total = sum(est.values())
        parts = ", ".join(f"{k} {v / 3600:.1f}" for k, v in est.items())
        print(f"{path}: {total / 3600:.1f} CPU-hours ({parts})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
