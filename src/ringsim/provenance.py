"""Provenance: which code, commit and configuration made a file (one place for all).

:func:`git_commit` is read by the simulations (:func:`provenance`, the global attributes
of every run file), by ``ringsim combine`` and by the workflow's product scripts
(``workflow/scripts/_common.py``); :func:`require_known` is the check that a product
names a real commit.
"""

from __future__ import annotations

import datetime as _dt
import functools
import json
import os
import subprocess
from pathlib import Path

from ringsim import __version__

#: what :func:`git_commit` returns when the commit cannot be determined
UNKNOWN = "unknown"


def now() -> str:
    """The current UTC time, ISO 8601 to the second (the ``created`` attributes)."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def git_commit() -> str:
    """Commit of the ringsim source tree (``+dirty`` if modified), or ``unknown``.

    Read once per process, at the first call (the CLI makes it at start-up), so that a
    run that takes hours records the commit of the code it loaded, not of whatever the
    checkout holds when it writes its result. ``RINGSIM_GIT_COMMIT`` overrides it.
    """
    env = os.environ.get("RINGSIM_GIT_COMMIT")
    if env:
        return env
    return _tree_commit(str(Path(__file__).resolve().parent))


@functools.cache
def _tree_commit(here: str) -> str:
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10
        ).stdout.strip()
        if not commit:
            return UNKNOWN
        dirty = subprocess.run(
            # the products under figures/ are tracked but do not make the code dirty
            ["git", "status", "--porcelain", "--untracked-files=no", "--", ":(top,exclude)figures"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return commit + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return UNKNOWN


def provenance(config: dict, seed: int | None = None) -> dict[str, str | int]:
    """Global attributes recording what made a file."""
    attrs: dict[str, str | int] = {
        "ringsim_version": __version__,
        "git_commit": git_commit(),
        "config": json.dumps(config, sort_keys=True),
        "created": now(),
    }
    if seed is not None:
        attrs["seed"] = int(seed)
    return attrs


def require_known(commit: str, what: str = "product") -> str:
    """``commit`` itself, or ValueError when it is empty or ``unknown``.

    A product whose commit is unknown cannot be traced back to the code that made it.
    """
    commit = str(commit or "").strip()
    if not commit or commit.split("+")[0].split("-dirty")[0] == UNKNOWN:
        raise ValueError(f"{what}: unknown git commit (set RINGSIM_GIT_COMMIT outside a checkout)")
    return commit
