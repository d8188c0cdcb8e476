"""The help formatter of every ``ringsim`` subcommand (one source of defaults), and
:func:`add_command`, the one way the commands of :mod:`ringsim.cli` add themselves."""

from __future__ import annotations

import argparse


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows each option's default once, from the parser: ``(default: X)``.

    Options whose help already says what the default means (``default: ...`` written
    by hand for a computed default) and required or valueless options get none.
    """

    def _get_help_string(self, action):
        text = action.help or ""
        if (
            "default" in text
            or action.required
            or action.default in (None, argparse.SUPPRESS)
            or action.nargs == 0
        ):
            return text
        return text + " (default: %(default)s)"


def add_command(sub, name: str, summary: str, description: str, func) -> argparse.ArgumentParser:
    """Add subcommand ``name`` (``summary`` in ``ringsim --help``, ``description`` in its
    own help) that runs ``func(args)``, with :class:`HelpFormatter`."""
    parser = sub.add_parser(
        name, help=summary, description=description, formatter_class=HelpFormatter
    )
    parser.set_defaults(func=func)
    return parser
