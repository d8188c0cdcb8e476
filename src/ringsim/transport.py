"""The transport-coefficient fits of docs §5.1-5.4, on top of the reduction and fitting.

Bulk viscosity (compression against the steady pressure relation), heat conductivity
(heat flux against the temperature gradient), the temperature derivatives (pressure,
viscosity and cooling against scaled temperatures) and the density derivatives of the
steady tau grid. The zone profiles they fit come from :mod:`ringsim.reduce`, the linear
fits, jackknife errors, interpolation and log-derivatives from :mod:`ringsim.fitting`.

Units are r (particle radius) and Omega = 1 throughout, and "simulation quantities" are
used (sigma replaced by tau), so pressures and heat fluxes are per unit area in units of
tau (r Omega)^2 and tau (r Omega)^3, and the transport coefficients are kinematic
[r^2 Omega].
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ringsim.fitting import linear_fit, log_derivative_weights, quadratic_interpolator
from ringsim.reduce import lowpass_profile, periodic_derivative

__all__ = [
    "DEFAULT_ZETA_VARIANT",
    "ZETA_VARIANTS",
    "zeta_variables",
    "offset_variables",
    "steady_pressure_relation",
    "bulk_compression",
    "fit_pressure_response",
    "fit_bulk_viscosity",
    "fit_heat_conductivity",
    "energy_balance",
    "fit_temperature_derivatives",
    "relaxation_samples",
    "density_derivatives",
]


# ---------------------------------------------------------------------------------
# bulk viscosity (docs §5.2)
# ---------------------------------------------------------------------------------
#: the two bulk-viscosity fits of ``ringsim bulk``: the product estimate (``smoothed``:
#: the compression low-passed to the kicked harmonic) and the ``plain`` zone-by-zone fit,
#: which zone noise in the compression dilutes in small boxes
ZETA_VARIANTS: dict[str, str] = {
    "smoothed": "fit with the compression low-passed to the fundamental mode (zone noise "
    "dilutes the plain fit in small boxes)",
    "plain": "plain fit of p - p_c = -tau zeta Delta over all zones and intervals",
}
#: the variant the products use unless told otherwise (the workflow: config analysis.zeta_variant)
DEFAULT_ZETA_VARIANT = "smoothed"


def zeta_variables(variables, variant: str = DEFAULT_ZETA_VARIANT) -> dict[str, str]:
    """Names of the total/local/nonlocal bulk viscosity of ``variant`` in a bulk dataset.

    ``variables`` is the dataset (or its variable names). The product estimate carries
    the plain name: ``zeta``, ``zeta_local``, ``zeta_nonlocal`` are the smoothed fit and
    ``zeta*_plain`` the plain one. Files written before that naming (``zeta`` the plain
    fit, ``zeta*_smoothed`` the smoothed one; no ``zeta_plain``) are read by their own
    names, so products rebuilt from old results are unchanged.
    """
    if variant not in ZETA_VARIANTS:
        raise ValueError(f"unknown zeta variant {variant!r}; use one of {sorted(ZETA_VARIANTS)}")
    names = set(variables)
    legacy = "zeta_smoothed" in names and "zeta_plain" not in names
    if variant == "smoothed":
        suffix = "_smoothed" if legacy else ""
    else:
        suffix = "" if legacy else "_plain"
    return {
        c: f"zeta{'' if c == 'total' else '_' + c}{suffix}" for c in ("total", "local", "nonlocal")
    }


def offset_variables(variant: str = DEFAULT_ZETA_VARIANT) -> dict[str, str]:
    """Names of the local/nonlocal fitted constants of the bulk-viscosity fit ``variant``.

    The intercepts of p - p_c = offset - tau zeta Delta: ``offset_local``,
    ``offset_nonlocal`` of the plain fit (in every bulk run file) and
    ``offset_local_smoothed``, ``offset_nonlocal_smoothed`` of the smoothed one (in the
    fit files of ``ringsim bulk-fit`` and in the run files of this version).
    """
    if variant not in ZETA_VARIANTS:
        raise ValueError(f"unknown zeta variant {variant!r}; use one of {sorted(ZETA_VARIANTS)}")
    suffix = "_smoothed" if variant == "smoothed" else ""
    return {c: f"offset_{c}{suffix}" for c in ("local", "nonlocal")}


def steady_pressure_relation(
    taus: np.ndarray, p_local: np.ndarray, p_nonlocal: np.ndarray, log: bool = True
) -> tuple[Callable[[np.ndarray], np.ndarray], Callable[[np.ndarray], np.ndarray]]:
    """Equilibrium pressures p_c,local(tau), p_c,nonlocal(tau) from steady-state runs.

    Second-degree (quadratic) interpolation between the tabulated optical depths, as
    in the paper (Sect. 3.2.2): each query uses the quadratic through the three grid
    points nearest to it (linear with only two points; extrapolates at the ends).

    Parameters
    ----------
    taus : array_like, shape (m,)
        Optical depths of the steady-state runs (m >= 2, distinct).
    p_local, p_nonlocal : array_like, shape (m,)
        Their steady-state local and nonlocal pressures [(r Omega)^2].
    log : bool
        Interpolate ln p as a quadratic in ln tau (default; exact for power laws,
        which p(tau) nearly is) instead of p in tau.  Falls back to the linear variables
        for a relation with non-positive values.

    Returns
    -------
    (p_c_local, p_c_nonlocal) : callables tau -> pressure [(r Omega)^2]
    """
    taus = np.asarray(taus, dtype=float)
    if np.unique(taus).size != taus.size:
        raise ValueError("tabulated optical depths must be distinct")

    def relation(values):
        values = np.asarray(values, dtype=float)
        if log and np.all(values > 0) and np.all(taus > 0):
            f = quadratic_interpolator(np.log(taus), np.log(values))
            return lambda t: np.exp(f(np.log(np.asarray(t, dtype=float))))
        return quadratic_interpolator(taus, values)

    return relation(p_local), relation(p_nonlocal)


def fit_bulk_viscosity(
    tau: np.ndarray,
    p_local: np.ndarray,
    p_nonlocal: np.ndarray,
    du_x: np.ndarray,
    dx: float,
    p_c_local: Callable[[np.ndarray], np.ndarray],
    p_c_nonlocal: Callable[[np.ndarray], np.ndarray],
    intercept: bool = True,
    groups: np.ndarray | None = None,
    smooth_modes: int | None = None,
) -> dict[str, float | np.ndarray]:
    """Kinematic bulk viscosity from p - p_c(tau) = -tau zeta Delta (docs §5.2).

    Parameters
    ----------
    tau, p_local, p_nonlocal, du_x : ndarray, shape (n_intervals, n_zones)
        Zone optical depth [1], local and nonlocal pressure [(r Omega)^2] and mean
        radial velocity [r Omega] per collection interval (relaxation already removed).
    dx : float
        Zone width L_x / n_zones [r].
    p_c_local, p_c_nonlocal : callable
        Steady-state pressure at the zone's instantaneous tau, e.g. from
        :func:`steady_pressure_relation`.
    intercept : bool
        Allow a constant offset of p - p_c (absorbs a small heating of the perturbed
        system); the slope is unaffected by a uniform offset.
    groups : ndarray of int, shape (n_intervals,) or (n_intervals, n_zones), optional
        Group labels for jackknife errors (e.g. the kick cycle of each interval); see
        :func:`linear_fit`.  Without, errors are OLS errors, which ignore the
        correlations between neighbouring zones and intervals (too small).
    smooth_modes : int, optional
        Low-pass du_x to the harmonics |m| <= smooth_modes before differencing
        (:func:`lowpass_profile`).  Default None: plain centred differences (docs §5.2).
        Noise in the zone means of du_x enters the regressor, and a least-squares
        slope is then biased low by var(signal) / (var(signal) + var(noise))
        ("regression dilution"): with ~15 particles per zone (N = 300) zeta came out
        ~2.5 times too small, which low-passing to the kicked harmonic removes; with
        hundreds of particles per zone the bias is small.

    Returns
    -------
    dict with the fit of :func:`fit_pressure_response` (``zeta``, ``zeta_local``,
    ``zeta_nonlocal`` and their ``_err`` [r^2 Omega], the offsets
    ``offset_local``/``offset_nonlocal`` [(r Omega)^2], ``n_points``, ``error_method``)
    and the arrays ``compression`` (Delta [Omega]),
    ``dp_local``, ``dp_nonlocal`` (p - p_c) used in the fit.
    """
    tau = np.asarray(tau, dtype=float)
    delta = bulk_compression(du_x, dx, smooth_modes)
    dp_l = np.asarray(p_local) - p_c_local(tau)
    dp_nl = np.asarray(p_nonlocal) - p_c_nonlocal(tau)
    out = fit_pressure_response(tau, delta, dp_l, dp_nl, intercept=intercept, groups=groups)
    out["compression"] = delta
    out["dp_local"] = dp_l
    out["dp_nonlocal"] = dp_nl
    return out


def bulk_compression(du_x: np.ndarray, dx: float, smooth_modes: int | None = None) -> np.ndarray:
    """Compression Delta = d_x du_x [Omega] of zone mean radial velocities (docs §5.2).

    Periodic centred differences along the last (zone) axis of ``du_x`` [r Omega], zone
    width ``dx`` [r]; with ``smooth_modes``, of du_x low-passed to the harmonics
    |m| <= smooth_modes (:func:`ringsim.reduce.lowpass_profile`). Rows are independent.
    """
    du_x = np.asarray(du_x, dtype=float)
    if smooth_modes is not None:
        du_x = lowpass_profile(du_x, smooth_modes)
    return periodic_derivative(du_x, dx)


def fit_pressure_response(
    tau: np.ndarray,
    compression: np.ndarray,
    dp_local: np.ndarray,
    dp_nonlocal: np.ndarray,
    intercept: bool = True,
    groups: np.ndarray | None = None,
) -> dict[str, float]:
    """The least-squares lines p - p_c = offset - tau zeta Delta of the bulk viscosity.

    :func:`ringsim.fitting.linear_fit` of ``dp_local + dp_nonlocal``, ``dp_local`` and
    ``dp_nonlocal`` (p - p_c(tau) [(r Omega)^2]) against the regressor ``-tau *
    compression`` (Delta [Omega]), all of one shape (n_intervals, n_zones); non-finite
    points are left out. ``intercept`` and ``groups`` as in
    :func:`fit_bulk_viscosity` (which fits through this).

    Returns
    -------
    dict with ``zeta``, ``zeta_local``, ``zeta_nonlocal`` and their ``_err``
    [r^2 Omega] (the slopes), ``offset_local``, ``offset_nonlocal`` [(r Omega)^2] (the
    intercepts), ``n_points`` and ``error_method``.
    """
    tau = np.asarray(tau, dtype=float)
    xfit = -tau * np.asarray(compression, dtype=float)
    dp_l = np.asarray(dp_local, dtype=float)
    dp_nl = np.asarray(dp_nonlocal, dtype=float)
    if groups is not None:
        groups = np.asarray(groups)
        if groups.ndim == 1 and tau.ndim == 2:
            groups = groups[:, None]
        groups = np.broadcast_to(groups, tau.shape)
    out: dict[str, float] = {}
    for name, y in (("", dp_l + dp_nl), ("_local", dp_l), ("_nonlocal", dp_nl)):
        fit = linear_fit(xfit, y, intercept=intercept, groups=groups)
        out[f"zeta{name}"] = fit["slope"]
        out[f"zeta{name}_err"] = fit["slope_err"]
        if name:
            out[f"offset{name}"] = fit["intercept"]
        out["n_points"] = fit["n"]
        out["error_method"] = fit["error_method"]
    return out


# ---------------------------------------------------------------------------------
# heat conductivity (docs §5.3)
# ---------------------------------------------------------------------------------
def energy_balance(
    tau: np.ndarray,
    T: np.ndarray,
    du_y: np.ndarray,
    pxy: np.ndarray,
    gamma: np.ndarray,
    kappa: float,
    dx: float,
    q: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Per-zone energy balance tau nu [-(3/2) Omega + d_x du_y]^2 + d_x(tau kappa d_x T) - Gamma.

    The viscous gain is evaluated as the work of the measured shear stress on the
    actual shear, ``G = P_xy (3/2 - d_x du_y)``, which equals
    ``tau nu [-(3/2) + d_x du_y]^2`` for ``nu = P_xy / (tau (3/2 - d_x du_y))`` (docs §5.3,
    paper Eq. 27).

    Parameters
    ----------
    tau, T, du_y, pxy, gamma : ndarray, shape (n_zones,)
        Time-averaged zone optical depth, temperature [(r Omega)^2], mean azimuthal
        velocity relative to the Keplerian shear [r Omega], total P_xy [(r Omega)^2]
        and dissipation rate [r^2 Omega^3].
    kappa : float
        Kinematic heat conductivity [r^2 Omega].
    dx : float
        Zone width [r].
    q : ndarray, shape (n_zones,), optional
        Measured total radial heat flux; adds ``heat_direct`` = -d_x q and
        ``residual_direct``.

    Returns
    -------
    dict of ndarrays (n_zones,) [r^2 Omega^3]: ``gain``, ``heat`` = d_x(tau kappa d_x T),
    ``gamma``, ``residual`` = gain + heat - gamma (and the direct versions).
    """
    shear = 1.5 - periodic_derivative(du_y, dx)
    gain = np.asarray(pxy) * shear
    heat = periodic_derivative(np.asarray(tau) * kappa * periodic_derivative(T, dx), dx)
    out = {"gain": gain, "heat": heat, "gamma": np.asarray(gamma), "residual": gain + heat - gamma}
    if q is not None:
        out["heat_direct"] = -periodic_derivative(q, dx)
        out["residual_direct"] = gain + out["heat_direct"] - gamma
    return out


