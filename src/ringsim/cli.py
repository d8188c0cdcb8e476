"""Command-line interface: ``ringsim <subcommand> ...`` (also ``python -m ringsim``).

Each experiment module exposes ``register(subparsers)`` which adds its subcommand and sets
``func`` on the parser defaults; ``func(args)`` returns the process exit code.
"""

from __future__ import annotations

import argparse
import importlib
import sys

#: modules that provide subcommands, in the order shown by ``--help``
SUBCOMMAND_MODULES = (
    "ringsim.experiments.steady",
    "ringsim.experiments.bulk",
    "ringsim.experiments.heat",
    "ringsim.experiments.tderiv",
    "ringsim.experiments.overstability",
    "ringsim.overstability_analysis",
    "ringsim.combine",
    "ringsim.stability",
    "ringsim.gravity.cli",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ringsim",
        description=(
            "Event-driven local shearing-box simulations of dense planetary rings "
            "(Salo, Schmidt & Spahn 2001 reproduction). Units: particle radius r, "
            "orbital frequency Omega; velocities in r*Omega."
        ),
    )
    from ringsim import __version__

    parser.add_argument("--version", action="version", version=f"ringsim {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:  # a subcommand still under construction
            if exc.name != name:
                raise
            continue
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        # validation errors: a clear message naming the bad value, no traceback
        print(f"ringsim {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
