"""The refit commands ``ringsim bulk-fit``, ``heat-fit`` and ``tderiv-fit``: a transport
run's fits recomputed from its stored data (``refit_run`` of
:mod:`ringsim.experiments.bulk`, :mod:`~ringsim.experiments.heat`,
:mod:`~ringsim.experiments.tderiv`), with the fitted lines Figs. 7, 8 and 10 draw.

One parser and one handler serve the three; each command differs only in its experiment,
its help text and the fits its last line reports.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import xarray as xr

from ringsim.cli.formatting import add_command
from ringsim.cli.simulation import fit_summary
from ringsim.experiments import bulk, heat, tderiv
from ringsim.io import read_netcdf, write_netcdf
from ringsim.transport import zeta_variables

BULK_DESCRIPTION = (
    "Read a `ringsim bulk` run file and write its bulk-viscosity fits recomputed from the "
    "stored zone data (p - p_c against -tau Delta after the relaxation, jackknife over the "
    "kicks), both variants with their fitted lines: the estimate zeta, zeta_local, "
    "zeta_nonlocal (compression low-passed, compression_smoothed; intercepts "
    "offset_local_smoothed, offset_nonlocal_smoothed) and the plain fit zeta*_plain "
    "(intercepts offset_local, offset_nonlocal), with the run's other variables, without "
    "its raw zone sums."
)
HEAT_DESCRIPTION = (
    "Read a `ringsim heat` run file and write its heat-conductivity fits recomputed from "
    "the stored zone profiles (q against -tau d_x T; errors from the error blocks): kappa, "
    "kappa_local, kappa_nonlocal with errors and the fitted lines' intercepts "
    "offset_local, offset_nonlocal, the per-block profiles (recomputed from the raw sums "
    "for a run that did not store them) and the run's other variables, without its raw "
    "zone sums."
)
TDERIV_DESCRIPTION = (
    "Read a `ringsim tderiv` run file and write its temperature-derivative fit recomputed "
    "from the stored relaxation data (the run's window and samples): Dp_DT, Dnu_DT, E_T "
    "with errors, the fitted lines (slopes dp_dT, dnu_dT, dcooling_dT and intercepts "
    "p_intercept, nu_intercept, cooling_intercept), fitted_relax (the intervals in the "
    "fit) and the run's other variables, without its raw zone sums."
)


def _bulk_line(ds: xr.Dataset) -> str:
    names = tuple(zeta_variables(ds).values())
    return f"{fit_summary(ds, names)} ({int(ds['n_points'])} points)"


def _heat_line(ds: xr.Dataset) -> str:
    return fit_summary(ds, ("kappa", "kappa_local", "kappa_nonlocal"))


def _tderiv_line(ds: xr.Dataset) -> str:
    return (
        f"{fit_summary(ds, ('Dp_DT', 'Dnu_DT', 'E_T'), '.3f')} "
        f"({int(ds['n_points'])} intervals in the window)"
    )


def _add_refit(
    sub,
    name: str,
    experiment: str,
    summary: str,
    description: str,
    refit: Callable[..., xr.Dataset],
    last_line: Callable[[xr.Dataset], str],
) -> None:
    def run(args: argparse.Namespace) -> int:
        ds = refit(read_netcdf(args.run), source=args.run)
        write_netcdf(ds, args.out)
        print(f"[ringsim] wrote {args.out}: {last_line(ds)}")
        return 0

    p = add_command(sub, name, summary, description, run)
    p.add_argument("run", help=f"netCDF file written by `ringsim {experiment}`")
    p.add_argument("--out", required=True, help="output netCDF file (written atomically)")


#: command name -> (experiment, one-line summary, description, refit, last line)
REFITS = {
    "bulk-fit": (
        "bulk",
        "refit a bulk run file: bulk viscosities and their fitted lines",
        BULK_DESCRIPTION,
        bulk.refit_run,
        _bulk_line,
    ),
    "heat-fit": (
        "heat",
        "refit a heat run file: heat conductivities and their fitted lines",
        HEAT_DESCRIPTION,
        heat.refit_run,
        _heat_line,
    ),
    "tderiv-fit": (
        "tderiv",
        "refit a tderiv run file: temperature derivatives and their fitted lines",
        TDERIV_DESCRIPTION,
        tderiv.refit_run,
        _tderiv_line,
    ),
}


def register_bulk_fit(sub) -> None:
    _add_refit(sub, "bulk-fit", *REFITS["bulk-fit"])


def register_heat_fit(sub) -> None:
    _add_refit(sub, "heat-fit", *REFITS["heat-fit"])


def register_tderiv_fit(sub) -> None:
    _add_refit(sub, "tderiv-fit", *REFITS["tderiv-fit"])