def fit_heat_conductivity(
    tau: np.ndarray,
    T: np.ndarray,
    q_local: np.ndarray,
    q_nonlocal: np.ndarray,
    dx: float,
    intercept: bool = True,
    du_y: np.ndarray | None = None,
    pxy: np.ndarray | None = None,
    gamma: np.ndarray | None = None,
) -> dict[str, float | np.ndarray]:
    """Kinematic heat conductivity from q = -kappa tau d_x T (docs §5.3).

    Parameters
    ----------
    tau, T, q_local, q_nonlocal : ndarray, shape (n_zones,) or (n_blocks, n_zones)
        Time-averaged zone optical depth [1], temperature [(r Omega)^2] and local and
        nonlocal radial heat flux [(r Omega)^3].  With 2-D input (profiles of
        consecutive, equally long time blocks) kappa is fitted to the block-mean
        profiles and its error is the standard error of the per-block fits (at least
        two blocks); with 1-D input the error is the OLS error over the zones.
    dx : float
        Zone width [r].
    intercept : bool
        Allow a uniform flux offset in the fit.
    du_y, pxy, gamma : ndarray, same shape as ``T``, optional
        If all given, the per-zone energy balance (:func:`energy_balance`) of the
        mean profiles with the fitted kappa is returned too (``balance_*`` keys).

    Returns
    -------
    dict with ``kappa``, ``kappa_local``, ``kappa_nonlocal`` and their ``_err``
    [r^2 Omega], ``offset_local``, ``offset_nonlocal`` [(r Omega)^3] (the intercepts of
    the fits to the mean profiles: uniform flux offsets), ``error_method``, and arrays
    ``dTdx`` [r Omega^2], ``tau``, ``T``, ``q_local``, ``q_nonlocal`` (mean profiles).
    """
    arrays = [np.asarray(a, dtype=float) for a in (tau, T, q_local, q_nonlocal)]
    blocks = arrays[0].ndim == 2
    mean = [a.mean(axis=0) if blocks else a for a in arrays]
    tau_m, T_m, ql_m, qnl_m = mean
    dTdx = periodic_derivative(T_m, dx)
    out: dict[str, float | np.ndarray] = {}
    for name, qm, qi in (
        ("", ql_m + qnl_m, arrays[2] + arrays[3]),
        ("_local", ql_m, arrays[2]),
        ("_nonlocal", qnl_m, arrays[3]),
    ):
        fit = linear_fit(-tau_m * dTdx, qm, intercept=intercept)
        out[f"kappa{name}"] = fit["slope"]
        if name:
            out[f"offset{name}"] = fit["intercept"]
        if blocks and arrays[0].shape[0] >= 2:
            per = [
                linear_fit(-arrays[0][b] * periodic_derivative(arrays[1][b], dx), qi[b], intercept)[
                    "slope"
                ]
                for b in range(arrays[0].shape[0])
            ]
            out[f"kappa{name}_err"] = float(np.std(per, ddof=1) / math.sqrt(len(per)))
            out["error_method"] = "blocks"
        else:
            out[f"kappa{name}_err"] = fit["slope_err"]
            out["error_method"] = "ols"
    out.update({"dTdx": dTdx, "tau": tau_m, "T": T_m, "q_local": ql_m, "q_nonlocal": qnl_m})
    if du_y is not None and pxy is not None and gamma is not None:
        extra = [np.asarray(a, dtype=float) for a in (du_y, pxy, gamma)]
        du_y_m, pxy_m, gamma_m = (a.mean(axis=0) if blocks else a for a in extra)
        bal = energy_balance(
            tau_m, T_m, du_y_m, pxy_m, gamma_m, float(out["kappa"]), dx, q=ql_m + qnl_m
        )
        out.update({f"balance_{k}": v for k, v in bal.items()})
    return out


