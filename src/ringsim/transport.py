"""Zone-resolved profiles and transport-coefficient fits (docs §5.1-5.4).

Pure numpy functions; units are r (particle radius) and Omega = 1 throughout, and
"simulation quantities" are used (sigma replaced by tau), so pressures and heat fluxes
are per unit area in units of tau (r Omega)^2 and tau (r Omega)^3, and the transport
coefficients are kinematic [r^2 Omega].

Inputs are the raw sums a run records per collection interval and radial zone
(``loc[..., zone, LOC_*]``, ``coll[..., zone, COLL_*]``, ``samples[...]``; see
:mod:`ringsim.measure`).

Zone normalisation
------------------
The box of area ``lx * ly`` is cut into ``n_zones`` radial zones of equal area
``A_z = lx * ly / n_zones``.  The box nonlocal pressure is
``P_nl = (tau / (N dt)) sum_impacts R_a dv_b`` (docs §3).  The same flux density
restricted to a zone is the zone's impact sum divided by the zone area instead of the
box area, i.e. ``P_nl,zone = (tau * n_zones / (N dt)) sum_zone R_a dv_b``, so that the
*mean over zones* reproduces the box value exactly (and likewise for Gamma_sim and
q_nl).  The zone optical depth is ``sum pi r_i^2 / (A_z * samples)`` and its mean over
zones is the box tau.  The zone temperature uses the zone's own mean velocity; the mean
over zones of ``tau_z (T_z + |u_z - u_box|^2 / 3)`` equals the box ``tau T``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ringsim.kernels.frame import COLL_ELOSS, COLL_IMPACTS, COLL_PNL, COLL_QNL
from ringsim.kernels.sampling import LOC_AREA, LOC_C, LOC_COUNT
from ringsim.measure import moments

__all__ = [
    "zone_profiles",
    "time_averaged_profiles",
    "periodic_derivative",
    "lowpass_profile",
    "linear_fit",
    "steady_pressure_relation",
    "fit_bulk_viscosity",
    "fit_heat_conductivity",
    "energy_balance",
    "fit_temperature_derivatives",
    "relaxation_samples",
    "density_derivatives",
]


# ---------------------------------------------------------------------------------
# profiles
# ---------------------------------------------------------------------------------
def zone_profiles(
    loc: np.ndarray,
    coll: np.ndarray,
    samples: np.ndarray | float,
    n: int,
    lx: float,
    ly: float,
    duration: np.ndarray | float,
    tau_box: float | None = None,
) -> dict[str, np.ndarray]:
    """Zone-resolved quantities from raw zone sums.

    Parameters
    ----------
    loc : ndarray, shape (..., n_zones, N_LOC)
        Local sums (frame-end particle samples) of one set of intervals per leading
        index (e.g. one interval, or a block of intervals summed).
    coll : ndarray, shape (..., n_zones, N_COLL)
        Impact sums of the same intervals.
    samples : int or ndarray, shape (...)
        Number of frame-end samples in each set of intervals.
    n : int
        Number of particles in the box.
    lx, ly : float
        Box size [r].
    duration : float or ndarray, shape (...)
        Length of each set of intervals [1/Omega].
    tau_box : float, optional
        Optical depth of the box (``Simulation.tau``); default ``n pi / (lx ly)``
        (identical particles of radius 1).

    Returns
    -------
    dict of ndarrays, shape (..., n_zones):

    - ``tau`` zone optical depth [1]
    - ``T`` kinetic temperature about the zone's own mean velocity [(r Omega)^2]
    - ``p_local`` = tau_z T_z, ``p_nonlocal``, ``p`` [(r Omega)^2]
    - ``pxy_local`` = tau_z <c_x c_y>, ``pxy_nonlocal``, ``pxy`` [(r Omega)^2]
    - ``nu_local``, ``nu_nonlocal``, ``nu`` = (2/3) P_xy / tau_z [r^2 Omega]
      (the steady-state definition, with the unperturbed shear 3/2 Omega)
    - ``du_x``, ``du_y`` mean radial velocity and mean azimuthal velocity relative to
      the Keplerian shear (u_y + 1.5 Omega x) [r Omega]
    - ``du_z`` mean vertical velocity [r Omega]
    - ``q_local`` = (tau_z / 2) <|c|^2 c_x> (central), ``q_nonlocal`` (also in the frame
      of the zone's mean flow), ``q`` radial heat flux [(r Omega)^3]
    - ``gamma`` collisional dissipation rate per unit area [r^2 Omega^3]
    - ``impact_rate`` impacts per unit time and per particle of the box average,
      zone-normalised like gamma [Omega]
    - ``count`` mean number of particles in the zone [1]
    """
    loc = np.asarray(loc, dtype=float)
    coll = np.asarray(coll, dtype=float)
    n_zones = loc.shape[-2]
    samples = np.asarray(samples, dtype=float)[..., None]
    duration = np.asarray(duration, dtype=float)[..., None]
    zone_area = lx * ly / n_zones
    count = loc[..., LOC_COUNT]
    tau_z = loc[..., LOC_AREA] / (zone_area * samples)
    mom = moments(loc)
    cc = mom["cc"]
    T = np.trace(cc, axis1=-2, axis2=-1) / 3.0
    mean_c = loc[..., LOC_C : LOC_C + 3] / count[..., None]
    if tau_box is None:
        tau_box = n * math.pi / (lx * ly)  # identical particles r = 1
    # tau_box / (N dt) per unit box area, times n_zones for the zone area
    norm = tau_box * n_zones / (n * duration)
    pnl = coll[..., COLL_PNL : COLL_PNL + 9].reshape(coll.shape[:-1] + (3, 3)) * norm[..., None]
    p_local = tau_z * T
    p_nonlocal = np.trace(pnl, axis1=-2, axis2=-1) / 3.0
    pxy_local = tau_z * cc[..., 0, 1]
    pxy_nonlocal = pnl[..., 0, 1]
    q_local = 0.5 * tau_z * mom["q"]
    # The impact kernel books the energy an impact hands across R as dp_2 . c_cm with the
    # centre-of-mass velocity taken relative to the Keplerian shear.  The heat flux is
    # the energy flux in the frame of the zone's own mean flow, the frame of the central
    # local flux and of the viscous gain P_xy (3/2 Omega - d_x du_y): the two differ by the
    # work flux sum_b P^nl_xb du_b of the collisional stress on the mean-flow perturbation.
    # In a non-uniform layer du_y is geostrophic (2 Omega tau du_y = d_x P_xx), so that
    # term is proportional to d_x T and left in it would bias kappa low wherever the
    # nonlocal stress dominates.
    q_nonlocal = coll[..., COLL_QNL] * norm - np.einsum("...b,...b->...", pnl[..., 0, :], mean_c)
    return {
        "tau": tau_z,
        "T": T,
        "p_local": p_local,
        "p_nonlocal": p_nonlocal,
        "p": p_local + p_nonlocal,
        "pxy_local": pxy_local,
        "pxy_nonlocal": pxy_nonlocal,
        "pxy": pxy_local + pxy_nonlocal,
        "nu_local": (2.0 / 3.0) * pxy_local / tau_z,
        "nu_nonlocal": (2.0 / 3.0) * pxy_nonlocal / tau_z,
        "nu": (2.0 / 3.0) * (pxy_local + pxy_nonlocal) / tau_z,
        "du_x": mean_c[..., 0],
        "du_y": mean_c[..., 1],
        "du_z": mean_c[..., 2],
        "q_local": q_local,
        "q_nonlocal": q_nonlocal,
        "q": q_local + q_nonlocal,
        "gamma": coll[..., COLL_ELOSS] * norm,
        "impact_rate": 2.0 * coll[..., COLL_IMPACTS] * n_zones / (n * duration),
        "count": count / samples,
    }


def time_averaged_profiles(
    loc: np.ndarray,
    coll: np.ndarray,
    samples: np.ndarray,
    n: int,
    lx: float,
    ly: float,
    interval_length: float,
    start: int = 0,
    stop: int | None = None,
    block_intervals: int | None = None,
    tau_box: float | None = None,
) -> dict[str, np.ndarray]:
    """Zone profiles of intervals ``start:stop`` summed (ratios of sums).

    Parameters
    ----------
    loc, coll : ndarray, shape (n_intervals, n_zones, N_LOC / N_COLL)
    samples : ndarray, shape (n_intervals,)
    n, lx, ly : see :func:`zone_profiles`
    interval_length : float
        Length of one collection interval [1/Omega].
    start, stop : int
        Interval range (e.g. skip the relaxation).
    block_intervals : int, optional
        If given, profiles of consecutive blocks of this many intervals are returned
        instead (shape (n_blocks, n_zones); an incomplete last block is dropped).
    tau_box : float, optional
        See :func:`zone_profiles`.

    Returns
    -------
    dict of ndarrays, shape (n_zones,) or (n_blocks, n_zones); see :func:`zone_profiles`.
    """
    loc = np.asarray(loc)[start:stop]
    coll = np.asarray(coll)[start:stop]
    samples = np.asarray(samples)[start:stop]
    if loc.shape[0] == 0:
        raise ValueError("no intervals in the requested range")
    if block_intervals is None:
        return zone_profiles(
            loc.sum(axis=0),
            coll.sum(axis=0),
            samples.sum(),
            n,
            lx,
            ly,
            loc.shape[0] * interval_length,
            tau_box,
        )
    nb = loc.shape[0] // block_intervals
    if nb < 1:
        raise ValueError(f"fewer than {block_intervals} intervals for one block")
    k = nb * block_intervals

    def blocks(a):
        return a[:k].reshape((nb, block_intervals) + a.shape[1:]).sum(axis=1)

    return zone_profiles(
        blocks(loc),
        blocks(coll),
        blocks(samples),
        n,
        lx,
        ly,
        block_intervals * interval_length,
        tau_box,
    )


def lowpass_profile(f: np.ndarray, modes: int) -> np.ndarray:
    """Keep only the radial harmonics |m| <= ``modes`` of a periodic zone profile.

    Parameters
    ----------
    f : ndarray, shape (..., n_zones)
    modes : int
        Highest harmonic kept (0 keeps only the mean).

    Returns
    -------
    ndarray, same shape, real.
    """
    spec = np.fft.rfft(np.asarray(f, dtype=float), axis=-1)
    spec[..., modes + 1 :] = 0.0
    return np.fft.irfft(spec, n=f.shape[-1], axis=-1)


def periodic_derivative(f: np.ndarray, dx: float) -> np.ndarray:
    """Centred finite difference along the last (zone) axis of a periodic profile.

    Parameters
    ----------
    f : ndarray, shape (..., n_zones)
    dx : float
        Zone width [r].

    Returns
    -------
    ndarray, same shape: (f[i+1] - f[i-1]) / (2 dx), indices modulo n_zones.
    """
    f = np.asarray(f, dtype=float)
    return (np.roll(f, -1, axis=-1) - np.roll(f, 1, axis=-1)) / (2.0 * dx)


# ---------------------------------------------------------------------------------
# fitting helpers
# ---------------------------------------------------------------------------------
def linear_fit(
    x: np.ndarray, y: np.ndarray, intercept: bool = True, groups: np.ndarray | None = None
) -> dict[str, float]:
    """Ordinary least-squares fit y = a + b x (or y = b x).

    Parameters
    ----------
    x, y : array_like, same shape (flattened)
    intercept : bool
        Fit the offset ``a`` too (otherwise a = 0).
    groups : array_like of int, optional
        Group label per point (e.g. the kick cycle or the run).  With at least three
        groups the standard errors are delete-one-group jackknife errors, which allow
        for correlations between points of a group; otherwise the usual OLS errors
        from the residual scatter (which assume independent points).

    Returns
    -------
    dict with ``slope``, ``slope_err``, ``intercept``, ``intercept_err``, ``n``
    (points used) and ``error_method`` ("ols" or "jackknife").
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    ok = np.isfinite(x) & np.isfinite(y)
    g = None if groups is None else np.asarray(groups).ravel()[ok]
    x, y = x[ok], y[ok]
    npar = 2 if intercept else 1
    if x.size <= npar:
        raise ValueError(f"need more than {npar} points for the fit, got {x.size}")

    def solve(xx, yy):
        if intercept:
            xm, ym = xx.mean(), yy.mean()
            sxx = np.sum((xx - xm) ** 2)
            b = np.sum((xx - xm) * (yy - ym)) / sxx
            return ym - b * xm, b
        return 0.0, np.sum(xx * yy) / np.sum(xx * xx)

    a, b = solve(x, y)
    labels = None if g is None else np.unique(g)
    if labels is not None and labels.size >= 3:
        est = np.array([solve(x[g != lab], y[g != lab]) for lab in labels])
        m = labels.size
        var = (m - 1) / m * np.sum((est - est.mean(axis=0)) ** 2, axis=0)
        a_err, b_err = np.sqrt(var)
        method = "jackknife"
    else:
        res = y - a - b * x
        s2 = np.sum(res**2) / (x.size - npar)
        if intercept:
            sxx = np.sum((x - x.mean()) ** 2)
            b_err = math.sqrt(s2 / sxx)
            a_err = math.sqrt(s2 * (1.0 / x.size + x.mean() ** 2 / sxx))
        else:
            b_err = math.sqrt(s2 / np.sum(x * x))
            a_err = 0.0
        method = "ols"
    if not intercept:
        a_err = 0.0
    return {
        "slope": float(b),
        "slope_err": float(b_err),
        "intercept": float(a),
        "intercept_err": float(a_err),
        "n": int(x.size),
        "error_method": method,
    }


# ---------------------------------------------------------------------------------
# bulk viscosity (docs §5.2)
# ---------------------------------------------------------------------------------
def _quadratic_interpolator(xg: np.ndarray, yg: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """Piecewise quadratic (Lagrange through the three nearest grid points)."""
    order = np.argsort(xg)
    xg = np.asarray(xg, dtype=float)[order]
    yg = np.asarray(yg, dtype=float)[order]
    m = xg.size
    if m < 2:
        raise ValueError("need at least two tabulated points")

    def f(x):
        x = np.asarray(x, dtype=float)
        if m == 2:
            return yg[0] + (yg[1] - yg[0]) * (x - xg[0]) / (xg[1] - xg[0])
        # centre index of the 3-point stencil: nearest grid point, kept off the ends
        k = np.clip(np.searchsorted(xg, x), 1, m - 1)
        nearest = np.where(np.abs(x - xg[k - 1]) < np.abs(x - xg[k]), k - 1, k)
        c = np.clip(nearest, 1, m - 2)
        x0, x1, x2 = xg[c - 1], xg[c], xg[c + 1]
        y0, y1, y2 = yg[c - 1], yg[c], yg[c + 1]
        l0 = (x - x1) * (x - x2) / ((x0 - x1) * (x0 - x2))
        l1 = (x - x0) * (x - x2) / ((x1 - x0) * (x1 - x2))
        l2 = (x - x0) * (x - x1) / ((x2 - x0) * (x2 - x1))
        return y0 * l0 + y1 * l1 + y2 * l2

    return f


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
            f = _quadratic_interpolator(np.log(taus), np.log(values))
            return lambda t: np.exp(f(np.log(np.asarray(t, dtype=float))))
        return _quadratic_interpolator(taus, values)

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
    dict with ``zeta``, ``zeta_local``, ``zeta_nonlocal`` and their ``_err``
    [r^2 Omega], the offsets ``offset_local``/``offset_nonlocal`` [(r Omega)^2],
    ``n_points``, ``error_method``, and the arrays ``compression`` (Delta [Omega]),
    ``dp_local``, ``dp_nonlocal`` (p - p_c) used in the fit.
    """
    tau = np.asarray(tau, dtype=float)
    du_x = np.asarray(du_x, dtype=float)
    if smooth_modes is not None:
        du_x = lowpass_profile(du_x, smooth_modes)
    delta = periodic_derivative(du_x, dx)
    dp_l = np.asarray(p_local) - p_c_local(tau)
    dp_nl = np.asarray(p_nonlocal) - p_c_nonlocal(tau)
    xfit = -tau * delta
    if groups is not None:
        groups = np.asarray(groups)
        if groups.ndim == 1 and tau.ndim == 2:
            groups = groups[:, None]
        groups = np.broadcast_to(groups, tau.shape)
    out: dict[str, float | np.ndarray] = {}
    for name, y in (("", dp_l + dp_nl), ("_local", dp_l), ("_nonlocal", dp_nl)):
        fit = linear_fit(xfit, y, intercept=intercept, groups=groups)
        out[f"zeta{name}"] = fit["slope"]
        out[f"zeta{name}_err"] = fit["slope_err"]
        if name:
            out[f"offset{name}"] = fit["intercept"]
        out["n_points"] = fit["n"]
        out["error_method"] = fit["error_method"]
    out["compression"] = delta
    out["dp_local"] = dp_l
    out["dp_nonlocal"] = dp_nl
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
    [r^2 Omega], ``error_method``, and arrays ``dTdx`` [r Omega^2], ``tau``, ``T``,
    ``q_local``, ``q_nonlocal`` (mean profiles).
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
    the raw slopes ``dp_dT``, ``dnu_dT``, ``dcooling_dT`` and ``n_points``.
    """
    T = np.asarray(T, dtype=float)
    dT = T - T_st
    rel = np.abs(dT) / T_st
    sel = (rel > lower) & (rel < upper) & np.isfinite(dT)
    if eligible is not None:
        sel &= np.asarray(eligible, dtype=bool)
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
        "n_points": fp["n"],
        "error_method": fp["error_method"],
    }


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
def _log_derivative_weights(lx: np.ndarray, method: str) -> np.ndarray:
    """Weights W (m, m) with d ln y / d ln x at grid point k = sum_j W[k, j] ln y_j."""
    m = lx.size
    w = np.zeros((m, m))
    if m < 2:
        raise ValueError("need at least two tau values for density derivatives")
    if method not in ("quadratic", "centred"):
        raise ValueError(f"unknown method {method!r}; use 'quadratic' or 'centred'")
    if m == 2 or method == "centred":
        for k in range(m):
            i, j = max(k - 1, 0), min(k + 1, m - 1)  # one-sided at the ends
            w[k, i] -= 1.0 / (lx[j] - lx[i])
            w[k, j] += 1.0 / (lx[j] - lx[i])
        return w
    for k in range(m):
        c = min(max(k, 1), m - 2)
        s = [c - 1, c, c + 1]
        x = lx[k]
        for a in range(3):
            others = [s[b] for b in range(3) if b != a]
            xa = lx[s[a]]
            denom = (xa - lx[others[0]]) * (xa - lx[others[1]])
            # derivative of the Lagrange basis polynomial at x
            w[k, s[a]] += ((x - lx[others[0]]) + (x - lx[others[1]])) / denom
    return w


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
    w = _log_derivative_weights(np.log(tau), method)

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
