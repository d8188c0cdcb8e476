"""The one reduction of raw sums: zone profiles, and box values as their sum over zones.

Inputs are the raw sums a run records per collection interval and radial zone:
``loc[interval, zone, LOC_*]`` (frame-end samples of particle quantities) and
``coll[interval, zone, COLL_*]`` (sums over impacts), plus ``samples[interval]``
(number of frame-end samples in the interval). "Simulation quantities" are reported
(sigma replaced by tau), kinematic coefficients, units r and Omega; pressures and heat
fluxes are per unit area in units of tau (r Omega)^2 and tau (r Omega)^3.

:func:`zone_profiles` reduces the sums of each zone, :func:`box_values` the sums of the
box (the zones summed) through the same code (:func:`_reduce`); the steady-state
measurement (:mod:`ringsim.measure`), the transport fits (:mod:`ringsim.transport`) and
the experiments all take their quantities from here.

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

import numpy as np

from ringsim.kernels.frame import COLL_ELOSS, COLL_IMPACTS, COLL_PNL, COLL_QNL
from ringsim.kernels.sampling import LOC_AREA, LOC_C, LOC_C2C, LOC_CC, LOC_COUNT, LOC_Z, LOC_Z2

__all__ = [
    "block_sums",
    "box_values",
    "dispersion_shape",
    "lowpass_profile",
    "moments",
    "periodic_derivative",
    "time_averaged_profiles",
    "zone_mean_dispersion",
    "zone_profiles",
]


def block_sums(a: np.ndarray, block: int) -> np.ndarray:
    """Sum consecutive groups of ``block`` intervals (drops an incomplete last group)."""
    nb = a.shape[0] // block
    return a[: nb * block].reshape((nb, block) + a.shape[1:]).sum(axis=1)


def moments(loc: np.ndarray) -> dict[str, np.ndarray]:
    """Central velocity moments from local sums summed over zones.

    Parameters
    ----------
    loc : ndarray, shape (..., N_LOC)

    Returns
    -------
    dict with ``cc`` (..., 3, 3) dispersion tensor <c_i c_j> - <c_i><c_j> [(r Omega)^2]
    and ``q`` (...) central third moment <|c'|^2 c'_x> [(r Omega)^3].
    """
    s = loc[..., LOC_COUNT]
    m = loc[..., LOC_C : LOC_C + 3] / s[..., None]
    raw = loc[..., LOC_CC : LOC_CC + 6] / s[..., None]
    idx = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
    cc = np.empty(s.shape + (3, 3))
    for k, (a, b) in enumerate(idx):
        v = raw[..., k] - m[..., a] * m[..., b]
        cc[..., a, b] = v
        cc[..., b, a] = v
    # <|c - m|^2 (c_x - m_x)> from raw moments
    c2cx = loc[..., LOC_C2C] / s
    tr_raw = raw[..., 0] + raw[..., 1] + raw[..., 2]
    m2 = (m**2).sum(axis=-1)
    # sum_k <c_k c_k c_x> - 2 m_k <c_k c_x> - m_x <c_k c_k> + 2 m_x |m|^2 ... expanded:
    ck_cx = np.stack([raw[..., 0], raw[..., 3], raw[..., 4]], axis=-1)  # <c_k c_x>
    q = c2cx - 2.0 * (m * ck_cx).sum(axis=-1) - m[..., 0] * tr_raw + 2.0 * m[..., 0] * m2
    return {"cc": cc, "q": q}


def dispersion_shape(cc: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Principal in-plane axes c1 >= c2, vertical c3 and tilt delta of the major axis."""
    xx, yy, xy, zz = cc[..., 0, 0], cc[..., 1, 1], cc[..., 0, 1], cc[..., 2, 2]
    mean = 0.5 * (xx + yy)
    rad = np.sqrt((0.5 * (xx - yy)) ** 2 + xy**2)
    c1 = np.sqrt(mean + rad)
    c2 = np.sqrt(np.maximum(mean - rad, 0.0))
    c3 = np.sqrt(zz)
    delta = 0.5 * np.arctan2(2.0 * xy, xx - yy)
    return c1, c2, c3, delta


