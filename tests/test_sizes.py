"""Size distributions (docs §6.2): the power-law radii, the box they fill, and a run
of unequal particles in the engine (impacts with the reduced mass, no overlaps)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation
from ringsim.kernels.layout import DIAG_IMPACTS
from ringsim.sizes import log_size_bins, moment, power_law_radii


@pytest.mark.parametrize("q", [0.0, 1.0, 2.5, 3.0, 4.0])
def test_power_law_radii_have_the_continuous_moments(q):
    r = power_law_radii(200_000, 0.5, 5.0, q)
    assert r.min() >= 0.5 and r.max() <= 5.0
    assert np.all(np.diff(r) <= 0.0)  # largest first
    for p in (1, 2, 3):
        assert np.mean(r**p) == pytest.approx(moment(0.5, 5.0, q, p), rel=1e-4)


def test_q3_puts_equal_optical_depth_in_each_logarithmic_bin():
    """n(r) ∝ r^-3: each factor in r carries the same sum of pi r^2 (the paper's bins)."""
    r = power_law_radii(300_000, 0.5, 5.0, 3.0)
    edges = log_size_bins(0.5, 5.0, 6)
    area = [np.sum(r[(r >= a) & (r < b)] ** 2) for a, b in zip(edges[:-1], edges[1:], strict=True)]
    np.testing.assert_allclose(area, np.mean(area), rtol=2e-3)
    # the mass-weighted radius <r^3>/<r^2> that sets sigma: 4.5 / ln 10 m
    assert moment(0.5, 5.0, 3.0, 3) / moment(0.5, 5.0, 3.0, 2) == pytest.approx(4.5 / math.log(10))


def test_identical_particles_are_the_default():
    box = BoxConfig(tau=1.0, n=1000)
    assert box.identical and np.all(box.radii() == 1.0)
    assert box.box_size[0] == pytest.approx(math.sqrt(1000 * math.pi))


def test_box_of_a_size_distribution_has_the_requested_tau():
    box = BoxConfig(omegaz=3.6, tau=1.4, n=4000, lx=None, ly=None, r_min=0.5, r_max=3.0)
    lx, ly = box.box_size
    assert math.pi * np.sum(box.radii() ** 2) / (lx * ly) == pytest.approx(1.4, rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(r_min=2.0, r_max=1.0), "r_min <= r_max"),
        (dict(r_min=0.0, r_max=1.0), "r_min <= r_max"),
        (dict(r_min=0.5, r_max=5.0, n=200), "too small for particles up to r_max"),
        (dict(r_min=0.5, r_max=5.0, size_exponent=math.inf), "size_exponent"),
    ],
)
def test_bad_sizes_are_refused(kwargs, match):
    args = dict(tau=1.0, n=3000) | kwargs
    with pytest.raises(ValueError, match=match):
        BoxConfig(**args)


def test_unequal_particles_collide_without_overlap_and_conserve_momentum():
    box = BoxConfig(omegaz=3.6, tau=0.8, n=1500, r_min=0.5, r_max=2.0, size_exponent=3.0)
    cfg = RunConfig(box, seed=4, frames_per_orbit=100)
    sim = Simulation(cfg)
    assert sim.tau == pytest.approx(0.8, rel=1e-12)
    for _ in range(50):  # half an orbit
        sim.step_frame()
    assert sim.max_overlap_depth < 1e-9
    assert int(sim.diag[DIAG_IMPACTS]) > 1000  # impacts happened
    # impacts conserve momentum, and the centre of mass starts without peculiar motion
    # (initial_state), so sum m (v_x, v_y + 1.5 Omega x, v_z) stays zero
    v = sim.state[:, 3:6].copy()
    v[:, 1] += 1.5 * sim.state[:, 0]
    p = sim.mass @ v
    assert np.all(np.abs(p) < 1e-8 * sim.mass.sum()), p
