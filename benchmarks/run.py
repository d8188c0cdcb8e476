"""Benchmark ringsim's event-driven shearing box against REBOUND on the same problem.

Problem (units: particle radius r = 1, orbital frequency Omega = 1): N identical hard
spheres in a square shearing box with optical depth tau = N pi r^2 / (Lx Ly), vertical
frequency Omega_z/Omega (default 3.6), Bridges et al. restitution
eps_n = min(1, (v_n/v_c)^-0.234) with v_c = 0.3959 r Omega, frictionless, spin-free,
no self-gravity.  Initial state: dilute layer (|z| < 3 tau + 2), shear flow plus
Gaussian velocities of 2 r Omega per component; it settles during the relaxation.

For each code and tau, after --relax orbits, a window of --orbits orbits is measured:
  s/orbit     wall seconds per orbit in the window (single thread)
  impacts/s   impacts in the window / wall seconds of the window
  T           kinetic temperature (1/3)<|v - (0, -1.5 Omega x, 0)|^2>, window average
  w_c/Omega   impact frequency per particle, 2 N_impacts / (N dt_window)
  speed ratio REBOUND s/orbit / ringsim s/orbit  (> 1: ringsim is faster)

A scaling run (ringsim only) measures s/orbit and s/orbit/N for N = 1e3 ... 1e5 at tau = 1.
A frame profile (ringsim only) splits a frame into neighbour build, first predictions
and events, and times a frame restart after a global velocity change per particle
(N = 1e3, 1e4, 1e5 by default).

Results are printed as tables and written to JSON (default benchmarks/out/); --compare
OLD.json prints this run beside an earlier one.  Both codes run single-threaded
(NUMBA_NUM_THREADS = OMP_NUM_THREADS = 1 are set before anything is imported);
--threads 1,2 also runs ringsim with the first predictions of its frame restarts
on 2 threads, labelled "ringsim/2t" (same trajectories; wall time).

Examples:
  python benchmarks/run.py --codes ringsim,rebound --tau 0.25,1,2 --n 1000
  python benchmarks/run.py --codes rebound --tau 1 --relax 2 --orbits 2 --no-scaling
  python benchmarks/run.py --codes ringsim --tau 1 --scaling-max-n 10000
  python benchmarks/run.py --codes ringsim,rebound --tau 1,2 --threads 1,2
  python benchmarks/run.py --ringsim-mock --relax 0.2 --orbits 0.2   # exercise the runner
"""

from __future__ import annotations

import os
import sys

# Single-threaded for both codes (numba gets the largest --threads count, for ringsim's
# first predictions); must happen before numpy / numba / rebound load.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from thread_setup import single_threaded_except_numba  # noqa: E402

single_threaded_except_numba(sys.argv[1:])

import argparse  # noqa: E402
import datetime as _dt  # noqa: E402
import importlib.metadata as _md  # noqa: E402
import inspect  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402
import traceback  # noqa: E402
from pathlib import Path  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

TWO_PI = 2.0 * math.pi
DEFAULT_SCALING_N = "1000,3000,10000,30000,100000"
DEFAULT_PROFILE_N = "1000,10000,100000"
JSON_SCHEMA = "ringsim-benchmark/1"


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------
def _floats(s: str) -> list[float]:
    return [float(x) for x in s.split(",") if x.strip()]


def _ints(s: str) -> list[int]:
    return [int(float(x)) for x in s.split(",") if x.strip()]


def _version(dist: str) -> str | None:
    try:
        return _md.version(dist)
    except _md.PackageNotFoundError:
        return None


