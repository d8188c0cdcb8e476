"""Tests of the hydrodynamic linear-stability module (docs §7)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from ringsim import cli
from ringsim.theory import linear
from ringsim.theory.linear import Coefficients

TABLE1 = linear.default_coefficients_path()


@pytest.fixture(scope="module")
def table36() -> list[Coefficients]:
    return linear.load_coefficients(TABLE1, 3.6)


@pytest.fixture(scope="module")
def table10() -> list[Coefficients]:
    return linear.load_coefficients(TABLE1, 1.0)


def _generic(**over: float) -> Coefficients:
    """A dense-ring-like coefficient set with all couplings switched on."""
    base = dict(
        tau=1.0,
        p=10.8,
        T=1.73,
        nu=3.87,
        zeta=8.27,
        kappa=16.1,
        Dp_Dtau=2.19,
        beta=1.15,
        Dp_DT=0.21,
        Dnu_DT=-0.12,
        E_T=2.5,
    )
    base.update(over)
    return Coefficients(**base)


def _assert_same_spectrum(actual: np.ndarray, expected: np.ndarray, atol: float) -> None:
    """Eigenvalue sets equal up to order (greedy nearest matching)."""
    left = list(np.asarray(expected, dtype=complex))
    assert len(left) == len(actual)
    for w in np.asarray(actual, dtype=complex):
        j = int(np.argmin([abs(w - e) for e in left]))
        assert abs(w - left[j]) <= atol, (actual, expected)
        left.pop(j)


# --------------------------------------------------------------------------------------
# loading and interpolation
# --------------------------------------------------------------------------------------


def test_load_coefficients_rows(table36: list[Coefficients]) -> None:
    assert [c.tau for c in table36] == [0.25, 0.5, 1.0, 1.5, 2.0]
    row = table36[2]
    assert row.p == 10.8 and row.nu == 3.87 and row.zeta == 8.27 and row.E_T == 2.5
    # omegaz is matched with a tolerance
    assert linear.load_coefficients(TABLE1, 3.6000001)[2] == row


def test_load_unknown_omegaz_names_available() -> None:
    with pytest.raises(ValueError, match=r"omegaz = 2 .*available.*1, 3\.6"):
        linear.load_coefficients(TABLE1, 2.0)


def test_load_missing_column(tmp_path) -> None:
    f = tmp_path / "bad.csv"
    f.write_text("# comment\nomegaz_over_omega,tau,p\n3.6,1.0,10.8\n")
    with pytest.raises(ValueError, match="missing column"):
        linear.load_coefficients(f, 3.6)


def test_interpolate_nodes_and_midpoint(table36: list[Coefficients]) -> None:
    assert linear.interpolate(table36, 1.0) == table36[2]
    mid = linear.interpolate(table36, 0.75)
    lo, hi = table36[1], table36[2]
    for f in dataclasses.fields(Coefficients):
        expect = 0.5 * (getattr(lo, f.name) + getattr(hi, f.name))
        assert getattr(mid, f.name) == pytest.approx(expect)
    # p itself (not p/tau) is interpolated linearly
    assert mid.p == pytest.approx(0.5 * (3.09 + 10.8))


@pytest.mark.parametrize("tau", [0.1, 2.5])
def test_interpolate_out_of_range(table36: list[Coefficients], tau: float) -> None:
    with pytest.raises(ValueError, match=rf"tau = {tau:g} .*\[0\.25, 2\]"):
        linear.interpolate(table36, tau)


# --------------------------------------------------------------------------------------
# matrix and limits
# --------------------------------------------------------------------------------------


def test_matrix_shapes() -> None:
    c = _generic()
    assert linear.stability_matrix(c, 0.1).shape == (4, 4)
    assert linear.stability_matrix(c, 0.1, isothermal=True).shape == (3, 3)
    m = linear.stability_matrix(c, np.array([0.1, 0.2]))
    assert m.shape == (2, 4, 4) and m.dtype == complex
    np.testing.assert_allclose(m[1], linear.stability_matrix(c, 0.2))
    # isothermal matrix is the (a, u, v) block of the full one
    np.testing.assert_allclose(
        linear.stability_matrix(c, 0.1, isothermal=True), linear.stability_matrix(c, 0.1)[:3, :3]
    )


def test_k_to_zero_eigenvalues() -> None:
    c = _generic(E_T=2.5)
    w = np.linalg.eigvals(linear.stability_matrix(c, 0.0))
    _assert_same_spectrum(w, [-2.5, -1j, 0.0, 1j], atol=1e-12)
    w = linear.eigenvalues(c, 1e-6)
    assert w[-1] == pytest.approx(-2.5, abs=1e-6)  # sorted by decreasing real part
    _assert_same_spectrum(w, [-2.5, -1j, 0.0, 1j], atol=1e-5)
    wi = np.linalg.eigvals(linear.stability_matrix(c, 0.0, isothermal=True))
    _assert_same_spectrum(wi, [-1j, 0.0, 1j], atol=1e-12)


def test_beta_cr_iso_formula() -> None:
    assert linear.beta_cr_long_wave_iso(1.0, 1.0) == pytest.approx(1.0 / 9.0)
    assert linear.beta_cr_long_wave_iso(8.27, 3.87) == pytest.approx(8.27 / (3 * 3.87) - 2 / 9)


@pytest.mark.parametrize("zeta_equals_nu", [True, False])
def test_long_wave_isothermal_sign_change(zeta_equals_nu: bool) -> None:
    base = _generic()
    zeta = base.nu if zeta_equals_nu else base.zeta
    b_cr = linear.beta_cr_long_wave_iso(zeta, base.nu)
    if zeta_equals_nu:
        assert b_cr == pytest.approx(1.0 / 9.0)
    k = 1e-4
    for db, sign in ((+0.02, 1.0), (-0.02, -1.0)):
        c = dataclasses.replace(base, beta=b_cr + db)
        g, freq = linear.growth_rate(c, k, isothermal=True, zeta_equals_nu=zeta_equals_nu)
        assert math.copysign(1.0, g) == sign
        assert freq == pytest.approx(1.0, abs=1e-3)
        expect = linear.long_wave_growth(c, k, isothermal=True, zeta_equals_nu=zeta_equals_nu)
        assert expect == pytest.approx(0.5 * c.nu * k**2 * (3 * c.beta + 2 / 3 - zeta / c.nu))
        assert g == pytest.approx(expect, rel=1e-3)


def test_long_wave_isothermal_growth_matches_formula() -> None:
    c = _generic(beta=0.3, zeta=2.0, nu=1.5, p=4.0)
    ks = np.array([1e-4, 3e-4, 1e-3])
    g, _ = linear.growth_rate(c, ks, isothermal=True)
    expect = 0.5 * c.nu * ks**2 * (3 * c.beta + 2 / 3 - c.zeta / c.nu)
    np.testing.assert_allclose(g, expect, rtol=1e-3)
    # the deviation is of higher order in k
    err = np.abs(g / expect - 1.0)
    assert err[0] < 1e-5 and err[2] > err[1] > err[0]


@pytest.mark.parametrize("omegaz", [3.6, 1.0])
def test_long_wave_nonisothermal_formula(omegaz: float) -> None:
    for c in linear.load_coefficients(TABLE1, omegaz):
        g, _ = linear.growth_rate(c, 1e-4)
        assert g == pytest.approx(linear.long_wave_growth(c, 1e-4), rel=1e-5)


def test_fast_thermal_relaxation_gives_isothermal() -> None:
    ks = 2 * np.pi / np.geomspace(20.0, 2000.0, 25)
    iso_g, iso_f = linear.growth_rate(_generic(), ks, isothermal=True)
    assert iso_g.max() > 0.01  # an overstable case, so the comparison is not trivial
    for dp, dn in ((0.0, 0.0), (0.21, -0.12), (0.8, 0.5)):
        dev = []
        for e_t in (1e3, 1e5, 1e7):
            g, f = linear.growth_rate(_generic(E_T=e_t, Dp_DT=dp, Dnu_DT=dn), ks)
            dev.append(max(np.max(np.abs(g - iso_g)), np.max(np.abs(f - iso_f))))
        assert dev[2] < 1e-6
        if dp or dn:  # the thermal correction falls off like 1/E_T
            assert dev[0] > 30 * dev[1] > 900 * dev[2]
    # and the non-isothermal long-wave beta_cr tends to the isothermal one
    assert linear.beta_cr_long_wave(_generic(E_T=1e8)) == pytest.approx(
        linear.beta_cr_long_wave(_generic(), isothermal=True), abs=1e-6
    )


def test_no_thermal_coupling_decouples() -> None:
    # Dp_DT = Dnu_DT = 0: the density/velocity block does not feel theta
    c = _generic(Dp_DT=0.0, Dnu_DT=0.0, E_T=0.7)
    ks = np.array([0.01, 0.05, 0.2])
    full = linear.eigenvalues(c, ks)
    iso = linear.eigenvalues(c, ks, isothermal=True)
    thermal = -0.7 - (2 / 3) * c.kappa * ks**2
    for j in range(len(ks)):
        _assert_same_spectrum(full[j], np.append(iso[j], thermal[j]), atol=1e-10)


def test_growth_rate_scalar_and_vector() -> None:
    c = _generic()
    g, f = linear.growth_rate(c, 0.07)
    assert isinstance(g, float) and isinstance(f, float)
    gv, fv = linear.growth_rate(c, np.array([0.07, 0.1]))
    assert gv.shape == (2,) and gv[0] == pytest.approx(g) and fv[0] == pytest.approx(f)


# --------------------------------------------------------------------------------------
# published Table I expectations (docs §7)
# --------------------------------------------------------------------------------------


def test_published_36_tau1(table36: list[Coefficients]) -> None:
    res = linear.most_unstable(linear.interpolate(table36, 1.0))
    assert res["growth_rate"] == pytest.approx(0.0045, abs=2e-4)
    assert res["wavelength"] == pytest.approx(91.0, abs=3.0)
    assert res["frequency"] == pytest.approx(1.05, abs=0.01)
    assert not res["at_boundary"]
    # the refined value is a local maximum of the growth curve
    k = res["k"]
    for dk in (0.97, 1.03):
        assert linear.growth_rate(table36[2], k * dk)[0] < res["growth_rate"]


def test_published_36_tau05_stable(table36: list[Coefficients]) -> None:
    res = linear.most_unstable(linear.interpolate(table36, 0.5))
    assert res["growth_rate"] < 0


def test_published_10_stable_to_tau2(table10: list[Coefficients]) -> None:
    for tau in np.linspace(0.25, 2.0, 8):
        res = linear.most_unstable(linear.interpolate(table10, tau), n_grid=100)
        assert res["growth_rate"] < 0, tau
    assert linear.critical_tau(table10, n_tau=8, n_grid=60)["status"] == "stable"


def test_critical_tau_36(table36: list[Coefficients]) -> None:
    res = linear.critical_tau(table36, n_tau=15, n_grid=80)
    assert res["status"] == "crossing"
    assert 0.5 < res["tau"] < 1.0
    c = linear.interpolate(table36, res["tau"])
    assert res["beta"] == pytest.approx(c.beta)
    # the onset is a long-wave one: beta there equals the long-wave critical beta
    assert res["at_boundary"]
    assert res["beta"] == pytest.approx(linear.beta_cr_long_wave(c), abs=1e-3)
    assert (
        linear.most_unstable(linear.interpolate(table36, res["tau"] + 0.02))["growth_rate"]
        > 0
        > linear.most_unstable(linear.interpolate(table36, res["tau"] - 0.02))["growth_rate"]
    )


def test_critical_tau_isothermal_long_wave(table36: list[Coefficients]) -> None:
    res = linear.critical_tau(table36, isothermal=True, n_tau=15, n_grid=80)
    c = linear.interpolate(table36, res["tau"])
    assert res["beta"] == pytest.approx(linear.beta_cr_long_wave_iso(c.zeta, c.nu), abs=1e-3)
    # zeta = nu: beta > 1/9 everywhere in the table, unstable throughout
    iso_sn = linear.critical_tau(table36, isothermal=True, zeta_equals_nu=True, n_tau=5, n_grid=60)
    assert iso_sn["status"] == "unstable" and math.isnan(iso_sn["tau"])


# --------------------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------------------


def test_cli_json(capsys: pytest.CaptureFixture[str]) -> None:
    rc = cli.main(
        ["stability", "--coefficients", str(TABLE1), "--omegaz", "3.6", "--tau", "1.0", "--json"]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"growth_rate", "wavelength", "frequency"}
    assert out["growth_rate"] == pytest.approx(0.0045, abs=2e-4)
    assert out["wavelength"] == pytest.approx(91.0, abs=3.0)
    assert out["frequency"] == pytest.approx(1.05, abs=0.01)


def test_cli_variants_text(capsys: pytest.CaptureFixture[str]) -> None:
    rc = cli.main(
        ["stability", "--omegaz", "3.6", "--tau", "0.75", "--isothermal", "--zeta-equals-nu"]
    )
    assert rc == 0
    out = capsys.readouterr().out
    assert "overstable" in out and "isothermal, zeta = nu" in out
    rc = cli.main(["stability", "--omegaz", "1.0", "--tau", "1.0"])
    assert rc == 0 and "stable" in capsys.readouterr().out


def test_cli_critical_json(capsys: pytest.CaptureFixture[str]) -> None:
    rc = cli.main(["stability", "--omegaz", "1.0", "--critical", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "stable" and out["tau"] is None


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--omegaz", "3.6", "--tau", "3.0"], "tau = 3 is outside"),
        (["--omegaz", "3.6", "--tau", "0.1"], "tau = 0.1 is outside"),
        (["--omegaz", "2.0", "--tau", "1.0"], "omegaz = 2 not found"),
    ],
)
def test_cli_bad_input(capsys: pytest.CaptureFixture[str], argv: list[str], message: str) -> None:
    rc = cli.main(["stability", "--coefficients", str(TABLE1), *argv])
    assert rc == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_cli_missing_file(capsys: pytest.CaptureFixture[str], tmp_path) -> None:
    rc = cli.main(
        ["stability", "--coefficients", str(tmp_path / "nope.csv"), "--omegaz", "3.6", "--tau", "1"]
    )
    assert rc == 2