def zone_mean_dispersion(loc: np.ndarray) -> np.ndarray:
    """Dispersion tensor about the zone mean velocities, averaged over the zones.

    Parameters
    ----------
    loc : ndarray, shape (B, n_zones, N_LOC)

    Returns
    -------
    ndarray, shape (B, 3, 3): sum_z S_z <c c>'_z / sum_z S_z, where <c c>'_z is zone z's
    dispersion about its own mean velocity and S_z its number of samples [(r Omega)^2].
    Unlike the dispersion of the zone-summed sums, it excludes the kinetic energy of a
    radially varying mean flow (a density wave).
    """
    counts = loc[..., LOC_COUNT]
    with np.errstate(invalid="ignore", divide="ignore"):
        cc = moments(loc)["cc"]
    cc = np.where(counts[..., None, None] > 0, cc, 0.0)
    return (cc * counts[..., None, None]).sum(axis=1) / counts.sum(axis=1)[:, None, None]


def box_values(
    loc: np.ndarray,
    coll: np.ndarray,
    n: int,
    tau: float,
    duration: np.ndarray | float,
    about_zone_means: bool = False,
) -> dict[str, np.ndarray]:
    """Steady-state quantities of the whole box for each block of intervals.

    The box is the sum of its zones: the raw sums summed over zones go through the same
    reduction as one zone of :func:`zone_profiles` (``n_zones = 1``, optical depth
    ``tau``), so the box values and the zone profiles cannot disagree about a
    normalisation or a frame (the heat flux's mean-flow correction is written once).

    Parameters
    ----------
    loc : ndarray, shape (B, n_zones, N_LOC)
    coll : ndarray, shape (B, n_zones, N_COLL)
    n : int
        Number of particles.
    tau : float
        Optical depth of the box.
    duration : float or ndarray, shape (B,)
        Length of each block [1/Omega].
    about_zone_means : bool
        Take the velocity dispersion (T, local pressure and viscosity, c1..c3) about the
        zone mean velocities (:func:`zone_mean_dispersion`) instead of the box mean.

    Returns
    -------
    dict of ndarrays (B,): the names of :data:`ringsim.measure.STEADY_VARIABLES`.
    """
    zone_cc = zone_mean_dispersion(loc) if about_zone_means else None
    duration = np.asarray(duration)
    r = _reduce(loc.sum(axis=1), coll.sum(axis=1), tau, n, duration, tau, 1, zone_cc)
    c1, c2, c3, delta = dispersion_shape(r["cc"])
    h_eff = np.sqrt(12.0 * np.maximum(r["z2"], 0.0))
    return {
        "T": r["T"],
        "p": r["p"],
        "p_local": r["p_local"],
        "p_nonlocal": r["p_nonlocal"],
        "pl_over_p": r["p_local"] / r["p"],
        "nu": r["nu"],
        "nu_local": r["nu_local"],
        "nu_nonlocal": r["nu_nonlocal"],
        "wc_over_omega": r["impact_rate"],
        "gamma_sim": r["gamma"],
        "energy_balance": r["gamma"] / (2.25 * tau * r["nu"]),
        "c1": c1,
        "c2": c2,
        "c3": c3,
        "delta": delta,
        "q_local": r["q_local"],
        "q_nonlocal": r["q_nonlocal"],
        "H_eff": h_eff,
        "filling_factor": (4.0 / 3.0) * tau / h_eff,
    }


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
    tau_z = loc[..., LOC_AREA] / (lx * ly / n_zones * samples)
    if tau_box is None:
        tau_box = n * math.pi / (lx * ly)  # identical particles r = 1
    out = _reduce(loc, coll, tau_z, n, duration, tau_box, n_zones)
    out["count"] = loc[..., LOC_COUNT] / samples
    return out


