"""Hydrodynamic linear stability of the uniform ring ground state (docs §7).

Axisymmetric perturbations ``∝ exp(i k x + ω t)`` of the uniform, linearly sheared ground
state, written in "simulation quantities" (surface density replaced by the optical depth
τ). With ``a = δτ/τ₀``, ``u = δu_x``, ``v = δu_y`` and ``θ = δT/T₀`` the linearised
continuity, momentum and energy equations read (docs §7)::

    ω a = −ik u
    ω u = 2Ω v − ik (p₀/τ₀)(Dp_Dτ a + Dp_DT θ) − (4ν₀/3 + ζ₀) k² u
    ω v = −(Ω/2) u − (3/2) ik Ω ν₀ ((1 + β) a + Dnu_DT θ) − ν₀ k² v
    ω θ = −(2ik p₀/(3τ₀T₀)) u − (2ik Ω ν₀/T₀) v − Ω E_T θ − (2/3) κ₀ k² θ

The energy equation is ``(3/2) τ (∂_t + u·∇) T = −P:∇u − ∇·q − Γ_sim``; with
``∂ln Γ_sim/∂ln τ = β + 1`` the density terms of viscous heating and collisional cooling
cancel, and ``E_T = (2/(3Ω)) ∂_T(Γ_sim − (9/4)Ω²τν)/τ`` is the net-cooling derivative per
unit mass (docs §5.4). The growth rate of a wavenumber is the largest real part of the
eigenvalues of the 4×4 matrix; dropping the θ equation (θ ≡ 0) gives the isothermal
3×3 system of Schmit & Tscharnuter (1995), whose long-wave limit is
``Re ω = (ν₀ k²/2)(3β + 2/3 − ζ₀/ν₀)``, i.e. ``β_cr,iso = ζ/(3ν) − 2/9`` (= 1/9 for ζ = ν).

Units throughout: length r (particle radius), time 1/Ω, so Ω = 1; T and p in (rΩ)²;
ν, ζ, κ in r²Ω; k in 1/r; wavelengths λ = 2π/k in r; growth rates and frequencies in Ω.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq, minimize_scalar

from ringsim.theory.table import (
    _COEFF_FIELDS,
    OMEGAZ_TOL,
    TABLE_COLUMNS,
    Coefficients,
    available_omegaz,
    default_coefficients_path,
    load_coefficients,
    load_errors,
)

__all__ = [
    "OMEGA",
    "OMEGAZ_TOL",
    "TABLE_COLUMNS",
    "Coefficients",
    "available_omegaz",
    "beta_cr_long_wave",
    "beta_cr_long_wave_iso",
    "critical_tau",
    "default_coefficients_path",
    "eigenvalues",
    "growth_rate",
    "interpolate",
    "load_coefficients",
    "load_errors",
    "long_wave_growth",
    "most_unstable",
    "self_gravity_term",
    "smooth_interpolate",
    "smooth_interpolator",
    "stability_matrix",
]

#: orbital frequency in the code units (the tables are in units of Ω)
OMEGA: float = 1.0

#: default scanned wavelength range [r]
LAMBDA_MIN_DEFAULT: float = 10.0
LAMBDA_MAX_DEFAULT: float = 1.0e4


def _tau(c: Coefficients) -> float:
    return c.tau


def _tau_range(rows: Sequence[Coefficients], tau: float) -> float:
    """``tau`` clipped to the table's τ range, ValueError when it lies outside."""
    if not rows:
        raise ValueError("empty coefficient table")
    tau = float(tau)
    lo, hi = float(rows[0].tau), float(rows[-1].tau)
    eps = 1e-12 * max(1.0, abs(hi))
    if not (lo - eps <= tau <= hi + eps) or not math.isfinite(tau):
        raise ValueError(
            f"tau = {tau:g} is outside the range of the coefficient table "
            f"[{lo:g}, {hi:g}] (no extrapolation)"
        )
    return min(max(tau, lo), hi)


