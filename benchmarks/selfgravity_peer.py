"""Self-gravity benchmark: ringsim against REBOUND's shearing sheet with tree gravity.

The rho = 225 kg m^-3 configuration of the paper's Fig. 1 (r = 2 m, tau = 1.4, sigma =
840 kg m^-2, box 10 x 4 lambda_cr, N = 15,253, Bridges law), run side by side in one
process, one core each:

* ringsim: ``ringsim.experiments.selfgravity.run_selfgravity`` with its defaults (exact
  event-driven impacts; mesh + pair gravity once per frame, 100 frames per orbit);
* REBOUND: integrator ``sei``, boundary ``shear``, gravity ``tree`` with opening angle
  theta (``opening_angle2`` = theta^2), 2 x 2 ghost boxes in x and y (none in z), no
  softening, collisions ``tree`` resolved by REBOUND's hard-sphere resolver with the
  Bridges law compiled in C (``benchmarks/restitution_bridges.c``, as in
  ``rebound_peer.py``), dt = 1e-3 orbit, 5 x 2 root boxes of L_y / 2. SI units.

Both start from the same particle state (ringsim's initial state for the patch). The
wall seconds per orbit of each are measured after ``--relax`` untimed orbits, and the
force error of each code's gravity against the exact slab-Ewald sum
(``ringsim.gravity``) on the 200-particle accuracy-contract layer at two shear offsets.
For ringsim it also splits one kick: the gravity evaluation (the run's mean) and the
frame restart that the changed velocities force (best of 10 on the final state).

    python benchmarks/selfgravity_peer.py [--orbits 1] [--relax 0.2] [--theta 0.5] [--json F]
"""

from __future__ import annotations

import os

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import ctypes  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from rebound_peer import BridgesLaw, _set_hardsphere, build_restitution_library  # noqa: E402

from ringsim.experiments.selfgravity import patch_parameters, run_selfgravity  # noqa: E402
from ringsim.gravity.checks import (  # noqa: E402
    CONTRACT_LX,
    CONTRACT_LY,
    contract_layer,
    force_errors,  # noqa: E402
)
from ringsim.gravity.params import G_SI, OMEGA_SATURN  # noqa: E402
from ringsim.gravity.solver import SelfGravity, exact_accelerations, resolve_settings  # noqa: E402

TWO_PI = 2.0 * math.pi
V_B = 0.077e-3  # m/s, Bridges et al. velocity scale
RHO = 225.0


def rebound_simulation(lx: float, ly: float, theta: float, omega: float = OMEGA_SATURN):
    """A REBOUND shearing sheet with tree gravity over 2 x 2 ghost boxes (SI units)."""
    import rebound

    sim = rebound.Simulation()
    sim.G = G_SI
    sim.integrator = "sei"
    sim.OMEGA = omega
    sim.OMEGAZ = omega
    sim.boundary = "shear"
    sim.gravity = "tree"
    sim.opening_angle2 = theta * theta
    sim.softening = 0.0
    root = ly / 2.0
    nx = int(round(lx / root))
    if abs(nx * root - lx) > 1e-9 * lx:
        raise ValueError(f"L_x = {lx} is not a whole number of root boxes of {root} m")
    sim.root_size = root
    sim.N_root_x, sim.N_root_y, sim.N_root_z = nx, 2, 1  # z periodic: one tall root box
    sim.N_ghost_x, sim.N_ghost_y, sim.N_ghost_z = 2, 2, 0
    sim.dt = 1e-3 * TWO_PI / omega
    return sim


def rebound_accelerations(sim) -> np.ndarray:
    """Gravity of REBOUND's tree at the current positions (N, 3) [m s^-2]."""
    import rebound

    rebound.clibrebound.reb_simulation_update_acceleration(ctypes.byref(sim))
    return np.array([[p.ax, p.ay, p.az] for p in sim.particles])


