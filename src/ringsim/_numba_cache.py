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

A second fault is that numba keys a cached kernel on its own source file only, while
the machine code it stores embeds every kernel it calls, from whatever module: after an
edit of ``kernels/neighbours.py`` alone, ``kernels/frame.py``'s cached event loop would
go on running the old neighbour build, silently (seen here: a tighter list criterion
that "changed nothing" until the caches were deleted). :func:`install` therefore also
extends the source stamp of every ringsim kernel with a digest of all of ringsim's kernel
sources (:func:`kernel_sources_digest`, every module that uses numba's ``njit``): any
change to any of them makes every ringsim cache entry stale, and each kernel is
compiled afresh once. Kernels of other packages keep numba's stamp.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import itertools
import os
import warnings
from pathlib import Path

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

#: the ringsim package directory: kernels defined below it get the extended stamp
PACKAGE_DIR = Path(__file__).resolve().parent


def kernel_sources_digest(package_dir: Path = PACKAGE_DIR) -> bytes:
    """SHA-256 over every module below ``package_dir`` that defines numba kernels.

    A module counts if its text contains ``njit``; the digest covers each such module's
    path (relative to ``package_dir``) and bytes, in sorted order.
    """
    digest = hashlib.sha256()
    for path in sorted(Path(package_dir).rglob("*.py")):
        text = path.read_bytes()
        if b"njit" in text:
            digest.update(path.relative_to(package_dir).as_posix().encode() + b"\0")
            digest.update(hashlib.sha256(text).digest())
    return digest.digest()


@functools.lru_cache(maxsize=1)
def _package_digest() -> bytes:
    return kernel_sources_digest(PACKAGE_DIR)


#: numba's locator of kernels defined in a source file, and its own source stamp (the
#: file's hash); None in a numba without them
_LOCATOR = getattr(caching, "_SourceFileBackedLocatorMixin", None)
NUMBA_STAMP = getattr(_LOCATOR, "get_source_stamp", None)


def _stamp_with_kernel_sources(self):
    """numba's stamp of the kernel's file, with the digest of all of ringsim's kernels."""
    stamp = NUMBA_STAMP(self)
    try:
        inside = Path(self._py_file).resolve().is_relative_to(PACKAGE_DIR)
    except (OSError, TypeError):
        inside = False
    return (stamp, _package_digest()) if inside else stamp


_stamp_with_kernel_sources._ringsim_stamp = True


def install() -> bool:
    """Put the locked save and the extended source stamp in place (once); False if this
    numba lacks the expected parts."""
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
    if NUMBA_STAMP is not None and not getattr(_LOCATOR.get_source_stamp, "_ringsim_stamp", False):
        _LOCATOR.get_source_stamp = _stamp_with_kernel_sources
    return True