def interpolate(table: Sequence[Coefficients], tau: float) -> Coefficients:
    """Coefficients at optical depth ``tau``, linear in τ between the table rows.

    Every field (p itself, not p/τ, as tabulated; ν, ζ, κ, T and the log-derivatives) is
    interpolated linearly in τ between the two bracketing rows. No extrapolation.

    Parameters
    ----------
    table : sequence of Coefficients
        Rows of one Ω_z/Ω block (any order; see :func:`load_coefficients`).
    tau : float
        Optical depth, within ``[min τ, max τ]`` of the table.

    Returns
    -------
    Coefficients
        Interpolated coefficients (``tau`` field equal to the requested τ).

    Raises
    ------
    ValueError
        If ``tau`` lies outside the tabulated range (the message names both) or the table
        is empty.
    """
    rows = sorted(table, key=_tau)
    tau = _tau_range(rows, tau)
    taus = np.array([r.tau for r in rows])
    values = {
        name: float(np.interp(tau, taus, [getattr(r, name) for r in rows]))
        for name in _COEFF_FIELDS
        if name != "tau"
    }
    return Coefficients(tau=tau, **values)


def smooth_interpolator(table: Sequence[Coefficients]) -> Callable[[float], Coefficients]:
    """Coefficients as a smooth function of τ: monotone cubic (PCHIP) in ln τ.

    Each field is interpolated against ln τ through the table rows, as ln of the value
    where the column is positive in every row (p, T, ν, ζ, κ, ...), as the value itself
    otherwise (log-derivatives that change sign). PCHIP keeps the rows' values, does not
    overshoot between them and has a continuous first derivative, so curves against τ
    have no kinks at the table rows (unlike the linear :func:`interpolate`). The
    interpolants are built once; the returned function raises ValueError outside the
    table's τ range (no extrapolation).
    """
    from scipy.interpolate import PchipInterpolator

    rows = sorted(table, key=_tau)
    if len(rows) < 2:
        raise ValueError("smooth interpolation needs at least two coefficient rows")
    x = np.log([r.tau for r in rows])
    curves: dict[str, tuple[Any, bool]] = {}
    for name in _COEFF_FIELDS:
        if name == "tau":
            continue
        y = np.array([getattr(r, name) for r in rows], float)
        positive = bool(np.all(y > 0))
        curves[name] = (PchipInterpolator(x, np.log(y) if positive else y), positive)

    def at(tau: float) -> Coefficients:
        tau = _tau_range(rows, tau)
        lt = math.log(tau)
        values = {
            name: float(np.exp(f(lt))) if positive else float(f(lt))
            for name, (f, positive) in curves.items()
        }
        return Coefficients(tau=tau, **values)

    return at


def smooth_interpolate(table: Sequence[Coefficients], tau: float) -> Coefficients:
    """Coefficients at ``tau`` from :func:`smooth_interpolator` (PCHIP in ln τ)."""
    return smooth_interpolator(table)(tau)


# --------------------------------------------------------------------------------------
# linear system
# --------------------------------------------------------------------------------------