def contract_errors(theta: float, offsets=(0.3, 0.4999)) -> dict:
    """Force error of REBOUND's tree and of ringsim's defaults against slab Ewald.

    REBOUND's root boxes are cubes, so the contract layer (583 m x 233 m) is stretched to
    582.5 m x 233 m (5 x 2 root boxes of 116.5 m); both codes see that same layer.
    """
    pos, mass = contract_layer()
    ly = CONTRACT_LY
    lx = 2.5 * ly
    pos[:, 0] *= lx / CONTRACT_LX
    sigma = mass.sum() / (lx * ly)
    solver = SelfGravity.from_settings(lx, ly, resolve_settings(lx, ly, sigma))
    out = {}
    for frac in offsets:
        offset = frac * ly
        exact = exact_accelerations(pos, mass, lx, ly, offset)
        sim = rebound_simulation(lx, ly, theta)
        sim.t = offset / (1.5 * OMEGA_SATURN * lx)  # REBOUND's shift is 1.5 Omega L_x t
        for p, m in zip(pos, mass, strict=True):
            sim.add(m=float(m), r=1.0, x=float(p[0]), y=float(p[1]), z=float(p[2]))
        reb = force_errors(rebound_accelerations(sim), exact, mass)
        ours = force_errors(solver.accelerations(pos, mass, offset), exact, mass)
        out[f"{frac:g}"] = {"rebound": reb, "ringsim": ours}
    return out


def initial_patch(seed: int = 1):
    """The patch's particle state in SI units from ringsim's own initial state."""
    from ringsim.config import BoxConfig, RunConfig
    from ringsim.engine import initial_state

    par = patch_parameters(RHO)
    box = BoxConfig(omegaz=1.0, tau=1.4, n=par["n"], lx=par["lx"], ly=par["ly"])
    state, _, _ = initial_state(RunConfig(box=box, seed=seed))
    r = par["radius_m"]
    return state[:, :3] * r, state[:, 3:] * r * OMEGA_SATURN, par


def run_rebound(orbits: float, relax: float, theta: float, seed: int = 1) -> dict:
    pos, vel, par = initial_patch(seed)
    sim = rebound_simulation(par["lx_m"], par["ly_m"], theta)
    from rebound.simulation import CORFF

    sim.collision = "tree"
    keep: list = []
    _set_hardsphere(sim, "c", keep)  # REBOUND's C resolver, no Python per pair
    law = BridgesLaw(build_restitution_library(), vc=V_B)
    cor = CORFF(law.address)
    keep.append(cor)
    sim._coefficient_of_restitution = cor
    sim.minimum_collision_velocity = 1e-3 * par["radius_m"] * OMEGA_SATURN
    for p, v in zip(pos, vel, strict=True):
        sim.add(
            m=par["mass_kg"], r=par["radius_m"], x=p[0], y=p[1], z=p[2],
            vx=v[0], vy=v[1], vz=v[2],
        )  # fmt: skip
    period = TWO_PI / OMEGA_SATURN
    sim.integrate(relax * period, exact_finish_time=0)
    law.reset()
    t0 = time.perf_counter()
    sim.integrate(sim.t + orbits * period, exact_finish_time=0)
    wall = time.perf_counter() - t0
    return {"n": par["n"], "orbits": orbits, "s_per_orbit": wall / orbits, "impacts": law.count}


def time_restart(sim, repeat: int = 10, seed: int = 1) -> float:
    """Best-of-``repeat`` CPU seconds of the frame restart after a velocity change.

    Every particle's velocity is changed a little (as a gravity kick does), which
    invalidates every prediction and allowance; ``start_frame`` then redoes them
    (allowances, neighbour lists, first predictions, queue), each time on a copy.
    """
    from ringsim.kernels.frame import Box, Lists, start_frame
    from ringsim.kernels.layout import N_DIAG

    rng = np.random.default_rng(seed)
    kick = 1e-3 * rng.normal(size=(sim.state.shape[0], 3))
    sim.perturb_velocities(lambda s: s[:, 3:] + kick)
    box = Box(sim.lx, sim.ly, sim.offset, sim.cfg.box.omegaz)
    lists = Lists(sim._nb, sim._nbimg, sim._nbcount)
    best = math.inf
    for _ in range(repeat):
        ref = sim.state.copy()
        diag = np.zeros(N_DIAG)
        t0 = time.process_time()
        status, _ = start_frame(ref, sim.radius, box, sim.cfg.frame_length, lists, sim._work, diag)
        best = min(best, time.process_time() - t0)
        if status != 0:
            raise RuntimeError(f"frame status {status}")
    return best


