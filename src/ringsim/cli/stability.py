"""``ringsim stability``: the linear theory of :mod:`ringsim.theory.linear` for one state."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from ringsim.theory.linear import (
    LAMBDA_MAX_DEFAULT,
    LAMBDA_MIN_DEFAULT,
    critical_tau,
    default_coefficients_path,
    interpolate,
    load_coefficients,
    most_unstable,
    self_gravity_term,
)


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``stability`` subcommand to an argparse ``subparsers`` object."""
    parser = subparsers.add_parser(
        "stability",
        help="hydrodynamic linear stability (overstability) from transport coefficients",
        description=(
            "Linear stability of the uniform ring ground state against axisymmetric "
            "perturbations exp(ikx + wt) (docs §7), using transport coefficients "
            "from a Table-I-style CSV interpolated linearly in tau. Prints the maximum "
            "growth rate (units Omega; > 0 means overstable), the most unstable wavelength "
            "(units r, particle radius) and the oscillation frequency (units Omega). With "
            "--critical, prints instead the onset tau where the maximum growth rate "
            "crosses zero, with beta and the most unstable wavelength there."
        ),
    )
    parser.add_argument(
        "--coefficients",
        metavar="FILE.csv",
        default=str(default_coefficients_path()),
        help=(
            "CSV with the Table I columns (omegaz_over_omega, tau, T, p, nu, zeta, kappa, "
            "Dp_Dtau, beta, Dp_DT, Dnu_DT, E_T, ...; '#' lines are comments); T, p in "
            "(r Omega)^2, nu, zeta, kappa in r^2 Omega (default: the packaged published "
            "Table I)"
        ),
    )
    parser.add_argument(
        "--omegaz",
        type=float,
        default=3.6,
        metavar="RATIO",
        help="vertical frequency ratio Omega_z/Omega selecting the rows of the table "
        "(matched to the omegaz_over_omega column within 1e-3; default: 3.6, as in the "
        "simulation commands)",
    )
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument(
        "--tau",
        type=float,
        metavar="TAU",
        help="dynamical optical depth at which to evaluate the stability; coefficients "
        "are interpolated linearly in tau and it must lie within the tabulated tau range",
    )
    mode.add_argument(
        "--critical",
        action="store_true",
        help="instead of one tau, find the critical tau (first zero crossing of the "
        "maximum growth rate along the table) and report beta and the wavelength there",
    )
    parser.add_argument(
        "--isothermal",
        action="store_true",
        help="drop the energy equation (delta T = 0): the isothermal cubic dispersion "
        "relation of Schmit & Tscharnuter (1995)",
    )
    parser.add_argument(
        "--zeta-equals-nu",
        action="store_true",
        help="use a bulk viscosity equal to the shear viscosity (zeta = nu) instead of "
        "the tabulated zeta",
    )
    parser.add_argument(
        "--lambda-min",
        type=float,
        default=LAMBDA_MIN_DEFAULT,
        metavar="R",
        help="shortest scanned wavelength in r (default: %(default)g)",
    )
    parser.add_argument(
        "--lambda-max",
        type=float,
        default=LAMBDA_MAX_DEFAULT,
        metavar="R",
        help="longest scanned wavelength in r (default: %(default)g)",
    )
    parser.add_argument(
        "--lambda-cr",
        type=float,
        default=0.0,
        metavar="R",
        help="add the self-gravity of a thin layer with Toomre wavelength lambda_cr = "
        "4 pi^2 G sigma / Omega^2, in r (e.g. 58.5 m / 2 m = 29.3 for the paper's rho = 225 "
        "runs); 0 = no self-gravity (default)",
    )
    parser.add_argument(
        "--json",
        action="store_true",
        help='print a JSON object: {"growth_rate": ..., "wavelength": ..., "frequency": '
        '...} (units Omega, r, Omega); with --critical also "tau", "beta", "at_boundary", "status"',
    )
    parser.set_defaults(func=_main)
    return parser


def _finite_or_none(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _variant(args: argparse.Namespace) -> str:
    return ("isothermal" if args.isothermal else "non-isothermal") + (
        ", zeta = nu" if args.zeta_equals_nu else ", measured zeta"
    )


def _main(args: argparse.Namespace) -> int:
    """Run the ``stability`` subcommand; returns the exit code."""
    table = load_coefficients(args.coefficients, args.omegaz)
    opts = dict(
        isothermal=args.isothermal,
        zeta_equals_nu=args.zeta_equals_nu,
        lambda_min=args.lambda_min,
        lambda_max=args.lambda_max,
    )
    if args.critical:
        if args.lambda_cr:
            raise ValueError("--lambda-cr is for a single --tau (critical_tau has no gravity)")
        res = critical_tau(table, **opts)
        if args.json:
            out = {
                key: _finite_or_none(res[key])
                for key in (
                    "tau",
                    "beta",
                    "growth_rate",
                    "wavelength",
                    "frequency",
                    "at_boundary",
                    "status",
                )
            }
            print(json.dumps(out, allow_nan=False))
        elif res["status"] == "crossing":
            note = " (long-wave onset: at the --lambda-max limit)" if res["at_boundary"] else ""
            print(
                f"Omega_z/Omega = {args.omegaz:g} ({_variant(args)}): tau_cr = {res['tau']:.4f}, "
                f"beta_cr = {res['beta']:.4f}, most unstable wavelength = "
                f"{res['wavelength']:.1f} r{note}, frequency = {res['frequency']:.4f} Omega"
            )
        else:
            taus = [c.tau for c in table]
            print(
                f"Omega_z/Omega = {args.omegaz:g} ({_variant(args)}): no onset for "
                f"tau in [{min(taus):g}, {max(taus):g}] ({res['status']})"
            )
        return 0
    coeffs = interpolate(table, args.tau)
    res = most_unstable(coeffs, **opts, self_gravity=self_gravity_term(args.lambda_cr))
    if args.json:
        out = {key: res[key] for key in ("growth_rate", "wavelength", "frequency")}
        print(json.dumps(out, allow_nan=False))
    else:
        state = "overstable" if res["growth_rate"] > 0 else "stable"
        note = " (at the edge of the scanned range)" if res["at_boundary"] else ""
        print(
            f"Omega_z/Omega = {args.omegaz:g}, tau = {args.tau:g} ({_variant(args)}): {state}; "
            f"max growth rate = {res['growth_rate']:.4g} Omega at wavelength = "
            f"{res['wavelength']:.1f} r{note}, frequency = {res['frequency']:.4f} Omega"
        )
    return 0