def stability_matrix(
    coeffs: Coefficients,
    k: ArrayLike,
    isothermal: bool = False,
    zeta_equals_nu: bool = False,
    self_gravity: float = 0.0,
) -> NDArray[np.complex128]:
    """Matrix M of the linearised system ``ω X = M X`` for ``X = (a, u, v, θ)``.

    Parameters
    ----------
    coeffs : Coefficients
        Ground-state coefficients (simulation units, Ω = 1).
    k : float or array_like
        Radial wavenumber(s) in 1/r (λ = 2π/k).
    isothermal : bool, optional
        Drop the energy equation (θ ≡ 0): 3×3 system for ``(a, u, v)``.
    zeta_equals_nu : bool, optional
        Replace the bulk viscosity ζ₀ by ν₀ (Schmit & Tscharnuter's assumption).
    self_gravity : float, optional
        g = 2πGσ₀ in units of rΩ² (= λ_cr / (2π r)); 0 without self-gravity. The
        perturbed surface density δσ = σ₀ a of a thin layer has the potential
        Φ₁ = −g a / |k|, so the radial momentum equation gains −ik Φ₁ = i sgn(k) g a
        (the cold, inviscid limit is s² = Ω² − g|k| + c²k², Toomre's dispersion relation).

    Returns
    -------
    ndarray of complex, shape ``(4, 4)`` or ``(3, 3)`` (leading ``k.shape`` for arrays)
        Rows/columns ordered a = δτ/τ₀, u = δu_x [rΩ], v = δu_y [rΩ], θ = δT/T₀; the
        eigenvalues are ω in units of Ω.
    """
    c = coeffs
    kk = np.asarray(k, dtype=float)
    ik = 1j * kk
    k2 = kk * kk
    zeta = c.nu if zeta_equals_nu else c.zeta
    n = 3 if isothermal else 4
    m = np.zeros(kk.shape + (n, n), dtype=complex)
    a, u, v, th = 0, 1, 2, 3
    # continuity
    m[..., a, u] = -ik
    # radial momentum
    m[..., u, a] = -ik * (c.p / c.tau) * c.Dp_Dtau + 1j * np.sign(kk) * self_gravity
    m[..., u, u] = -(4.0 * c.nu / 3.0 + zeta) * k2
    m[..., u, v] = 2.0 * OMEGA
    # azimuthal momentum
    m[..., v, a] = -1.5 * ik * OMEGA * c.nu * (1.0 + c.beta)
    m[..., v, u] = -0.5 * OMEGA
    m[..., v, v] = -c.nu * k2
    if not isothermal:
        m[..., u, th] = -ik * (c.p / c.tau) * c.Dp_DT
        m[..., v, th] = -1.5 * ik * OMEGA * c.nu * c.Dnu_DT
        # energy (temperature) equation
        m[..., th, u] = -2.0 * ik * c.p / (3.0 * c.tau * c.T)
        m[..., th, v] = -2.0 * ik * OMEGA * c.nu / c.T
        m[..., th, th] = -OMEGA * c.E_T - (2.0 / 3.0) * c.kappa * k2
    return m


def self_gravity_term(lambda_cr: float) -> float:
    """2πGσ₀ in rΩ² from Toomre's λ_cr = 4π²Gσ₀/Ω² in r: g = λ_cr / (2π)."""
    if not (lambda_cr >= 0 and math.isfinite(lambda_cr)):
        raise ValueError(f"--lambda-cr must be a finite number >= 0, got {lambda_cr}")
    return lambda_cr / (2.0 * math.pi)


def eigenvalues(
    coeffs: Coefficients,
    k: ArrayLike,
    isothermal: bool = False,
    zeta_equals_nu: bool = False,
    self_gravity: float = 0.0,
) -> NDArray[np.complex128]:
    """Eigenvalues ω [Ω] of :func:`stability_matrix`, sorted by decreasing real part.

    Returns an array of shape ``k.shape + (n,)`` with n = 4 (3 if ``isothermal``).
    """
    w = np.linalg.eigvals(stability_matrix(coeffs, k, isothermal, zeta_equals_nu, self_gravity))
    order = np.argsort(-w.real, axis=-1)
    return np.take_along_axis(w, order, axis=-1)


def growth_rate(
    coeffs: Coefficients,
    k: ArrayLike,
    isothermal: bool = False,
    zeta_equals_nu: bool = False,
    self_gravity: float = 0.0,
) -> tuple[Any, Any]:
    """Growth rate and oscillation frequency of the least stable mode at wavenumber k.

    Parameters
    ----------
    coeffs : Coefficients
        Ground-state coefficients.
    k : float or array_like
        Radial wavenumber(s) in 1/r.
    isothermal, zeta_equals_nu : bool, optional
        See :func:`stability_matrix`.
    self_gravity : float, optional
        2πGσ₀ in rΩ² (:func:`stability_matrix`).

    Returns
    -------
    growth : float or ndarray
        Largest real part of the eigenvalues, in Ω (> 0: unstable).
    frequency : float or ndarray
        |Im ω| of that eigenvalue, in Ω (≈ Ω for the overstable epicyclic mode).
        Floats for scalar ``k``, arrays of ``k``'s shape otherwise.
    """
    w = eigenvalues(coeffs, k, isothermal, zeta_equals_nu, self_gravity)[..., 0]
    growth, freq = w.real, np.abs(w.imag)
    if np.ndim(k) == 0:
        return float(growth), float(freq)
    return growth, freq