def machine_info() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        affinity = sorted(os.sched_getaffinity(0))
    except AttributeError:
        affinity = None
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    try:
        gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True, timeout=10)
        gcc = gcc.stdout.splitlines()[0] if gcc.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        gcc = None
    try:
        git = subprocess.run(
            ["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        commit = git.stdout.strip() if git.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        commit = None
    return {
        "cpu_model": cpu,
        "cpu_count": os.cpu_count(),
        "cpu_affinity": affinity,
        "load_average_at_start": load,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": _version("numpy"),
        "numba": _version("numba"),
        "xarray": _version("xarray"),
        "rebound": _version("rebound"),
        "ringsim": _version("ringsim"),
        "gcc": gcc,
        "git_commit": commit,
        "threads_env": {k: os.environ.get(k) for k in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS")},
    }


def _scalar(ds, name):
    """A scalar from an xarray Dataset: a data variable first, then an attribute."""
    if name in getattr(ds, "data_vars", {}):
        return ds[name].values.item()
    if name in getattr(ds, "coords", {}):
        return ds.coords[name].values.item()
    if name in getattr(ds, "attrs", {}):
        return ds.attrs[name]
    raise KeyError(name)


# --------------------------------------------------------------------------------------
# ringsim
# --------------------------------------------------------------------------------------
def mock_run_steady(omegaz, tau, n, orbits, relax, seed, law="bridges", vc_ratio=1.0):
    """Stand-in with run_steady's signature and outputs; numbers are synthetic.

    It sleeps a little so the timing path is exercised. Only used with --ringsim-mock.
    """
    import numpy as np
    import xarray as xr

    wc = 8.0 * tau  # made up
    T = 1.0 / (1.0 + tau)  # made up
    n_impacts = int(round(wc * n * orbits * TWO_PI / 2.0))
    wall = 1e-6 * n_impacts + 1e-6 * n * orbits * 100
    time.sleep(min(wall, 2.0))
    ds = xr.Dataset(
        {
            "T": ((), np.float64(T)),
            "wc_over_omega": ((), np.float64(wc)),
            "wall_time_s": ((), np.float64(wall)),
            "n_impacts": ((), np.int64(n_impacts)),
        },
        attrs={"orbits": float(orbits), "mock": 1},
    )
    return ds


def get_run_steady(mock: bool):
    """(run_steady, label, error). error is a string when the real one is unavailable."""
    if mock:
        return mock_run_steady, "ringsim[MOCK]", None
    try:
        from ringsim.experiments.steady import run_steady
    except Exception as exc:  # not written yet, or broken
        return None, "ringsim", f"{type(exc).__name__}: {exc}"
    return run_steady, "ringsim", None


def run_ringsim(run_steady, label, *, n, tau, omegaz, orbits, relax, seed, threads=1) -> dict:
    kwargs = {}
    if threads > 1:
        # first predictions on threads (ringsim.engine.Simulation); same trajectory
        label = f"{label}/{threads}t"
        if "threads" in inspect.signature(run_steady).parameters:
            kwargs["threads"] = threads
    # ringsim's run_steady also takes block_orbits (error-bar blocks, default 2 orbits),
    # which must not exceed the window; it does not change the measured means.
    if "block_orbits" in inspect.signature(run_steady).parameters:
        kwargs["block_orbits"] = min(2.0, orbits)
    w0, c0 = time.perf_counter(), time.process_time()
    ds = run_steady(
        omegaz=omegaz,
        tau=tau,
        n=n,
        orbits=orbits,
        relax=relax,
        seed=seed,
        law="bridges",
        vc_ratio=1.0,
        **kwargs,
    )
    call_wall = time.perf_counter() - w0
    call_cpu = time.process_time() - c0
    wall = float(_scalar(ds, "wall_time_s"))
    try:
        orb = float(_scalar(ds, "orbits"))
    except KeyError:
        orb = float(orbits)
    n_imp = int(_scalar(ds, "n_impacts"))
    res = {
        "code": label,
        "threads": threads,
        "n": n,
        "tau": tau,
        "omegaz": omegaz,
        "orbits": orb,
        "relax": relax,
        "seed": seed,
        "wall_time_s": wall,
        "s_per_orbit": wall / orb,
        "n_impacts": n_imp,
        "impacts_per_s": n_imp / wall if wall > 0 else float("nan"),
        "T": float(_scalar(ds, "T")),
        "wc_over_omega": float(_scalar(ds, "wc_over_omega")),
        "wc_over_omega_from_count": 2.0 * n_imp / (n * orb * TWO_PI),
        "impacts_per_orbit": n_imp / orb,
        "call_wall_time_s": call_wall,
        "call_cpu_time_s": call_cpu,
        "mock": "MOCK" in label,
    }
    for extra in ("T_err", "wc_over_omega_err", "overlap_count", "max_overlap_depth"):
        try:
            res[extra] = float(_scalar(ds, extra))
        except (KeyError, TypeError, ValueError):
            pass
    return res


def repeated(fn, repeat: int) -> dict:
    """Run fn() `repeat` times; keep the fastest result, record every timing.

    The runs are deterministic (same seed), so only the timing differs between them;
    the minimum is the least disturbed by other load on the machine.
    """
    results = [fn() for _ in range(max(1, repeat))]
    if any("error" in r for r in results):
        return next(r for r in results if "error" in r)
    best = min(results, key=lambda r: r["s_per_orbit"])
    best = dict(best)
    best["repeats"] = len(results)
    best["s_per_orbit_all"] = [r["s_per_orbit"] for r in results]
    return best


def warm_up(run_steady, omegaz, log) -> None:
    """Compile the numba kernels outside every timed window (a tiny run)."""
    t0 = time.perf_counter()
    kwargs = {}
    if "block_orbits" in inspect.signature(run_steady).parameters:
        kwargs["block_orbits"] = 0.05
    try:
        run_steady(omegaz=omegaz, tau=1.0, n=200, orbits=0.1, relax=0.05, seed=12345, **kwargs)
    except Exception as exc:
        log(f"  warm-up run failed ({type(exc).__name__}: {exc}); continuing")
        return
    log(f"  warm-up (JIT compile) {time.perf_counter() - t0:.1f} s")


def frame_profile(*, n, tau, omegaz, relax, seed, repeat, frames=5, threads=1) -> dict:
    """Per-frame cost split of ringsim on a relaxed layer, and the frame restart.

    After ``relax`` orbits, a few frames are timed phase by phase, each on a copy of
    the same state (best of ``repeat``): the neighbour build, the frame start
    (allowances, build, first prediction of every listed pair, event queue: what a
    frame restart after a global velocity change costs, since that invalidates all
    predictions and allowances) and the whole frame.  The restart is timed after
    every particle's velocity was changed (``Simulation.perturb_velocities``), as a
    self-gravity kick does.  Events = whole frame - frame start.  Timed in CPU time of
    this process (``time.process_time``): on a shared machine the wall clock also
    counts the time spent waiting for a core.  With ``threads`` > 1 the first predictions
    run on that many threads and the wall clock is used instead
    (CPU time would add the threads up).
    """
    import numpy as np

    from ringsim.config import BoxConfig, RunConfig
    from ringsim.engine import Simulation
    from ringsim.kernels.frame import ALLOWANCE_GROWTH, Box, Lists, advance_frame, start_frame
    from ringsim.kernels.layout import DIAG_IMPACTS, N_COLL, N_DIAG
    from ringsim.kernels.neighbours import build_neighbour_lists, frame_allowance

    cfg = RunConfig(box=BoxConfig(omegaz=omegaz, tau=tau, n=n), seed=seed, frames_per_orbit=100)
    sim = Simulation(cfg, threads=threads)
    sim.run_intervals(max(1, round(relax * cfg.intervals_per_orbit)))
    h = cfg.frame_length
    clock = time.perf_counter if threads > 1 else time.process_time
    best = {"build": math.inf, "restart": math.inf, "frame": math.inf}
    impacts = 0.0
    rng = np.random.default_rng(seed)
    for _ in range(frames):
        # a global velocity change: every prediction and allowance is invalid
        kick = 1e-3 * rng.normal(size=(n, 3))
        sim.perturb_velocities(lambda s, kick=kick: s[:, 3:] + kick)
        box = Box(sim.lx, sim.ly, sim.offset, omegaz)
        lists = Lists(sim._nb, sim._nbimg, sim._nbcount)
        for _ in range(max(1, repeat)):
            ref = sim.state.copy()
            diag = np.zeros(N_DIAG)
            t0 = clock()
            allowance = frame_allowance(ref, h, omegaz, ALLOWANCE_GROWTH)
            build_neighbour_lists(
                ref[:, :3].copy(), sim.radius, allowance, box, h, lists, diag, sim._work.build
            )
            t1 = clock()
            status, _ = start_frame(ref, sim.radius, box, h, lists, sim._work, diag)
            t2 = clock()
            ref = sim.state.copy()
            diag = np.zeros(N_DIAG)
            coll = np.zeros((cfg.n_zones, N_COLL))
            t3 = clock()
            status = advance_frame(
                ref, sim.radius, sim.mass, box, h, sim.law_id, sim.law_params,
                sim.last_impact.copy(), lists, coll, diag, sim._work,
            )  # fmt: skip
            t4 = clock()
            if status != 0:
                raise RuntimeError(f"frame status {status}; lists too short or frame too long")
            best["build"] = min(best["build"], t1 - t0)
            best["restart"] = min(best["restart"], t2 - t1)
            best["frame"] = min(best["frame"], t4 - t3)
            impacts = diag[DIAG_IMPACTS]
        sim.step_frame()
    events = best["frame"] - best["restart"]
    return {
        "code": "ringsim" if threads == 1 else f"ringsim/{threads}t",
        "threads": threads,
        "clock": "wall" if threads > 1 else "cpu",
        "n": n,
        "tau": tau,
        "omegaz": omegaz,
        "relax": relax,
        "seed": seed,
        "frames_per_orbit": cfg.frames_per_orbit,
        "build_us": 1e6 * best["build"],
        "first_predictions_us": 1e6 * (best["restart"] - best["build"]),
        "restart_us": 1e6 * best["restart"],
        "restart_us_per_particle": 1e6 * best["restart"] / n,
        "events_us": 1e6 * events,
        "impacts_per_frame": impacts,
        "events_us_per_impact": 1e6 * events / max(impacts, 1.0),
        "frame_us": 1e6 * best["frame"],
        "mean_list_length": float(sim._nbcount.mean()),
    }


def profile_rows(results):
    rows = []
    for r in results:
        if "error" in r:
            rows.append(
                [r["code"], str(r["n"]), _fmt(r["tau"], "g")] + ["-"] * 7 + [r["error"][:40]]
            )
            continue
        rows.append(
            [
                r["code"],
                str(r["n"]),
                _fmt(r["tau"], "g"),
                _fmt(r["build_us"], ".0f"),
                _fmt(r["first_predictions_us"], ".0f"),
                _fmt(r["restart_us_per_particle"], ".3f"),
                _fmt(r["impacts_per_frame"], ".0f"),
                _fmt(r["events_us_per_impact"], ".3f"),
                _fmt(r["frame_us"], ".0f"),
                _fmt(r["mean_list_length"], ".2f"),
                "wall time" if r.get("clock") == "wall" else "",
            ]
        )
    return rows


PROFILE_HEADERS = [
    "code",
    "N",
    "tau",
    "build us",
    "first pred us",
    "restart us/N",
    "impacts/frame",
    "events us/impact",
    "frame us",
    "list length",
    "note",
]


# --------------------------------------------------------------------------------------
# tables
# --------------------------------------------------------------------------------------
def _fmt(x, spec):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return format(x, spec)


def print_table(headers, rows, out=sys.stdout) -> None:
    widths = [
        max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)
    ]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))
    print(line, file=out)
    print("-" * len(line), file=out)
    for r in rows:
        print("  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)), file=out)


def cpu_over_wall(r) -> float | None:
    """CPU / wall time: well below 1 means the process waited for a core (shared machine).

    REBOUND: its measurement window; ringsim: the whole run_steady call (relax included).
    """
    if "cpu_time_s" in r and r.get("wall_time_s"):
        return r["cpu_time_s"] / r["wall_time_s"]
    if "call_cpu_time_s" in r and r.get("call_wall_time_s"):
        return r["call_cpu_time_s"] / r["call_wall_time_s"]
    return None


def comparison_rows(results):
    rows = []
    for r in results:
        if "error" in r:
            rows.append(
                [r["code"], _fmt(r["tau"], "g"), str(r["n"])]
                + ["-"] * (len(COMPARISON_HEADERS) - 4)
                + [r["error"][:40]]
            )
            continue
        rows.append(
            [
                r["code"],
                _fmt(r["tau"], "g"),
                str(r["n"]),
                _fmt(r["orbits"], "g"),
                _fmt(r["s_per_orbit"], ".3f"),
                _fmt(r["impacts_per_s"], ".3e"),
                _fmt(r["T"], ".4f"),
                _fmt(r["wc_over_omega"], ".3f"),
                _fmt(r["impacts_per_orbit"], ".0f"),
                _fmt(cpu_over_wall(r), ".2f"),
                "",
            ]
        )
    return rows


COMPARISON_HEADERS = [
    "code",
    "tau",
    "N",
    "orbits",
    "s/orbit",
    "impacts/s",
    "T[(rW)^2]",
    "w_c/W",
    "impacts/orbit",
    "cpu/wall",
    "note",
]


def ratio_rows(results):
    by = {}
    for r in results:
        if "error" in r:
            continue
        kind = "rebound" if r["code"].startswith("rebound") else r["code"]
        by.setdefault((r["tau"], r["n"]), {})[kind] = r
    rows = []
    for (tau, n), d in sorted(by.items()):
        if "rebound" not in d:
            continue
        a = d["rebound"]
        for code, b in d.items():
            if code == "rebound":
                continue
            rows.append(
                [
                    code,
                    _fmt(tau, "g"),
                    str(n),
                    _fmt(a["s_per_orbit"] / b["s_per_orbit"], ".2f"),
                    _fmt(b["impacts_per_s"] / a["impacts_per_s"], ".2f"),
                    _fmt(a["wc_over_omega"] / b["wc_over_omega"], ".3f"),
                    _fmt(a["T"] / b["T"], ".3f"),
                    "MOCK" if b.get("mock") else "",
                ]
            )
    return rows


RATIO_HEADERS = [
    "ringsim",
    "tau",
    "N",
    "speed ratio (REB s/orb / ringsim s/orb)",
    "ringsim/REB impacts/s",
    "REB/ringsim w_c",
    "REB/ringsim T",
    "note",
]


def scaling_rows(results):
    rows = []
    for r in results:
        if "error" in r:
            rows.append(
                [r["code"], str(r["n"])] + ["-"] * (len(SCALING_HEADERS) - 3) + [r["error"][:40]]
            )
            continue
        rows.append(
            [
                r["code"],
                str(r["n"]),
                _fmt(r["orbits"], "g"),
                _fmt(r["s_per_orbit"], ".3f"),
                _fmt(1e6 * r["s_per_orbit"] / r["n"], ".2f"),
                _fmt(r["impacts_per_s"], ".3e"),
                _fmt(r["wc_over_omega"], ".3f"),
                _fmt(r["T"], ".4f"),
                _fmt(cpu_over_wall(r), ".2f"),
                "",
            ]
        )
    return rows


SCALING_HEADERS = [
    "code",
    "N",
    "orbits",
    "s/orbit",
    "us/orbit/N",
    "impacts/s",
    "w_c/W",
    "T",
    "cpu/wall",
    "note",
]


def _key(section, r):
    return f"{section}|{r['code'].split('[')[0]}|tau={r['tau']:g}|n={r['n']}"


def print_compare(old_path: Path, new: dict) -> None:
    old = json.loads(Path(old_path).read_text())
    o = {}
    for section in ("comparison", "scaling"):
        for r in old.get(section, []):
            if "error" not in r:
                o[_key(section, r)] = r
    rows = []
    for section in ("comparison", "scaling"):
        for r in new.get(section, []):
            if "error" in r:
                continue
            k = _key(section, r)
            if k not in o:
                continue
            a = o[k]
            rows.append(
                [
                    section,
                    r["code"],
                    _fmt(r["tau"], "g"),
                    str(r["n"]),
                    _fmt(a["s_per_orbit"], ".3f"),
                    _fmt(r["s_per_orbit"], ".3f"),
                    _fmt(a["s_per_orbit"] / r["s_per_orbit"], ".2f"),
                    _fmt(a["wc_over_omega"], ".3f"),
                    _fmt(r["wc_over_omega"], ".3f"),
                    _fmt(a["T"], ".4f"),
                    _fmt(r["T"], ".4f"),
                ]
            )
    print(f"\nComparison with {old_path} (written {old.get('created', '?')}):")
    om, nm = old.get("machine", {}), new.get("machine", {})
    if om.get("cpu_model") != nm.get("cpu_model"):
        print(f"  note: different CPU: old {om.get('cpu_model')!r}, new {nm.get('cpu_model')!r}")
    if not rows:
        print("  no matching (section, code, tau, N) entries")
        return
    print_table(
        [
            "section",
            "code",
            "tau",
            "N",
            "old s/orb",
            "new s/orb",
            "speedup",
            "old w_c",
            "new w_c",
            "old T",
            "new T",
        ],
        rows,
    )


# --------------------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python benchmarks/run.py",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    g = ap.add_argument_group("problem and measurement")
    g.add_argument(
        "--codes",
        default="ringsim,rebound",
        help="comma-separated codes to run: ringsim, rebound (default: both)",
    )
    g.add_argument("--tau", default="0.25,1,2", help="optical depths (default 0.25,1,2)")
    g.add_argument("--n", default="1000", help="particle numbers for the comparison (default 1000)")
    g.add_argument("--omegaz", type=float, default=3.6, help="Omega_z/Omega (default 3.6)")
    g.add_argument(
        "--relax", type=float, default=5.0, help="relaxation orbits, untimed (default 5)"
    )
    g.add_argument(
        "--orbits", type=float, default=5.0, help="measured window in orbits (default 5)"
    )
    g.add_argument("--seed", type=int, default=1, help="random seed of the initial state")
    g = ap.add_argument_group("scaling with N (ringsim only)")
    g.add_argument("--no-scaling", action="store_true", help="skip the scaling run")
    g.add_argument(
        "--scaling-n",
        default=DEFAULT_SCALING_N,
        help=f"particle numbers (default {DEFAULT_SCALING_N})",
    )
    g.add_argument("--scaling-max-n", type=float, default=None, help="drop scaling N above this")
    g.add_argument(
        "--scaling-tau", type=float, default=1.0, help="tau of the scaling run (default 1)"
    )
    g.add_argument("--scaling-relax", type=float, default=2.0, help="relax orbits (default 2)")
    g.add_argument("--scaling-orbits", type=float, default=1.0, help="window orbits (default 1)")
    g = ap.add_argument_group("frame profile and frame restart (ringsim only)")
    g.add_argument("--no-profile", action="store_true", help="skip the frame profile")
    g.add_argument(
        "--profile-n",
        default=DEFAULT_PROFILE_N,
        help=f"particle numbers of the frame profile (default {DEFAULT_PROFILE_N})",
    )
    g.add_argument(
        "--profile-tau", default="1", help="optical depths of the frame profile (default 1)"
    )
    g.add_argument(
        "--profile-relax", type=float, default=2.0, help="relax orbits before it (default 2)"
    )
    g = ap.add_argument_group("ringsim")
    g.add_argument(
        "--ringsim-mock",
        action="store_true",
        help="use a synthetic stand-in for ringsim.experiments.steady.run_steady "
        "(numbers are fake; rows are labelled MOCK)",
    )
    g.add_argument("--no-warmup", action="store_true", help="skip the JIT warm-up run")
    g.add_argument(
        "--threads",
        default="1",
        help="ringsim's thread counts, e.g. 1,2: every ringsim measurement (comparison, "
        "scaling, profile) is made once per count; > 1 runs the first predictions of the "
        "frame restarts on that many threads, with the same trajectories (default 1)",
    )
    g = ap.add_argument_group("REBOUND")
    g.add_argument(
        "--rebound-collision",
        choices=["tree", "linetree"],
        default="tree",
        help="collision search: 'tree' (overlap at the end of a step, as REBOUND's "
        "shearing-sheet example) or 'linetree' (overlapping trajectories during the step)",
    )
    g.add_argument(
        "--rebound-resolve",
        choices=["c", "setter"],
        default="c",
        help="'c': REBOUND's C hard-sphere resolver as a raw function pointer (default); "
        "'setter': sim.collision_resolve = 'hardsphere' (rebound 5 wraps it in a "
        "Python-calling ctypes thunk)",
    )
    g.add_argument(
        "--rebound-min-collision-velocity",
        type=float,
        default=1e-3,
        help="sim.minimum_collision_velocity in r Omega (default 1e-3, as the example)",
    )
    g.add_argument(
        "--rebound-steps-per-orbit",
        type=int,
        default=1000,
        help="time steps per orbit, dt = 2 pi / this (default 1000, i.e. dt = 1e-3 orbit)",
    )
    g.add_argument(
        "--rebound-samples", type=int, default=20, help="T samples per orbit (default 20)"
    )
    g = ap.add_argument_group("output")
    g.add_argument(
        "--out", default=None, help="JSON output (default benchmarks/out/bench-<time>.json)"
    )
    g.add_argument(
        "--compare", default=None, metavar="OLD.json", help="print beside an earlier run"
    )
    g.add_argument(
        "--pin", type=int, default=None, metavar="CPU", help="pin the process to one CPU"
    )
    g.add_argument(
        "--repeat",
        type=int,
        default=1,
        help="run each measurement this many times and report the fastest (default 1)",
    )
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    log = print
    codes = [c.strip().lower() for c in args.codes.split(",") if c.strip()]
    unknown = set(codes) - {"ringsim", "rebound"}
    if unknown:
        print(f"unknown code(s): {', '.join(sorted(unknown))}", file=sys.stderr)
        return 2
    taus = _floats(args.tau)
    ns = _ints(args.n)
    thread_counts = _ints(args.threads)
    if not thread_counts or min(thread_counts) < 1:
        print(f"--threads: counts >= 1 expected, got {args.threads!r}", file=sys.stderr)
        return 2
    if args.pin is not None:
        os.sched_setaffinity(0, {args.pin})

    created = _dt.datetime.now().astimezone()
    report = {
        "schema": JSON_SCHEMA,
        "created": created.isoformat(timespec="seconds"),
        "argv": sys.argv[1:] if argv is None else list(argv),
        "machine": machine_info(),
        "problem": {
            "radius": 1.0,
            "omega": 1.0,
            "omegaz": args.omegaz,
            "law": "bridges: eps=min(1,(v/vc)^-0.234), vc=0.3959 r Omega",
            "initial": "uniform, no overlaps, |z|<3tau+2; v=(0,-1.5x,0)+N(0,2^2) per component",
            "relax_orbits": args.relax,
            "window_orbits": args.orbits,
            "seed": args.seed,
        },
        "comparison": [],
        "scaling": [],
    }
    m = report["machine"]
    log(
        f"machine: {m['cpu_model']}  python {m['python']}  "
        f"numba {m['numba']}  rebound {m['rebound']}"
    )
    if m["load_average_at_start"]:
        log(f"load average at start: {', '.join(f'{x:.2f}' for x in m['load_average_at_start'])}")

    run_steady = label = None
    if "ringsim" in codes:
        run_steady, label, err = get_run_steady(args.ringsim_mock)
        if err:
            log(f"ringsim unavailable ({err}); use --ringsim-mock to exercise the runner")
            report["ringsim_unavailable"] = err
        elif not args.no_warmup and not args.ringsim_mock:
            warm_up(run_steady, args.omegaz, log)

    # ---- side-by-side comparison
    def measure(code, n, tau, threads=1):
        if code == "ringsim":
            if run_steady is None:
                return {
                    "code": "ringsim",
                    "n": n,
                    "tau": tau,
                    "error": "unavailable",
                    "skipped": True,
                }
            return run_ringsim(
                run_steady,
                label,
                n=n,
                tau=tau,
                omegaz=args.omegaz,
                orbits=args.orbits,
                relax=args.relax,
                seed=args.seed,
                threads=threads,
            )
        from rebound_peer import ReboundConfig, run_rebound

        cfg = ReboundConfig(
            n=n,
            tau=tau,
            omegaz=args.omegaz,
            relax=args.relax,
            orbits=args.orbits,
            seed=args.seed,
            collision=args.rebound_collision,
            resolve=args.rebound_resolve,
            min_collision_velocity=args.rebound_min_collision_velocity,
            samples_per_orbit=args.rebound_samples,
            steps_per_orbit=args.rebound_steps_per_orbit,
        )
        return run_rebound(cfg, log=log)

    for n in ns:
        for tau in taus:
            for code, threads in [
                (c, t) for c in codes for t in (thread_counts if c == "ringsim" else [1])
            ]:
                name = code if threads == 1 else f"{code}/{threads}t"
                log(f"[{name}] tau={tau:g} N={n} relax={args.relax:g} orbits={args.orbits:g} ...")
                try:
                    res = repeated(
                        lambda code=code, n=n, tau=tau, t=threads: measure(code, n, tau, t),
                        args.repeat,
                    )
                except Exception as exc:
                    traceback.print_exc()
                    res = {
                        "code": code,
                        "n": n,
                        "tau": tau,
                        "error": f"{type(exc).__name__}: {exc}",
                    }
                if "error" not in res:
                    log(
                        f"    {res['s_per_orbit']:.3f} s/orbit, "
                        f"{res['impacts_per_s']:.3e} impacts/s, "
                        f"T={res['T']:.4f}, w_c={res['wc_over_omega']:.3f}"
                    )
                report["comparison"].append(res)

    # ---- scaling with N (ringsim only)
    if "ringsim" in codes and not args.no_scaling and run_steady is not None:
        sns = _ints(args.scaling_n)
        if args.scaling_max_n is not None:
            sns = [n for n in sns if n <= args.scaling_max_n]
        for n, threads in [(n, t) for n in sns for t in thread_counts]:
            log(f"[scaling] N={n} tau={args.scaling_tau:g} threads={threads} ...")
            try:
                res = repeated(
                    lambda n=n, t=threads: run_ringsim(
                        run_steady,
                        label,
                        n=n,
                        tau=args.scaling_tau,
                        omegaz=args.omegaz,
                        orbits=args.scaling_orbits,
                        relax=args.scaling_relax,
                        seed=args.seed,
                        threads=t,
                    ),
                    args.repeat,
                )
                res["us_per_orbit_per_particle"] = 1e6 * res["s_per_orbit"] / n
                log(
                    f"    {res['s_per_orbit']:.3f} s/orbit, "
                    f"{res['us_per_orbit_per_particle']:.2f} us/orbit/N"
                )
            except Exception as exc:
                traceback.print_exc()
                res = {
                    "code": label,
                    "n": n,
                    "tau": args.scaling_tau,
                    "error": f"{type(exc).__name__}: {exc}",
                }
            report["scaling"].append(res)

    # ---- per-frame profile and frame restart (ringsim only)
    report["profile"] = []
    if "ringsim" in codes and not args.no_profile and not args.ringsim_mock and run_steady:
        for tau, n, threads in [
            (tau, n, t)
            for tau in _floats(args.profile_tau)
            for n in _ints(args.profile_n)
            for t in thread_counts
        ]:
            log(f"[profile] N={n} tau={tau:g} threads={threads} ...")
            try:
                res = frame_profile(
                    n=n,
                    tau=tau,
                    omegaz=args.omegaz,
                    relax=args.profile_relax,
                    seed=args.seed,
                    repeat=max(3, args.repeat),
                    threads=threads,
                )
                log(
                    f"    build {res['build_us']:.0f} us, first predictions "
                    f"{res['first_predictions_us']:.0f} us, restart "
                    f"{res['restart_us_per_particle']:.3f} us/particle, events "
                    f"{res['events_us_per_impact']:.3f} us/impact"
                )
            except Exception as exc:
                traceback.print_exc()
                res = {"code": "ringsim", "n": n, "tau": tau, "threads": threads, "error": f"{exc}"}
            report["profile"].append(res)

    # ---- report
    print()
    print(
        f"Comparison: Omega_z/Omega={args.omegaz:g}, relax {args.relax:g} orbits, "
        f"window {args.orbits:g} orbits"
    )
    print_table(COMPARISON_HEADERS, comparison_rows(report["comparison"]))
    rr = ratio_rows(report["comparison"])
    if rr:
        print()
        print_table(RATIO_HEADERS, rr)
    if report["scaling"]:
        print()
        print(
            f"Scaling (ringsim): tau={args.scaling_tau:g}, relax {args.scaling_relax:g}, "
            f"window {args.scaling_orbits:g} orbits"
        )
        print_table(SCALING_HEADERS, scaling_rows(report["scaling"]))
    if report["profile"]:
        print()
        print(
            f"Frame profile (ringsim, CPU time, 100 frames/orbit, after {args.profile_relax:g} "
            "orbits; restart = allowances + lists + first predictions + queue, after a "
            "velocity kick)"
        )
        print_table(PROFILE_HEADERS, profile_rows(report["profile"]))
    try:
        report["machine"]["load_average_at_end"] = os.getloadavg()
    except OSError:
        pass

    out = Path(args.out) if args.out else HERE / "out" / f"bench-{created:%Y%m%d-%H%M%S}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(report, indent=2, default=float) + "\n")
    print(f"\nwrote {out}")
    if args.compare:
        print_compare(Path(args.compare), report)
    failed = [
        r
        for r in report["comparison"] + report["scaling"] + report["profile"]
        if "error" in r and not r.get("skipped")
    ]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
