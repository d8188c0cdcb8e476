"""``ringsim compile-kernels``: compile every kernel once, in this one process.

Numba compiles a kernel on first use and caches the machine code beside the source. Its
cache is not safe for several processes that fill it at once: a kernel's cached code
embeds its callees under names that are unique within one process only, so code cached
by two jobs that compiled side by side can call each other's functions with the wrong
signature, and every later job that loads it segfaults (seen with ``snakemake --cores
2`` on a fresh clone). Compiling everything first, in one process, leaves the parallel
jobs nothing to compile: they only load. The workflow does this before its first job
(``onstart`` in the Snakefile); it is also useful before submitting many SLURM jobs.

It runs tiny versions of the simulation commands (a steady run, a large box, and
self-gravity with full, vertical-only and cut gravity, a size distribution and a
constant eps_n) in a temporary directory; with a warm cache it only loads and takes
seconds.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import tempfile
import time
from pathlib import Path

#: tiny runs that reach every kernel the workflow's jobs use (argument lists of ``ringsim``)
WARM_UP_RUNS = (
    ["steady", "--omegaz", "3.6", "--tau", "0.5", "--n", "100", "--orbits", "0.2", "--relax",
     "0", "--block-orbits", "0.1", "--seed", "1"],
    ["overstability", "--omegaz", "3.6", "--tau", "0.5", "--lx", "40", "--ly", "12", "--relax",
     "0", "--orbits", "0.2", "--seed", "1", "--kmax", "3"],
    ["selfgravity", "--rho", "225", "--lx-lambda", "2", "--ly-lambda", "1", "--relax", "0",
     "--orbits", "0.05", "--seed", "1"],
    ["selfgravity", "--rho", "225", "--lx-lambda", "2", "--ly-lambda", "1", "--relax", "0",
     "--orbits", "0.05", "--seed", "1", "--gravity", "vertical"],
    ["selfgravity", "--rho", "450", "--lx-lambda", "2", "--ly-lambda", "1", "--relax", "0",
     "--orbits", "0.05", "--seed", "1", "--gravity", "cut", "--rcut-lambda", "0.5"],
    ["selfgravity", "--rho", "225", "--lx-lambda", "2", "--ly-lambda", "1", "--relax", "0",
     "--orbits", "0.05", "--seed", "1", "--r-min", "0.5", "--r-max", "2", "--size-exponent",
     "3", "--law", "constant", "--epsilon", "0.5", "--elastic-below", "1", "--contact-time",
     "0.05"],
)  # fmt: skip


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "compile-kernels",
        help="compile every kernel once, before parallel jobs (numba's cache is not "
        "safe for jobs that fill it at once)",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.set_defaults(func=_main)


def _main(args: argparse.Namespace) -> int:
    from ringsim.cli import main

    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="ringsim-compile-") as tmp:
        for k, argv in enumerate(WARM_UP_RUNS):
            out = str(Path(tmp) / f"warm{k}.nc")
            log = io.StringIO()
            with contextlib.redirect_stderr(log), contextlib.redirect_stdout(log):
                status = main([*argv, "--out", out])
            if status != 0:
                print(f"ringsim compile-kernels: {' '.join(argv[:1])} failed:\n{log.getvalue()}",
                      file=sys.stderr)  # fmt: skip
                return status
    print(f"[ringsim] kernels compiled or loaded in {time.monotonic() - start:.0f} s")
    return 0