def most_unstable(
    coeffs: Coefficients,
    isothermal: bool = False,
    zeta_equals_nu: bool = False,
    lambda_min: float = LAMBDA_MIN_DEFAULT,
    lambda_max: float = LAMBDA_MAX_DEFAULT,
    n_grid: int = 400,
    self_gravity: float = 0.0,
) -> dict[str, Any]:
    """Wavelength of maximum growth rate within ``[lambda_min, lambda_max]``.

    The growth rate is evaluated on a logarithmic grid of λ and the best grid point is
    refined by bounded scalar minimisation in ln λ between its neighbours.

    Parameters
    ----------
    coeffs : Coefficients
        Ground-state coefficients.
    isothermal, zeta_equals_nu : bool, optional
        See :func:`stability_matrix`.
    lambda_min, lambda_max : float, optional
        Scanned wavelength range in r (default 10–10⁴ r).
    n_grid : int, optional
        Number of grid points of the logarithmic scan.
    self_gravity : float, optional
        2πGσ₀ in rΩ² (:func:`stability_matrix`).

    Returns
    -------
    dict
        ``growth_rate`` [Ω] (max over the range; < 0 when every mode decays),
        ``wavelength`` [r], ``k`` [1/r], ``frequency`` [Ω] (|Im ω| of that mode) and
        ``at_boundary`` (True when the maximum lies at an end of the range, typically
        λ_max for a stable state whose least-damped modes are the longest ones).
    """
    if not (0 < lambda_min < lambda_max):
        raise ValueError(
            f"need 0 < lambda_min < lambda_max, got lambda_min = {lambda_min:g}, "
            f"lambda_max = {lambda_max:g}"
        )
    if n_grid < 3:
        raise ValueError(f"n_grid must be >= 3, got {n_grid}")
    loglam = np.linspace(math.log(lambda_min), math.log(lambda_max), n_grid)
    sg = self_gravity
    g, _ = growth_rate(coeffs, 2.0 * np.pi / np.exp(loglam), isothermal, zeta_equals_nu, sg)
    i = int(np.argmax(g))
    best_ll, best_g = float(loglam[i]), float(g[i])
    if 0 < i < n_grid - 1:

        def neg(ll: float) -> float:
            k = 2.0 * np.pi / math.exp(ll)
            return -growth_rate(coeffs, k, isothermal, zeta_equals_nu, sg)[0]

        res = minimize_scalar(
            neg,
            bounds=(float(loglam[i - 1]), float(loglam[i + 1])),
            method="bounded",
            options={"xatol": 1e-7},
        )
        if res.success and -res.fun >= best_g:
            best_ll, best_g = float(res.x), float(-res.fun)
    lam = math.exp(best_ll)
    k = 2.0 * math.pi / lam
    growth, freq = growth_rate(coeffs, k, isothermal, zeta_equals_nu, sg)
    return {
        "growth_rate": growth,
        "wavelength": lam,
        "k": k,
        "frequency": freq,
        "at_boundary": i in (0, n_grid - 1),
    }


def beta_cr_long_wave_iso(zeta: float, nu: float) -> float:
    """Critical β of the isothermal long-wave limit, β_cr,iso = ζ/(3ν) − 2/9.

    From ``Re ω = (ν k²/2)(3β + 2/3 − ζ/ν)`` for k → 0. With ζ = ν this is the
    β_cr = 1/9 of Schmit & Tscharnuter (1995).

    Parameters
    ----------
    zeta, nu : float
        Kinematic bulk and shear viscosities (same units, e.g. r²Ω).
    """
    return zeta / (3.0 * nu) - 2.0 / 9.0


