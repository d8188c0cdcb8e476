"""What the simulation commands (``steady``, ``bulk``, ``heat``, ``tderiv``,
``overstability``, ``selfgravity``) share: the argparse types, the common options (names
are a contract), the run configuration and checkpoint keywords from them, and the
commands' last line. The runs themselves are :mod:`ringsim.experiments`."""

from __future__ import annotations

import argparse
import math

import xarray as xr

from ringsim.cli.formatting import HelpFormatter
from ringsim.config import BoxConfig, RunConfig
from ringsim.experiments.common import MIN_PARTICLES, Runner


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None


def positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    value = _number(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def nonneg_float(text: str) -> float:
    """argparse type: a finite number >= 0."""
    value = _number(text)
    if not math.isfinite(value) or not value >= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return value


def thread_count(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def particle_number(text: str) -> int:
    """argparse type: an integer >= :data:`ringsim.experiments.common.MIN_PARTICLES`."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if value < MIN_PARTICLES:
        raise argparse.ArgumentTypeError(f"must be >= {MIN_PARTICLES}, got {value}")
    return value


def add_common_options(
    p: argparse.ArgumentParser, orbits: bool = True, omegaz: bool = True, n: bool = True
) -> None:
    """The options every simulation subcommand shares (names are a contract).

    ``orbits=False`` leaves out ``--orbits`` for experiments whose length is set by
    their own options; ``omegaz=False`` and ``n=False`` leave out ``--omegaz`` and
    ``--n`` for experiments that set them from other parameters.
    """
    g = p.add_argument_group("system")
    if omegaz:
        g.add_argument(
            "--omegaz", type=float, default=3.6, help="vertical frequency Omega_z/Omega, >= 1"
        )
    g.add_argument(
        "--tau", type=float, default=1.0, help="dynamical optical depth N pi r^2/(Lx Ly), > 0"
    )
    if n:
        g.add_argument(
            "--n",
            type=particle_number,
            default=1000,
            help=f"number of identical particles of radius r = 1, >= {MIN_PARTICLES}; "
            "the square box side sqrt(N pi / tau) must be >= 12 r",
        )
    g.add_argument(
        "--law",
        default="bridges",
        choices=["bridges", "constant", "bridges_x"],
        help="normal restitution law: Bridges et al. (1984), constant eps_n, or "
        "Bridges with a radially varying v_c(x)",
    )
    g.add_argument(
        "--vc-ratio",
        type=positive_float,
        default=1.0,
        help="v_c/v_B of the Bridges law, v_B = 0.077 mm/s",
    )
    g.add_argument("--epsilon", type=float, default=0.5, help="eps_n of the constant law")
    g = p.add_argument_group("integration")
    g.add_argument("--seed", type=int, default=1, help="random seed of the initial state")
    g.add_argument(
        "--frames-per-orbit",
        type=int,
        default=RunConfig.frames_per_orbit,
        help="event-loop frames per orbit (neighbour lists are rebuilt each frame; "
        "a multiple of 20). Results do not depend on it",
    )
    g.add_argument(
        "--relax",
        type=nonneg_float,
        default=20.0,
        help="orbits of relaxation before averaging starts",
    )
    if orbits:
        g.add_argument(
            "--orbits",
            type=positive_float,
            default=60.0,
            help="orbits averaged after the relaxation",
        )
    g = p.add_argument_group("output")
    g.add_argument(
        "--out",
        required=True,
        help="output netCDF file (written atomically; its directory must exist)",
    )
    g.add_argument(
        "--checkpoint",
        default=None,
        help="checkpoint file (default: OUT.ckpt.npz); a run finding a checkpoint "
        "of the same configuration resumes from it exactly",
    )
    g.add_argument(
        "--checkpoint-every",
        type=positive_float,
        default=120.0,
        help="wall seconds between checkpoints (one is also written on Ctrl-C or SIGTERM)",
    )
    g.add_argument(
        "--progress",
        type=nonneg_float,
        default=30.0,
        help="wall seconds between progress lines on stderr, 0 = quiet",
    )


def add_block_orbits(group, default: float, note: str = "") -> None:
    """The ``--block-orbits`` option: block length of the block-average standard errors."""
    group.add_argument(
        "--block-orbits",
        type=positive_float,
        default=default,
        help=f"block length for the standard errors [orbits]{note}",
    )


def add_simulation_parser(
    sub, name: str, help: str, description: str, orbits: bool = True
) -> argparse.ArgumentParser:
    """A subcommand parser for a simulation experiment, with the shared options
    (:func:`add_common_options`) already added and defaults shown in ``--help``."""
    p = sub.add_parser(name, help=help, description=description, formatter_class=HelpFormatter)
    add_common_options(p, orbits=orbits)
    return p


def run_config_from_args(args: argparse.Namespace, **box_extra) -> RunConfig:
    """The :class:`~ringsim.config.RunConfig` of the common options (and ``box_extra``)."""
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


def runner_options(args: argparse.Namespace) -> dict:
    """Checkpoint and progress keywords of the run functions from the common CLI options."""
    return {
        "checkpoint": args.checkpoint or f"{args.out}.ckpt.npz",
        "checkpoint_every": args.checkpoint_every,
        "progress": args.progress,
    }


def publish_and_report(runner: Runner, ds: xr.Dataset, out: str, summary: str) -> int:
    """Write the result atomically (then drop the checkpoint) and print the CLI's last line:
    ``[ringsim] wrote OUT: SUMMARY, overlaps = K``. Returns the exit status 0."""
    runner.publish(ds, out)
    print(f"[ringsim] wrote {out}: {summary}, overlaps = {int(ds['overlap_count'])}")
    return 0


def fit_summary(ds: xr.Dataset, names: tuple[str, ...], fmt: str = ".4g") -> str:
    """``name = value +- error`` for each name, comma separated (for the CLI's last line)."""
    return ", ".join(f"{n} = {float(ds[n]):{fmt}} +- {float(ds[f'{n}_err']):.2g}" for n in names)
