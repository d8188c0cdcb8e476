"""Transport-coefficient profiles and fits (ringsim.transport) on synthetic data with known
answers, and the zone profiles of a real tiny run against the box quantities."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ringsim import fitting, reduce
from ringsim import transport as tr
from ringsim.kernels.frame import COLL_PNL
from ringsim.kernels.sampling import LOC_C, LOC_COUNT
from ringsim.reduce import box_values as block_quantities
from ringsim.reduce import moments

N_ZONES = 20
LX = 40.0
DX = LX / N_ZONES
X = -0.5 * LX + (np.arange(N_ZONES) + 0.5) * DX
K = 2.0 * math.pi / LX


# ---------------------------------------------------------------------------------
# profiles of a real run
# ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny_run():
    from ringsim.config import BoxConfig, RunConfig
    from ringsim.engine import Simulation

    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=0.5, n=200), seed=5, frames_per_orbit=100)
    sim = Simulation(cfg)
    sim.run_intervals(2 * cfg.intervals_per_orbit)
    return sim


def test_zone_profiles_reproduce_box_quantities(tiny_run):
    sim = tiny_run
    loc = np.array(sim.loc)
    coll = np.array(sim.coll)
    samples = np.array(sim.samples)
    dt = 2.0 * math.pi / sim.cfg.intervals_per_orbit
    n = sim.state.shape[0]
    # per interval and for the whole run summed
    cases = [
        (loc, coll, samples, dt),
        (loc.sum(0)[None], coll.sum(0)[None], samples.sum()[None], loc.shape[0] * dt),
    ]
    for lo, co, sa, dur in cases:
        prof = reduce.zone_profiles(lo, co, sa, n, sim.lx, sim.ly, dur, tau_box=sim.tau)
        box = block_quantities(lo, co, n, sim.tau, dur)
        assert prof["tau"].shape == lo.shape[:2]
        np.testing.assert_allclose(prof["tau"].mean(-1), sim.tau, rtol=1e-12)
        for zone_name, box_name in [
            ("p_nonlocal", "p_nonlocal"),
            ("gamma", "gamma_sim"),
            ("impact_rate", "wc_over_omega"),
        ]:
            np.testing.assert_allclose(prof[zone_name].mean(-1), box[box_name], rtol=1e-10)
        # the nonlocal heat flux is taken in the frame of the zone's (box's) mean flow;
        # adding the work flux P^nl_xb u_b back gives the booked shear-frame flux, whose
        # zone mean is the box value
        norm = sim.tau * sim.cfg.n_zones / (n * np.asarray(dur))
        pnl = co[..., COLL_PNL : COLL_PNL + 9].reshape(co.shape[:-1] + (3, 3))
        pnl = pnl * np.reshape(norm, (-1, 1, 1, 1))
        u_zone = np.stack([prof["du_x"], prof["du_y"], prof["du_z"]], -1)
        m_box = lo[..., LOC_C : LOC_C + 3].sum(-2) / lo[..., LOC_COUNT].sum(-1)[..., None]
        booked = prof["q_nonlocal"] + np.einsum("...b,...b->...", pnl[..., 0, :], u_zone)
        booked_box = box["q_nonlocal"] + np.einsum("kb,kb->k", pnl[..., 0, :].mean(-2), m_box)
        np.testing.assert_allclose(booked.mean(-1), booked_box, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(
            (prof["pxy_nonlocal"].mean(-1) / sim.tau) * 2.0 / 3.0, box["nu_nonlocal"], rtol=1e-10
        )
        # local parts: zone moments are about the zone's own mean velocity; adding the
        # between-zone spread of the mean velocities back gives the box value exactly
        dm = np.stack([prof["du_x"], prof["du_y"], prof["du_z"]], -1) - m_box[..., None, :]
        corr_t = prof["tau"] * (dm**2).sum(-1) / 3.0
        np.testing.assert_allclose((prof["p_local"] + corr_t).mean(-1), box["p_local"], rtol=1e-10)
        corr_xy = prof["tau"] * dm[..., 0] * dm[..., 1]
        np.testing.assert_allclose(
            (prof["pxy_local"] + corr_xy).mean(-1) * 2.0 / 3.0 / sim.tau, box["nu_local"], rtol=1e-9
        )
        if lo.shape[0] == 1:
            # over a whole run the zone's own mean makes only a small difference (per
            # 0.05-orbit interval, with ~10 particles per zone, it removes ~10% of T)
            np.testing.assert_allclose(prof["p_local"].mean(-1), box["p_local"], rtol=0.02)
            np.testing.assert_allclose(prof["q_local"].mean(-1), box["q_local"], atol=0.05)
    # a zone temperature is the central moment of that zone's particles
    whole = reduce.time_averaged_profiles(loc, coll, samples, n, sim.lx, sim.ly, dt, start=0)
    cc = moments(loc.sum(0))["cc"]
    np.testing.assert_allclose(whole["T"], np.trace(cc, axis1=-2, axis2=-1) / 3.0)
    blocks = reduce.time_averaged_profiles(
        loc, coll, samples, n, sim.lx, sim.ly, dt, start=0, block_intervals=10
    )
    assert blocks["T"].shape == (4, sim.cfg.n_zones)


def test_zeta_variables_name_the_estimate_plainly_and_read_old_files():
    new = ["zeta", "zeta_local", "zeta_nonlocal", "zeta_plain", "zeta_local_plain"]
    old = ["zeta", "zeta_local", "zeta_nonlocal", "zeta_smoothed", "zeta_local_smoothed"]
    assert tr.zeta_variables(new)["total"] == "zeta"
    assert tr.zeta_variables(new, "plain")["local"] == "zeta_local_plain"
    assert tr.zeta_variables(old)["local"] == "zeta_local_smoothed"
    assert tr.zeta_variables(old, "plain")["total"] == "zeta"
    with pytest.raises(ValueError, match="unknown zeta variant"):
        tr.zeta_variables(new, "diluted")
    # the intercepts: offset_* (plain) in every bulk file, offset_*_smoothed of the estimate
    assert tr.offset_variables("plain") == {"local": "offset_local", "nonlocal": "offset_nonlocal"}
    assert tr.offset_variables()["nonlocal"] == "offset_nonlocal_smoothed"
    with pytest.raises(ValueError, match="unknown zeta variant"):
        tr.offset_variables("diluted")


def test_periodic_derivative():
    f = np.sin(K * X)
    d = reduce.periodic_derivative(f, DX)
    # centred differences: exact up to the factor sin(k dx) / (k dx)
    np.testing.assert_allclose(d, K * np.cos(K * X) * math.sin(K * DX) / (K * DX), atol=1e-12)


# ---------------------------------------------------------------------------------
# linear fits and their errors
# ---------------------------------------------------------------------------------
def test_linear_fit_errors_match_scatter():
    rng = np.random.default_rng(0)
    x = np.linspace(-1, 1, 50)
    est, errs = [], []
    for _ in range(400):
        y = 0.3 + 2.0 * x + rng.normal(scale=0.5, size=x.size)
        fit = fitting.linear_fit(x, y)
        est.append(fit["slope"])
        errs.append(fit["slope_err"])
    assert abs(np.mean(est) - 2.0) < 4 * np.std(est) / math.sqrt(len(est))
    assert 0.85 < np.mean(errs) / np.std(est) < 1.15
    # jackknife over correlated groups: each group shares one random offset in y and x
    est, errs = [], []
    for _ in range(300):
        g = np.repeat(np.arange(10), 20)
        xx = rng.normal(size=g.size) + rng.normal(size=10)[g]
        yy = 2.0 * xx + rng.normal(scale=0.3, size=g.size) + 0.8 * rng.normal(size=10)[g] * xx
        fit = fitting.linear_fit(xx, yy, groups=g)
        assert fit["error_method"] == "jackknife"
        est.append(fit["slope"])
        errs.append(fit["slope_err"])
    assert 0.7 < np.mean(errs) / np.std(est) < 1.4


# ---------------------------------------------------------------------------------
# bulk viscosity
# ---------------------------------------------------------------------------------
def test_steady_pressure_relation():
    taus = np.array([0.25, 0.5, 1.0, 1.5, 2.0])
    q = np.linspace(0.2, 2.1, 50)
    pl, pnl = tr.steady_pressure_relation(taus, 1.0 + 2.0 * taus**2, 3.0 * taus**2.2, log=False)
    np.testing.assert_allclose(pl(q), 1.0 + 2.0 * q**2, rtol=1e-12)  # exact for quadratics
    np.testing.assert_allclose(pnl(q), 3.0 * q**2.2, rtol=0.07)
    np.testing.assert_allclose(pnl(taus), 3.0 * taus**2.2, rtol=1e-12)
    # default: quadratic in log-log, exact for power laws, close for p_l = tau T(tau)
    pl, pnl = tr.steady_pressure_relation(taus, taus * (2.0 + 1.0 / taus), 3.0 * taus**2.2)
    np.testing.assert_allclose(pnl(q), 3.0 * q**2.2, rtol=1e-12)
    np.testing.assert_allclose(pl(q), q * (2.0 + 1.0 / q), rtol=0.01)
    three = tr.steady_pressure_relation([0.4, 0.5, 0.6], [1.0, 2.0, 4.0], [0.0, 0.0, 0.0])[0]
    assert three(0.5) == pytest.approx(2.0)
    with pytest.raises(ValueError):
        tr.steady_pressure_relation([0.5, 0.5], [1.0, 1.0], [1.0, 1.0])


def _synthetic_compression(rng, zeta_l, zeta_nl, noise, n_int=200, tau0=0.5):
    """Decaying standing compression waves with p - p_c = -tau zeta Delta + noise."""
    t = np.arange(n_int) * 0.05 * 2 * math.pi
    phase = np.sin(0.7 * t)[:, None] * np.exp(-0.02 * (t % 20.0))[:, None]
    du_x = 2.0 * phase * np.sin(K * X)[None, :]
    tau = tau0 * (1.0 + 0.2 * np.cos(0.7 * t)[:, None] * np.cos(K * X)[None, :])
    delta = reduce.periodic_derivative(du_x, DX)

    def pcl(s):
        return 2.5 * s

    def pcnl(s):
        return 1.8 * s**2.2 / tau0**1.2

    p_l = pcl(tau) - tau * zeta_l * delta + rng.normal(scale=noise, size=tau.shape) + 0.03
    p_nl = pcnl(tau) - tau * zeta_nl * delta + rng.normal(scale=noise, size=tau.shape)
    return tau, p_l, p_nl, du_x, pcl, pcnl


def test_fit_bulk_viscosity_recovers_zeta():
    rng = np.random.default_rng(1)
    est, errs = [], []
    for _ in range(200):
        tau, p_l, p_nl, du_x, pcl, pcnl = _synthetic_compression(rng, 2.0, 4.5, noise=0.3)
        fit = tr.fit_bulk_viscosity(tau, p_l, p_nl, du_x, DX, pcl, pcnl)
        est.append([fit["zeta_local"], fit["zeta_nonlocal"], fit["zeta"]])
        errs.append([fit["zeta_local_err"], fit["zeta_nonlocal_err"], fit["zeta_err"]])
    est, errs = np.array(est), np.array(errs)
    truth = np.array([2.0, 4.5, 6.5])
    # each single fit within a few sigma, the mean very close
    assert np.all(np.abs(est - truth) < 5 * errs)
    np.testing.assert_allclose(est.mean(0), truth, atol=4 * est.std(0).max() / math.sqrt(200))
    ratio = errs.mean(0) / est.std(0)
    assert np.all((ratio > 0.8) & (ratio < 1.25)), ratio
    assert fit["offset_local"] == pytest.approx(0.03, abs=0.02)
    assert fit["compression"].shape == tau.shape
    # noiseless: exact; and groups give jackknife errors
    tau, p_l, p_nl, du_x, pcl, pcnl = _synthetic_compression(rng, 2.0, 4.5, noise=0.0)
    groups = np.arange(tau.shape[0]) // 20
    fit = tr.fit_bulk_viscosity(tau, p_l, p_nl, du_x, DX, pcl, pcnl, groups=groups)
    assert fit["zeta_local"] == pytest.approx(2.0, rel=1e-10)
    assert fit["zeta_nonlocal"] == pytest.approx(4.5, rel=1e-10)
    assert fit["error_method"] == "jackknife"
    # the same lines from the compression and p - p_c alone (what a refit of a run file has)
    dp_l, dp_nl = p_l - pcl(tau), p_nl - pcnl(tau)
    again = tr.fit_pressure_response(tau, fit["compression"], dp_l, dp_nl, groups=groups)
    for key in ("zeta", "zeta_local_err", "offset_local", "offset_nonlocal", "n_points"):
        assert again[key] == fit[key]
    direct = fitting.linear_fit(-tau * fit["compression"], dp_nl)
    assert again["offset_nonlocal"] == pytest.approx(direct["intercept"], rel=1e-12)


# ---------------------------------------------------------------------------------
# heat conductivity
# ---------------------------------------------------------------------------------
def _synthetic_heat(rng, kappa_l, kappa_nl, noise, n_blocks=10):
    T = 2.0 * (1.0 + 0.1 * np.cos(K * X))
    tau = 0.5 * (1.0 - 0.05 * np.cos(K * X))
    grad = reduce.periodic_derivative(T, DX)
    shape = (n_blocks, N_ZONES)
    T_b = T + rng.normal(scale=0.01, size=shape) * 0
    q_l = -kappa_l * tau * grad + rng.normal(scale=noise, size=shape)
    q_nl = -kappa_nl * tau * grad + rng.normal(scale=noise, size=shape)
    return np.broadcast_to(tau, shape), T_b, q_l, q_nl


def test_fit_heat_conductivity_recovers_kappa():
    rng = np.random.default_rng(2)
    truth = np.array([9.0, 5.0, 14.0])
    for n_blocks in (1, 10):
        est, errs = [], []
        for _ in range(200):
            tau, T, q_l, q_nl = _synthetic_heat(rng, 9.0, 5.0, noise=0.05, n_blocks=n_blocks)
            if n_blocks == 1:
                tau, T, q_l, q_nl = tau[0], T[0], q_l[0], q_nl[0]
            fit = tr.fit_heat_conductivity(tau, T, q_l, q_nl, DX)
            est.append([fit["kappa_local"], fit["kappa_nonlocal"], fit["kappa"]])
            errs.append([fit["kappa_local_err"], fit["kappa_nonlocal_err"], fit["kappa_err"]])
        est, errs = np.array(est), np.array(errs)
        assert fit["error_method"] == ("ols" if n_blocks == 1 else "blocks")
        assert np.all(np.abs(est - truth) < 5 * errs)
        # the fitted lines' intercepts: those of the fits to the mean profiles
        x = -fit["tau"] * fit["dTdx"]
        direct = fitting.linear_fit(x, fit["q_local"])
        assert fit["offset_local"] == pytest.approx(direct["intercept"], rel=1e-12)
        assert fit["kappa_local"] == pytest.approx(direct["slope"], rel=1e-12)
        ratio = errs.mean(0) / est.std(0)
        assert np.all((ratio > 0.75) & (ratio < 1.3)), (n_blocks, ratio)


def test_energy_balance_residual():
    kappa = 7.0
    T = 2.0 * (1.0 + 0.1 * np.cos(K * X))
    tau = 0.5 * (1.0 - 0.05 * np.cos(K * X))
    du_y = 0.05 * np.sin(K * X)
    nu = 2.0 * (1.0 + 0.1 * np.cos(K * X))
    shear = 1.5 - reduce.periodic_derivative(du_y, DX)
    pxy = tau * nu * shear  # P_xy = tau nu (3/2 - d_x du_y)
    heat = reduce.periodic_derivative(tau * kappa * reduce.periodic_derivative(T, DX), DX)
    gamma = tau * nu * shear**2 + heat  # exactly balanced
    q = -kappa * tau * reduce.periodic_derivative(T, DX)
    fit = tr.fit_heat_conductivity(tau, T, 0.4 * q, 0.6 * q, DX, du_y=du_y, pxy=pxy, gamma=gamma)
    assert fit["kappa"] == pytest.approx(kappa, rel=1e-10)
    assert fit["kappa_local"] == pytest.approx(0.4 * kappa, rel=1e-10)
    np.testing.assert_allclose(fit["balance_residual"], 0.0, atol=1e-12)
    np.testing.assert_allclose(fit["balance_gain"], tau * nu * shear**2, rtol=1e-12)
    # the direct heat term uses -d_x q with a second centred difference: close, not exact
    scale = np.abs(heat).max()
    np.testing.assert_allclose(fit["balance_residual_direct"], 0.0, atol=0.05 * scale)


# ---------------------------------------------------------------------------------
# temperature derivatives
# ---------------------------------------------------------------------------------
def _synthetic_relaxation(rng, dp, dnu, dcool, noise):
    T_st, p_st, nu_st = 1.7, 10.8, 3.9
    f = np.linspace(0.5, 2.0, 11)
    t = np.arange(40) * 0.05 * 2 * math.pi
    rel = (f[:, None] ** 2 - 1.0) * np.exp(-t[None, :] / 2.0)
    T = T_st * (1.0 + rel.ravel())
    dT = T - T_st
    p = p_st * (1.0 + dp * dT / T_st) + rng.normal(scale=noise * p_st, size=T.size)
    nu = nu_st * (1.0 + dnu * dT / T_st) + rng.normal(scale=noise * nu_st, size=T.size)
    cool = dcool * dT + rng.normal(scale=noise * 10, size=T.size)
    groups = np.repeat(np.arange(f.size), t.size)
    return T, p, nu, cool, T_st, p_st, nu_st, groups


def test_fit_temperature_derivatives():
    rng = np.random.default_rng(3)
    tau = 1.0
    truth = np.array([0.21, -0.12, 2.5])
    dcool = 2.5 * 1.5 * tau  # E_T = (2/3) dcool / tau
    est, errs = [], []
    for _ in range(200):
        T, p, nu, cool, T_st, p_st, nu_st, _g = _synthetic_relaxation(
            rng, 0.21, -0.12, dcool, noise=0.01
        )
        fit = tr.fit_temperature_derivatives(T, p, nu, cool, T_st, tau)
        est.append([fit["Dp_DT"], fit["Dnu_DT"], fit["E_T"]])
        errs.append([fit["Dp_DT_err"], fit["Dnu_DT_err"], fit["E_T_err"]])
    est, errs = np.array(est), np.array(errs)
    assert np.all(np.abs(est - truth) < 5 * errs)
    np.testing.assert_allclose(est.mean(0), truth, atol=4 * est.std(0).max() / math.sqrt(200))
    ratio = errs.mean(0) / est.std(0)
    assert np.all((ratio > 0.75) & (ratio < 1.3)), ratio
    # only the window 0.05 < |dT/T| < 0.2 is used
    rel = np.abs(T / T_st - 1.0)
    assert fit["n_points"] == np.count_nonzero((rel > 0.05) & (rel < 0.2))
    # noiseless, with given steady values and jackknife groups
    T, p, nu, cool, T_st, p_st, nu_st, g = _synthetic_relaxation(rng, 0.21, -0.12, dcool, 0.0)
    fit = tr.fit_temperature_derivatives(T, p, nu, cool, T_st, tau, p_st, nu_st, groups=g)
    assert fit["Dp_DT"] == pytest.approx(0.21, rel=1e-9)
    assert fit["Dnu_DT"] == pytest.approx(-0.12, rel=1e-9)
    assert fit["E_T"] == pytest.approx(2.5, rel=1e-9)
    with pytest.raises(ValueError):
        tr.fit_temperature_derivatives(T, p, nu, cool, T_st, tau, lower=0.5, upper=0.51)


def test_relaxation_samples_stop_at_the_first_passage():
    T = np.array([[1.5, 1.2, 1.06, 1.03, 1.08, 0.9], [0.7, 0.97, 0.8, 0.9, 1.0, 1.0]])
    keep = tr.relaxation_samples(T, 1.0, 0.05)
    np.testing.assert_array_equal(keep, [[1, 1, 1, 0, 0, 0], [1, 0, 0, 0, 0, 0]])


def test_steady_noise_after_the_relaxation_biases_the_window_fit():
    """Fast relaxations (a few intervals, as in dense layers) followed by steady-state
    noise whose T, p, nu fluctuations are correlated like isochoric ones (dln nu/dln T
    = +1): fitting every interval in the window pulls Dnu_DT towards +1; stopping each
    relaxation at its first passage into the steady band recovers the true value."""
    rng = np.random.default_rng(11)
    tau, T_st, p_st, nu_st = 1.5, 1.7, 29.0, 6.7
    truth_p, truth_nu, E_T = 0.15, -0.10, 3.8
    factors = np.linspace(0.5, 2.0, 11)
    n_pert, n_step, dt = 8, 60, 2 * math.pi * 0.05
    t = np.arange(n_step) * dt
    # relaxation dT(t) = (f^2 - 1) T_st exp(-E_T Omega t) (E_T is the relaxation rate)
    dT = (factors[:, None, None] ** 2 - 1) * T_st * np.exp(-E_T * t)[None, None, :]
    dT = np.broadcast_to(dT, (factors.size, n_pert, n_step)).copy()
    noise = rng.normal(0.0, 0.03 * T_st, dT.shape)  # per-interval T noise
    T = T_st + dT + noise
    # deterministic response plus the noise's own (isochoric) correlation
    p = p_st * (1 + truth_p * dT / T_st + 0.7 * noise / T_st)
    nu = nu_st * (1 + truth_nu * dT / T_st + 1.0 * noise / T_st)
    cool = 1.5 * tau * E_T * (dT + noise)
    groups = np.broadcast_to(np.arange(n_pert)[None, :, None], dT.shape).ravel()
    args = (T.ravel(), p.ravel(), nu.ravel(), cool.ravel(), T_st, tau, p_st, nu_st)
    every = tr.fit_temperature_derivatives(*args, groups=groups)
    keep = tr.relaxation_samples(T, T_st, 0.05).ravel()
    first = tr.fit_temperature_derivatives(*args, groups=groups, eligible=keep)
    assert every["Dnu_DT"] - truth_nu > 0.2  # the bias this guards against
    assert abs(first["Dnu_DT"] - truth_nu) < 0.1
    assert abs(first["Dp_DT"] - truth_p) < 0.1
    assert first["n_points"] < every["n_points"]


# ---------------------------------------------------------------------------------
# density derivatives
# ---------------------------------------------------------------------------------
def test_density_derivatives():
    tau = np.array([0.25, 0.5, 1.0, 1.5, 2.0, 3.0])
    p = 3.0 * tau**1.8
    nu = 2.0 * tau**0.7 * np.exp(0.3 * np.log(tau) ** 2)  # ln nu quadratic in ln tau
    beta_true = 0.7 + 0.6 * np.log(tau)
    gamma = 2.25 * tau * nu
    err = 0.01 * np.ones_like(tau)
    out = tr.density_derivatives(tau, p, nu, err * p, err * nu, gamma, err * gamma)
    np.testing.assert_allclose(out["Dp_Dtau"], 1.8, rtol=1e-10)
    np.testing.assert_allclose(out["beta"], beta_true, atol=1e-10)
    np.testing.assert_allclose(out["beta_check"], 0.0, atol=1e-10)
    cen = tr.density_derivatives(tau, p, nu, err * p, err * nu, method="centred")
    np.testing.assert_allclose(cen["Dp_Dtau"], 1.8, rtol=1e-10)
    # propagated errors against Monte Carlo
    rng = np.random.default_rng(4)
    draws = np.array(
        [
            tr.density_derivatives(
                tau,
                p * (1 + rng.normal(scale=0.01, size=tau.size)),
                nu * (1 + rng.normal(scale=0.01, size=tau.size)),
                err * p,
                err * nu,
            )["Dp_Dtau"]
            for _ in range(2000)
        ]
    )
    np.testing.assert_allclose(draws.std(0) / out["Dp_Dtau_err"], 1.0, atol=0.1)
    # unsorted input is sorted; two points give the secant slope
    two = tr.density_derivatives([1.0, 0.5], [4.0, 1.0], [2.0, 1.0], [0.1, 0.1], [0.1, 0.1])
    np.testing.assert_allclose(two["Dp_Dtau"], 2.0)
    np.testing.assert_allclose(two["beta"], 1.0)


# ---------------------------------------------------------------------------------
# experiments (tiny runs: N = 300, a few orbits; seconds each)
# ---------------------------------------------------------------------------------
def _parse(argv):
    """The arguments of ``ringsim COMMAND ...`` from the command's own module
    (:mod:`ringsim.cli.COMMAND`) alone."""
    import argparse
    import importlib

    parser = argparse.ArgumentParser()
    importlib.import_module(f"ringsim.cli.{argv[0]}").register(parser.add_subparsers())
    return parser.parse_args(argv)


TINY = ["--n", "300", "--tau", "0.5", "--omegaz", "3.6", "--frames-per-orbit", "100"]
TINY += ["--progress", "0"]


def test_bulk_experiment(tmp_path):
    import xarray as xr

    from ringsim.experiments import bulk

    out = tmp_path / "bulk.nc"
    args = _parse(
        ["bulk", *TINY, "--relax", "3", "--orbits", "12", "--kick-every", "2"]
        + ["--aux-orbits", "4", "--out", str(out)]
    )
    assert args.velocity_amplitude == 2.0
    assert args.func(args) == 0
    assert not (tmp_path / "bulk.nc.ckpt.npz").exists()
    ds = xr.open_dataset(out)
    for name in ("zeta", "zeta_local", "zeta_nonlocal"):
        assert np.isfinite(float(ds[name])) and float(ds[f"{name}_err"]) > 0
        assert ds[name].attrs["units"] == "r^2 Omega"
    assert float(ds["zeta"]) == pytest.approx(float(ds["zeta_local"] + ds["zeta_nonlocal"]))
    assert int(ds["n_kicks"]) == 6
    assert ds["kick_index"].values[:60].tolist() == [-1] * 60
    assert ds["p_local_zone"].dims == ("interval", "zone")
    assert ds.sizes["steady_tau"] == 3
    # Table I (tau = 0.5, Omega_z = 3.6): zeta = 6.65; the tiny box is noisy and the
    # plain zone fit is diluted by the zone noise (see fit_bulk_viscosity)
    # zeta (the estimate) is the smoothed fit, zeta_plain the diluted zone-by-zone one
    assert 2.0 < float(ds["zeta"]) < 13.0
    assert 0.5 < float(ds["zeta_plain"]) < float(ds["zeta"])
    assert "zeta_smoothed" not in ds and float(ds["zeta_local_plain_err"]) > 0
    # what Fig. 7 plots is stored: the compression of the estimate and its harmonics
    assert ds["compression_smoothed"].dims == ("interval", "zone") and int(ds["smooth_modes"]) == 1
    assert tr.zeta_variables(ds, "smoothed")["total"] == "zeta"
    assert tr.zeta_variables(ds, "plain")["nonlocal"] == "zeta_nonlocal_plain"
    assert int(ds["overlap_count"]) == 0
    # p_c from a combined steady dataset instead of auxiliary runs
    steady = xr.Dataset(
        {
            "p_local": (("omegaz", "tau"), ds["steady_p_local"].values[None]),
            "p_nonlocal": (("omegaz", "tau"), ds["steady_p_nonlocal"].values[None]),
        },
        coords={"omegaz": [3.6], "tau": ds["steady_tau"].values},
    )
    steady.to_netcdf(tmp_path / "steady.nc")
    out2 = tmp_path / "bulk2.nc"
    args = _parse(
        ["bulk", *TINY, "--relax", "3", "--orbits", "12", "--kick-every", "2"]
        + ["--steady", str(tmp_path / "steady.nc"), "--out", str(out2)]
    )
    assert args.func(args) == 0
    ds2 = xr.open_dataset(out2)
    assert float(ds2["zeta"]) == pytest.approx(float(ds["zeta"]), rel=1e-12)
    with pytest.raises(ValueError):
        bulk.steady_relation_from_dataset(str(tmp_path / "steady.nc"), 1.0)


def test_heat_experiment(tmp_path):
    import xarray as xr

    from ringsim.config import BoxConfig, RunConfig
    from ringsim.experiments import heat

    out = tmp_path / "heat.nc"
    args = _parse(["heat", *TINY, "--relax", "4", "--orbits", "16", "--out", str(out)])
    assert args.vc_amplitude == 0.2
    assert args.func(args) == 0
    ds = xr.open_dataset(out)
    for name in ("kappa", "kappa_local", "kappa_nonlocal"):
        assert np.isfinite(float(ds[name])) and float(ds[f"{name}_err"]) > 0
    # Table I (tau = 0.5, Omega_z = 3.6): kappa = 13.9
    assert 4.0 < float(ds["kappa"]) < 30.0
    # hotter where v_c is larger (more elastic impacts): the middle of the box
    x = ds["x_zone"].values
    assert np.corrcoef(ds["T_zone"].values, np.cos(2 * np.pi * x / float(ds.lx)))[0, 1] > 0.8
    # what Figs. 8 and 9 plot is stored: the block profiles equal the raw sums' reduction
    import importlib.util
    import json

    from ringsim.reduce import time_averaged_profiles

    cfg = json.loads(ds.attrs["config"])
    ipo = cfg["run"]["intervals_per_orbit"]
    prof = time_averaged_profiles(
        ds["loc_sums"].values,
        ds["coll_sums"].values,
        ds["samples"].values,
        int(ds["n"]),
        float(ds.lx),
        float(ds.ly),
        2 * np.pi / ipo,
        start=int(round(cfg["relax"] * ipo)),
        block_intervals=int(round(cfg["block_orbits"] * ipo)),
        tau_box=float(ds["tau"]),
    )
    for key in ("tau", "T", "q", "q_nonlocal", "gamma"):
        np.testing.assert_allclose(ds[f"{key}_zone_blocks"].values, prof[key], rtol=1e-12)
    scripts = Path(__file__).resolve().parents[1] / "workflow" / "scripts"
    spec = importlib.util.spec_from_file_location("_examples_test", scripts / "_examples.py")
    examples = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(examples)
    loaded = examples.heat_profiles(ds.load())
    np.testing.assert_array_equal(loaded["dTdx"], ds["dTdx_zone_blocks"].values)
    # per-zone energy balance: gain ~ Gamma, residual small compared to either
    gain = ds["balance_gain"].values
    assert np.all(np.abs(ds["balance_residual"].values) < 0.1 * gain)
    cfg = RunConfig(box=BoxConfig(tau=0.5, n=300, law="bridges"), frames_per_orbit=100)
    with pytest.raises(ValueError, match="bridges_x"):
        heat.run_heat(cfg, 1.0, 0.0)


def test_velocity_scaling_scales_dispersion_keeps_zone_means():
    from ringsim.experiments.tderiv import velocity_scaling

    rng = np.random.default_rng(4)
    n, lx, zones = 4000, 40.0, 10
    state = np.zeros((n, 6))
    state[:, 0] = rng.uniform(-lx / 2, lx / 2, n)
    c = rng.normal(0.0, 1.0, (n, 3))
    wave = 2.0 * np.cos(2 * np.pi * state[:, 0] / lx)  # a coherent radial mean flow
    c[:, 0] += wave
    state[:, 3:] = c
    state[:, 4] -= 1.5 * state[:, 0]  # rotating-frame velocity = c + shear flow
    v = velocity_scaling(1.5, lx, zones)(state)
    c_new = v.copy()
    c_new[:, 1] += 1.5 * state[:, 0]
    zone = np.clip(((state[:, 0] / lx + 0.5) * zones).astype(int), 0, zones - 1)
    for z in range(zones):
        sel = zone == z
        # zone mean flow (the wave) unchanged, momentum conserved per zone
        np.testing.assert_allclose(c_new[sel].mean(0), c[sel].mean(0), atol=1e-12)
        # dispersion about the zone mean multiplied by f^2
        np.testing.assert_allclose(c_new[sel].var(0), 2.25 * c[sel].var(0), rtol=1e-10)


def test_tderiv_experiment(tmp_path):
    import xarray as xr

    out = tmp_path / "tderiv.nc"
    argv = ["tderiv", *TINY[:6], "--tau", "1.0", "--omegaz", "3.6", "--progress", "0"]
    argv += ["--relax", "2", "--steady-orbits", "2", "--perturbations", "3"]
    argv += ["--cycle-orbits", "1", "--factors", "0.6", "1.4", "--out", str(out)]
    args = _parse(argv)
    assert args.func(args) == 0
    assert not (tmp_path / "tderiv.nc.ckpt.npz").exists()
    ds = xr.open_dataset(out)
    assert ds["T_relax"].dims == ("factor", "perturbation", "step")
    assert ds["T_relax"].shape == (2, 3, 20)
    T = ds["T_relax"].values
    T_st = float(ds["T_st"])
    # the first interval after f = 0.6 is colder, after f = 1.4 hotter; both relax back
    assert np.all(T[0, :, 0] < 0.95 * T_st) and np.all(T[1, :, 0] > 1.05 * T_st)
    assert abs(T[:, :, -5:].mean() / T_st - 1) < 0.05
    for name in ("Dp_DT", "Dnu_DT", "E_T"):
        assert np.isfinite(float(ds[name])) and float(ds[f"{name}_err"]) > 0
    # p rises with T (local pressure tau T), the net cooling grows with T (E_T > 0):
    # Table I (tau = 1, Omega_z = 3.6): Dp_DT = 0.21, E_T = 2.5
    assert 0.05 < float(ds["Dp_DT"]) < 0.6 and 0.5 < float(ds["E_T"]) < 6.0
    assert int(ds["overlap_count"]) == 0
    # by default each relaxation is fitted only up to its first passage into the band
    keep = ds["eligible_relax"].values.astype(bool)
    np.testing.assert_array_equal(keep, tr.relaxation_samples(T, T_st, 0.05))
    assert keep[:, :, 0].all() and not keep[:, :, -1].any()
    with pytest.raises(ValueError, match="perturbations"):
        cfg_args = _parse([*argv[:-2], "--perturbations", "1", "--out", str(out)])
        cfg_args.func(cfg_args)


def test_tderiv_fit_stores_the_lines_that_fig10_draws(tmp_path, monkeypatch):
    """``ringsim tderiv-fit`` (the cheap stage before Fig. 10) stores the fitted lines: its
    slopes and intercepts are a direct least-squares fit of its stored relaxation data
    over its stored fitted intervals, the fit equals the run's, and Fig. 10 draws exactly
    those points and lines (it fits nothing itself)."""
    import importlib.util
    import sys

    import xarray as xr
    from matplotlib.figure import Figure

    from ringsim.cli import main
    from ringsim.experiments.tderiv import FIT_LINES

    run, fit = tmp_path / "tderiv.nc", tmp_path / "fit.nc"
    argv = ["tderiv", *TINY[:6], "--tau", "1.0", "--omegaz", "3.6", "--progress", "0"]
    argv += ["--relax", "2", "--steady-orbits", "2", "--perturbations", "3"]
    argv += ["--cycle-orbits", "1", "--factors", "0.6", "1.4", "--out", str(run)]
    assert main(argv) == 0
    # a run file written before the fitted lines were stored: the refit adds them
    with xr.open_dataset(run) as ds:
        old = ds.load().drop_vars(["fitted_relax", "p_intercept", "nu_intercept"])
    old = old.drop_vars(["cooling_intercept"])
    old.to_netcdf(tmp_path / "old.nc")
    assert main(["tderiv-fit", str(tmp_path / "old.nc"), "--out", str(fit)]) == 0
    ds, r = xr.open_dataset(fit), xr.open_dataset(run)
    assert "loc_sums" not in ds and "interval" not in ds.dims  # no raw sums
    T = ds["T_relax"].values
    T_st, lower, upper = float(ds["T_st"]), float(ds["window_lower"]), float(ds["window_upper"])
    rel = np.abs(T / T_st - 1)
    fitted = ds["fitted_relax"].values.astype(bool)
    expected = (rel > lower) & (rel < upper) & ds["eligible_relax"].values.astype(bool)
    np.testing.assert_array_equal(fitted, expected)
    assert int(ds["n_points"]) == fitted.sum() >= 3
    for data, slope, intercept, *_ in FIT_LINES.values():
        direct = fitting.linear_fit(T[fitted] - T_st, ds[data].values[fitted])
        assert float(ds[slope]) == pytest.approx(direct["slope"], rel=1e-12)
        assert float(ds[intercept]) == pytest.approx(direct["intercept"], rel=1e-12)
    for name in ("Dp_DT", "Dnu_DT", "E_T", "Dp_DT_err", "dp_dT", "p_intercept", "fitted_relax"):
        np.testing.assert_array_equal(ds[name].values, r[name].values)  # the run's own fit
    assert "tderiv" in ds.attrs["config"] and ds.attrs["input_git_commits"]

    # Fig. 10 of the fit file: the fitted points and the stored lines, nothing refitted
    scripts = Path(__file__).resolve().parents[1] / "workflow" / "scripts"
    monkeypatch.syspath_prepend(str(scripts))
    spec = importlib.util.spec_from_file_location("fig10_test", scripts / "fig10.py")
    fig10 = importlib.util.module_from_spec(spec)
    sys.modules["fig10_test"] = fig10
    spec.loader.exec_module(fig10)
    saved = []
    original = Figure.savefig
    monkeypatch.setattr(
        Figure, "savefig", lambda self, *a, **k: (saved.append(self), original(self, *a, **k))[1]
    )
    assert fig10.main(["--out", str(tmp_path / "fig10.png"), str(fit)]) == 0
    with pytest.raises(SystemExit, match="tderiv-fit"):
        fig10.main(["--out", str(tmp_path / "old.png"), str(tmp_path / "old.nc")])
    axes = [ax for ax in saved[0].axes if ax.get_xlabel().startswith(r"$\Delta T")]
    assert len(axes) == 3
    dT = T - T_st
    for ax, (data, slope, intercept, *_) in zip(axes, FIT_LINES.values(), strict=True):
        points = ax.collections[1].get_offsets()  # the fitted intervals, coloured by f
        np.testing.assert_array_equal(points[:, 0], dT[fitted])
        np.testing.assert_array_equal(points[:, 1], ds[data].values[fitted])
        (line,) = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 50]
        x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
        np.testing.assert_allclose(y, float(ds[intercept]) + float(ds[slope]) * x, rtol=1e-12)


def test_potential_energy_terms_of_the_heat_balance():
    """W = Omega_z^2 tau <z c_z>, q_pot = (tau/2) Omega_z^2 (<z^2 c_x> - <z^2><c_x>)."""
    from ringsim.experiments.heat import first_harmonic, potential_energy_terms
    from ringsim.kernels.sampling import LOC_C, LOC_COUNT, LOC_Z2, LOC_Z2CX, LOC_ZCZ, N_LOC

    nz, dx, omegaz = 20, 2.0, 3.6
    x = (np.arange(nz) + 0.5) * dx
    k = 2 * np.pi / (nz * dx)
    loc = np.zeros((nz, N_LOC))
    count = 1000.0
    loc[:, LOC_COUNT] = count
    loc[:, LOC_ZCZ] = count * 0.01 * np.cos(k * x)  # <z c_z>
    loc[:, LOC_Z2] = count * 2.0  # <z^2>
    loc[:, LOC_C] = count * 0.1  # <c_x>
    loc[:, LOC_Z2CX] = count * (0.2 + 0.3 * np.sin(k * x))  # <z^2 c_x>
    tau = np.full(nz, 1.5)
    out = potential_energy_terms(loc, tau, omegaz, dx)
    np.testing.assert_allclose(out["W"], omegaz**2 * 1.5 * 0.01 * np.cos(k * x))
    np.testing.assert_allclose(out["q_pot"], 0.5 * omegaz**2 * 1.5 * (0.3 * np.sin(k * x)))
    # d_x q_pot of the sine is k times a cosine (centred differences: sin(k dx)/(k dx))
    expected = 0.5 * omegaz**2 * 1.5 * 0.3 * np.sin(k * dx) / dx
    assert abs(abs(first_harmonic(out["dqpot_dx"])) - expected) < 1e-9


def test_zone_heat_flux_is_the_flux_in_the_zone_mean_flow_frame():
    """Adding a velocity U_zone to every particle and impact of a zone (a change of the
    zone's mean flow) leaves its temperature, stresses and local and nonlocal heat flux
    unchanged: the impact sums book energy with velocities relative to the Keplerian
    shear, so the nonlocal flux must be taken relative to the zone's mean flow."""
    from ringsim.kernels.frame import COLL_QNL, N_COLL
    from ringsim.kernels.sampling import N_LOC, sample_local

    rng = np.random.default_rng(3)
    n_part, n_imp, ly = 2000, 4000, 30.0
    state = np.zeros((n_part, 6))
    state[:, 0] = rng.uniform(-0.5 * LX, 0.5 * LX, n_part)
    state[:, 3:] = rng.normal(0.0, 1.5, (n_part, 3))
    state[:, 4] += -1.5 * state[:, 0]  # Keplerian shear
    radius = np.ones(n_part)
    mass = np.ones(n_part)
    zone_part = ((state[:, 0] + 0.5 * LX) / DX).astype(int)
    # impacts: contact-midpoint zone, separation R (|R| = 2), kick on partner 2 and the
    # centre-of-mass velocity relative to the shear
    zone_imp = rng.integers(0, N_ZONES, n_imp)
    r_vec = rng.normal(size=(n_imp, 3))
    r_vec *= 2.0 / np.linalg.norm(r_vec, axis=1)[:, None]
    kick = rng.normal(size=(n_imp, 3)) + np.array([0.3, 0.5, 0.0])  # a net P_xy
    c_cm = rng.normal(0.0, 1.5, (n_imp, 3))
    boost = np.stack([0.2 * np.sin(K * X), 0.8 * np.cos(K * X), 0.1 * np.ones(N_ZONES)], -1)

    def sums(u_zone):
        st = state.copy()
        st[:, 3:] += u_zone[zone_part]
        loc = np.zeros((N_ZONES, N_LOC))
        sample_local(st, radius, mass, LX, loc)
        coll = np.zeros((N_ZONES, N_COLL))
        energy = np.einsum("ib,ib->i", kick, c_cm + u_zone[zone_imp])
        for a in range(3):
            np.add.at(coll[:, COLL_QNL + a], zone_imp, r_vec[:, a] * energy)
            for b in range(3):
                np.add.at(coll[:, COLL_PNL + 3 * a + b], zone_imp, r_vec[:, a] * kick[:, b])
        return reduce.zone_profiles(loc, coll, 1.0, n_part, LX, ly, 10.0, tau_box=1.0)

    rest, moved = sums(np.zeros((N_ZONES, 3))), sums(boost)
    np.testing.assert_allclose(moved["du_y"] - rest["du_y"], boost[:, 1], atol=1e-12)
    for name in ("T", "pxy", "p", "q_local", "q_nonlocal"):
        np.testing.assert_allclose(moved[name], rest[name], rtol=1e-9, atol=1e-12, err_msg=name)
    # and the booked (shear-frame) energy flux would have changed by P^nl_xb U_b
    assert np.max(np.abs(moved["pxy_nonlocal"] * boost[:, 1])) > 0.1 * np.max(
        np.abs(rest["q_nonlocal"])
    )


@pytest.mark.slow
def test_heat_balance_closes_in_a_dense_confined_layer():
    """Omega_z/Omega = 3.6, tau = 2 (filling factor ~0.4; the heat flux is ~97% nonlocal):
    the k = 1 part of the per-zone energy balance G - Gamma - W = d_x q closes, and kappa
    is near the published 38.9 r^2 Omega. With the nonlocal flux booked relative to the
    Keplerian shear instead of the zone's mean flow the closure was ~0.5 here and kappa
    ~14 (measured with N = 500, 30 orbits, two seeds: closure 0.52, 0.49)."""
    from ringsim.config import BoxConfig, RunConfig
    from ringsim.experiments.heat import run_heat

    box = BoxConfig(omegaz=3.6, tau=2.0, n=500, law="bridges_x", amplitude=0.2)
    cfg = RunConfig(box=box, seed=1, frames_per_orbit=100)
    ds, _ = run_heat(cfg, orbits=30.0, relax=5.0, block_orbits=5.0)
    # two seeds gave 1.00 and 0.97 (block errors ~0.05)
    assert 0.85 < float(ds["balance_closure_potential"]) < 1.15
    # two seeds gave 37.8 +- 1.6 and 41.6 +- 1.9
    assert abs(float(ds["kappa"]) / 38.9 - 1.0) < 0.2
    assert float(ds["kappa_nonlocal"]) > 0.9 * float(ds["kappa"])


def _load_figure(name: str, monkeypatch):
    """workflow/scripts/NAME.py as a module, and the list that collects its saved figures."""
    import importlib.util
    import sys

    from matplotlib.figure import Figure

    scripts = Path(__file__).resolve().parents[1] / "workflow" / "scripts"
    monkeypatch.syspath_prepend(str(scripts))
    spec = importlib.util.spec_from_file_location(f"{name}_test", scripts / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[f"{name}_test"] = module
    spec.loader.exec_module(module)
    saved = []
    original = Figure.savefig
    monkeypatch.setattr(
        Figure, "savefig", lambda self, *a, **k: (saved.append(self), original(self, *a, **k))[1]
    )
    return module, saved


def _fit_panels(figure, command, fit, tmp_path, monkeypatch):
    """Draw ``figure`` from a fit file; a run file without the fits is refused (naming the
    refit ``command``). Returns the two fit panels (x axis -tau ...)."""
    module, saved = _load_figure(figure, monkeypatch)
    assert module.main(["--out", str(tmp_path / f"{figure}.png"), str(fit)]) == 0
    with pytest.raises(SystemExit, match=command):
        module.main(["--out", str(tmp_path / "old.png"), str(tmp_path / "old.nc")])
    fit_axes = [ax for ax in saved[0].axes if ax.get_xlabel().startswith(r"$-\tau")]
    assert len(fit_axes) == 2
    return fit_axes


def test_bulk_fit_stores_the_lines_that_fig07_draws(tmp_path, monkeypatch):
    """``ringsim bulk-fit`` (the cheap stage before Fig. 7) stores both fitted lines of
    each pressure: its slopes and intercepts are a direct least-squares fit of its stored
    zone data (p - p_c against -tau Delta after the relaxation, Delta the plain or the
    low-passed compression), the fit equals the run's, a run written before the smoothed
    intercepts and compression were stored gets them, and Fig. 7 draws exactly those
    lines (it fits nothing itself)."""
    import xarray as xr

    from ringsim.cli import main

    run, fit = tmp_path / "bulk.nc", tmp_path / "fit.nc"
    argv = ["bulk", *TINY, "--relax", "3", "--orbits", "12", "--kick-every", "2"]
    assert main([*argv, "--aux-orbits", "4", "--out", str(run)]) == 0
    new = ["offset_local_smoothed", "offset_nonlocal_smoothed", "compression_smoothed"]
    with xr.open_dataset(run) as ds:
        old = ds.load().drop_vars([*new, "smooth_modes"])  # a run file written before
    old.to_netcdf(tmp_path / "old.nc")
    assert main(["bulk-fit", str(tmp_path / "old.nc"), "--out", str(fit)]) == 0
    ds, r = xr.open_dataset(fit), xr.open_dataset(run)
    assert "loc_sums" not in ds and "samples" not in ds and "loc_column" not in ds.dims
    # the smoothed compression rebuilt from du_x_zone is the run's
    np.testing.assert_allclose(ds["compression_smoothed"], r["compression_smoothed"], rtol=1e-12)
    assert int(ds["smooth_modes"]) == 1
    after = ds["kick_index"].values >= 0
    tau = ds["tau_zone"].values[after]
    for variant, compression in (("plain", "compression"), ("smoothed", "compression_smoothed")):
        x = -tau * ds[compression].values[after]
        slopes, offsets = tr.zeta_variables(ds, variant), tr.offset_variables(variant)
        for comp in ("local", "nonlocal"):
            y = (ds[f"p_{comp}_zone"] - ds[f"p_c_{comp}_zone"]).values[after]
            direct = fitting.linear_fit(x, y)
            assert float(ds[slopes[comp]]) == pytest.approx(direct["slope"], rel=1e-12)
            assert float(ds[offsets[comp]]) == pytest.approx(direct["intercept"], rel=1e-12)
    names = ["zeta", "zeta_err", "zeta_local_plain", "zeta_nonlocal_plain_err", "n_points"]
    for name in (*names, "offset_local", *new):
        np.testing.assert_array_equal(ds[name].values, r[name].values)  # the run's own fit
    assert json.loads(ds.attrs["config"])["run_config"]["experiment"] == "bulk"
    assert ds.attrs["input_git_commits"]

    # Fig. 7 of the fit file: the stored lines, nothing refitted
    fit_axes = _fit_panels("fig07", "bulk-fit", fit, tmp_path, monkeypatch)
    for ax, comp in zip(fit_axes, ("local", "nonlocal"), strict=True):
        lines = {ln.get_linestyle(): ln for ln in ax.get_lines() if len(ln.get_xdata()) == 20}
        for style, variant in (("-", "plain"), ("--", "smoothed")):
            slope = float(ds[tr.zeta_variables(ds, variant)[comp]])
            offset = float(ds[tr.offset_variables(variant)[comp]])
            x, y = (np.asarray(v, float) for v in lines[style].get_data())
            np.testing.assert_allclose(y, offset + slope * x, rtol=1e-12, atol=1e-15)
        assert float(ds[f"zeta_{comp}"]) != float(ds[f"zeta_{comp}_plain"])


def test_heat_fit_stores_the_lines_that_fig08_draws(tmp_path, monkeypatch):
    """``ringsim heat-fit`` (the cheap stage before Fig. 8) stores the fitted lines of
    both heat fluxes: slopes and intercepts a direct least-squares fit of its stored
    time-averaged profiles (q against -tau d_x T), the fit equals the run's, a run
    written before the intercepts and the block profiles were stored gets them (from its
    raw sums), and Fig. 8 draws exactly those points and lines."""
    import xarray as xr

    from ringsim.cli import main

    run, fit = tmp_path / "heat.nc", tmp_path / "fit.nc"
    assert main(["heat", *TINY, "--relax", "4", "--orbits", "16", "--out", str(run)]) == 0
    with xr.open_dataset(run) as ds:
        blocks = [v for v in ds.data_vars if v.endswith("_zone_blocks") and v != "T_zone_blocks"]
        old = ds.load().drop_vars(["offset_local", "offset_nonlocal", *blocks])
    old.to_netcdf(tmp_path / "old.nc")
    assert main(["heat-fit", str(tmp_path / "old.nc"), "--out", str(fit)]) == 0
    ds, r = xr.open_dataset(fit), xr.open_dataset(run)
    assert "loc_sums" not in ds and "samples" not in ds and "coll_column" not in ds.dims
    for name in blocks:  # the block profiles, recomputed from the raw sums
        np.testing.assert_allclose(ds[name].values, r[name].values, rtol=1e-12, atol=1e-15)
    x = -ds["tau_zone"].values * ds["dTdx_zone"].values
    for comp in ("local", "nonlocal"):
        direct = fitting.linear_fit(x, ds[f"q_{comp}_zone"].values)
        assert float(ds[f"kappa_{comp}"]) == pytest.approx(direct["slope"], rel=1e-12)
        assert float(ds[f"offset_{comp}"]) == pytest.approx(direct["intercept"], rel=1e-12)
    for name in ("kappa", "kappa_err", "kappa_local_err", "offset_local", "offset_nonlocal"):
        np.testing.assert_array_equal(ds[name].values, r[name].values)  # the run's own fit
    assert json.loads(ds.attrs["config"])["fitted_from"] == str(tmp_path / "old.nc")

    # Fig. 8 of the fit file: the zones and the stored lines, nothing refitted
    fit_axes = _fit_panels("fig08", "heat-fit", fit, tmp_path, monkeypatch)
    for ax, comp in zip(fit_axes, ("local", "nonlocal"), strict=True):
        (line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("fit: ")]
        xx, yy = (np.asarray(v, float) for v in line.get_data())
        slope, offset = float(ds[f"kappa_{comp}"]), float(ds[f"offset_{comp}"])
        np.testing.assert_allclose(yy, offset + slope * xx, rtol=1e-12, atol=1e-15)
        points = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == x.size]
        assert any(
            np.array_equal(ln.get_xdata(), x)
            and np.array_equal(ln.get_ydata(), ds[f"q_{comp}_zone"].values)
            for ln in points
        )
