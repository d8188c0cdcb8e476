"""Diagnostic: does vertical potential energy close the heat-run energy balance?

    python tools/heat_potential_energy.py OMEGAZ TAU ORBITS

Runs the heat-conductivity set-up of ``ringsim heat`` (N = 1000, Bridges law with
v_c(x) = v_B [1 + 0.2 cos(2 pi x / L_x)], 10 orbits of relaxation) and, at the end of every
0.05-orbit interval, sums per radial zone z c_z and z^2 c_x of the particles. It prints the
k = 1 components of the per-zone balance of the kinetic energy (SPEC 5.3):

    G - Gamma = d_x q                   (kinetic + collisional heat flux q)

and of the same balance with the exchange with vertical potential energy, either as the
conversion rate W = Omega_z^2 tau <z c_z> or as the divergence of the potential-energy flux
q_pot = (tau / 2) Omega_z^2 <z^2 c_x> (equal in a steady state):

    G - Gamma - W = d_x q,    G - Gamma = d_x (q + q_pot).

The ``closure`` numbers are d_x q / (right-hand side): 1 means the balance closes.
Caveat: sampling only at interval ends (every 0.05 orbit) aliases the fast vertical
oscillation at large Omega_z/Omega (its mean W is then not zero); ``ringsim heat`` now
samples z c_z and z^2 c_x every frame and stores ``balance_closure_potential``, which
supersedes this check.
"""

from __future__ import annotations

import sys

import numpy as np

from ringsim.config import TWO_PI, BoxConfig, RunConfig
from ringsim.engine import Simulation
from ringsim.transport import periodic_derivative, time_averaged_profiles


def first_harmonic(a: np.ndarray) -> complex:
    return complex(np.fft.rfft(a)[1] * 2 / a.size)


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print(__doc__)
        return 2
    omegaz, tau, orbits = float(argv[0]), float(argv[1]), int(argv[2])
    box = BoxConfig(omegaz=omegaz, tau=tau, n=1000, law="bridges_x", amplitude=0.2)
    cfg = RunConfig(box=box, frames_per_orbit=100)
    sim = Simulation(cfg)
    sim.run_intervals(10 * cfg.intervals_per_orbit)
    nz, lx = cfg.n_zones, sim.lx
    sums = {k: np.zeros(nz) for k in ("n", "zcz", "z2cx", "z2", "cx")}
    start = sim.n_intervals
    for _ in range(orbits * cfg.intervals_per_orbit):
        sim.run_intervals(1)
        st = sim.state
        x, z, cx, cz = st[:, 0], st[:, 2] - st[:, 2].mean(), st[:, 3], st[:, 5]
        zone = np.clip(((x / lx + 0.5) * nz).astype(int), 0, nz - 1)
        for key, w in (
            ("n", np.ones_like(x)),
            ("zcz", z * cz),
            ("z2cx", z * z * cx),
            ("z2", z * z),
            ("cx", cx),
        ):
            sums[key] += np.bincount(zone, weights=w, minlength=nz)
    loc = np.array(sim.loc).reshape(sim.n_intervals, nz, -1)
    coll = np.array(sim.coll).reshape(sim.n_intervals, nz, -1)
    prof = time_averaged_profiles(
        loc,
        coll,
        np.array(sim.samples),
        box.n,
        lx,
        sim.ly,
        TWO_PI / cfg.intervals_per_orbit,
        start=start,
        tau_box=sim.tau,
    )
    dx = lx / nz
    tz = prof["tau"]
    mean = {k: v / sums["n"] for k, v in sums.items() if k != "n"}
    w_exchange = omegaz**2 * tz * mean["zcz"]
    q_pot = 0.5 * omegaz**2 * tz * (mean["z2cx"] - mean["z2"] * mean["cx"])
    gain = prof["pxy"] * (1.5 - periodic_derivative(prof["du_y"], dx))
    net = first_harmonic(gain - prof["gamma"])
    dq = first_harmonic(periodic_derivative(prof["q_local"] + prof["q_nonlocal"], dx))
    w1 = first_harmonic(w_exchange)
    dqpot = first_harmonic(periodic_derivative(q_pot, dx))
    print(f"Omega_z/Omega = {omegaz}, tau = {tau}, {orbits} orbits averaged")
    print(f"k = 1: G - Gamma {net:.4f}, d_x q {dq:.4f}, W {w1:.4f}, d_x q_pot {dqpot:.4f}")
    print(
        f"closure: kinetic only {(dq / net).real:.3f}, with W {(dq / (net - w1)).real:.3f}, "
        f"with q_pot {((dq + dqpot) / net).real:.3f}"
    )
    pot = 0.5 * omegaz**2 * mean["z2"]
    print(f"mean potential energy per particle {pot.mean():.3f}, mean T {prof['T'].mean():.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
