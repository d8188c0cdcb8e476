"""The first predictions of a frame restart on threads (numba's prange) must be the
serial ones bit for bit: the same first events, hence the same trajectories; only the
root-finder step count of the diagnostics may differ (the threads search longer
windows).  The lists and the pair record (a serial build) are checked alongside."""

import numpy as np
import pytest

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation
from ringsim.kernels.frame import Box, Lists, frame_work, start_frame
from ringsim.kernels.layout import DIAG_ROOT_ITER, N_DIAG


def make(tau=1.0, n=300, seed=1):
    return RunConfig(box=BoxConfig(omegaz=3.6, tau=tau, n=n), seed=seed, frames_per_orbit=100)


def frame_start(sim, threads):
    """Everything start_frame sets up from the simulation's current state, on threads."""
    h = sim.cfg.frame_length
    box = Box(sim.lx, sim.ly, sim.offset, sim.cfg.box.omegaz)
    work = frame_work(sim.state.shape[0], sim._capacity, threads)
    lists = Lists(sim._nb.copy(), sim._nbimg.copy(), sim._nbcount.copy())
    diag = np.zeros(N_DIAG)
    status, fr = start_frame(sim.state.copy(), sim.radius, box, h, lists, work, diag)
    count = lists.nbcount.copy()
    listed = np.arange(lists.nb.shape[1])[None, :] < count[:, None]
    c = work.build.pair_count[0]
    return {
        "status": status,
        "count": count,
        "nb": np.where(listed, lists.nb, -1),
        "img": np.where(listed, lists.nbimg, 9),
        "pairs": (
            work.build.pair_i[:c].copy(),
            work.build.pair_j[:c].copy(),
            work.build.pair_img[:c].copy(),
        ),  # fmt: skip
        "time": fr.events.time.copy(),
        "partner": fr.events.partner.copy(),
        "event_img": fr.events.img.copy(),
        "queue": fr.queue.id.copy(),
        "overlaps": diag[:DIAG_ROOT_ITER].copy(),
    }


@pytest.mark.parametrize("tau,n,hot", [(1.0, 1000, 0.0), (2.0, 1500, 0.0), (0.5, 1200, 30.0)])
def test_frame_restart_on_threads_is_the_serial_one(tau, n, hot):
    sim = Simulation(make(tau=tau, n=n))
    sim.run_intervals(2)
    # a hot particle: an outlier of the build, with a wide search window
    sim.state[11, 3] += hot
    serial = frame_start(sim, 1)
    assert serial["status"] == 0 and serial["pairs"][0].size > n
    assert np.isfinite(serial["time"]).sum() > n // 10
    for threads in (2, 3, 5):
        split = frame_start(sim, threads)
        for key in serial:
            a, b = serial[key], split[key]
            if isinstance(a, tuple):
                assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True)), key
            else:
                assert np.array_equal(a, b), (key, threads)


@pytest.mark.parametrize("capacity,hot", [(24, 0.0), (3, 0.0), (24, 400.0)])
def test_trajectories_do_not_depend_on_threads(capacity, hot):
    """Also when the lists must grow (capacity 3) or a frame is split (hot particle), and
    across a restart from a snapshot with another thread count."""
    runs = {}
    for threads in (1, 2, 3):
        sim = Simulation(make(tau=1.0, n=300), threads=threads)
        sim._capacity = capacity
        sim._alloc_lists()
        sim.state[7, 3] += hot
        sim.run_intervals(2)
        if threads == 3:  # continue from a snapshot on one thread
            sim = Simulation.from_snapshot(sim.cfg, sim.snapshot(), threads=1)
        sim.run_intervals(2)
        runs[threads] = sim
    a = runs[1]
    assert a.n_impacts > 500
    keep = np.arange(a.diag.size) != DIAG_ROOT_ITER
    for threads in (2, 3):
        b = runs[threads]
        assert np.array_equal(a.state_by_id(), b.state_by_id())
        assert np.array_equal(a.diag[keep], b.diag[keep])
        assert a.offset == b.offset and a.samples == b.samples
        for x, y in zip(a.loc + a.coll, b.loc + b.coll, strict=True):
            assert np.array_equal(x, y)


@pytest.mark.parametrize("threads", [0, -1, 1.5, True])
def test_bad_thread_counts_are_rejected(threads):
    with pytest.raises(ValueError, match="threads must be a whole number >= 1"):
        Simulation(make(n=100), threads=threads)