def _thermal_long_wave_term(c: Coefficients) -> float:
    """C/(T₀(1 + E_T²)) of the non-isothermal long-wave growth (see :func:`long_wave_growth`)."""
    nu, pt, e = c.nu, c.p / c.tau, c.E_T
    num = e * (3.0 * nu**2 * c.Dnu_DT + (2.0 / 3.0) * pt**2 * c.Dp_DT) + nu * pt * (
        c.Dp_DT - 2.0 * c.Dnu_DT
    )
    return num / (c.T * (1.0 + e * e))


def long_wave_growth(
    coeffs: Coefficients, k: ArrayLike, isothermal: bool = False, zeta_equals_nu: bool = False
) -> Any:
    """Long-wave (k → 0) growth rate of the epicyclic mode, to order k², in Ω.

    Isothermal (docs §7): ``Re ω = (ν₀k²/2)(3β + 2/3 − ζ₀/ν₀)``. Non-isothermal, second
    order perturbation theory of the 4×4 system about ω₀ = iΩ (derived for this module,
    not given in the docs or the paper; Ω = 1, P = p₀/τ₀)::

        Re ω = (ν₀k²/2)(3β + 2/3 − ζ₀/ν₀)
               − k² [E_T (3ν₀² Dnu_DT + (2/3) P² Dp_DT) + ν₀ P (Dp_DT − 2 Dnu_DT)]
                 / (2 T₀ (1 + E_T²))

    which tends to the isothermal result for E_T → ∞ and does not involve κ₀.

    Parameters
    ----------
    coeffs : Coefficients
        Ground-state coefficients.
    k : float or array_like
        Wavenumber(s) in 1/r (small: k² ν₀ ≪ Ω, k² κ₀ ≪ Ω E_T).
    isothermal, zeta_equals_nu : bool, optional
        See :func:`stability_matrix`.
    """
    c = coeffs
    zeta = c.nu if zeta_equals_nu else c.zeta
    k2 = np.asarray(k, dtype=float) ** 2
    coef = 0.5 * c.nu * (3.0 * c.beta + 2.0 / 3.0 - zeta / c.nu)
    if not isothermal:
        coef -= 0.5 * _thermal_long_wave_term(c)
    return coef * k2


def beta_cr_long_wave(
    coeffs: Coefficients, isothermal: bool = False, zeta_equals_nu: bool = False
) -> float:
    """β at which the k² coefficient of :func:`long_wave_growth` vanishes.

    ``β_cr = ζ₀/(3ν₀) − 2/9`` (+ ``C/(3ν₀T₀(1 + E_T²))`` non-isothermally, C as in
    :func:`long_wave_growth`), with every other coefficient held at its value in
    ``coeffs``. Dimensionless.
    """
    zeta = coeffs.nu if zeta_equals_nu else coeffs.zeta
    b = beta_cr_long_wave_iso(zeta, coeffs.nu)
    if not isothermal:
        b += _thermal_long_wave_term(coeffs) / (3.0 * coeffs.nu)
    return b


