"""Numba's kernel cache under parallel writers (ringsim._numba_cache): with the locked
save, writers that save different signatures of one kernel at the same time keep every
index entry pointing at its own data, and the data is on disk before the index names
it; numba's own save loses entries in the same race."""

from __future__ import annotations

import os
import threading
import time

import pytest
from numba.core import caching

import ringsim.kernels  # noqa: F401  (installs the locked save)
from ringsim import _numba_cache

STAMP = ("source stamp", 1)


def cache_file(directory) -> caching.IndexDataCacheFile:
    """One process's view of a kernel's cache entry (its own object, as in a job)."""
    return caching.IndexDataCacheFile(str(directory), "kernel-10.py311", STAMP)


@pytest.fixture
def slow_writes(monkeypatch):
    """Writes that take a while, so that parallel writers overlap."""
    save_index, save_data = (
        caching.IndexDataCacheFile._save_index,
        caching.IndexDataCacheFile._save_data,
    )

    def slow_index(self, overloads):
        time.sleep(0.002)
        save_index(self, overloads)

    def slow_data(self, name, data):
        time.sleep(0.001)
        save_data(self, name, data)

    monkeypatch.setattr(caching.IndexDataCacheFile, "_save_index", slow_index)
    monkeypatch.setattr(caching.IndexDataCacheFile, "_save_data", slow_data)


def save_in_parallel(directory, keys, n_writers=8):
    chunks = [keys[i::n_writers] for i in range(n_writers)]

    def writer(chunk):
        entry = cache_file(directory)
        for key in chunk:
            entry.save(key, {"machine code of": key})

    threads = [threading.Thread(target=writer, args=(c,)) for c in chunks]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    reader = cache_file(directory)
    return {key: reader.load(key) for key in keys}


def test_the_locked_save_is_installed():
    assert caching.IndexDataCacheFile.save is _numba_cache._locked_save
    assert _numba_cache.install() is True  # idempotent


def test_parallel_writers_keep_every_entry_with_its_own_data(tmp_path, slow_writes):
    keys = [(f"signature {i}", "cpu", ("host", "")) for i in range(40)]
    loaded = save_in_parallel(tmp_path, keys)
    assert loaded == {key: {"machine code of": key} for key in keys}
    assert (tmp_path / _numba_cache.LOCK_NAME).exists()


def test_numbas_own_save_loses_entries_in_the_same_race(tmp_path, slow_writes, monkeypatch):
    """The race the lock removes (so the test above can fail)."""
    monkeypatch.setattr(caching.IndexDataCacheFile, "save", _numba_cache.NUMBA_SAVE)
    keys = [(f"signature {i}", "cpu", ("host", "")) for i in range(40)]
    loaded = save_in_parallel(tmp_path, keys)
    wrong = [k for k, v in loaded.items() if v != {"machine code of": k}]
    assert wrong  # lost index entries, or entries pointing at another signature's code


def test_data_is_written_before_the_index_names_it(tmp_path, monkeypatch):
    seen = []
    save_index = caching.IndexDataCacheFile._save_index

    def checking_index(self, overloads):
        seen.extend(os.path.exists(os.path.join(self._cache_path, n)) for n in overloads.values())
        save_index(self, overloads)

    monkeypatch.setattr(caching.IndexDataCacheFile, "_save_index", checking_index)
    entry = cache_file(tmp_path)
    for i in range(3):
        entry.save((f"signature {i}",), i)
    assert seen and all(seen)
    # a stale data file of an older source is replaced before a new index points at it
    stale = cache_file(tmp_path)
    stale._source_stamp = ("newer source", 2)
    stale.save(("signature 0",), "new code")
    assert stale.load(("signature 0",)) == "new code"


def test_a_kernels_cache_entry_goes_stale_when_any_ringsim_kernel_changes(tmp_path):
    """A kernel's stored code embeds its callees from other modules, so its cache stamp
    must cover their sources too: editing neighbours.py alone must change the stamp
    under which frame.py's event loop is cached."""
    import shutil

    from ringsim.kernels import frame

    locator = caching.InTreeCacheLocator.from_function(frame.advance_frame.py_func, frame.__file__)
    own, kernels = locator.get_source_stamp()
    assert own == _numba_cache.NUMBA_STAMP(locator)
    assert kernels == _numba_cache._package_digest()  # as of this process's import

    copy = tmp_path / "ringsim"
    shutil.copytree(_numba_cache.PACKAGE_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = _numba_cache.kernel_sources_digest(copy)
    assert before == _numba_cache.kernel_sources_digest(_numba_cache.PACKAGE_DIR)
    neighbours = copy / "kernels" / "neighbours.py"
    neighbours.write_text(neighbours.read_text() + "\n# an edit\n")
    assert _numba_cache.kernel_sources_digest(copy) != before
    # modules without kernels do not count
    changed = _numba_cache.kernel_sources_digest(copy)
    (copy / "cli_notes.py").write_text("# no kernels here\n")
    assert _numba_cache.kernel_sources_digest(copy) == changed


def test_kernels_of_other_packages_keep_numbas_stamp(tmp_path):
    source = tmp_path / "elsewhere.py"
    source.write_text("def f(x):\n    return x\n")
    namespace: dict = {}
    exec(compile(source.read_text(), str(source), "exec"), namespace)
    locator = caching.InTreeCacheLocator.from_function(namespace["f"], str(source))
    assert locator.get_source_stamp() == _numba_cache.NUMBA_STAMP(locator)
