"""``ringsim tderiv``: temperature derivatives (:func:`ringsim.experiments.tderiv.run_tderiv`)."""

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
from ringsim.experiments.tderiv import (
    DEFAULT_CYCLE_ORBITS,
    DEFAULT_FACTORS,
    DEFAULT_PERTURBATIONS,
    DEFAULT_STEADY_ORBITS,
    DEFAULT_WINDOW,
    SAMPLE_CHOICES,
    run_tderiv,
)


def register(sub) -> None:
    p = add_simulation_parser(
        sub,
        "tderiv",
        help="temperature derivatives Dp_DT, Dnu_DT, E_T from scaled velocities (docs §5.4)",
        description=(
            "Relax, average a steady segment, then repeatedly multiply the shear-corrected "
            "velocities by f (each factor --perturbations times) and fit p, nu and "
            "Gamma_sim - (9/4) tau nu against T - T_st during the relaxation back, using "
            "only lower < |T - T_st| / T_st < upper. The run lasts --relax + "
            "--steady-orbits + (number of factors) x --perturbations x --cycle-orbits orbits."
        ),
        orbits=False,
    )
    g = p.add_argument_group("temperature derivatives")
    g.add_argument(
        "--factors",
        type=positive_float,
        nargs="+",
        default=list(DEFAULT_FACTORS),
        help="velocity scaling factors f",
    )
    g.add_argument(
        "--perturbations",
        type=int,
        default=DEFAULT_PERTURBATIONS,
        help="perturbations per f, >= 2 (jackknife groups)",
    )
    g.add_argument(
        "--cycle-orbits",
        type=positive_float,
        default=DEFAULT_CYCLE_ORBITS,
        help="orbits followed after each perturbation",
    )
    g.add_argument(
        "--steady-orbits",
        type=positive_float,
        default=DEFAULT_STEADY_ORBITS,
        help="orbits of the unperturbed steady segment (T_st, p_st, nu_st)",
    )
    g.add_argument(
        "--window",
        type=float,
        nargs=2,
        default=list(DEFAULT_WINDOW),
        metavar=("LOWER", "UPPER"),
        help="window on |T - T_st| / T_st used in the fits",
    )
    g.add_argument(
        "--samples",
        choices=SAMPLE_CHOICES,
        default="relaxation",
        help=(
            "relaxation: fit each relaxation only up to its first interval with "
            "|T - T_st| / T_st < LOWER (later intervals are steady-state noise); "
            "all: every interval inside the window"
        ),
    )
    p.set_defaults(func=_main, relax=10.0)


def _main(args: argparse.Namespace) -> int:
    cfg = run_config_from_args(args)
    ds, runner = run_tderiv(
        cfg,
        args.relax,
        steady_orbits=args.steady_orbits,
        factors=tuple(args.factors),
        perturbations=args.perturbations,
        cycle_orbits=args.cycle_orbits,
        window=tuple(args.window),
        samples=args.samples,
        **runner_options(args),
    )
    summary = (
        f"{fit_summary(ds, ('Dp_DT', 'Dnu_DT', 'E_T'), '.3f')} "
        f"({int(ds['n_points'])} intervals in the window)"
    )
    return publish_and_report(runner, ds, args.out, summary)