# ---------------------------------------------------------------------------------
# temperature derivatives (docs §5.4)
# ---------------------------------------------------------------------------------
def fit_temperature_derivatives(
    T: np.ndarray,
    p: np.ndarray,
    nu: np.ndarray,
    cooling: np.ndarray,
    T_st: float,
    tau: float,
    p_st: float | None = None,
    nu_st: float | None = None,
    lower: float = 0.05,
    upper: float = 0.2,
    groups: np.ndarray | None = None,
    eligible: np.ndarray | None = None,
) -> dict[str, float]:
    """Temperature derivatives from relaxation after a velocity scaling (docs §5.4).

    Linear fits of p, nu and the net cooling ``Gamma_sim - (9/4) Omega^2 tau nu`` against
    ``Delta T = T - T_st``, using only samples with ``lower < |Delta T / T_st| < upper``.

    Parameters
    ----------
    T, p, nu, cooling : ndarray, shape (m,)
        Per short interval after each perturbation: box temperature [(r Omega)^2],
        pressure [(r Omega)^2], shear viscosity [r^2 Omega] and
        ``Gamma_sim - (9/4) tau nu`` [r^2 Omega^3].
    T_st : float
        Steady-state temperature [(r Omega)^2].
    tau : float
        Optical depth of the box.
    p_st, nu_st : float, optional
        Steady-state p and nu for the logarithmic derivatives; default the fitted
        values at Delta T = 0 (intercepts).
    lower, upper : float
        Window on |Delta T| / T_st.
    groups : ndarray of int, shape (m,), optional
        Label per sample (e.g. run and perturbation) for jackknife errors; default OLS.
    eligible : ndarray of bool, shape (m,), optional
        Samples that may enter the fit at all (e.g. :func:`relaxation_samples`); the
        window is applied on top. Default: every sample.

    Returns
    -------
    dict with ``Dp_DT`` = d ln p / d ln T, ``Dnu_DT`` = d ln nu / d ln T,
    ``E_T`` = (2 / (3 Omega)) d(Gamma_sim - (9/4) Omega^2 tau nu)/dT / tau (per unit mass,
    see docs §5.4) [1], their ``_err`` (from the slope errors only), ``p_st``, ``nu_st``,
    the fitted lines (:func:`ringsim.fitting.linear_fit` of the samples of
    :func:`fitted_samples`): the raw slopes ``dp_dT``, ``dnu_dT``, ``dcooling_dT`` and
    the intercepts ``p_intercept``, ``nu_intercept``, ``cooling_intercept`` (the fitted
    values at Delta T = 0), and ``n_points``.
    """
    T = np.asarray(T, dtype=float)
    dT = T - T_st
    sel = fitted_samples(T, T_st, lower, upper, eligible)
    if np.count_nonzero(sel) < 3:
        raise ValueError(f"only {np.count_nonzero(sel)} samples with {lower} < |dT/T_st| < {upper}")
    g = None if groups is None else np.asarray(groups)[sel]
    fp = linear_fit(dT[sel], np.asarray(p, dtype=float)[sel], groups=g)
    fn = linear_fit(dT[sel], np.asarray(nu, dtype=float)[sel], groups=g)
    fc = linear_fit(dT[sel], np.asarray(cooling, dtype=float)[sel], groups=g)
    p_ref = fp["intercept"] if p_st is None else p_st
    nu_ref = fn["intercept"] if nu_st is None else nu_st
    k = 2.0 / 3.0 / tau
    return {
        "Dp_DT": fp["slope"] * T_st / p_ref,
        "Dp_DT_err": fp["slope_err"] * T_st / abs(p_ref),
        "Dnu_DT": fn["slope"] * T_st / nu_ref,
        "Dnu_DT_err": fn["slope_err"] * T_st / abs(nu_ref),
        "E_T": k * fc["slope"],
        "E_T_err": k * fc["slope_err"],
        "p_st": float(p_ref),
        "nu_st": float(nu_ref),
        "dp_dT": fp["slope"],
        "dnu_dT": fn["slope"],
        "dcooling_dT": fc["slope"],
        "p_intercept": fp["intercept"],
        "nu_intercept": fn["intercept"],
        "cooling_intercept": fc["intercept"],
        "n_points": fp["n"],
        "error_method": fp["error_method"],
    }


