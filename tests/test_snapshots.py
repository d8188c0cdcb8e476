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
    # the shear offset of each snapshot: the last is the run's, and they advance by
    # 1.5 Omega L_x per unit time (mod L_y)
    offsets = snap["snap_offset"].values
    assert offsets.shape == (4,) and offsets[-1] == runner.sim.offset
    step = 1.5 * lx * 0.2 * 2 * np.pi % ly
    np.testing.assert_allclose((offsets[1:] - offsets[:-1]) % ly, step, atol=1e-9)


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
    np.testing.assert_array_equal(ds["snap_offset"].values, ref["snap_offset"].values)
    runner.publish(ds, tmp_path / "run.nc")  # the result written: both files go
    assert not ckpt.exists() and not ckpt.with_name(ckpt.name + ".snapshots.npz").exists()


def test_selfgravity_snapshots_do_not_change_the_run():
    """ringsim selfgravity --snapshots: identical particles get the wakes' history (x, y,
    v_x, offset) and the same run; a size distribution refuses it (it takes its own)."""
    from ringsim.experiments.selfgravity import run_selfgravity

    tiny = dict(rho=225.0, lx_lambda=2, ly_lambda=1, relax=0.1, orbits=0.2, seed=2)
    plain, _ = run_selfgravity(**tiny)
    snap, runner = run_selfgravity(**tiny, snapshot_every=0.1)
    np.testing.assert_array_equal(plain["vx_zone"].values, snap["vx_zone"].values)
    np.testing.assert_array_equal(plain["x_final"].values, snap["x_final"].values)
    np.testing.assert_allclose(snap["snap_t"].values, [0.0, 0.1, 0.2], atol=1e-12)
    np.testing.assert_allclose(snap["snap_x"].values[-1], snap["x_final"].values, rtol=1e-6)
    assert float(snap["snap_offset"].values[-1]) == float(snap["offset_final"])
    with pytest.raises(ValueError, match="identical particles"):
        run_selfgravity(**tiny, snapshot_every=0.1, sizes=(0.5, 4.0, 3.0))