def critical_tau(
    table: Sequence[Coefficients],
    isothermal: bool = False,
    zeta_equals_nu: bool = False,
    lambda_min: float = LAMBDA_MIN_DEFAULT,
    lambda_max: float = LAMBDA_MAX_DEFAULT,
    n_tau: int = 41,
    n_grid: int = 200,
    smooth: bool = False,
) -> dict[str, Any]:
    """Onset optical depth: where the maximum growth rate first crosses zero upwards.

    The maximum growth over ``[lambda_min, lambda_max]`` (:func:`most_unstable`) is a
    continuous function of τ along the linearly interpolated table. It is sampled on
    ``n_tau`` points plus the table nodes; the first stable → unstable sign change (in
    increasing τ) is refined with Brent's method.

    When the onset is a long-wave one (the k² coefficient of :func:`long_wave_growth`
    changes sign while the k⁴ term is stabilising, as for the published Table I), the
    longest scanned wavelength goes unstable first: the most unstable wavelength at τ_cr
    is then ``lambda_max`` (``at_boundary`` True) and τ_cr depends on ``lambda_max`` only
    through O(k²) terms. Pass ``lambda_max`` = the radial box size L_x to obtain the onset
    for a shearing box that fits wavelengths up to L_x only.

    Parameters
    ----------
    table : sequence of Coefficients
        Rows of one Ω_z/Ω block.
    isothermal, zeta_equals_nu : bool, optional
        See :func:`stability_matrix`.
    lambda_min, lambda_max : float, optional
        Wavelength range in r over which the growth is maximised.
    n_tau : int, optional
        Number of uniformly spaced τ samples used to bracket the crossing.
    n_grid : int, optional
        λ grid size passed to :func:`most_unstable`.
    smooth : bool, optional
        Interpolate the table smoothly in τ (:func:`smooth_interpolator`) instead of
        linearly (:func:`interpolate`, the default).

    Returns
    -------
    dict
        ``tau`` (τ_cr, NaN if no upward crossing in the table range), ``beta`` (β at τ_cr,
        interpolated), ``wavelength`` [r], ``k`` [1/r], ``frequency`` [Ω] and
        ``growth_rate`` [Ω] of the most unstable mode at τ_cr (NaN without crossing),
        ``at_boundary`` (that mode lies at an end of the λ range; None without crossing),
        ``status``: ``"crossing"``, ``"stable"`` (stable over the whole range),
        ``"unstable"`` (unstable over the whole range) or ``"restabilises"`` (unstable at
        the low-τ end and stable later, with no upward crossing; ``tau`` is then NaN).
        ``crossings`` lists every sign change as ``(tau, direction)``, direction +1 for
        stable → unstable and −1 for the reverse.
    """
    rows = sorted(table, key=_tau)
    if len(rows) < 2:
        raise ValueError("critical_tau needs at least two table rows")
    lo, hi = rows[0].tau, rows[-1].tau
    taus = np.unique(np.concatenate([np.linspace(lo, hi, n_tau), [r.tau for r in rows]]))
    coefficients_at = smooth_interpolator(rows) if smooth else lambda t: interpolate(rows, t)

    def fmax(t: float) -> float:
        return most_unstable(
            coefficients_at(t), isothermal, zeta_equals_nu, lambda_min, lambda_max, n_grid
        )["growth_rate"]

    g = np.array([fmax(t) for t in taus])
    crossings: list[tuple[float, int]] = []
    for j in range(len(taus) - 1):
        g0, g1 = g[j], g[j + 1]
        if (g0 <= 0.0 < g1) or (g0 > 0.0 >= g1):
            if g1 == 0.0 or g0 == 0.0:
                t0 = float(taus[j + 1] if g1 == 0.0 else taus[j])
            else:
                t0 = float(brentq(fmax, taus[j], taus[j + 1], xtol=1e-10, rtol=1e-12))
            crossings.append((t0, 1 if g1 > 0.0 else -1))
    up = [t for t, d in crossings if d > 0]
    nan = float("nan")
    result: dict[str, Any] = {
        "tau": nan,
        "beta": nan,
        "wavelength": nan,
        "k": nan,
        "frequency": nan,
        "growth_rate": nan,
        "at_boundary": None,
        "crossings": crossings,
    }
    if up:
        t_cr = up[0]
        c = coefficients_at(t_cr)
        mu = most_unstable(c, isothermal, zeta_equals_nu, lambda_min, lambda_max, n_grid)
        result.update(
            tau=t_cr,
            beta=c.beta,
            wavelength=mu["wavelength"],
            k=mu["k"],
            frequency=mu["frequency"],
            growth_rate=mu["growth_rate"],
            at_boundary=mu["at_boundary"],
            status="crossing",
        )
    elif np.all(g <= 0.0):
        result["status"] = "stable"
    elif np.all(g > 0.0):
        result["status"] = "unstable"
    else:
        result["status"] = "restabilises"
    return result
