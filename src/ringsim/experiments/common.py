"""Run loop, checks and dataset assembly shared by every experiment (their commands:
:mod:`ringsim.cli`, with the shared options in :mod:`ringsim.cli.simulation`)."""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from ringsim import interrupts
from ringsim.config import TWO_PI, RunConfig
from ringsim.engine import Simulation
from ringsim.io import (  # noqa: F401 (add_variables: the experiments' import path)
    add_variables,
    load_checkpoint,
    provenance,
    save_checkpoint,
    write_netcdf,
)
from ringsim.kernels.layout import COLL_COLUMNS, DIAG_OVERLAP_PAIRS, LOC_COLUMNS, N_COLL, N_LOC

#: the smallest particle number a run accepts (``--n``; the workflow schema's minimum too)
MIN_PARTICLES = 50


#: frames per orbit of the simulation commands and the run functions: the dataclass's
#: default (:class:`ringsim.config.RunConfig`), its one source
DEFAULT_FRAMES_PER_ORBIT = RunConfig.frames_per_orbit


def check_blocks(orbits: float, block_orbits: float, intervals_per_orbit: int) -> None:
    """Check an error-block length against the averaged orbits, before the run.

    A block holds at least one collection interval and the window at least two
    blocks (a standard error needs two).
    """
    if not (math.isfinite(block_orbits) and block_orbits * intervals_per_orbit >= 1 - 1e-9):
        raise ValueError(
            f"--block-orbits = {block_orbits} must be at least one collection interval "
            f"({1.0 / intervals_per_orbit:g} orbit)"
        )
    if orbits < 2 * block_orbits - 1e-9:
        raise ValueError(
            f"--orbits = {orbits} must hold at least two error blocks: "
            f"2 x --block-orbits = {2 * block_orbits:g}"
        )


def orbits_to_intervals(cfg: RunConfig, orbits: float, what: str) -> int:
    k = orbits * cfg.intervals_per_orbit
    if abs(k - round(k)) > 1e-9:
        raise ValueError(
            f"{what} = {orbits} orbits is not a whole number of "
            f"{1.0 / cfg.intervals_per_orbit:g}-orbit collection intervals"
        )
    return int(round(k))


class Runner:
    """Runs a :class:`Simulation` to a target number of intervals with checkpoints.

    The checkpoint is keyed by the run configuration (and any experiment settings in
    ``meta``); a mismatching checkpoint is an error rather than silently reused.
    ``total_intervals`` (the whole run) gives the progress lines their percentage and
    time remaining and the memory estimate its length; ``threads`` is the simulation's
    (:class:`~ringsim.engine.Simulation`; not part of the checkpoint's key, since the
    trajectory does not depend on it). After every interval the runner
    looks for a stop request (:mod:`ringsim.interrupts`): it then writes the checkpoint
    and raises :class:`~ringsim.interrupts.RunInterrupted`.
    """

    def __init__(
        self,
        cfg: RunConfig,
        checkpoint: str | os.PathLike | None,
        meta: dict,
        checkpoint_every: float = 120.0,
        progress: float = 30.0,
        total_intervals: int | None = None,
        threads: int = 1,
    ) -> None:
        self.cfg = cfg
        self.meta = {"run_config": cfg.to_dict(), **meta}
        self.path = Path(checkpoint) if checkpoint else None
        self.every = checkpoint_every
        self.total = total_intervals
        self.progress = progress_reporter(progress, total_intervals) if progress > 0 else None
        self._last = 0.0
        self.resumed = False
        check_memory(cfg, total_intervals or 0)
        if self.path is not None and self.path.exists():
            arrays, saved_meta = load_checkpoint(self.path)
            if saved_meta != _jsonable(self.meta):
                raise ValueError(
                    f"checkpoint {self.path} belongs to a different configuration; "
                    "remove it or choose another --checkpoint"
                )
            self.sim = Simulation.from_snapshot(cfg, arrays, threads=threads)
            self.resumed = True
            print(
                f"[ringsim] resumed from {self.path} at t = {self.sim.orbits:.2f} orbits",
                file=sys.stderr,
            )
        else:
            self.sim = Simulation(cfg, threads=threads)

    def save(self) -> None:
        if self.path is not None:
            save_checkpoint(self.path, self.sim.snapshot(), self.meta)
            self._last = self.sim.wall_time

    def _after_interval(self, sim: Simulation) -> None:
        signum = interrupts.stop_requested()
        if signum is not None:
            self.save()
            raise interrupts.RunInterrupted(
                signum, sim.orbits, None if self.path is None else str(self.path)
            )
        if self.path is not None and sim.wall_time - self._last >= self.every:
            self.save()

    def run_to(self, n_intervals: int) -> None:
        todo = n_intervals - self.sim.n_intervals
        if todo > 0:
            with interrupts.run_loop():
                self.sim.run_intervals(
                    todo, progress=self.progress, checkpoint=self._after_interval
                )

    def finish(self) -> None:
        """Remove the checkpoint once the result file is safely written."""
        if self.path is not None and self.path.exists():
            self.path.unlink()

    def publish(self, ds: xr.Dataset, out: str | os.PathLike) -> None:
        """Write the result atomically, and only then remove the checkpoint."""
        write_netcdf(ds, out)
        self.finish()


