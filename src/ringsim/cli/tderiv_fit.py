"""``ringsim tderiv-fit``: a tderiv run's fit recomputed from its relaxation data
(:func:`ringsim.experiments.tderiv.refit_run`), with the fitted lines Fig. 10 draws."""

from __future__ import annotations

import argparse

from ringsim.cli.formatting import add_command
from ringsim.cli.simulation import fit_summary
from ringsim.experiments.tderiv import refit_run
from ringsim.io import read_netcdf, write_netcdf

SUMMARY = "refit a tderiv run file: temperature derivatives and their fitted lines"
DESCRIPTION = (
    "Read a `ringsim tderiv` run file and write its temperature-derivative fit recomputed "
    "from the stored relaxation data (the run's window and samples): Dp_DT, Dnu_DT, E_T "
    "with errors, the fitted lines (slopes dp_dT, dnu_dT, dcooling_dT and intercepts "
    "p_intercept, nu_intercept, cooling_intercept), fitted_relax (the intervals in the "
    "fit) and the run's other variables, without its raw zone sums."
)


def register(sub) -> None:
    p = add_command(sub, "tderiv-fit", SUMMARY, DESCRIPTION, _main)
    p.add_argument("run", help="netCDF file written by `ringsim tderiv`")
    p.add_argument("--out", required=True, help="output netCDF file (written atomically)")


def _main(args: argparse.Namespace) -> int:
    ds = refit_run(read_netcdf(args.run), source=args.run)
    write_netcdf(ds, args.out)
    print(
        f"[ringsim] wrote {args.out}: {fit_summary(ds, ('Dp_DT', 'Dnu_DT', 'E_T'), '.3f')} "
        f"({int(ds['n_points'])} intervals in the window)"
    )
    return 0
