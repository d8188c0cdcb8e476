"""REBOUND peer for the ringsim benchmark: the same shearing-box problem in REBOUND.

Problem (units r = 1, 1/Omega = 1): N identical hard spheres of radius 1 in a square
shearing box, L_x = L_y = sqrt(N pi / tau), vertical frequency Omega_z, Bridges et al.
restitution eps_n = min(1, (v_n / v_c)^-0.234), v_c = 0.3959 r Omega, frictionless,
spin-free, no gravity.

REBOUND set-up (after REBOUND's shearing-sheet example, code written for this benchmark):
  * integrator "sei" (symplectic epicycle integrator), OMEGA = 1, OMEGAZ = Omega_z/Omega,
  * boundary "shear", gravity "none",
  * collision "tree" (or "linetree"), collision_resolve = REBOUND's C hard-sphere resolver,
  * coefficient_of_restitution = ``bridges_cor`` from ``restitution_bridges.c``, compiled
    here with gcc into a shared library and handed to REBOUND as a raw C function pointer
    (no Python in the collision path),
  * dt = 1e-3 orbit = 2 pi 1e-3 / Omega,
  * 2 x 2 root boxes in x, y of side L/2 (as the shearing-sheet example), as many root
    boxes in z as needed to hold the layer, ghost boxes (2, 2, 0).

Only this module's ``run_rebound`` is used by ``benchmarks/run.py``; it can also be run on
its own: ``python benchmarks/rebound_peer.py --tau 1 --relax 1 --orbits 1``.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import shutil
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
C_SOURCE = HERE / "restitution_bridges.c"
DEFAULT_BUILD_DIR = HERE / "out" / "build"

TWO_PI = 2.0 * math.pi
STEPS_PER_ORBIT = 1000  # default dt = 1e-3 orbit
BRIDGES_VC = 0.077e-3 / 1.945e-4  # = 0.3959 r Omega (v_B = 0.077 mm/s, r = 1 m, Omega = 1.945e-4/s)
BRIDGES_EXPONENT = -0.234


# --------------------------------------------------------------------------------------
# The C coefficient of restitution
# --------------------------------------------------------------------------------------
def build_restitution_library(build_dir: Path = DEFAULT_BUILD_DIR, cc: str | None = None) -> Path:
    """Compile restitution_bridges.c into a shared library (again only if it is stale)."""
    build_dir = Path(build_dir)
    build_dir.mkdir(parents=True, exist_ok=True)
    lib = build_dir / "librestitution_bridges.so"
    if lib.exists() and lib.stat().st_mtime >= C_SOURCE.stat().st_mtime:
        return lib
    cc = cc or os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    if not cc:
        raise RuntimeError("no C compiler found (need gcc or cc, or set CC)")
    tmp = lib.with_suffix(f".so.tmp{os.getpid()}")
    cmd = [cc, "-O2", "-shared", "-fPIC", "-o", str(tmp), str(C_SOURCE), "-lm"]
    subprocess.run(cmd, check=True)
    os.replace(tmp, lib)
    return lib


class BridgesLaw:
    """ctypes handle on the compiled restitution function and its impact counter."""

    def __init__(self, lib_path: Path, vc: float = BRIDGES_VC, exponent: float = BRIDGES_EXPONENT):
        self.lib = ctypes.CDLL(str(lib_path))
        self.lib.bridges_set_params.argtypes = [ctypes.c_double, ctypes.c_double]
        self.lib.bridges_set_params.restype = None
        self.lib.bridges_get_count.argtypes = []
        self.lib.bridges_get_count.restype = ctypes.c_int64
        self.lib.bridges_reset_count.argtypes = []
        self.lib.bridges_reset_count.restype = None
        self.lib.bridges_cor.argtypes = [ctypes.c_void_p, ctypes.c_double]
        self.lib.bridges_cor.restype = ctypes.c_double
        self.lib.bridges_set_params(vc, exponent)
        # Address of the C function: a CFUNCTYPE built from an integer address is a plain
        # C function pointer; built from a Python callable (including a ctypes function
        # object) it would be a libffi thunk that calls back into Python.
        self.address = ctypes.cast(self.lib.bridges_cor, ctypes.c_void_p).value

    @property
    def count(self) -> int:
        return int(self.lib.bridges_get_count())

    def reset(self) -> None:
        self.lib.bridges_reset_count()

    def eps(self, v: float) -> float:
        return float(self.lib.bridges_cor(None, v))


# --------------------------------------------------------------------------------------
# Initial conditions
# --------------------------------------------------------------------------------------
def box_size(n: int, tau: float, radius: float = 1.0) -> float:
    """Side of the square box giving optical depth tau = N pi r^2 / L^2."""
    return math.sqrt(n * math.pi * radius**2 / tau)


def z_spread(tau: float) -> float:
    """Half-thickness (in r) of the initial, dilute layer: roughly +-(3 tau + 2) r."""
    return 3.0 * tau + 2.0


def initial_conditions(
    n: int, tau: float, seed: int, radius: float = 1.0, sigma_v: float = 2.0, omega: float = 1.0
) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Non-overlapping uniform positions and shear flow plus Gaussian velocities.

    Returns (pos[n, 3], vel[n, 3], L, zmax). Positions fill |x|, |y| < L/2 and
    |z| < zmax; overlaps are rejected with periodic minimum-image distances in x and y
    (the box is exactly periodic at t = 0). Velocities are (0, -1.5 Omega x, 0) plus
    N(0, sigma_v^2) per component.
    """
    rng = np.random.default_rng(seed)
    L = box_size(n, tau, radius)
    zmax = z_spread(tau) * radius
    d2min = (2.0 * radius) ** 2
    # Cell list of accepted particles so each trial costs O(1).
    ncell = max(1, int(L // (2.0 * radius)))
    csize = L / ncell
    nz = max(1, int((2.0 * zmax) // (2.0 * radius)))
    czsize = 2.0 * zmax / nz
    cells: dict[tuple[int, int, int], list[int]] = {}
    pos = np.empty((n, 3))
    k = 0
    trials = 0
    while k < n:
        trials += 1
        if trials > 2000 * n:
            raise RuntimeError(f"could not place {n} non-overlapping spheres (tau={tau})")
        p = rng.uniform((-L / 2, -L / 2, -zmax + radius), (L / 2, L / 2, zmax - radius))
        ci = int((p[0] + L / 2) / csize) % ncell
        cj = int((p[1] + L / 2) / csize) % ncell
        ck = min(nz - 1, int((p[2] + zmax) / czsize))
        ok = True
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for dk in (-1, 0, 1):
                    for m in cells.get(((ci + di) % ncell, (cj + dj) % ncell, ck + dk), ()):
                        d = p - pos[m]
                        d[0] -= L * round(d[0] / L)
                        d[1] -= L * round(d[1] / L)
                        if d @ d < d2min:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            pos[k] = p
            cells.setdefault((ci, cj, ck), []).append(k)
            k += 1
    vel = rng.normal(0.0, sigma_v, size=(n, 3))
    vel[:, 1] += -1.5 * omega * pos[:, 0]
    return pos, vel, L, zmax


# --------------------------------------------------------------------------------------
# Diagnostics
# --------------------------------------------------------------------------------------
def kinetic_temperature(pos: np.ndarray, vel: np.ndarray, omega: float = 1.0) -> float:
    """T = (1/3) < |v - (0, -1.5 Omega x, 0)|^2 >."""
    dv = vel.copy()
    dv[:, 1] += 1.5 * omega * pos[:, 0]
    return float(np.mean(np.sum(dv * dv, axis=1)) / 3.0)


def overlap_stats(pos: np.ndarray, L: float, radius: float = 1.0) -> tuple[int, float]:
    """(number of overlapping pairs, deepest penetration 2r - d) at one instant.

    Periodic in y; pairs across the shear-periodic x boundary are ignored (x is treated
    as open), which slightly undercounts.
    """
    from scipy.spatial import cKDTree

    q = pos.copy()
    q[:, 1] = np.mod(q[:, 1] + L / 2, L)
    q[q[:, 1] >= L, 1] = 0.0  # np.mod can round up to L
    big = 4.0 * (np.abs(pos[:, [0, 2]]).max() + 10.0 * radius)
    q[:, 0] += big / 2
    q[:, 2] += big / 2
    tree = cKDTree(q, boxsize=[big, L, big])
    pairs = tree.query_pairs(2.0 * radius, output_type="ndarray")
    if len(pairs) == 0:
        return 0, 0.0
    d = q[pairs[:, 0]] - q[pairs[:, 1]]
    d[:, 1] -= L * np.round(d[:, 1] / L)
    dist = np.sqrt(np.sum(d * d, axis=1))
    return int(len(pairs)), float(np.max(2.0 * radius - dist))


# --------------------------------------------------------------------------------------
# The run
# --------------------------------------------------------------------------------------
@dataclass
class ReboundConfig:
    n: int = 1000
    tau: float = 1.0
    omegaz: float = 3.6
    relax: float = 5.0  # orbits
    orbits: float = 5.0  # orbits in the averaging window
    seed: int = 1
    collision: str = "tree"  # or "linetree"
    resolve: str = "c"  # "c": raw C pointer; "setter": sim.collision_resolve = "hardsphere"
    min_collision_velocity: float = 1e-3  # r Omega, as REBOUND's shearing-sheet example
    samples_per_orbit: int = 20
    n_root_xy: int = 2
    steps_per_orbit: int = STEPS_PER_ORBIT  # dt = 2 pi / steps_per_orbit
    vc: float = BRIDGES_VC
    sigma_v: float = 2.0
    build_dir: str = str(DEFAULT_BUILD_DIR)


def _set_hardsphere(sim, mode: str, keep: list) -> None:
    import rebound
    from rebound.simulation import COLRFF

    if mode == "setter":
        # The documented Python route.  In rebound 5.x this wraps the ctypes function
        # object of reb_collision_resolve_hardsphere in a CFUNCTYPE, i.e. a libffi
        # thunk that calls back into Python on every candidate pair.
        sim.collision_resolve = "hardsphere"
    elif mode == "c":
        addr = ctypes.cast(rebound.clibrebound.reb_collision_resolve_hardsphere, ctypes.c_void_p)
        fp = COLRFF(addr.value)
        keep.append(fp)  # keep the ctypes object alive as long as the simulation
        sim._collision_resolve = fp
    else:
        raise ValueError(f"unknown resolve mode {mode!r}")


def run_rebound(cfg: ReboundConfig, log=print) -> dict:
    """Relax, then measure a window; returns a dict of results (JSON-serialisable)."""
    import rebound
    from rebound.simulation import CORFF

    law = BridgesLaw(build_restitution_library(Path(cfg.build_dir)), vc=cfg.vc)
    pos, vel, L, zmax = initial_conditions(cfg.n, cfg.tau, cfg.seed, sigma_v=cfg.sigma_v)

    sim = rebound.Simulation()
    sim.OMEGA = 1.0
    sim.OMEGAZ = cfg.omegaz
    sim.G = 0.0
    sim.rand_seed = cfg.seed  # REBOUND shuffles each step's collision list with rand_r
    spo = cfg.steps_per_orbit
    sim.dt = TWO_PI / spo
    sim.integrator = "sei"
    sim.boundary = "shear"
    sim.gravity = "none"
    sim.collision = cfg.collision
    root = L / cfg.n_root_xy
    # z is periodic in REBOUND's shear boundary and has no ghost boxes, so the box must
    # hold the whole layer with room to spare.
    z_need = 1.5 * zmax + 3.0
    n_root_z = max(1, math.ceil(2.0 * z_need / root))
    sim.root_size = root
    sim.N_root_x = cfg.n_root_xy
    sim.N_root_y = cfg.n_root_xy
    sim.N_root_z = n_root_z
    sim.N_ghost_x = 2
    sim.N_ghost_y = 2
    sim.N_ghost_z = 0
    keep: list = []
    _set_hardsphere(sim, cfg.resolve, keep)
    cor = CORFF(law.address)  # raw C function pointer
    keep.append(cor)
    sim._coefficient_of_restitution = cor
    sim.minimum_collision_velocity = cfg.min_collision_velocity
    for p, v in zip(pos, vel, strict=True):
        sim.add(m=1.0, r=1.0, x=p[0], y=p[1], z=p[2], vx=v[0], vy=v[1], vz=v[2])
    assert sim.N == cfg.n

    xyz = np.zeros((cfg.n, 3))
    vxyz = np.zeros((cfg.n, 3))

    def snapshot():
        sim.serialize_particle_data(xyz=xyz, vxvyvz=vxyz)
        return xyz, vxyz

    # Relaxation
    relax_steps = round(cfg.relax * spo)
    t0 = time.perf_counter()
    if relax_steps:
        sim.steps(relax_steps)
    relax_wall = time.perf_counter() - t0
    relax_impacts = law.count
    p_, v_ = snapshot()
    T_end_relax = kinetic_temperature(p_, v_)

    # Measurement window: time only the integration calls, sample in between.
    law.reset()
    log0 = sim.collisions_log_n
    chunk = max(1, spo // cfg.samples_per_orbit)
    n_steps = round(cfg.orbits * spo)
    wall = 0.0
    cpu = 0.0
    temps = []
    n_overlap = []
    max_pen = 0.0
    zabs_max = 0.0
    done = 0
    while done < n_steps:
        k = min(chunk, n_steps - done)
        w0, c0 = time.perf_counter(), time.process_time()
        sim.steps(k)
        wall += time.perf_counter() - w0
        cpu += time.process_time() - c0
        done += k
        p_, v_ = snapshot()
        temps.append(kinetic_temperature(p_, v_))
        npairs, pen = overlap_stats(p_, L)
        n_overlap.append(npairs)
        max_pen = max(max_pen, pen)
        zabs_max = max(zabs_max, float(np.abs(p_[:, 2]).max()))
    impacts = law.count
    impacts_log = int(sim.collisions_log_n - log0)
    orbits = n_steps / spo
    dt_window = orbits * TWO_PI  # in 1/Omega
    box_z = root * n_root_z
    variant = []
    if cfg.collision != "tree":
        variant.append(cfg.collision)
    if cfg.resolve != "c":
        variant.append(f"resolve={cfg.resolve}")
    if spo != STEPS_PER_ORBIT:
        variant.append(f"{spo}steps/orbit")
    res = {
        "code": "rebound" + (f"[{','.join(variant)}]" if variant else ""),
        "n": cfg.n,
        "tau": cfg.tau,
        "omegaz": cfg.omegaz,
        "orbits": orbits,
        "relax": cfg.relax,
        "seed": cfg.seed,
        "wall_time_s": wall,
        "cpu_time_s": cpu,
        "s_per_orbit": wall / orbits,
        "n_impacts": impacts,
        "n_impacts_rebound_log": impacts_log,
        "impacts_per_s": impacts / wall if wall > 0 else float("nan"),
        "T": float(np.mean(temps)),
        "wc_over_omega": 2.0 * impacts / (cfg.n * dt_window),
        "impacts_per_orbit": impacts / orbits,
        "relax_wall_time_s": relax_wall,
        "relax_impacts": relax_impacts,
        "T_end_of_relax": T_end_relax,
        "overlapping_pairs_mean": float(np.mean(n_overlap)),
        "overlap_max_penetration_r": max_pen,
        "z_abs_max": zabs_max,
        "n_end": int(sim.N),
        "box": {"Lx": L, "Ly": L, "Lz": box_z, "n_root": [cfg.n_root_xy, cfg.n_root_xy, n_root_z]},
        "settings": {
            **{k: v for k, v in asdict(cfg).items() if k not in ("build_dir",)},
            "integrator": "sei",
            "boundary": "shear",
            "gravity": "none",
            "dt": sim.dt,
            "N_ghost": [2, 2, 0],
            "coefficient_of_restitution": "C (restitution_bridges.c), raw function pointer",
        },
    }
    if zabs_max > 0.45 * box_z:
        log(f"  warning: |z| reached {zabs_max:.1f} r, box half-height {box_z / 2:.1f} r")
    if sim.N != cfg.n:
        log(f"  warning: REBOUND lost particles: N = {sim.N}")
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--tau", type=float, default=1.0)
    ap.add_argument("--omegaz", type=float, default=3.6)
    ap.add_argument("--relax", type=float, default=5.0)
    ap.add_argument("--orbits", type=float, default=5.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--collision", choices=["tree", "linetree"], default="tree")
    ap.add_argument("--resolve", choices=["c", "setter"], default="c")
    ap.add_argument("--n-root-xy", type=int, default=2)
    ap.add_argument("--steps-per-orbit", type=int, default=STEPS_PER_ORBIT)
    args = ap.parse_args(argv)
    cfg = ReboundConfig(
        n=args.n,
        tau=args.tau,
        omegaz=args.omegaz,
        relax=args.relax,
        orbits=args.orbits,
        seed=args.seed,
        collision=args.collision,
        resolve=args.resolve,
        n_root_xy=args.n_root_xy,
        steps_per_orbit=args.steps_per_orbit,
    )
    res = run_rebound(cfg)
    json.dump(res, sys.stdout, indent=2)
    print()
    return 0


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    sys.exit(main())