def _duration(seconds: float) -> str:
    seconds = int(round(max(seconds, 0.0)))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


def progress_reporter(seconds: float, total_intervals: int | None, stream=None):
    """A progress callback printing at most every ``seconds`` wall seconds.

    Each line gives the simulated time, the share of the run done and the time
    remaining (from this process's own speed, so a resumed run estimates correctly),
    the impact count and rate and the overlap count.
    """
    import time

    start = {"wall": time.perf_counter(), "intervals": None}
    last = [start["wall"]]

    def report(sim: Simulation) -> None:
        now = time.perf_counter()
        if start["intervals"] is None:  # first interval of this process
            start["intervals"] = sim.n_intervals - 1
            start["wall"] = now - sim.interval_wall[-1]
        if now - last[0] < seconds:
            return
        last[0] = now
        rate = sim.n_impacts / max(sim.wall_time, 1e-9)
        done = sim.n_intervals
        line = f"[ringsim] t = {sim.orbits:.2f}"
        if total_intervals:
            per_orbit = sim.cfg.intervals_per_orbit
            ran = done - start["intervals"]
            left = (now - start["wall"]) / max(ran, 1) * max(total_intervals - done, 0)
            share = 100.0 * done / total_intervals
            line += (
                f" / {total_intervals / per_orbit:.2f} orbits ({share:.1f} %)"
                f", elapsed {_duration(now - start['wall'])}, remaining ~{_duration(left)}"
            )
        else:
            line += " orbits"
        overlaps = int(sim.diag[DIAG_OVERLAP_PAIRS])
        line += f", impacts = {sim.n_impacts:,} ({rate:,.0f}/s), overlaps = {overlaps}"
        print(line, file=stream or sys.stderr, flush=True)

    return report


#: bytes of engine memory per particle (state, neighbour lists, cells, heap): the peak
#: RSS grows by 0.52 kB per particle between N = 1e4 (169 MiB) and 1e5 (215 MiB); twice
#: that leaves room for neighbour lists that double in a dense or hot layer
BYTES_PER_PARTICLE = 1024
#: bytes of interpreter, Numba and libraries before the first particle
BYTES_BASE = 200 * 2**20


def estimated_memory(cfg: RunConfig, total_intervals: int = 0) -> int:
    """Bytes a run needs: the particles plus the raw sums kept per interval."""
    from ringsim.kernels.frame import N_COLL
    from ringsim.kernels.sampling import N_LOC

    per_interval = cfg.n_zones * (N_LOC + N_COLL) * 8 * 2  # lists, then the dataset copy
    return BYTES_BASE + cfg.box.n * BYTES_PER_PARTICLE + total_intervals * per_interval


