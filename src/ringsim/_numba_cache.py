"""Numba's on-disk kernel cache, made safe for jobs that fill it in parallel.

Every kernel is compiled with ``cache=True``: the first process that calls it writes the
machine code beside the source (``__pycache__/<function>-<line>.pyXY.nbi`` index and
numbered ``.nbc`` data files), later processes load it. Numba writes an entry in two
unsynchronised steps, index first, then data, and numbers a new data file from the index
it has just read. Two jobs that compile different signatures of one kernel at the same
time -- a fresh checkout or an edited kernel under ``snakemake --cores all``, or SLURM
jobs starting together -- can both take data file 1, so that the index entry of one
points to the other's machine code, or a reader can load an index entry whose data file
is still the stale one of an older source. The next job that loads it crashes
(segmentation fault), and so does every job after it (numba issues 4807 and 10128; seen
here as a segfault of a large-box run started beside four self-gravity runs).

:func:`install` replaces the save step (``IndexDataCacheFile.save``) with one that holds
an exclusive ``flock`` on a lock file in the cache directory while it re-reads the index,
picks the data file, writes the data and only then the index that points to it. Writers
are serialised and a reader sees an index entry only when its data is complete; loading
is unchanged (and lock-free). Installed when :mod:`ringsim.kernels` or
:mod:`ringsim.gravity` is imported, i.e. before any kernel is compiled.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import warnings

from numba.core import caching

#: lock file in each cache directory (numba's __pycache__ or NUMBA_CACHE_DIR)
LOCK_NAME = ".ringsim-numba-cache.lock"

try:  # POSIX; elsewhere the save stays numba's own
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None

_NEEDED = ("save", "_load_index", "_save_index", "_save_data", "_data_name")

#: numba's own save, kept for the tests that show the race it has
NUMBA_SAVE = caching.IndexDataCacheFile.save


@contextlib.contextmanager
def cache_directory_lock(directory: str):
    """Hold an exclusive flock on ``directory``/LOCK_NAME (no lock if it cannot be opened)."""
    try:
        handle = open(os.path.join(directory, LOCK_NAME), "a")
    except OSError:
        yield  # not writable: numba cannot write its cache there either
        return
    with handle:
        if fcntl is not None:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            if fcntl is not None:
                fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


def _locked_save(self, key, data) -> None:
    """IndexDataCacheFile.save under the directory lock, data before index."""
    with cache_directory_lock(self._cache_path):
        overloads = self._load_index()  # as it is now, after any other writer
        data_name = overloads.get(key)
        if data_name is not None:
            self._save_data(data_name, data)  # atomic replace of this key's own file
            return
        taken = set(overloads.values())
        data_name = next(
            name for name in map(self._data_name, itertools.count(1)) if name not in taken
        )
        self._save_data(data_name, data)
        overloads[key] = data_name
        self._save_index(overloads)


_locked_save._ringsim_locked = True


def install() -> bool:
    """Put the locked save in place (once); False if this numba lacks the expected parts."""
    cls = caching.IndexDataCacheFile
    if getattr(cls.save, "_ringsim_locked", False):
        return True
    if fcntl is None or not all(hasattr(cls, name) for name in _NEEDED):
        warnings.warn(
            "ringsim: numba's cache layout differs from the one ringsim guards; parallel "
            "jobs that compile kernels at the same time may corrupt the cache "
            "(remove the __pycache__ directories under ringsim if a job segfaults)",
            RuntimeWarning,
            stacklevel=2,
        )
        return False
    cls.save = _locked_save
    return True
