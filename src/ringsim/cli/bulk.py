"""``ringsim bulk``: the bulk-viscosity experiment (:func:`ringsim.experiments.bulk.run_bulk`)."""

from __future__ import annotations

import argparse

from ringsim.cli.simulation import (
    add_simulation_parser,
    fit_summary,
    positive_float,
    publish_and_report,
    run_config_from_args,
    runner_options,
)
from ringsim.experiments.bulk import (
    DEFAULT_AMPLITUDE,
    DEFAULT_AUX_ORBITS,
    DEFAULT_AUX_SPREAD,
    DEFAULT_KICK_EVERY,
    run_bulk,
    steady_relation_from_dataset,
)


def register(sub) -> None:
    p = add_simulation_parser(
        sub,
        "bulk",
        help="bulk viscosity from kicked standing compression waves (docs §5.2)",
        description=(
            "Relax, then repeatedly add dv_x = A_v cos(2 pi x / L_x) to every particle and "
            "fit p - p_c(tau) = -tau zeta d(du_x)/dx over radial zones and 0.05-orbit "
            "intervals, separately for the local and nonlocal pressure."
        ),
    )
    g = p.add_argument_group("bulk viscosity")
    g.add_argument(
        "--velocity-amplitude",
        type=positive_float,
        default=DEFAULT_AMPLITUDE,
        help="A_v of the kicks dv_x = A_v cos(2 pi x / L_x) [r Omega]",
    )
    g.add_argument(
        "--kick-every", type=positive_float, default=DEFAULT_KICK_EVERY, help="orbits between kicks"
    )
    g.add_argument(
        "--steady",
        default=None,
        help="combined steady dataset (omegaz, tau) giving p_local(tau), p_nonlocal(tau); "
        "default: auxiliary steady runs at tau (1 -+ aux-spread)",
    )
    g.add_argument(
        "--aux-spread", type=positive_float, default=DEFAULT_AUX_SPREAD, help="relative tau offset"
    )
    g.add_argument(
        "--aux-orbits",
        type=positive_float,
        default=DEFAULT_AUX_ORBITS,
        help="orbits averaged in each auxiliary steady run (after --relax)",
    )
    p.set_defaults(func=_main)


def _main(args: argparse.Namespace) -> int:
    cfg = run_config_from_args(args)
    steady = None
    if args.steady:
        steady = steady_relation_from_dataset(args.steady, args.omegaz, args.vc_ratio)
    ds, runner = run_bulk(
        cfg,
        args.orbits,
        args.relax,
        amplitude=args.velocity_amplitude,
        kick_every=args.kick_every,
        steady=steady,
        aux_spread=args.aux_spread,
        aux_orbits=args.aux_orbits,
        **runner_options(args),
    )
    summary = fit_summary(ds, ("zeta", "zeta_local", "zeta_nonlocal", "zeta_plain"))
    return publish_and_report(runner, ds, args.out, summary)
