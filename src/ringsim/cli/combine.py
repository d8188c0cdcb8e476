"""``ringsim combine``: single-run files -> one (omegaz, tau) dataset (:mod:`ringsim.combine`)."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from ringsim.combine import SEED_COMBINATION, atomic_to_netcdf, combine_files


def register(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "combine",
        help="combine single-run netCDF files into one (omegaz, tau) dataset",
        description=(
            "Combine single-run results (ringsim measure output) into one netCDF dataset "
            "with dimensions omegaz and tau. Runs with different seeds at the same "
            "(omegaz, tau) are merged: " + SEED_COMBINATION + "."
        ),
    )
    parser.add_argument("inputs", nargs="+", metavar="IN.nc", help="single-run netCDF files")
    parser.add_argument("--out", required=True, metavar="OUT.nc", help="combined dataset")
    parser.add_argument(
        "--raw-out",
        metavar="RAW.nc",
        default=None,
        help="also write the uncombined dataset with a seed dimension",
    )
    parser.add_argument(
        "--label", default=None, help="free-text provenance label stored as a global attribute"
    )
    parser.add_argument(
        "--scalars-only",
        action="store_true",
        help="keep only the scalar variables of the inputs (e.g. the fitted transport "
        "coefficients of bulk/heat/tderiv run files, not their zone data)",
    )
    parser.set_defaults(func=_main)
    return parser


def _main(args: argparse.Namespace) -> int:
    inputs: Sequence[str] = args.inputs
    combined, raw = combine_files(inputs, args.label, args.scalars_only)
    atomic_to_netcdf(combined, args.out)
    msg = f"combined {len(inputs)} runs -> {args.out}"
    if args.raw_out:
        atomic_to_netcdf(raw, args.raw_out)
        msg += f" (per seed: {args.raw_out})"
    print(msg)
    return 0
