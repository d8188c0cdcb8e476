"""Command-line interface: ``ringsim <subcommand> ...`` (also ``python -m ringsim``).

Every subcommand is a module with ``register(subparsers)``, which adds its parser and sets
``func`` on the parser defaults; ``func(args)`` returns the process exit code. The
commands live in this package, one module each, a parser and a thin handler over a
library function: the simulation commands over :mod:`ringsim.experiments` (their shared
options in :mod:`ringsim.cli.simulation`), ``measure``, the refits ``bulk-fit``,
``heat-fit`` and ``tderiv-fit`` (one module, :mod:`ringsim.cli.refit`), ``onset``,
``combine``, ``stability``, ``forces`` (the self-gravity force check), ``check-config``
and ``compile-kernels``. A subcommand module that fails to import is an error (a broken
installation), never a command silently missing from ``--help``. Every subcommand's help
shows each default once, from the parser (:class:`ringsim.cli.formatting.HelpFormatter`).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys

#: modules that provide subcommands, in the order shown by ``--help``
#: (``module:function`` names a registering function other than ``register``)
SUBCOMMAND_MODULES = (
    "ringsim.cli.steady",
    "ringsim.cli.measure",
    "ringsim.cli.bulk",
    "ringsim.cli.refit:register_bulk_fit",
    "ringsim.cli.heat",
    "ringsim.cli.refit:register_heat_fit",
    "ringsim.cli.tderiv",
    "ringsim.cli.refit:register_tderiv_fit",
    "ringsim.cli.overstability",
    "ringsim.cli.selfgravity",
    "ringsim.cli.onset",
    "ringsim.cli.combine",
    "ringsim.cli.stability",
    "ringsim.cli.forces",
    "ringsim.cli.check_config",
    "ringsim.cli.compile_kernels",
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
        module, _, function = name.partition(":")
        # a subcommand module that fails to import is a broken installation: let it raise
        getattr(importlib.import_module(module), function or "register")(sub)
    from ringsim.cli.formatting import HelpFormatter

    for command in sub.choices.values():
        # every default is shown once, from the parser (one source of defaults)
        command.formatter_class = HelpFormatter
    return parser


def _preflight(args: argparse.Namespace) -> contextlib.AbstractContextManager:
    """Checks of the output before any work, and the lock held while it is written.

    Every command with ``--out`` gets its file checked for writability (existing
    directory, not a directory itself) and locked against a second run writing it.
    """
    out = getattr(args, "out", None)
    if not out:
        return contextlib.nullcontext()
    from ringsim.io import OutputLock, check_writable

    check_writable(out)
    return OutputLock(out)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    from ringsim.interrupts import RunInterrupted, Stopped, stop_on_signals
    from ringsim.provenance import git_commit

    git_commit()  # the commit of the code this process runs, read now (see its docstring)

    try:
        with stop_on_signals(), _preflight(args):
            return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        # validation errors: a clear message naming the bad value, no traceback
        print(f"ringsim {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except RunInterrupted as exc:
        print(f"ringsim {args.command}: {exc}", file=sys.stderr)
        return exc.exit_status
    except Stopped as exc:
        # outside a run loop (set-up, analysis or writing): files are written atomically,
        # so nothing half-written is left behind
        print(f"ringsim {args.command}: {exc}; no result was written", file=sys.stderr)
        return exc.exit_status


if __name__ == "__main__":
    raise SystemExit(main())
