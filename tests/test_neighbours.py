"""Neighbour lists: complete (every pair that can touch within the frame is listed),
each pair once per image, symmetric; the half-stencil, outlier and small-box paths."""

import math

import numpy as np
import pytest

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation, initial_state
from ringsim.kernels.boundary import Box, pair_shrink
from ringsim.kernels.frame import ALLOWANCE_GROWTH
from ringsim.kernels.hill import propagate
from ringsim.kernels.layout import N_DIAG
from ringsim.kernels.neighbours import (
    OUTLIER_FACTOR,
    Lists,
    allowance_limit,
    build_neighbour_lists,
    build_work,
    frame_allowance,
)


def brute_force_pairs(r0, radius, allowance, lx, ly, offset, h, criterion="sheared"):
    """All (i, j, n), i != j or n != 0, that the shear can bring within sigma + l_i + l_j.

    ``criterion="sheared"`` (the lists'): the separation of the two shear-flow points,
    (dx, dy - 1.5 dx s, dz), comes within sigma + l_i + l_j at some 0 <= s <= h;
    ``"shrink"``: the looser d0 (1 - 1.5 h) <= sigma + l_i + l_j (a superset).
    """
    out = set()
    shrink = pair_shrink(h)
    for n in (-1, 0, 1):
        img = r0.copy()
        img[:, 0] += n * lx
        img[:, 1] -= n * offset
        d = img[None, :, :] - r0[:, None, :]
        d[..., 1] -= ly * np.floor(d[..., 1] / ly + 0.5)
        lim = radius[:, None] + radius[None, :] + allowance[:, None] + allowance[None, :]
        if criterion == "shrink":
            ok = np.sqrt((d**2).sum(axis=-1)) * shrink <= lim
        else:
            # dy at the frame's two ends; it passes zero in between if their signs differ
            y0 = d[..., 1]
            y1 = y0 - 1.5 * d[..., 0] * h
            ymin2 = np.where(y0 * y1 <= 0.0, 0.0, np.minimum(y0**2, y1**2))
            ok = d[..., 0] ** 2 + ymin2 + d[..., 2] ** 2 <= lim**2
        ii, jj = np.nonzero(ok)
        out.update((int(i), int(j), n) for i, j in zip(ii, jj, strict=True) if i != j or n != 0)
    return out


def listed_pairs(state, radius, lx, ly, offset, h, omegaz, allowance=None):
    n = state.shape[0]
    cap = 3 * n  # room for every partner in every image
    nb = np.empty((n, cap), dtype=np.int32)
    nbimg = np.empty((n, cap), dtype=np.int8)
    nbcount = np.zeros(n, dtype=np.int64)
    if allowance is None:
        allowance = frame_allowance(state, h, omegaz, ALLOWANCE_GROWTH)
    assert allowance.max() <= allowance_limit(lx, ly, h, radius.max())
    diag = np.zeros(N_DIAG)
    status, grid = build_neighbour_lists(
        state[:, :3].copy(),
        radius,
        allowance,
        Box(lx, ly, offset, omegaz),
        h,
        Lists(nb, nbimg, nbcount),
        diag,
        build_work(n, cap),
    )
    ncx, ncy = grid.ncx, grid.ncy
    assert status == 0
    entries = [(i, int(nb[i, k]), int(nbimg[i, k])) for i in range(n) for k in range(nbcount[i])]
    return entries, allowance, (ncx, ncy)


def touching_in_free_flight(state, lx, ly, offset, h, omegaz, steps=64):
    """Pairs (i, j, n) whose free-flight orbits come within contact during [0, h]."""
    out = set()
    times = np.linspace(0.0, h, steps + 1)
    traj = np.array([[propagate(*s, t, omegaz) for t in times] for s in state])  # (N, T, 6)
    for n in (-1, 0, 1):
        img = traj.copy()
        img[..., 0] += n * lx
        img[..., 1] -= n * (offset + 1.5 * lx * times[None, :])
        d = img[None, :, :, :3] - traj[:, None, :, :3]
        d[..., 1] -= ly * np.floor(d[..., 1] / ly + 0.5)
        dmin = np.sqrt((d**2).sum(axis=-1)).min(axis=-1)
        ii, jj = np.nonzero(dmin < 2.0)
        out.update((int(i), int(j), n) for i, j in zip(ii, jj, strict=True) if i != j or n != 0)
    return out


