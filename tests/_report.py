"""Helpers of the report tests: build `snakemake --report` of a finished run, read it.

A finished reduced run is expensive (minutes), so the end-to-end test of
tests/test_workflow.py builds the report of its run with :func:`build_report` and
leaves the paths in :data:`BUILT`; tests/test_workflow_report.py opens them in
headless Chromium (and makes a run of its own only when run without that test).
"""

from __future__ import annotations

import base64
import subprocess
from pathlib import Path

#: reports built in this pytest session: {"html": Path, "zip": Path, "workdir": Path}
BUILT: list[dict] = []

#: what the report of a full run must hold: the figures (PNG) and the pages of the
#: tables and the animation (HTML), by file name
REPORT_FIGURES = [
    "fig01.png",
    "fig02ab.png",
    "fig03sg.png",
    "fig04a.png",
    "fig05.png",
    "wake_history.png",
    "fig02c.png",
    "fig03.png",
    "fig04b.png",
    "fig06.png",
    "fig07.png",
    "fig08.png",
    "fig09.png",
    "fig10.png",
    "fig11.png",
    "fig12.png",
    "fig13.png",
    "fig14.png",
    "fig15.png",
    "fig16.png",
    "fig17.png",
    "onset.png",
    "betacr.png",
]
REPORT_PAGES = [
    "selfgravity_summary.html",
    "table1_comparison.html",
    "table1.html",
    "table2.html",
    "betacr.html",
    "waves.html",
]
#: the paper's sections (report categories, workflow/rules/common.smk REPORT_SECTIONS)
REPORT_SECTIONS = ["1 Overstability", "2 Steady state", "3 Transport coefficients", "4 Onset"]


def build_report(snakemake: list[str], workdir: Path, dest: Path, env=None, timeout=600) -> dict:
    """``snakemake --report`` (HTML and zip) of the finished run in ``workdir``."""
    dest.mkdir(parents=True, exist_ok=True)
    out = {"workdir": workdir}
    for kind in ("html", "zip"):
        path = dest / f"report.{kind}"
        res = subprocess.run(
            [*snakemake, "--report", str(path)],
            cwd=workdir,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        assert res.returncode == 0 and path.is_file(), res.stdout[-3000:] + res.stderr[-3000:]
        out[kind] = path
    BUILT.append(out)
    return out


def decode_data_uri(uri: str) -> bytes:
    return base64.b64decode(uri.split("base64,", 1)[1])
