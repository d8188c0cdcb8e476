"""The help formatter of every ``ringsim`` subcommand: one source of defaults."""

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