def fitted_samples(
    T: np.ndarray,
    T_st: float,
    lower: float = 0.05,
    upper: float = 0.2,
    eligible: np.ndarray | None = None,
) -> np.ndarray:
    """The samples that :func:`fit_temperature_derivatives` fits: ``eligible`` ones (default
    all) with ``lower < |T - T_st| / T_st < upper``; a bool array of T's shape."""
    dT = np.asarray(T, dtype=float) - T_st
    rel = np.abs(dT) / T_st
    sel = (rel > lower) & (rel < upper) & np.isfinite(dT)
    if eligible is not None:
        sel &= np.asarray(eligible, dtype=bool)
    return sel


def relaxation_samples(T: np.ndarray, T_st: float, lower: float) -> np.ndarray:
    """Intervals of each relaxation before T first comes within ``lower`` of T_st.

    After a velocity scaling T relaxes back to T_st, and from then on the intervals
    sample the steady state. Its fluctuations are not a response to a temperature
    change: they are nearly isochoric (the velocities fluctuate, the vertical structure
    does not), so p and nu fluctuate with T with slopes dln nu/dln T ~ +1 and
    dln p/dln T ~ 0.5-0.9 (measured in the unperturbed segments of N = 1000 runs). With
    per-interval noise sigma_T/T ~ 0.02-0.03, 3-14 % of those intervals still pass a
    lower window limit of 0.05, and in dense layers, where the relaxation itself lasts
    only a few intervals, they make up about half of the fitted samples and pull
    Dnu_DT and Dp_DT towards the fluctuation slopes. Keeping each relaxation only up
    to its first passage into the steady band removes them.

    Parameters
    ----------
    T : ndarray, shape (..., n_steps)
        Temperature in consecutive intervals after each perturbation (last axis: time).
    T_st : float
        Steady-state temperature.
    lower : float
        Relative half-width of the steady band (the fit window's lower limit).

    Returns
    -------
    ndarray of bool, same shape: True up to (not including) the first interval with
    ``|T / T_st - 1| < lower``.
    """
    inside = np.abs(np.asarray(T, dtype=float) / T_st - 1.0) < lower
    return np.cumsum(inside, axis=-1) == 0


