"""Thread settings of the benchmark runners, fixed before numpy and numba are imported."""

from __future__ import annotations

import os

#: the thread pools of the numerical libraries, all set to one unless a runner asks more
THREAD_VARIABLES = (
    "NUMBA_NUM_THREADS",
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)


def most_threads(argv: list[str]) -> int:
    """The largest count of ``--threads A,B`` in ``argv`` (1 without it): numba's pool
    size, which must be fixed before numba is imported."""
    for k, a in enumerate(argv):
        value = a.split("=", 1)[1] if a.startswith("--threads=") else None
        if a == "--threads" and k + 1 < len(argv):
            value = argv[k + 1]
        if value:
            try:
                return max(1, *(int(t) for t in value.split(",")))
            except ValueError:
                return 1
    return 1


def single_threaded_except_numba(argv: list[str]) -> int:
    """Set every pool to one thread and numba's to :func:`most_threads`; return the latter."""
    for var in THREAD_VARIABLES:
        os.environ[var] = "1"
    numba_threads = most_threads(argv)
    os.environ["NUMBA_NUM_THREADS"] = str(numba_threads)
    return numba_threads
