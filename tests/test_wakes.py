"""The wake analysis of a snapshot (ringsim.wakes): a planted inclined density wave in a
sheared box is found at its wavelength, pitch angle and sense, at any shear offset."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ringsim.wakes import wake_analysis

LX, LY, LAM = 300.0, 120.0, 60.0


def planted_wave(kx, ky, offset, amplitude=0.6, n=60_000, seed=1):
    """Particles whose density is 1 + A cos(K.r) for a K the sheared box allows, with a
    weaker axisymmetric wave on top."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(-LX / 2, LX / 2, 4 * n)
    y = rng.uniform(-LY / 2, LY / 2, 4 * n)
    k_axi = 2 * math.pi * 3 / LX
    dens = 1 + amplitude * np.cos(kx * x + ky * y) + 0.3 * np.cos(k_axi * x)
    keep = rng.uniform(0, 2.0, x.size) < dens
    return x[keep][:n], y[keep][:n]


@pytest.mark.parametrize("offset_frac", [0.0, 0.37, 0.999])
@pytest.mark.parametrize("sign", [1, -1])
def test_planted_wake_is_recovered(offset_frac, sign):
    offset = offset_frac * LY
    # the sheared box allows K = (2 pi m / Lx + (D / Lx) 2 pi n / Ly, 2 pi n / Ly)
    m_, n_ = 5, sign * 1
    ky = 2 * math.pi * n_ / LY
    kx = 2 * math.pi * m_ / LX + offset / LX * ky
    x, y = planted_wave(kx, ky, offset)
    w = wake_analysis(x, y, np.ones(x.size), LX, LY, offset, LAM)
    assert w["wavelength_m"] == pytest.approx(2 * math.pi / math.hypot(kx, ky), rel=1e-9)
    assert w["pitch_deg"] == pytest.approx(math.degrees(math.atan2(abs(ky), abs(kx))), abs=1e-9)
    assert w["trailing"] == (kx * ky > 0)
    # planted power ratio: (0.6 / 0.3)^2 = 4, within the shot noise of 60,000 particles
    assert 3.0 < w["nonaxisymmetric_ratio"] < 5.0


def test_axisymmetric_only_has_small_ratio():
    rng = np.random.default_rng(2)
    x = rng.uniform(-LX / 2, LX / 2, 200_000)
    y = rng.uniform(-LY / 2, LY / 2, 200_000)
    keep = rng.uniform(0, 2, x.size) < 1 + 0.8 * np.cos(2 * math.pi * 4 * x / LX)
    w = wake_analysis(x[keep], y[keep], np.ones(keep.sum()), LX, LY, 0.2 * LY, LAM)
    assert w["nonaxisymmetric_ratio"] < 0.05