def _reduce(
    loc: np.ndarray,
    coll: np.ndarray,
    tau_z: np.ndarray | float,
    n: int,
    duration: np.ndarray | float,
    tau_box: float,
    n_zones: int,
    cc: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """The one reduction of raw sums ``loc[..., N_LOC]``, ``coll[..., N_COLL]`` of a region.

    The region is one of ``n_zones`` equal radial zones (the box itself: ``n_zones = 1``)
    with optical depth ``tau_z``; ``cc`` replaces the dispersion of the region's own sums
    (the zone-mean dispersion of :func:`box_values`). Returns the keys of
    :func:`zone_profiles` without ``count``, plus ``cc`` and ``z2`` (<z^2> about the
    region's mean height).
    """
    mom = moments(loc)
    if cc is None:
        cc = mom["cc"]
    count = loc[..., LOC_COUNT]
    T = np.trace(cc, axis1=-2, axis2=-1) / 3.0
    mean_c = loc[..., LOC_C : LOC_C + 3] / count[..., None]
    # tau_box / (N dt) per unit box area, times n_zones for the zone area
    norm = tau_box * n_zones / (n * np.asarray(duration, dtype=float))
    pnl = coll[..., COLL_PNL : COLL_PNL + 9].reshape(coll.shape[:-1] + (3, 3))
    pnl = pnl * norm[..., None, None]
    p_local = tau_z * T
    p_nonlocal = np.trace(pnl, axis1=-2, axis2=-1) / 3.0
    pxy_local = tau_z * cc[..., 0, 1]
    pxy_nonlocal = pnl[..., 0, 1]
    nu_local = (2.0 / 3.0) * cc[..., 0, 1]
    nu_nonlocal = (2.0 / 3.0) * pxy_nonlocal / tau_z
    q_local = 0.5 * tau_z * mom["q"]
    # The impact kernel books the energy an impact hands across R as dp_2 . c_cm with the
    # centre-of-mass velocity taken relative to the Keplerian shear.  The heat flux is
    # the energy flux in the frame of the region's own mean flow, the frame of the central
    # local flux and of the viscous gain P_xy (3/2 Omega - d_x du_y): the two differ by the
    # work flux sum_b P^nl_xb du_b of the collisional stress on the mean-flow perturbation.
    # In a non-uniform layer du_y is geostrophic (2 Omega tau du_y = d_x P_xx), so that
    # term is proportional to d_x T and left in it would bias kappa low wherever the
    # nonlocal stress dominates.
    q_nonlocal = coll[..., COLL_QNL] * norm - np.einsum("...b,...b->...", pnl[..., 0, :], mean_c)
    zbar = loc[..., LOC_Z] / count
    return {
        "tau": tau_z,
        "T": T,
        "p_local": p_local,
        "p_nonlocal": p_nonlocal,
        "p": p_local + p_nonlocal,
        "pxy_local": pxy_local,
        "pxy_nonlocal": pxy_nonlocal,
        "pxy": pxy_local + pxy_nonlocal,
        "nu_local": nu_local,
        "nu_nonlocal": nu_nonlocal,
        "nu": nu_local + nu_nonlocal,
        "du_x": mean_c[..., 0],
        "du_y": mean_c[..., 1],
        "du_z": mean_c[..., 2],
        "q_local": q_local,
        "q_nonlocal": q_nonlocal,
        "q": q_local + q_nonlocal,
        "gamma": coll[..., COLL_ELOSS] * norm,
        "impact_rate": 2.0 * coll[..., COLL_IMPACTS] * n_zones / (n * np.asarray(duration)),
        "cc": cc,
        "z2": loc[..., LOC_Z2] / count - zbar**2,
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
    if loc.shape[0] < block_intervals:
        raise ValueError(f"fewer than {block_intervals} intervals for one block")
    return zone_profiles(
        block_sums(loc, block_intervals),
        block_sums(coll, block_intervals),
        block_sums(samples, block_intervals),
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