def run_ringsim(orbits: float, relax: float, seed: int = 1) -> dict:
    """Wall s/orbit of the patch, and the cost of one kick split into its parts.

    The kick is one gravity evaluation (the mesh and pair parts, plus putting the
    particles in identity order and the momentum diagnostic: the run's mean, wall
    time) and the frame restart that the changed velocities force (:func:`time_restart`,
    on the state at the end of the run). At one kick per frame the engine restarts
    every frame anyway, so the restart is also part of the same run without gravity.
    """
    run_selfgravity(rho=RHO, lx_lambda=2, ly_lambda=1, relax=0.0, orbits=0.05)  # compile
    ds, runner = run_selfgravity(rho=RHO, relax=relax, orbits=orbits, seed=seed)
    sim = runner.sim
    walls = np.asarray(sim.interval_wall)
    n_relax = int(round(relax * sim.cfg.intervals_per_orbit))
    wall = float(walls[n_relax:].sum())
    grav = sim.acceleration.diagnostics
    gravity_ms = 1e3 * grav["seconds"] / max(grav["evaluations"], 1)
    restart_ms = 1e3 * time_restart(sim)
    per_orbit = sim.cfg.frames_per_orbit
    return {
        "n": int(ds["n"]),
        "orbits": orbits,
        "s_per_orbit": wall / orbits,
        "kicks_per_orbit": per_orbit,
        "gravity_ms_per_kick": gravity_ms,
        "restart_ms": restart_ms,
        "kick_ms": gravity_ms + restart_ms,
        "gravity_fraction": gravity_ms * 1e-3 * per_orbit / (wall / orbits),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--orbits", type=float, default=1.0, help="timed orbits per code")
    parser.add_argument("--relax", type=float, default=0.2, help="untimed orbits first")
    parser.add_argument("--theta", type=float, default=0.5, help="REBOUND opening angle")
    parser.add_argument("--codes", default="ringsim,rebound", help="which codes to time")
    parser.add_argument("--json", default=None, help="write the numbers to this file")
    args = parser.parse_args(argv)
    result = {"theta": args.theta, "force_error": contract_errors(args.theta)}
    for frac, errs in result["force_error"].items():
        print(
            f"force error at offset {frac} L_y: ringsim rms {errs['ringsim']['rms']:.2%} "
            f"worst {errs['ringsim']['worst']:.2%}; REBOUND tree rms "
            f"{errs['rebound']['rms']:.2%} worst {errs['rebound']['worst']:.2%}",
            flush=True,
        )
    codes = args.codes.split(",")
    if "ringsim" in codes:
        result["ringsim"] = run_ringsim(args.orbits, args.relax)
        rs = result["ringsim"]
        print(
            f"ringsim: {rs['s_per_orbit']:.2f} s/orbit; one kick {rs['kick_ms']:.1f} ms = "
            f"gravity {rs['gravity_ms_per_kick']:.1f} (run mean, wall) + frame restart "
            f"{rs['restart_ms']:.1f} (best of 10, CPU); gravity {rs['gravity_fraction']:.0%} "
            f"of the run at {rs['kicks_per_orbit']} kicks per orbit",
            flush=True,
        )
    if "rebound" in codes:
        result["rebound"] = run_rebound(args.orbits, args.relax, args.theta)
        print(f"REBOUND: {result['rebound']['s_per_orbit']:.2f} s/orbit", flush=True)
    if "ringsim" in result and "rebound" in result:
        ratio = result["rebound"]["s_per_orbit"] / result["ringsim"]["s_per_orbit"]
        result["speed_ratio"] = ratio
        print(f"speed ratio REBOUND / ringsim: {ratio:.1f}")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