def settled_state(tau, n, seed, intervals, fpo=100):
    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=tau, n=n), seed=seed, frames_per_orbit=fpo)
    sim = Simulation(cfg)
    sim.run_intervals(intervals)
    return sim


@pytest.mark.parametrize(
    "tau,n,seed,intervals,hot",
    [
        (1.0, 400, 1, 10, 0),  # settled layer: half stencil only
        (2.0, 300, 2, 5, 5),  # a few hot particles: outliers searched alone
        (0.5, 200, 3, 0, 0),  # the hot, dilute initial layer
    ],
)
def test_lists_hold_every_pair_that_can_touch_and_each_once(tau, n, seed, intervals, hot):
    sim = settled_state(tau, n, seed, intervals)
    state = sim.state.copy()
    if hot:
        rng = np.random.default_rng(seed)
        state[rng.choice(n, hot, replace=False), 3:] += rng.normal(scale=8.0, size=(hot, 3))
    h = sim.cfg.frame_length
    lx, ly, off = sim.lx, sim.ly, sim.offset
    entries, allowance, (ncx, ncy) = listed_pairs(state, sim.radius, lx, ly, off, h, 3.6)
    if hot:
        assert np.sum(allowance > OUTLIER_FACTOR * allowance.mean()) >= 1
    assert min(ncx, ncy) >= 3  # the half stencil was used
    listed = set(entries)
    assert len(listed) == len(entries)  # no pair listed twice
    assert all((j, i, -m) in listed for i, j, m in listed)  # symmetric
    needed = brute_force_pairs(state[:, :3], sim.radius, allowance, lx, ly, off, h)
    assert needed <= listed  # complete under the allowance criterion
    assert listed <= needed  # and nothing else
    loose = brute_force_pairs(state[:, :3], sim.radius, allowance, lx, ly, off, h, "shrink")
    assert needed <= loose and len(needed) < len(loose)  # the shear criterion is tighter
    touching = touching_in_free_flight(state, lx, ly, off, h, 3.6)
    assert touching <= listed  # every pair touching within the frame is listed
    if intervals:
        assert len(touching) > 0


def test_half_stencil_across_the_radial_edge_for_every_shear_offset():
    # the image column across the radial edge is shifted by the offset: sweep it
    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=1.0, n=300), seed=5)
    state, radius, _ = initial_state(cfg)
    lx, ly = cfg.box.box_size
    h = 2 * math.pi / 100
    for off in np.linspace(0.0, ly, 13, endpoint=False):
        entries, allowance, _ = listed_pairs(state, radius, lx, ly, off, h, 3.6)
        assert set(entries) == brute_force_pairs(state[:, :3], radius, allowance, lx, ly, off, h)
        assert len(set(entries)) == len(entries)


def test_small_box_with_wide_allowances_falls_back_to_searching_each_particle():
    sim = settled_state(1.0, 150, 4, 5)
    h = sim.cfg.frame_length
    lx, ly, off = sim.lx, sim.ly, sim.offset
    allowance = np.full(150, 0.8 * allowance_limit(lx, ly, h, 1.0))
    entries, _, (ncx, ncy) = listed_pairs(sim.state, sim.radius, lx, ly, off, h, 3.6, allowance)
    assert min(ncx, ncy) < 3  # no distinct neighbour cells: the fallback path
    assert len(set(entries)) == len(entries)
    assert set(entries) == brute_force_pairs(
        sim.state[:, :3], sim.radius, allowance, lx, ly, off, h
    )
