"""The wake analysis of a snapshot (ringsim.wakes): a planted inclined density wave in a
sheared box is found at its wavelength, pitch angle and sense, at any shear offset; the
autocorrelation pitch recovers planted waves and elongated clumps at angles between those
the box's lattice allows."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ringsim.wakes import autocorrelation_pitch, time_mean, wake_analysis, wake_history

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


def wrap_sheared(x, y, lx, ly, offset):
    """Positions folded into the sheared-periodic box (image of (x, y): (x + L_x, y - D))."""
    n = np.floor(x / lx + 0.5)
    x = x - n * lx
    y = y + n * offset
    return x, y - ly * np.floor(y / ly + 0.5)


@pytest.mark.parametrize("offset_frac", [0.0, 0.37, 0.999])
@pytest.mark.parametrize("sign", [1, -1])
def test_autocorrelation_pitch_of_a_planted_wave(offset_frac, sign):
    """A pure inclined wave: the ridge of cos(K.r) is along its crests."""
    offset = offset_frac * LY
    ky = 2 * math.pi * sign / LY
    kx = 2 * math.pi * 5 / LX + offset / LX * ky
    rng = np.random.default_rng(4)
    x = rng.uniform(-LX / 2, LX / 2, 240_000)
    y = rng.uniform(-LY / 2, LY / 2, 240_000)
    keep = rng.uniform(0, 2.0, x.size) < 1 + 0.8 * np.cos(kx * x + ky * y)
    a = autocorrelation_pitch(x[keep], y[keep], np.ones(keep.sum()), LX, LY, offset, LAM)
    assert a["pitch_deg"] == pytest.approx(math.degrees(math.atan2(abs(ky), abs(kx))), abs=1.0)
    assert a["trailing"] == (kx * ky > 0)
    assert a["axis_ratio"] > 3.0


def planted_clumps(pitch, trailing, lx, ly, offset, seed, n=1600, per=40):
    """n Gaussian clumps of `per` particles, 0.4 x 0.08 lambda_cr (rms), their long axis
    at `pitch` from the azimuth (dy/dx < 0 when trailing), at random places."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform([-lx / 2, -ly / 2], [lx / 2, ly / 2], (n, 2))
    along = rng.normal(0.0, 0.4 * LAM, (n, per))
    across = rng.normal(0.0, 0.08 * LAM, (n, per))
    t = math.radians(pitch)
    ux, uy = (math.sin(t), -math.cos(t)) if trailing else (math.sin(t), math.cos(t))
    x = centres[:, :1] + along * ux - across * uy
    y = centres[:, 1:] + along * uy + across * ux
    return wrap_sheared(x.ravel(), y.ravel(), lx, ly, offset)


@pytest.mark.parametrize(
    "pitch, trailing, offset_frac", [(20.0, True, 0.0), (20.0, False, 0.6), (35.0, True, 0.3)]
)
def test_autocorrelation_pitch_of_elongated_clumps(pitch, trailing, offset_frac):
    """Clumps at angles the strongest mode of a 10 x 4 lambda_cr box need not have: the
    ACF's axis, averaged over four realisations (one scatters by about 2 deg here)."""
    lx, ly = 10 * LAM, 4 * LAM
    offset = offset_frac * ly
    found = []
    for seed in range(4):
        x, y = planted_clumps(pitch, trailing, lx, ly, offset, seed)
        a = autocorrelation_pitch(x, y, np.ones(x.size), lx, ly, offset, LAM)
        assert a["trailing"] == trailing
        assert a["axis_ratio"] > 3.0
        found.append(a["pitch_deg"])
    assert np.mean(found) == pytest.approx(pitch, abs=2.5)
    assert np.std(found) < 4.0


def test_wake_history_of_planted_snapshots():
    """wake_history: both analyses at every snapshot of a run (float32 positions in units
    of the particle radius, a shear offset each), equal to analysing each snapshot."""
    xr = pytest.importorskip("xarray")
    lx, ly, radius = 10 * LAM, 4 * LAM, 2.0
    offsets = [0.0, 0.3 * ly, 0.8 * ly]
    snaps = [planted_clumps(20.0, True, lx, ly, d, seed) for seed, d in enumerate(offsets)]
    n = min(x.size for x, _ in snaps)
    run = xr.Dataset(
        {
            "snap_x": (("snapshot", "particle"), np.stack([x[:n] / radius for x, _ in snaps])),
            "snap_y": (("snapshot", "particle"), np.stack([y[:n] / radius for _, y in snaps])),
            "snap_offset": (("snapshot",), np.array(offsets) / radius),
            "radius_m": radius,
            "lx_m": lx,
            "ly_m": ly,
            "lambda_cr_m": LAM,
        },
        coords={"snap_t": ("snapshot", [0.0, 1.0, 2.0])},
    )
    run["snap_x"] = run["snap_x"].astype(np.float32)
    run["snap_y"] = run["snap_y"].astype(np.float32)
    hist = wake_history(run)
    np.testing.assert_array_equal(hist["t_orbit"], [0.0, 1.0, 2.0])
    assert np.all(hist["acf_trailing"] == 1.0) and np.all(hist["acf_axis_ratio"] > 3.0)
    assert np.mean(hist["acf_pitch_deg"]) == pytest.approx(20.0, abs=2.5)
    for s, (x, y) in enumerate(snaps):  # the same as each snapshot analysed on its own
        x32 = (x[:n] / radius).astype(np.float32).astype(float) * radius
        y32 = (y[:n] / radius).astype(np.float32).astype(float) * radius
        one = autocorrelation_pitch(x32, y32, np.ones(n), lx, ly, offsets[s], LAM)
        assert hist["acf_pitch_deg"][s] == pytest.approx(one["pitch_deg"], abs=1e-9)
        mode = wake_analysis(x32, y32, np.ones(n), lx, ly, offsets[s], LAM)
        assert hist["mode_pitch_deg"][s] == pytest.approx(mode["pitch_deg"], abs=1e-9)
        assert hist["mode_lambda_m"][s] == pytest.approx(mode["wavelength_m"], rel=1e-12)
    with pytest.raises(ValueError, match="--snapshots"):
        wake_history(run.drop_vars("snap_offset"))


def test_time_mean():
    t = np.arange(6.0)
    v = np.array([50.0, 50.0, 1.0, 2.0, 3.0, np.nan])
    mean, err, sd = time_mean(v, t, after=2.0)
    assert mean == 2.0 and sd == 1.0 and err == pytest.approx(1.0 / math.sqrt(3.0))
    assert np.isnan(time_mean(v, t, after=10.0)[0])
