"""``ringsim bulk-fit``: a bulk run's fits recomputed from its zone data
(:func:`ringsim.experiments.bulk.refit_run`), with the fitted lines Fig. 7 draws."""

from __future__ import annotations

import argparse

from ringsim.cli.formatting import add_command
from ringsim.cli.simulation import fit_summary
from ringsim.experiments.bulk import refit_run
from ringsim.io import read_netcdf, write_netcdf
from ringsim.transport import zeta_variables

SUMMARY = "refit a bulk run file: bulk viscosities and their fitted lines"
DESCRIPTION = (
    "Read a `ringsim bulk` run file and write its bulk-viscosity fits recomputed from the "
    "stored zone data (p - p_c against -tau Delta after the relaxation, jackknife over the "
    "kicks), both variants with their fitted lines: the estimate zeta, zeta_local, "
    "zeta_nonlocal (compression low-passed, compression_smoothed; intercepts "
    "offset_local_smoothed, offset_nonlocal_smoothed) and the plain fit zeta*_plain "
    "(intercepts offset_local, offset_nonlocal), with the run's other variables, without "
    "its raw zone sums."
)


def register(sub) -> None:
    p = add_command(sub, "bulk-fit", SUMMARY, DESCRIPTION, _main)
    p.add_argument("run", help="netCDF file written by `ringsim bulk`")
    p.add_argument("--out", required=True, help="output netCDF file (written atomically)")


def _main(args: argparse.Namespace) -> int:
    ds = refit_run(read_netcdf(args.run), source=args.run)
    write_netcdf(ds, args.out)
    names = tuple(zeta_variables(ds).values())
    print(f"[ringsim] wrote {args.out}: {fit_summary(ds, names)} ({int(ds['n_points'])} points)")
    return 0
