"""Cost of one self-gravity kick and force error of the solver settings.

Kick cost: the rho = 225 kg m^-3 Fig. 1 configuration of Salo et al. (2001) (r = 2 m,
L = 583 m x 233 m, tau = 1.4, N = 15,133 particles, sigma = 840 kg m^-2): particles
uniform in the plane, z ~ N(0, --thickness), one call of the mesh part and one of
the pair part of ``SelfGravity`` timed separately (best of --repeat after a warm-up;
the engine's frame restart after a kick is *not* included).  Times are best-of-N
process CPU times (single-threaded, so equal to the wall time on a free core).  Force error: the
200-particle contract layer (:mod:`ringsim.gravity.checks`) against the slab-Ewald
reference at the shear offsets --offsets (fractions of L_y).

Settings measured: the production defaults (``resolve_settings`` with nothing given);
the paper's setting (256 x 64 x 8, r_cut = lambda_cr / 5) with r_s = r_cut / 5.5 and
TSC / cubic-z weights ("paper"), with CIC / linear-z weights ("paper-cic"), and with
r_s = r_cut / 4.5 ("paper-4.5"); plus any ``--extra GRID:RCUT`` pairs.
Single-threaded (NUMBA_NUM_THREADS = 1, one FFTW thread); ``--threads 1,2`` also times
the default pair part on 1 and 2 threads (wall time; numba then gets 2).

    python benchmarks/gravity.py [--repeat 5] [--extra 256x128x8:15] [--threads 1,2] \\
        [--json out.json]
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from thread_setup import single_threaded_except_numba  # noqa: E402

single_threaded_except_numba(sys.argv[1:])

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from ringsim.gravity.assign import deposit, interpolate  # noqa: E402
from ringsim.gravity.checks import (  # noqa: E402
    CONTRACT_LX,
    CONTRACT_LY,
    CONTRACT_SIGMA,
    contract_layer,
    force_errors,
)
from ringsim.gravity.ewald import reduce_offset  # noqa: E402
from ringsim.gravity.green import apply_green  # noqa: E402
from ringsim.gravity.params import G_SI, lambda_cr, particle_parameters  # noqa: E402
from ringsim.gravity.solver import (  # noqa: E402
    SelfGravity,
    exact_accelerations,
    parse_grid,
    resolve_settings,
)


def fig1_layer(thickness: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """N = 15,133 equal particles (r = 2 m, rho = 225) in 583 m x 233 m."""
    par = particle_parameters(225.0, 1.4, 450.0, CONTRACT_LX, CONTRACT_LY)
    rng = np.random.default_rng(seed)
    n = par["n"]
    pos = np.column_stack(
        [
            rng.uniform(-0.5 * CONTRACT_LX, 0.5 * CONTRACT_LX, n),
            rng.uniform(-0.5 * CONTRACT_LY, 0.5 * CONTRACT_LY, n),
            rng.normal(0.0, thickness, n),
        ]
    )
    # in memory the engine keeps particles sorted by 4 m cells (Simulation._sort_spatially)
    cell = 4.0
    ix = ((pos[:, 0] / CONTRACT_LX + 0.5) * int(CONTRACT_LX / cell)).astype(np.int64)
    iy = ((pos[:, 1] / CONTRACT_LY + 0.5) * int(CONTRACT_LY / cell)).astype(np.int64)
    pos = pos[np.argsort(ix * int(CONTRACT_LY / cell) + iy, kind="stable")]
    return np.ascontiguousarray(pos), np.full(n, par["mass"])


def _best(func, repeat: int) -> float:
    """Best-of-``repeat`` CPU time of this process [ms].

    CPU time, not wall time: on a shared machine the wall time of a 10 ms call
    includes whatever the other processes took; the single-threaded CPU time is the
    cost on one free core.
    """
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        func()
        best = min(best, time.process_time() - t0)
    return 1e3 * best


def time_kick(solver: SelfGravity, pos, mass, offset: float, repeat: int) -> dict:
    """Best-of-``repeat`` CPU times [ms] of the kick's parts (after a warm-up call)."""
    pos = solver.in_box(pos, offset)
    solver.accelerations(pos, mass, offset)  # compile and warm up
    out = {
        "mesh_ms": _best(lambda: solver.mesh_accelerations(pos, mass, offset), repeat),
        "pairs_ms": _best(lambda: solver.pair_accelerations(pos, mass, offset), repeat),
        "wrap_ms": _best(lambda: solver.in_box(pos, offset), repeat),
    }
    out["total_ms"] = out["mesh_ms"] + out["pairs_ms"] + out["wrap_ms"]
    out["pairs_per_particle"] = 2.0 * solver.last_pairs / pos.shape[0]
    mesh = solver.mesh
    if mesh is not None:
        # the mesh's stages, timed separately (their sum is a lower bound of mesh_ms)
        s = reduce_offset(offset, solver.ly) / solver.lx
        z0, dz, k, nz = mesh.planes(pos[:, 2])
        mesh._use(nz)
        ptab, dtab, h = mesh._table(k, dz, nz)
        out["planes"] = nz
        acc = np.empty((pos.shape[0], 3))
        args = (solver.lx, solver.ly, s)
        out["stages_ms"] = {
            "deposit": _best(
                lambda: deposit(pos, mass, *args, z0, dz, mesh.order, mesh.zorder, mesh._rho),
                repeat,
            ),
            "fft_forward": _best(mesh._forward, repeat),
            "green": _best(
                lambda: apply_green(
                    mesh._rhohat,
                    *args,
                    mesh.rs,
                    mesh.g,
                    ptab,
                    dtab,
                    h,
                    mesh.order,
                    mesh.deconvolve,
                    mesh._fhat,
                ),
                repeat,
            ),
            "fft_inverse": _best(mesh._backward, repeat),
            "interpolate": _best(
                lambda: interpolate(pos, *args, z0, dz, mesh.order, mesh.zorder, mesh._field, acc),
                repeat,
            ),
        }
    return out


