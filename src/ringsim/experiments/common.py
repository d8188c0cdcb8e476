"""Options, run loop and dataset assembly shared by every experiment."""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from ringsim.config import TWO_PI, BoxConfig, RunConfig
from ringsim.engine import Simulation, print_progress_every
from ringsim.io import load_checkpoint, provenance, save_checkpoint, write_netcdf
from ringsim.kernels.layout import COLL_COLUMNS, DIAG_OVERLAP_PAIRS, LOC_COLUMNS, N_COLL, N_LOC


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    value = float(text)
    if not value > 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def _nonneg_float(text: str) -> float:
    value = float(text)
    if not value >= 0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a number >= 0, got {text}")
    return value


def add_common_options(p: argparse.ArgumentParser) -> None:
    """The options every simulation subcommand shares (names are a contract)."""
    g = p.add_argument_group("system")
    g.add_argument(
        "--omegaz",
        type=float,
        default=3.6,
        help="vertical frequency Omega_z/Omega, >= 1 (default 3.6)",
    )
    g.add_argument(
        "--tau",
        type=float,
        default=1.0,
        help="dynamical optical depth N pi r^2/(Lx Ly), > 0 (default 1.0)",
    )
    g.add_argument(
        "--n",
        type=int,
        default=1000,
        help="number of identical particles of radius r = 1 (default 1000); "
        "the square box side sqrt(N pi / tau) must be >= 12 r",
    )
    g.add_argument(
        "--law",
        default="bridges",
        choices=["bridges", "constant", "bridges_x"],
        help="normal restitution law: Bridges et al. (1984), constant eps_n, or "
        "Bridges with a radially varying v_c(x) (default bridges)",
    )
    g.add_argument(
        "--vc-ratio",
        type=positive_float,
        default=1.0,
        help="v_c/v_B of the Bridges law, v_B = 0.077 mm/s (default 1)",
    )
    g.add_argument(
        "--epsilon", type=float, default=0.5, help="eps_n of the constant law (default 0.5)"
    )
    g = p.add_argument_group("integration")
    g.add_argument("--seed", type=int, default=1, help="random seed of the initial state")
    g.add_argument(
        "--frames-per-orbit",
        type=int,
        default=100,
        help="event-loop frames per orbit (neighbour lists are rebuilt each frame; "
        "a multiple of 20; default 100). Results do not depend on it.",
    )
    g.add_argument(
        "--relax",
        type=_nonneg_float,
        default=20.0,
        help="orbits of relaxation before averaging starts (default 20)",
    )
    g.add_argument(
        "--orbits",
        type=positive_float,
        default=60.0,
        help="orbits averaged after the relaxation (default 60)",
    )
    g = p.add_argument_group("output")
    g.add_argument("--out", required=True, help="output netCDF file (written atomically)")
    g.add_argument(
        "--checkpoint",
        default=None,
        help="checkpoint file (default OUT.ckpt.npz); a run finding a checkpoint "
        "of the same configuration resumes from it exactly",
    )
    g.add_argument(
        "--checkpoint-every",
        type=positive_float,
        default=120.0,
        help="wall seconds between checkpoints (default 120)",
    )
    g.add_argument(
        "--progress",
        type=_nonneg_float,
        default=30.0,
        help="wall seconds between progress lines on stderr, 0 = quiet (default 30)",
    )


def run_config_from_args(args: argparse.Namespace, **box_extra) -> RunConfig:
    box = BoxConfig(
        omegaz=args.omegaz,
        tau=args.tau,
        n=args.n,
        law=args.law,
        vc_ratio=args.vc_ratio,
        epsilon=args.epsilon,
        **box_extra,
    )
    return RunConfig(box=box, seed=args.seed, frames_per_orbit=args.frames_per_orbit)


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
    """

    def __init__(
        self,
        cfg: RunConfig,
        checkpoint: str | os.PathLike | None,
        meta: dict,
        checkpoint_every: float = 120.0,
        progress: float = 30.0,
    ) -> None:
        self.cfg = cfg
        self.meta = {"run_config": cfg.to_dict(), **meta}
        self.path = Path(checkpoint) if checkpoint else None
        self.every = checkpoint_every
        self.progress = print_progress_every(progress) if progress > 0 else None
        self._last = 0.0
        self.resumed = False
        if self.path is not None and self.path.exists():
            arrays, saved_meta = load_checkpoint(self.path)
            if saved_meta != _jsonable(self.meta):
                raise ValueError(
                    f"checkpoint {self.path} belongs to a different configuration; "
                    "remove it or choose another --checkpoint"
                )
            self.sim = Simulation.from_snapshot(cfg, arrays)
            self.resumed = True
            print(
                f"[ringsim] resumed from {self.path} at t = {self.sim.orbits:.2f} orbits",
                file=sys.stderr,
            )
        else:
            self.sim = Simulation(cfg)

    def save(self) -> None:
        if self.path is not None:
            save_checkpoint(self.path, self.sim.snapshot(), self.meta)
            self._last = self.sim.wall_time

    def _maybe_save(self, sim: Simulation) -> None:
        if self.path is not None and sim.wall_time - self._last >= self.every:
            self.save()

    def run_to(self, n_intervals: int) -> None:
        todo = n_intervals - self.sim.n_intervals
        if todo > 0:
            self.sim.run_intervals(todo, progress=self.progress, checkpoint=self._maybe_save)

    def finish(self) -> None:
        """Remove the checkpoint once the result file is safely written."""
        if self.path is not None and self.path.exists():
            self.path.unlink()

    def publish(self, ds: xr.Dataset, out: str | os.PathLike) -> None:
        """Write the result atomically, and only then remove the checkpoint."""
        write_netcdf(ds, out)
        self.finish()


def runner_options(args: argparse.Namespace) -> dict:
    """Checkpoint and progress keywords of the run functions from the common CLI options."""
    return {
        "checkpoint": args.checkpoint or f"{args.out}.ckpt.npz",
        "checkpoint_every": args.checkpoint_every,
        "progress": args.progress,
    }


def add_variables(ds: xr.Dataset, variables: dict, dims: tuple[str, ...] = ()) -> xr.Dataset:
    """Add ``{name: (values, units, long_name)}`` to ``ds`` (in place) with dimensions ``dims``."""
    for name, (values, units, long_name) in variables.items():
        ds[name] = (dims, values, {"units": units, "long_name": long_name})
    return ds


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


def add_simulation_parser(sub, name: str, help: str, description: str) -> argparse.ArgumentParser:
    """A subcommand parser for a simulation experiment, with the shared options
    (:func:`add_common_options`) already added and defaults shown in ``--help``."""
    p = sub.add_parser(
        name,
        help=help,
        description=description,
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_common_options(p)
    return p


def publish_and_report(runner: Runner, ds: xr.Dataset, out: str, summary: str) -> int:
    """Write the result atomically (then drop the checkpoint) and print the CLI's last line:
    ``[ringsim] wrote OUT: SUMMARY, overlaps = K``. Returns the exit status 0."""
    runner.publish(ds, out)
    print(f"[ringsim] wrote {out}: {summary}, overlaps = {int(ds['overlap_count'])}")
    return 0


def fit_summary(ds: xr.Dataset, names: tuple[str, ...], fmt: str = ".4g") -> str:
    """``name = value +- error`` for each name, comma separated (for the CLI's last line)."""
    return ", ".join(f"{n} = {float(ds[n]):{fmt}} +- {float(ds[f'{n}_err']):.2g}" for n in names)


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
