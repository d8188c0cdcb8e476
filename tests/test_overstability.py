"""Overstability runs (docs §6.1): analysis on synthetic signals, a tiny real run, the CLI."""

import argparse
import math

import numpy as np
import pytest
import xarray as xr

from ringsim.cli import overstability as ov_cli
from ringsim.experiments import overstability as ov
from ringsim.overstability_analysis import (
    analyse,
    dominant_k,
    growth_rates,
    lomb_periodogram,
    mode_amplification,
    onset_decision,
    oscillation_frequencies,
)

TINY = dict(omegaz=3.6, tau=1.0, lx=60.0, ly=16.0, relax=1.0, orbits=2.0, kmax=5, seed=3)


# ---- analysis on synthetic signals --------------------------------------------------
def _synthetic(rates_omega, freq=1.05, noise=0.05, orbits=40.0, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(0, orbits, 0.05) + 0.025
    s = np.asarray(rates_omega)
    amp = np.exp(np.outer(TWO_PI * t, s)) * (1.0 + noise * rng.standard_normal((t.size, s.size)))
    re = amp * np.cos(freq * TWO_PI * t)[:, None]
    return t, amp, re


TWO_PI = 2.0 * math.pi


def test_growth_rates_recover_known_rates_within_errors():
    true = np.array([0.0045, -0.002, 0.0, 0.01])
    t, amp, _ = _synthetic(true)
    fit = growth_rates(t, amp, 0.0, 40.0)
    assert np.all(np.abs(fit["rate"] - true) < 4 * fit["rate_err"])
    assert np.all(fit["rate_err"] < 5e-4)
    np.testing.assert_allclose(fit["rate_per_orbit"], TWO_PI * fit["rate"])
    np.testing.assert_allclose(fit["efold_orbits"][0], 1 / (TWO_PI * 0.0045), rtol=0.1)
    # unblocked fit agrees too, and the 1-D form returns scalars
    one = growth_rates(t, amp[:, 0], block_orbits=None)
    assert abs(one["rate"] - 0.0045) < 4 * one["rate_err"]
    assert np.ndim(one["rate"]) == 0


def test_dominant_k():
    amp = np.array([[1.0, 3.0, 2.0], [5.0, 1.0, 0.0]])
    assert list(dominant_k(amp)) == [2, 1]
    assert list(dominant_k(amp, k=[10, 20, 30])) == [20, 10]


def test_lomb_periodogram_finds_frequency_on_uneven_samples():
    rng = np.random.default_rng(1)
    t = np.sort(rng.uniform(0, 20, 300))
    y = np.sin(1.05 * TWO_PI * t + 0.3) + 0.3 * rng.standard_normal(t.size)
    freqs = np.arange(0.1, 3, 0.001)
    p = lomb_periodogram(t, y, freqs)
    assert abs(freqs[np.argmax(p)] - 1.05) < 0.01
    assert p.max() > 0.3 * t.size / 2  # normalized: ~N/2 for a clean sinusoid
    noise = lomb_periodogram(t, rng.standard_normal(t.size), freqs)
    assert 0.5 < noise.mean() < 1.5  # white noise: mean ~ 1


def test_oscillation_frequencies_of_re_a_k():
    t, _, re = _synthetic([0.004, 0.0], freq=1.1, noise=0.02)
    osc = oscillation_frequencies(t, re, t_max=20.0)
    np.testing.assert_allclose(osc["freq"], 1.1, atol=0.01)
    assert np.all(osc["fap"] < 1e-6)


def test_onset_decision_growing_and_not():
    rng = np.random.default_rng(2)
    t = np.arange(0, 100, 0.05)
    grow = np.exp(TWO_PI * 0.003 * t) * (1 + 0.05 * rng.standard_normal(t.size))
    flat = 1.5 * (1 + 0.05 * rng.standard_normal(t.size))
    g = onset_decision(t, grow)
    f = onset_decision(t, flat)
    assert g["growing"] and g["significance"] > 3
    assert abs(g["rate"] - 0.003) < 4 * g["rate_err"]
    assert not f["growing"]
    assert "3 standard errors" in g["criterion"]


def test_mode_amplification_sees_a_saturated_wave_that_the_onset_test_misses():
    rng = np.random.default_rng(4)
    t = np.arange(0, 50, 0.05)
    # grows by e^2 over the first 12 orbits, then flat at that level (saturated)
    level = np.exp(np.minimum(t, 12.0) / 6.0)
    sat = level * (1 + 0.05 * rng.standard_normal(t.size))
    flat = 1.0 + 0.05 * rng.standard_normal(t.size)
    assert not onset_decision(t, sat)["growing"]
    per = 20
    sat_orbit = sat.reshape(-1, per).mean(axis=1)[:, None]
    flat_orbit = flat.reshape(-1, per).mean(axis=1)[:, None]
    m = mode_amplification(np.hstack([flat_orbit, sat_orbit]), column=1)
    # baseline: mean of exp(t/6) over orbits 0-5 (= 1.56); plateau e^2
    base = 6.0 * (np.exp(5.0 / 6.0) - 1.0) / 5.0
    assert m["factor"] == pytest.approx(np.exp(2.0) / base, rel=0.05)
    assert 12 <= m["orbit"] <= 49
    assert m["final_factor"] == pytest.approx(np.exp(2.0) / base, rel=0.05)
    f = mode_amplification(np.hstack([flat_orbit, sat_orbit]), column=0)
    assert f["factor"] < 1.1
    # a short run: the first half is the baseline; under two orbits, nothing to say
    short = mode_amplification(sat_orbit[:4], column=0)
    assert short["factor"] == pytest.approx(sat_orbit[2:4].max() / sat_orbit[:2].mean())
    assert math.isnan(mode_amplification(sat_orbit[:1], column=0)["factor"])


# ---- the seed and the Fourier normalisation ------------------------------------------
def test_fourier_modes_normalisation_and_seed():
    lx, nz = 60.0, 15
    x = -0.5 * lx + (np.arange(nz) + 0.5) * lx / nz
    prof = 0.7 * np.cos(2 * math.pi * 2 * x / lx - 1.2) + 0.3 * np.cos(2 * math.pi * 5 * x / lx)
    a = ov.fourier_modes(prof, lx, 5)
    np.testing.assert_allclose(np.abs(a), [0, 0.7, 0, 0, 0.3], atol=1e-12)
    np.testing.assert_allclose(-np.angle(a[1]), 1.2, atol=1e-12)
    with pytest.raises(ValueError, match="kmax"):
        ov.fourier_modes(prof, lx, 8)
    # seed: requested amplitudes and phases, zero particle mean
    rng = np.random.default_rng(0)
    xp = rng.uniform(-0.5 * lx, 0.5 * lx, 200000)
    ph = ov.seed_phases(4, 5)
    dv = ov.seed_velocity(xp, lx, 1.0, ph)
    assert abs(dv.mean()) < 1e-12
    for k in range(1, 6):
        c = 2 * np.mean(dv * np.exp(-2j * math.pi * k * xp / lx))
        assert abs(abs(c) - 1.0) < 0.02
        assert abs(np.angle(c * np.exp(1j * ph[k - 1]))) < 0.02
    assert ov.default_zones(310) == 78 and ov.particle_number(1.0, 310, 20) == 1974


# ---- a tiny real run ------------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny():
    # seed amplitude 4 r Omega: well above the zone noise of this 300-particle box
    return ov.run_overstability(**TINY, seed_amplitude=4.0)


def test_tiny_run_variables_and_dims(tiny):
    ds = tiny
    assert ds.sizes["interval"] == 60 and ds.sizes["zone"] == 15 and ds.sizes["k"] == 5
    for name in ["tau_zone", "H_zone", "vx_zone", "vy_zone"]:
        assert ds[name].dims == ("interval", "zone")
    for name in ["amp_k", "phase_k", "re_k", "im_k"]:
        assert ds[name].dims == ("interval", "k")
    assert ds["rms_vx"].dims == ("interval",)
    for name in list(ds.data_vars) + ["t", "x_zone", "k", "wavelength"]:
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    assert int(ds["n"]) == round(1.0 * 60 * 16 / math.pi)
    assert abs(float(ds["tau"]) - 1.0) < 0.01
    assert "git_commit" in ds.attrs and "config" in ds.attrs and ds.attrs["raw_sums_kept"] == 1
    # zone tau averages to the box tau; H is finite and positive
    np.testing.assert_allclose(ds["tau_zone"].mean("zone"), float(ds["tau"]), rtol=1e-9)
    assert np.all(ds["H_zone"].values > 0)
    np.testing.assert_allclose(ds["t"].values[20], 0.025)  # first interval after the seed


def test_tiny_run_seed_gives_requested_amplitudes(tiny):
    ds = tiny
    expected = float(ds["seed_amplitude"]) * ds["zone_window"].values
    # instantaneous zone profile just after the seed: A_k = A sinc(k/n_zones) +- the
    # zone noise of the relaxed layer (~0.4 r Omega here, ~0.1 of A = 4 r Omega)
    np.testing.assert_allclose(ds["amp_k_seed"].values / expected, 1.0, atol=0.3)
    assert np.all(ds["amp_k_pre_seed"].values < 0.5 * expected)
    dphase = np.angle(np.exp(1j * (ds["phase_k_seed"].values - ds["seed_phase"].values)))
    assert np.all(np.abs(dphase) < 0.4)
    # the first 0.05-orbit interval average is lower: the seeded modes damp within the
    # interval (strongly at short wavelengths, k = 4, 5 here: lambda = 15, 12 r)
    after = ds["t"].values > 0
    first = ds["amp_k"].values[after][0] / expected
    assert np.all(first < 1.3) and np.all(first[:3] > 0.5) and np.all(first > 0.2)
    assert np.all(ds["amp_k"].values[after][0] > ds["amp_k"].values[~after][-1])


def test_tiny_run_analysis_summary(tiny):
    res = analyse(tiny, t_lomb=2.0)
    assert res["growth"]["rate"].shape == (5,) and res["dominant_k"].shape == (40,)
    assert isinstance(res["onset"]["growing"], bool)


def test_bad_settings_are_rejected():
    with pytest.raises(ValueError, match="zones"):
        ov.run_overstability(**{**TINY, "kmax": 10})
    with pytest.raises(ValueError, match="omit --n"):
        ov.run_overstability(**TINY, n=500)


# ---- command line ---------------------------------------------------------------------
def _parser():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    ov_cli.register(sub)
    return parser


def test_cli_defaults():
    args = _parser().parse_args(["overstability", "--out", "x.nc"])
    assert args.lx == 310 and args.ly == 20 and args.kmax == 30 and args.n is None
    assert args.seed_amplitude == pytest.approx(2e-4 / 1.945e-4)  # r Omega, as everywhere
    assert args.zones is None and args.func is ov_cli._main


def test_cli_main_writes_file(tmp_path, capsys):
    out = tmp_path / "ov.nc"
    argv = ["overstability", "--lx", "60", "--ly", "16", "--relax", "1", "--orbits", "1"]
    argv += ["--kmax", "5", "--seed", "3", "--progress", "0", "--out", str(out)]
    args = _parser().parse_args(argv)
    assert args.func(args) == 0
    with xr.open_dataset(out) as ds:
        assert ds.sizes["interval"] == 40 and ds.sizes["k"] == 5
        np.testing.assert_allclose(float(ds["seed_amplitude"]), 2e-4 / 1.945e-4)
    assert not (tmp_path / "ov.nc.ckpt.npz").exists()
    assert "wrote" in capsys.readouterr().out


def test_resume_from_final_checkpoint_is_identical(tmp_path):
    ckpt = tmp_path / "c.npz"
    kw = {**TINY, "orbits": 1.0, "checkpoint": str(ckpt), "checkpoint_every": 0.0}
    a, _ = ov.run_overstability_full(**kw)
    assert ckpt.exists()
    b, runner = ov.run_overstability_full(**kw)  # resumes at the end: no second seed
    assert runner.resumed
    np.testing.assert_array_equal(a["amp_k"].values, b["amp_k"].values)
    np.testing.assert_array_equal(a["rms_vx"].values, b["rms_vx"].values)


def test_analysis_dataset_of_tiny_run(tiny, tmp_path):
    from ringsim.cli.onset import register
    from ringsim.io import write_netcdf
    from ringsim.overstability_analysis import analysis_dataset

    out = analysis_dataset(tiny, t_lomb=2.0)
    assert out["rate_early"].dims == ("k",) and out.sizes["k"] == 5
    assert out["rms_vx_orbit"].dims == ("orbit",) and out.sizes["orbit"] == 2
    assert int(out["growing"]) in (0, 1) and float(out["lx"]) == 60.0
    # the orbit rms is the rms of the interval values
    after = tiny["t"].values > 0
    rms = tiny["rms_vx"].values[after][:20]
    np.testing.assert_allclose(out["rms_vx_orbit"].values[0], np.sqrt(np.mean(rms**2)))
    # CLI: ringsim onset RUN --out ANALYSIS
    run = tmp_path / "run.nc"
    write_netcdf(tiny, run)
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers())
    args = parser.parse_args(["onset", str(run), "--out", str(tmp_path / "a.nc")])
    assert args.func(args) == 0
    with xr.open_dataset(tmp_path / "a.nc") as ds:
        assert "onset_criterion" in ds.attrs and "git_commit" in ds.attrs


def test_onset_decision_ignores_a_negligible_drift():
    # e-folding time ~ 3e4 orbits: significant with tiny noise, but < 1 % growth in 400
    t = np.arange(0, 400, 0.05)
    rng = np.random.default_rng(1)
    rms = np.exp(TWO_PI * 5e-6 * t) * (1 + 1e-4 * rng.standard_normal(t.size))
    res = onset_decision(t, rms)
    assert res["significance"] > 3 and res["growth_over_window"] < 0.05
    assert not res["growing"]
    res = onset_decision(t, rms, min_growth=0.0)
    assert res["growing"]