# ---------------------------------------------------------------------------------
# density derivatives (docs §5.1)
# ---------------------------------------------------------------------------------
def density_derivatives(
    tau: np.ndarray,
    p: np.ndarray,
    nu: np.ndarray,
    p_err: np.ndarray,
    nu_err: np.ndarray,
    gamma: np.ndarray | None = None,
    gamma_err: np.ndarray | None = None,
    method: str = "quadratic",
) -> dict[str, np.ndarray]:
    """Logarithmic density derivatives on a tau grid with propagated errors (docs §5.1).

    At each grid point the derivative is that of the quadratic in (ln tau, ln y) through
    the point and its two neighbours (the three end points at the ends;
    ``method="quadratic"``), or the centred difference of ln y (one-sided at the ends;
    ``method="centred"``).  Either is a linear combination sum_j W_j ln y_j, so with
    independent errors the variance is sum_j W_j^2 (err_j / y_j)^2.

    Parameters
    ----------
    tau : array_like, shape (m,)
        Optical depths (m >= 2; sorted internally).
    p, nu : array_like, shape (m,)
        Steady-state pressure [(r Omega)^2] and shear viscosity [r^2 Omega].
    p_err, nu_err : array_like, shape (m,)
        Their standard errors.
    gamma, gamma_err : array_like, shape (m,), optional
        Steady-state dissipation Gamma_sim [r^2 Omega^3] and its error; adds
        ``Dgamma_Dtau`` = d ln Gamma / d ln tau and ``beta_check`` =
        Dgamma_Dtau - (beta + 1), which should vanish since Gamma = (9/4) tau nu.
    method : {"quadratic", "centred"}

    Returns
    -------
    dict of ndarrays (m,) in the order of the sorted ``tau``: ``tau``, ``Dp_Dtau``,
    ``Dp_Dtau_err``, ``beta``, ``beta_err`` (and the gamma keys).
    """
    tau = np.asarray(tau, dtype=float)
    order = np.argsort(tau)
    tau = tau[order]
    w = log_derivative_weights(np.log(tau), method)

    def deriv(y, err):
        y = np.asarray(y, dtype=float)[order]
        rel = np.asarray(err, dtype=float)[order] / y if err is not None else np.zeros_like(y)
        return w @ np.log(y), np.sqrt((w**2) @ (rel**2))

    out = {"tau": tau}
    out["Dp_Dtau"], out["Dp_Dtau_err"] = deriv(p, p_err)
    out["beta"], out["beta_err"] = deriv(nu, nu_err)
    if gamma is not None:
        out["Dgamma_Dtau"], out["Dgamma_Dtau_err"] = deriv(gamma, gamma_err)
        out["beta_check"] = out["Dgamma_Dtau"] - (out["beta"] + 1.0)
        out["beta_check_err"] = np.sqrt(out["Dgamma_Dtau_err"] ** 2 + out["beta_err"] ** 2)
    return out