def time_pairs_threads(st, pos, mass, offset: float, threads: list[int], repeat: int) -> dict:
    """Best-of-``repeat`` *wall* times [ms] of the pair part per thread count (CPU time
    would add the threads up); run it on an otherwise idle machine."""
    lx, ly = CONTRACT_LX, CONTRACT_LY
    out = {}
    for t in threads:
        solver = SelfGravity.from_settings(lx, ly, st, threads=t)
        p = solver.in_box(pos, offset)
        solver.pair_accelerations(p, mass, offset)  # compile and warm up
        best = float("inf")
        for _ in range(repeat):
            t0 = time.perf_counter()
            solver.pair_accelerations(p, mass, offset)
            best = min(best, time.perf_counter() - t0)
        out[t] = 1e3 * best
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=30, help="best of this many calls")
    ap.add_argument("--thickness", type=float, default=2.5, help="rms z of the layer [m]")
    ap.add_argument("--offsets", default="0.3,0.4999", help="shear offsets / L_y")
    ap.add_argument("--extra", default="", help="comma list GRID:RCUT, e.g. 256x128x8:15")
    ap.add_argument("--json", default=None, help="write the results here")
    ap.add_argument(
        "--threads",
        default="",
        help="comma list of thread counts: also time the default pair part with each (wall "
        "time, best of --repeat; numba uses at most NUMBA_NUM_THREADS)",
    )
    args = ap.parse_args(argv)

    lx, ly = CONTRACT_LX, CONTRACT_LY
    lam = lambda_cr(CONTRACT_SIGMA)
    paper = {"grid": (256, 64, 8), "rcut": lam / 5.0}
    cases = {
        "default": resolve_settings(lx, ly, CONTRACT_SIGMA),
        # the paper's grid and cutoff; r_s = r_cut / 5.5 as in docs/gravity.md §7
        "paper": resolve_settings(lx, ly, CONTRACT_SIGMA, rs=paper["rcut"] / 5.5, **paper),
        "paper-cic": resolve_settings(
            lx, ly, CONTRACT_SIGMA, rs=paper["rcut"] / 5.5, order=2, zorder=2, **paper
        ),
        # the paper's grid and cutoff with this solver's split ratio r_s = r_cut / 4.5
        "paper-4.5": resolve_settings(lx, ly, CONTRACT_SIGMA, **paper),
    }
    for item in filter(None, args.extra.split(",")):
        grid, rcut = item.split(":")
        cases[item] = resolve_settings(
            lx, ly, CONTRACT_SIGMA, grid=parse_grid(grid), rcut=float(rcut)
        )
    offsets = [float(f) for f in args.offsets.split(",")]
    pos200, m200 = contract_layer(1)
    exact = {f: exact_accelerations(pos200, m200, lx, ly, f * ly, G_SI) for f in offsets}
    big_pos, big_mass = fig1_layer(args.thickness)
    results = {}
    print(f"lambda_cr = {lam:.2f} m; kick at N = {big_pos.shape[0]}, one core")
    for name, st in cases.items():
        solver = SelfGravity.from_settings(lx, ly, st)
        row = {"settings": st.describe()}
        for f in offsets:
            e = force_errors(solver.accelerations(pos200, m200, f * ly), exact[f], m200)
            row[f"offset_{f}"] = e
        row.update(time_kick(solver, big_pos, big_mass, 0.3 * ly, args.repeat))
        results[name] = row
        errs = "  ".join(
            f"D={f}Ly: rms {row[f'offset_{f}']['rms']:.2%} worst {row[f'offset_{f}']['worst']:.2%}"
            f" |sum ma|/sum m|a| {row[f'offset_{f}']['momentum']:.1e}"
            for f in offsets
        )
        print(f"{name:>9}: {st.describe()}")
        print(f"          {errs}")
        planes = f", {row['planes']} z planes" if "planes" in row else ""
        print(
            f"          kick: mesh {row['mesh_ms']:.1f} ms + pairs {row['pairs_ms']:.1f} ms"
            f" + wrap {row['wrap_ms']:.1f} ms = {row['total_ms']:.1f} ms"
            f" ({row['pairs_per_particle']:.0f} partners/particle"
            f"{planes})"
        )
        if "stages_ms" in row:
            print(
                "          mesh stages: "
                + ", ".join(f"{k} {v:.2f}" for k, v in row["stages_ms"].items())
                + " ms"
            )
    if args.threads:
        counts = [int(t) for t in args.threads.split(",")]
        wall = time_pairs_threads(
            cases["default"], big_pos, big_mass, 0.3 * ly, counts, args.repeat
        )
        results["pairs_wall_ms_by_threads"] = wall
        print(
            "pairs (default settings), wall time: "
            + ", ".join(f"{t} thread(s) {ms:.1f} ms" for t, ms in wall.items())
        )
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
