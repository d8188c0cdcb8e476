"""All file I/O: netCDF results and checkpoints (provenance: :mod:`ringsim.provenance`).

Every file is written atomically (to a temporary file in the target directory, then
renamed), so a killed job never leaves a half-written file that looks finished.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from ringsim.provenance import git_commit, provenance  # noqa: F401 (the old import path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: mode of every file this package writes: read/write as the umask allows (a shared
#: results directory stays readable by the group), not the 0600 of a temporary file
FILE_MODE = 0o666


def _atomic_target(path: Path) -> tuple[int, str]:
    """A temporary file beside ``path`` (same file system, so the rename is atomic).

    The library creates missing directories; the command line refuses a ``--out`` in a
    directory that does not exist before any work (:func:`check_writable`).
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.fchmod(fd, FILE_MODE & ~_umask())
    return fd, tmp


def check_writable(path: str | os.PathLike, what: str = "--out") -> Path:
    """Check, before any work, that ``path`` can be written atomically.

    The directory must exist and accept a new file (a temporary probe is created and
    removed), and ``path`` must not be a directory. Raises ``ValueError`` naming
    ``what`` otherwise.
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{what} {path} is a directory; give a file name")
    if not path.parent.is_dir():
        raise ValueError(f"{what} {path}: directory {path.parent} does not exist")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=path.parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise ValueError(f"{what} {path}: cannot write in {path.parent} ({exc.strerror})") from None
    return path


class OutputLock:
    """Exclusive lock on an output file, held for the whole run that writes it.

    A second run asked to write the same file while the first is alive is refused
    (``ValueError``) instead of racing it. The lock is an ``flock`` on ``PATH.lock``,
    released (and the lock file removed) on exit, and released by the kernel if the
    process dies.
    """

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(f"{os.fspath(path)}.lock")
        self._fh = None

    def __enter__(self) -> OutputLock:
        import fcntl

        fh = open(self.path, "a+")
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            owner = fh.read().strip() or "another process"
            fh.close()
            raise ValueError(
                f"{self.path.name[:-5]} is being written by another ringsim run "
                f"(pid {owner}, lock {self.path}); wait for it or choose another --out"
            ) from None
        fh.seek(0)
        fh.truncate()
        fh.write(str(os.getpid()))
        fh.flush()
        self._fh = fh
        return self

    def __exit__(self, *exc) -> None:
        if self._fh is not None:
            try:
                self.path.unlink()
            except FileNotFoundError:
                pass
            self._fh.close()
            self._fh = None


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Write ``ds`` to ``path`` atomically."""
    path = Path(path)
    fd, tmp = _atomic_target(path)
    os.close(fd)
    try:
        ds.to_netcdf(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def read_netcdf(path: str | os.PathLike) -> xr.Dataset:
    """Load a dataset fully into memory (and close the file).

    A missing file raises ``FileNotFoundError``, a file that is not netCDF a
    ``ValueError``; both name the file.
    """
    if not Path(path).is_file():
        raise FileNotFoundError(f"input file {path} does not exist")
    try:
        with xr.open_dataset(path) as ds:
            return ds.load()
    except (OSError, ValueError, TypeError) as exc:
        raise ValueError(f"{path} is not a readable netCDF file ({exc})") from None


def save_checkpoint(path: str | os.PathLike, arrays: dict[str, np.ndarray], meta: dict) -> None:
    """Save a checkpoint (arrays + JSON metadata) atomically, fsynced before the rename."""
    path = Path(path)
    fd, tmp = _atomic_target(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, __meta__=np.array(json.dumps(meta, sort_keys=True)), **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_checkpoint(path: str | os.PathLike) -> tuple[dict[str, np.ndarray], dict]:
    """Load a checkpoint written by :func:`save_checkpoint`."""
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files if k != "__meta__"}
        meta = json.loads(str(data["__meta__"]))
    return arrays, meta


def add_variables(ds: xr.Dataset, variables: dict, dims: tuple[str, ...] = ()) -> xr.Dataset:
    """Add ``{name: (values, units, long_name)}`` to ``ds`` (in place) with dimensions ``dims``."""
    for name, (values, units, long_name) in variables.items():
        ds[name] = (dims, values, {"units": units, "long_name": long_name})
    return ds