def available_memory() -> int | None:
    """Memory available to a new allocation (``MemAvailable``), in bytes, if known."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(cfg: RunConfig, total_intervals: int = 0) -> None:
    """Refuse a run whose estimated memory exceeds what the machine has available."""
    need = estimated_memory(cfg, total_intervals)
    have = available_memory()
    if have is not None and need > have:
        raise ValueError(
            f"n = {cfg.box.n} needs about {need / 2**30:.1f} GiB of memory, but only "
            f"{have / 2**30:.1f} GiB is available on this machine; use a smaller --n "
            "or a larger machine"
        )


def add_fit_results(ds: xr.Dataset, fit: dict, names: dict) -> xr.Dataset:
    """Add fitted scalars ``{name: (units, long_name)}`` from ``fit`` with their ``_err``.

    ``fit`` holds ``name`` and ``name_err`` for each and ``error_method`` (how the errors
    were estimated, written into the error's long_name).
    """
    for name, (units, long_name) in names.items():
        ds[name] = ((), fit[name], {"units": units, "long_name": long_name})
        ds[f"{name}_err"] = (
            (),
            fit[f"{name}_err"],
            {"units": units, "long_name": f"standard error of {name} ({fit['error_method']})"},
        )
    return ds


def run_diagnostics(sim: Simulation) -> dict:
    """Overlap and wall-time scalars of a finished run, ``{name: (value, units, long_name)}``."""
    return {
        "overlap_count": (
            sim.diag[DIAG_OVERLAP_PAIRS],
            "1",
            "pairs found overlapping at frame starts",
        ),
        "max_overlap_depth": (sim.max_overlap_depth, "r", "deepest overlap seen"),
        "wall_time_total_s": (sim.wall_time, "s", "wall time of the run"),
    }


def _jsonable(obj):
    import json

    return json.loads(json.dumps(obj, sort_keys=True))


def raw_dataset(sim: Simulation) -> xr.Dataset:
    """Zone- and interval-resolved raw sums of a run, with coordinates and units."""
    cfg = sim.cfg
    n_int = sim.n_intervals
    dt = TWO_PI / cfg.intervals_per_orbit
    zone_edges = np.linspace(-0.5 * sim.lx, 0.5 * sim.lx, cfg.n_zones + 1)
    ds = xr.Dataset(
        {
            "loc_sums": (
                ("interval", "zone", "loc_column"),
                np.array(sim.loc).reshape(n_int, cfg.n_zones, N_LOC),
            ),
            "coll_sums": (
                ("interval", "zone", "coll_column"),
                np.array(sim.coll).reshape(n_int, cfg.n_zones, N_COLL),
            ),
            "samples": (("interval",), np.array(sim.samples, dtype=np.int64)),
        },
        coords={
            "interval": np.arange(n_int),
            "t_end": (
                ("interval",),
                (np.arange(n_int) + 1) * dt / TWO_PI,
                {"units": "orbit", "long_name": "end time of the collection interval"},
            ),
            "zone": np.arange(cfg.n_zones),
            "x_zone": (
                ("zone",),
                0.5 * (zone_edges[1:] + zone_edges[:-1]),
                {"units": "r", "long_name": "radial zone centre"},
            ),
            "loc_column": LOC_COLUMNS,
            "coll_column": COLL_COLUMNS,
        },
    )
    ds["loc_sums"].attrs = {
        "units": "sums over frame-end particle samples of 1, pi r^2, c, c c, |c|^2 c, z, z^2, m",
        "long_name": "zone sums of particle quantities (c = v - shear flow) per interval",
    }
    ds["coll_sums"].attrs = {
        "units": "r, r Omega, (r Omega)^2 products summed over impacts",
        "long_name": "zone sums over impacts (contact midpoint): count, R_a dv2_b, energy "
        "loss per unit mass, R_a dE^s_2, eps",
    }
    ds["samples"].attrs = {"units": "1", "long_name": "frame-end samples in the interval"}
    return ds


#: the raw sums of a run file (:func:`raw_dataset`), which a refit leaves out
RAW_VARIABLES = ("loc_sums", "coll_sums", "samples")


def refit_dataset(
    run: xr.Dataset,
    experiment: str,
    fit: xr.Dataset,
    source: str = "",
    drop_dims: tuple[str, ...] = ("loc_column", "coll_column"),
) -> xr.Dataset:
    """A run file with its fit recomputed: the cheap stages ``ringsim bulk-fit``,
    ``heat-fit`` and ``tderiv-fit`` (each experiment's ``refit_run``).

    The run's variables without its raw sums (:data:`RAW_VARIABLES`) and without the
    dimensions ``drop_dims`` (and what uses them), updated with ``fit`` (the
    experiment's fit variables, recomputed from the run's stored data). The attributes
    are the run's with this refit's provenance: ``config`` records the ``experiment``,
    ``fitted_from`` (``source``, the run file's name) and ``run_config`` (the run's own
    configuration); ``input_git_commits`` names the run's commit.
    """
    try:
        config = json.loads(run.attrs.get("config", "{}"))
    except ValueError:
        config = {}
    ds = run.drop_vars([v for v in RAW_VARIABLES if v in run.variables])
    ds = ds.drop_dims([d for d in drop_dims if d in ds.dims])
    ds.update(fit)
    ds.attrs = dict(run.attrs)
    ds.attrs.update(
        provenance(
            {"experiment": experiment, "fitted_from": source, "run_config": config},
            int(run["seed"]),
        )
    )
    ds.attrs["input_git_commits"] = str(
        run.attrs.get("input_git_commits") or run.attrs.get("git_commit", "unknown")
    )
    return ds


def run_attributes(sim: Simulation, seed: int, config: dict) -> dict:
    attrs = provenance(config, seed)
    box = sim.cfg.box
    attrs.update(
        {
            "law": box.law,
            "lx": sim.lx,
            "ly": sim.ly,
            "interval_length_orbits": 1.0 / sim.cfg.intervals_per_orbit,
            "frames_per_orbit": sim.cfg.frames_per_orbit,
        }
    )
    return attrs
