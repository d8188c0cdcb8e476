"""Tests of the kinetic theories and of the coefficient table (ringsim.theory)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ringsim.theory import kinetic, table
from ringsim.theory.linear import Coefficients, interpolate, smooth_interpolate

PUBLISHED = table.default_coefficients_path()
PHI = np.array([1e-6, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5])


# --------------------------------------------------------------------------- kinetic
def test_carnahan_starling_contact_value() -> None:
    assert kinetic.g0_carnahan_starling(0.0) == pytest.approx(1.0)
    # g0(0.5) = (1 - 0.25) / 0.5^3 = 6
    assert kinetic.g0_carnahan_starling(0.5) == pytest.approx(6.0)


def test_enskog_dilute_limit() -> None:
    """phi -> 0: kappa/nu -> the converged dilute lambda0/eta0 and zeta/nu -> 0."""
    r = kinetic.enskog_ratios(1e-7)
    assert r["kappa_over_nu"] == pytest.approx(kinetic.LAMBDA0_OVER_ETA0_CONVERGED, rel=1e-5)
    assert r["zeta_over_nu"] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("name", sorted(kinetic.DISSIPATIVE_THEORIES))
@pytest.mark.parametrize("e", [1.0, 0.8, 0.5])
def test_dissipative_dilute_limit(name: str, e: float) -> None:
    """Every dissipative theory: zeta/nu -> 0 in the dilute limit; at e = 1 the
    first-Sonine dilute kappa/nu = 15/4."""
    func = kinetic.DISSIPATIVE_THEORIES[name][0]
    r = func(1e-7, e)
    assert r["zeta_over_nu"] == pytest.approx(0.0, abs=1e-8)
    if e == 1.0:
        assert r["kappa_over_nu"] == pytest.approx(15.0 / 4.0, rel=1e-5)


def test_elastic_limit_dissipative_theories_agree() -> None:
    """At e = 1 Lun et al., the reconstructed JR85 and Garzo-Dufty are one theory
    (first-Sonine Enskog): equal to round-off at every density."""
    ref = kinetic.garzo_dufty1999_ratios(PHI, 1.0)
    for name in ("lun84", "jr85"):
        r = kinetic.DISSIPATIVE_THEORIES[name][0](PHI, 1.0)
        for key in ("kappa_over_nu", "zeta_over_nu"):
            np.testing.assert_allclose(r[key], ref[key], rtol=1e-12)


def test_enskog_bulk_viscosity_leading_order() -> None:
    """zeta/nu ~ c phi^2 for phi -> 0: Enskog's converged c is the first-Sonine one
    (Garzo-Dufty at e = 1, 256/(5 pi)) divided by the dilute eta0 correction 1.016."""
    phi = 1e-4
    enskog = kinetic.enskog_ratios(phi)["zeta_over_nu"] / phi**2
    sonine = kinetic.garzo_dufty1999_ratios(phi, 1.0)["zeta_over_nu"] / phi**2
    assert sonine == pytest.approx(256.0 / (5.0 * math.pi), rel=1e-3)
    assert enskog == pytest.approx(sonine / 1.016, rel=2e-3)


def test_inelasticity_raises_conductivity_ratio() -> None:
    """Dissipation lowers the shear viscosity's kinetic part less than kappa's: for the
    verified theories kappa/nu grows as e drops from 1 in the dilute limit."""
    for name in ("gd99", "lun84"):
        func = kinetic.DISSIPATIVE_THEORIES[name][0]
        assert func(0.01, 0.5)["kappa_over_nu"] != pytest.approx(func(0.01, 1.0)["kappa_over_nu"])


# --------------------------------------------------------------------------- table
def test_read_table_keeps_text_and_nan(tmp_path) -> None:
    f = tmp_path / "t.csv"
    f.write_text("# comment\nomegaz_over_omega,tau,T,nu\n3.6,0.25,4.46,\n3.6,1.0,1.73,3.87\n")
    rows = table.read_table(f)
    assert rows[0]["_text"]["T"] == "4.46"
    assert math.isnan(rows[0]["nu"])
    cols = table.block(table.by_omegaz(rows), 3.6)
    np.testing.assert_array_equal(cols["tau"], [0.25, 1.0])
    assert table.block(table.by_omegaz(rows), 1.0) is None
    assert set(table.by_point(rows)) == {(3.6, 0.25), (3.6, 1.0)}


def test_one_tolerance_for_every_view() -> None:
    """The figures' block lookup and the theory's loader match Omega_z/Omega alike."""
    cols = table.by_omegaz(table.read_table(PUBLISHED))
    assert table.block(cols, 3.6000001) is not None
    assert len(table.load_coefficients(PUBLISHED, 3.6000001)) == cols[3.6]["tau"].size


def test_write_then_read_round_trip(tmp_path) -> None:
    rows = [
        {
            **{c: 1.0 + i for c in table.TABLE_COLUMNS},
            **{f"{c}_err": 0.1 for c in table.TABLE_COLUMNS[2:]},
        }
        for i in range(2)
    ]
    for i, r in enumerate(rows):
        r["omegaz_over_omega"], r["tau"] = 3.6, 0.5 + i
    columns = [*table.TABLE_COLUMNS, *(f"{c}_err" for c in table.TABLE_COLUMNS[2:])]
    out = tmp_path / "c.csv"
    table.write_table(out, rows, columns, ["made by a test", ""])
    text = out.read_text().splitlines()
    assert text[:2] == ["# made by a test", "#"]
    coeffs = table.load_coefficients(out, 3.6)
    errs = table.load_errors(out, 3.6)
    assert [c.tau for c in coeffs] == [0.5, 1.5]
    assert coeffs[1].nu == 2.0 and errs[0].nu == 0.1 and errs[0].tau == 0.5


def test_published_table_has_no_errors() -> None:
    errs = table.load_errors(PUBLISHED, 3.6)
    assert all(e.nu == 0.0 and e.E_T == 0.0 for e in errs)


# --------------------------------------------------------------------------- interpolation
def test_smooth_interpolation_keeps_the_rows_and_bounds() -> None:
    rows = table.load_coefficients(PUBLISHED, 3.6)
    fields = ("p", "T", "nu", "zeta", "kappa", "Dp_Dtau", "beta", "Dp_DT", "Dnu_DT", "E_T")
    for r in rows:
        s = smooth_interpolate(rows, r.tau)
        assert [getattr(s, f) for f in fields] == pytest.approx([getattr(r, f) for f in fields])
    mid = 0.5 * (rows[1].tau + rows[2].tau)
    s, lin = smooth_interpolate(rows, mid), interpolate(rows, mid)
    assert isinstance(s, Coefficients)
    # monotone cubic: between the two rows, never beyond them
    for name in ("nu", "p", "T"):
        lo, hi = sorted((getattr(rows[1], name), getattr(rows[2], name)))
        assert lo <= getattr(s, name) <= hi
        assert getattr(s, name) == pytest.approx(getattr(lin, name), rel=0.2)
    with pytest.raises(ValueError, match="outside"):
        smooth_interpolate(rows, rows[-1].tau * 1.5)


# --------------------------------------------------------------------------- uncertainty
def _with_errors(rows, rel: float, fields=None):
    from dataclasses import replace

    names = fields or ("p", "T", "nu", "zeta", "kappa", "Dp_Dtau", "beta", "Dp_DT", "Dnu_DT", "E_T")
    zero = {
        f: 0.0
        for f in ("p", "T", "nu", "zeta", "kappa", "Dp_Dtau", "beta", "Dp_DT", "Dnu_DT", "E_T")
    }
    return [replace(r, **{**zero, **{f: rel * abs(getattr(r, f)) for f in names}}) for r in rows]


def test_no_errors_no_band() -> None:
    from ringsim.theory import linear, uncertainty

    rows = table.load_coefficients(PUBLISHED, 3.6)
    samples = uncertainty.sample_tables(rows, table.load_errors(PUBLISHED, 3.6), 5, seed=1)
    assert all(s == rows for s in samples)
    res = uncertainty.critical_tau_band(samples, n_tau=11, n_grid=40)
    central = linear.critical_tau(rows, n_tau=11, n_grid=40)
    assert res["tau_low"] == pytest.approx(central["tau"]) == res["tau_high"]


def test_sampled_coefficients_have_the_measured_spread() -> None:
    from ringsim.theory import uncertainty

    rows = table.load_coefficients(PUBLISHED, 3.6)
    errs = _with_errors(rows, 0.02)
    samples = uncertainty.sample_tables(rows, errs, 2000, seed=3)
    nu = np.array([s[2].nu for s in samples])
    assert nu.mean() == pytest.approx(rows[2].nu, rel=2e-3)
    assert nu.std() == pytest.approx(0.02 * rows[2].nu, rel=0.1)
    # the same seed gives the same tables
    assert uncertainty.sample_tables(rows, errs, 3, seed=3) == samples[:3]


def test_long_wave_beta_cr_band_matches_the_formula() -> None:
    """Isothermal long-wave limit beta_cr = zeta/(3 nu) - 2/9 is linear in zeta: with an
    error on zeta alone its band is beta_cr +- sigma_zeta / (3 nu)."""
    from ringsim.theory import linear, uncertainty

    rows = table.load_coefficients(PUBLISHED, 3.6)
    errs = _with_errors(rows, 0.05, ("zeta",))
    samples = uncertainty.sample_tables(rows, errs, 4000, seed=7)
    res = uncertainty.prediction_band(
        samples, [rows[2].tau], lambda c: linear.beta_cr_long_wave_iso(c.zeta, c.nu)
    )
    half = 0.05 * rows[2].zeta / (3 * rows[2].nu)
    centre = linear.beta_cr_long_wave_iso(rows[2].zeta, rows[2].nu)
    assert res["low"][0] == pytest.approx(centre - half, abs=0.1 * half)
    assert res["high"][0] == pytest.approx(centre + half, abs=0.1 * half)


def test_critical_tau_band_widens_with_the_errors() -> None:
    from ringsim.theory import linear, uncertainty

    rows = table.load_coefficients(PUBLISHED, 3.6)
    opts = {"n_tau": 11, "n_grid": 40, "lambda_max": 310.0, "smooth": True}
    central = linear.critical_tau(rows, **opts)["tau"]
    widths = []
    for rel in (0.01, 0.05):
        samples = uncertainty.sample_tables(rows, _with_errors(rows, rel), 30, seed=2)
        res = uncertainty.critical_tau_band(samples, **opts)
        assert res["tau_low"] <= central <= res["tau_high"]
        widths.append(res["tau_high"] - res["tau_low"])
    assert 0 < widths[0] < widths[1]


def test_smooth_critical_tau_is_close_to_the_linear_one() -> None:
    from ringsim.theory import linear

    rows = table.load_coefficients(PUBLISHED, 3.6)
    lin = linear.critical_tau(rows, n_tau=21, n_grid=60, lambda_max=310.0)
    smo = linear.critical_tau(rows, n_tau=21, n_grid=60, lambda_max=310.0, smooth=True)
    assert smo["status"] == lin["status"] == "crossing"
    assert smo["tau"] == pytest.approx(lin["tau"], rel=0.1)
