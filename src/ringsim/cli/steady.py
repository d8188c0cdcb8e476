"""``ringsim steady``: a steady-state run (:func:`ringsim.experiments.steady.run_steady_full`)."""

from __future__ import annotations

import argparse

from ringsim.cli.simulation import (
    add_block_orbits,
    add_simulation_parser,
    publish_and_report,
    run_config_from_args,
)
from ringsim.experiments.common import check_blocks, orbits_to_intervals
from ringsim.experiments.steady import DEFAULT_BLOCK_ORBITS, run_steady_full


def register(sub) -> None:
    p = add_simulation_parser(
        sub,
        "steady",
        help="steady-state run: relax, then average T, p, nu, w_c, Gamma (docs §5.1)",
        description=(
            "Run a shearing-box simulation of identical particles to a steady state and "
            "measure the kinetic temperature, local and nonlocal pressure and shear "
            "viscosity, impact frequency, dissipation and the velocity dispersion tensor "
            "(with block-average standard errors). Total simulated time = relax + orbits."
        ),
    )
    add_block_orbits(p, DEFAULT_BLOCK_ORBITS, "; --orbits must hold two")
    p.set_defaults(func=_main)


def _main(args: argparse.Namespace) -> int:
    cfg = run_config_from_args(args)
    # the command's result is its errors too: two blocks at least, checked before any work
    # (the library call allows shorter windows, e.g. for benchmarks, with NaN errors)
    orbits_to_intervals(cfg, args.relax, "--relax")
    orbits_to_intervals(cfg, args.orbits, "--orbits")
    check_blocks(args.orbits, args.block_orbits, cfg.intervals_per_orbit)
    checkpoint = args.checkpoint or f"{args.out}.ckpt.npz"
    ds, runner = run_steady_full(
        cfg,
        args.orbits,
        args.relax,
        args.block_orbits,
        checkpoint,
        args.checkpoint_every,
        args.progress,
    )
    summary = (
        f"T = {float(ds['T']):.4g} +- {float(ds['T_err']):.2g}, "
        f"w_c = {float(ds['wc_over_omega']):.4g}, nu = {float(ds['nu']):.4g}, "
        f"Gamma/(9/4 tau nu) = {float(ds['energy_balance']):.4f}"
    )
    return publish_and_report(runner, ds, args.out, summary)
