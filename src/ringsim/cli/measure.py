"""``ringsim measure``: a steady run's scalars from its raw sums
(:func:`ringsim.experiments.steady.measure_run`)."""

from __future__ import annotations

import argparse

from ringsim.cli.formatting import HelpFormatter
from ringsim.cli.simulation import add_block_orbits
from ringsim.experiments.steady import DEFAULT_BLOCK_ORBITS, measure_run
from ringsim.io import read_netcdf, write_netcdf


def register(sub) -> None:
    m = sub.add_parser(
        "measure",
        help="recompute the steady-state scalars from a run file's raw zone sums",
        description="Recompute T, p, nu, w_c, Gamma, ... (with errors) from the raw "
        "interval/zone sums stored in a `ringsim steady` output file.",
        formatter_class=HelpFormatter,
    )
    m.add_argument("run", help="netCDF file written by `ringsim steady`")
    m.add_argument("--out", required=True, help="output netCDF file (scalars only)")
    m.add_argument(
        "--relax", type=float, default=None, help="orbits to skip (default: the run's own --relax)"
    )
    add_block_orbits(m, DEFAULT_BLOCK_ORBITS)
    m.set_defaults(func=_main)


def _main(args: argparse.Namespace) -> int:
    ds = measure_run(read_netcdf(args.run), args.relax, args.block_orbits, source=args.run)
    write_netcdf(ds, args.out)
    relax, block = float(ds["relax_orbits"]), float(ds["block_orbits"])
    print(
        f"[ringsim] wrote {args.out}: T = {float(ds['T']):.4g} +- {float(ds['T_err']):.2g}, "
        f"nu = {float(ds['nu']):.4g} +- {float(ds['nu_err']):.2g}, "
        f"w_c = {float(ds['wc_over_omega']):.4g} (relax {relax:g}, blocks {block:g} orbits)"
    )
    return 0
