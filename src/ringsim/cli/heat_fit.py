"""``ringsim heat-fit``: a heat run's fits recomputed from its zone profiles
(:func:`ringsim.experiments.heat.refit_run`), with the fitted lines Fig. 8 draws."""

from __future__ import annotations

import argparse

from ringsim.cli.formatting import add_command
from ringsim.cli.simulation import fit_summary
from ringsim.experiments.heat import refit_run
from ringsim.io import read_netcdf, write_netcdf

SUMMARY = "refit a heat run file: heat conductivities and their fitted lines"
DESCRIPTION = (
    "Read a `ringsim heat` run file and write its heat-conductivity fits recomputed from "
    "the stored zone profiles (q against -tau d_x T; errors from the error blocks): kappa, "
    "kappa_local, kappa_nonlocal with errors and the fitted lines' intercepts "
    "offset_local, offset_nonlocal, the per-block profiles (recomputed from the raw sums "
    "for a run that did not store them) and the run's other variables, without its raw "
    "zone sums."
)


def register(sub) -> None:
    p = add_command(sub, "heat-fit", SUMMARY, DESCRIPTION, _main)
    p.add_argument("run", help="netCDF file written by `ringsim heat`")
    p.add_argument("--out", required=True, help="output netCDF file (written atomically)")


def _main(args: argparse.Namespace) -> int:
    ds = refit_run(read_netcdf(args.run), source=args.run)
    write_netcdf(ds, args.out)
    summary = fit_summary(ds, ("kappa", "kappa_local", "kappa_nonlocal"))
    print(f"[ringsim] wrote {args.out}: {summary}")
    return 0
