"""ringsim overstability --snapshots: stored particle states, unchanged run, resumable."""

from __future__ import annotations

import numpy as np
import pytest

from ringsim import interrupts
from ringsim.experiments.overstability import run_overstability_full

SMALL = dict(omegaz=3.6, tau=0.5, lx=40.0, ly=12.0, relax=0.2, orbits=0.6, kmax=4, seed=3)


def test_snapshots_are_stored_and_do_not_change_the_run(tmp_path):
    plain, _ = run_overstability_full(**SMALL, keep_raw=False)
    snap, runner = run_overstability_full(
        **SMALL, keep_raw=False, snapshot_every=0.2, checkpoint=str(tmp_path / "c.ckpt.npz")
    )
    np.testing.assert_array_equal(plain["vx_zone"].values, snap["vx_zone"].values)
    np.testing.assert_array_equal(plain["amp_k"].values, snap["amp_k"].values)
    np.testing.assert_allclose(snap["snap_t"].values, [0.0, 0.2, 0.4, 0.6], atol=1e-12)
    n = int(snap["n"])
    assert snap["snap_x"].shape == (4, n) and snap["snap_x"].dtype == np.float32
    lx, ly = float(snap["lx"]), float(snap["ly"])
    assert np.all(np.abs(snap["snap_x"].values) <= lx / 2 + 1e-3)
    assert np.all(np.abs(snap["snap_y"].values) <= ly / 2 + 1e-3)
    # the last snapshot is the final state
    np.testing.assert_allclose(
        snap["snap_vx"].values[-1], runner.sim.state_by_id()[:, 3], rtol=1e-6
    )
    assert "snap_x" not in plain


def test_snapshots_survive_an_interruption(tmp_path, monkeypatch):
    """Stopped mid-run (as by SIGTERM) and resumed: the same snapshots as uninterrupted."""
    ref, _ = run_overstability_full(**SMALL, keep_raw=False, snapshot_every=0.1)
    ckpt = tmp_path / "run.nc.ckpt.npz"
    calls = {"n": 0}
    real = interrupts.stop_requested

    def stop_after_some_intervals():
        calls["n"] += 1
        return 15 if calls["n"] == 9 else real()  # 15 = SIGTERM, after 9 intervals

    monkeypatch.setattr(interrupts, "stop_requested", stop_after_some_intervals)
    with pytest.raises(interrupts.RunInterrupted):
        run_overstability_full(**SMALL, keep_raw=False, snapshot_every=0.1, checkpoint=str(ckpt))
    monkeypatch.setattr(interrupts, "stop_requested", real)
    assert ckpt.exists() and ckpt.with_name(ckpt.name + ".snapshots.npz").exists()
    ds, runner = run_overstability_full(
        **SMALL, keep_raw=False, snapshot_every=0.1, checkpoint=str(ckpt)
    )
    np.testing.assert_array_equal(ds["snap_t"].values, ref["snap_t"].values)
    np.testing.assert_array_equal(ds["snap_x"].values, ref["snap_x"].values)
    np.testing.assert_array_equal(ds["snap_vx"].values, ref["snap_vx"].values)
    np.testing.assert_array_equal(ds["vx_zone"].values, ref["vx_zone"].values)
    runner.publish(ds, tmp_path / "run.nc")  # the result written: both files go
    assert not ckpt.exists() and not ckpt.with_name(ckpt.name + ".snapshots.npz").exists()
