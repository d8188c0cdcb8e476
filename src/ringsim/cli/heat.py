"""``ringsim heat``: heat conductivity (:func:`ringsim.experiments.heat.run_heat`)."""

from __future__ import annotations

import argparse
import math

from ringsim.cli.simulation import (
    add_block_orbits,
    add_simulation_parser,
    fit_summary,
    publish_and_report,
    run_config_from_args,
    runner_options,
)
from ringsim.experiments.heat import DEFAULT_AMPLITUDE, DEFAULT_BLOCK_ORBITS, run_heat


def register(sub) -> None:
    p = add_simulation_parser(
        sub,
        "heat",
        help="heat conductivity from a steady non-uniform temperature profile (docs §5.3)",
        description=(
            "Run with a radially varying Bridges velocity scale v_c(x) = v_c [1 + A_eps "
            "cos(2 pi x / L_x)] (law bridges_x; --law bridges is taken as bridges_x), "
            "time-average the zone T and heat fluxes and fit q = -kappa tau dT/dx, "
            "separately for the local and nonlocal flux; also the per-zone energy balance."
        ),
    )
    g = p.add_argument_group("heat conductivity")
    g.add_argument(
        "--vc-amplitude",
        type=_amplitude,
        default=DEFAULT_AMPLITUDE,
        help="A_eps, the relative amplitude of v_c(x) = v_c [1 + A_eps cos(2 pi x / L_x)] "
        "(dimensionless, in (0, 1))",
    )
    add_block_orbits(g, DEFAULT_BLOCK_ORBITS)
    p.set_defaults(func=_main)


def _main(args: argparse.Namespace) -> int:
    law = "bridges_x" if args.law == "bridges" else args.law
    args.law = law
    cfg = run_config_from_args(args, amplitude=args.vc_amplitude)
    ds, runner = run_heat(
        cfg, args.orbits, args.relax, block_orbits=args.block_orbits, **runner_options(args)
    )
    summary = (
        f"{fit_summary(ds, ('kappa', 'kappa_local', 'kappa_nonlocal'))}, "
        f"energy-balance closure {float(ds['balance_closure']):.2f} "
        f"(with potential energy {float(ds['balance_closure_potential']):.2f})"
    )
    return publish_and_report(runner, ds, args.out, summary)


def _amplitude(text: str) -> float:
    value = float(text)
    if not 0.0 < value < 1.0 or not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"A_eps must be in (0, 1), got {text}")
    return value
