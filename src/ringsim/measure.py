"""Reductions of the zone/interval sums into the quantities of docs §3.

Inputs are the raw sums a run records per collection interval and radial zone:
``loc[interval, zone, LOC_*]`` (frame-end samples of particle quantities) and
``coll[interval, zone, COLL_*]`` (sums over impacts), plus ``samples[interval]``
(number of frame-end samples in the interval).  "Simulation quantities" are
reported (sigma replaced by tau), kinematic coefficients, units r and Omega.
"""

from __future__ import annotations

import math

import numpy as np

from ringsim.kernels.frame import COLL_ELOSS, COLL_IMPACTS, COLL_PNL, COLL_QNL
from ringsim.kernels.sampling import LOC_C, LOC_C2C, LOC_CC, LOC_COUNT, LOC_Z, LOC_Z2

#: (name, units, long_name) of the steady-state scalars
STEADY_VARIABLES = [
    ("T", "(r Omega)^2", "kinetic temperature (1/3) tr <c c>"),
    ("p", "(r Omega)^2", "pressure (1/3) tr P (simulation units, sigma -> tau)"),
    ("p_local", "(r Omega)^2", "local (kinetic) pressure tau T"),
    ("p_nonlocal", "(r Omega)^2", "nonlocal (collisional) pressure"),
    ("pl_over_p", "1", "fraction of the pressure that is local, p_local / p"),
    ("nu", "r^2 Omega", "kinematic shear viscosity (2 / (3 Omega)) P_xy / tau"),
    ("nu_local", "r^2 Omega", "local shear viscosity"),
    ("nu_nonlocal", "r^2 Omega", "nonlocal shear viscosity"),
    ("wc_over_omega", "Omega", "impact frequency per particle, 2 N_impacts / (N dt)"),
    ("gamma_sim", "r^2 Omega^3", "collisional dissipation rate (tau / (N dt)) sum dE_loss"),
    ("energy_balance", "1", "gamma_sim / ((9/4) Omega^2 tau nu)"),
    ("c1", "r Omega", "major principal axis of the in-plane velocity dispersion"),
    ("c2", "r Omega", "minor principal axis of the in-plane velocity dispersion"),
    ("c3", "r Omega", "vertical velocity dispersion"),
    ("delta", "rad", "tilt of the major axis from the radial direction"),
    ("q_local", "(r Omega)^3", "local radial heat flux (tau / 2) <c^2 c_x>"),
    ("q_nonlocal", "(r Omega)^3", "nonlocal radial heat flux"),
    ("H_eff", "r", "layer thickness sqrt(12 <z^2>) (uniform slab with the same <z^2>)"),
    ("filling_factor", "1", "mean volume filling factor (4/3) tau r / H_eff within the slab"),
]


def _block_sums(a: np.ndarray, block: int) -> np.ndarray:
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


def block_quantities(
    loc: np.ndarray,
    coll: np.ndarray,
    n: int,
    tau: float,
    duration: np.ndarray | float,
    about_zone_means: bool = False,
) -> dict[str, np.ndarray]:
    """Steady-state quantities for each block of intervals, summed over zones.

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
    """
    zone_cc = zone_mean_dispersion(loc) if about_zone_means else None
    loc = loc.sum(axis=1)
    coll = coll.sum(axis=1)
    mom = moments(loc)
    cc = mom["cc"] if zone_cc is None else zone_cc
    norm = tau / (n * np.asarray(duration))
    pnl = coll[:, COLL_PNL : COLL_PNL + 9].reshape(-1, 3, 3) * norm[..., None, None]
    T = np.trace(cc, axis1=1, axis2=2) / 3.0
    p_local = tau * T
    p_nonlocal = np.trace(pnl, axis1=1, axis2=2) / 3.0
    p = p_local + p_nonlocal
    nu_local = (2.0 / 3.0) * cc[:, 0, 1]
    nu_nonlocal = (2.0 / 3.0) * pnl[:, 0, 1] / tau
    nu = nu_local + nu_nonlocal
    gamma = coll[:, COLL_ELOSS] * norm
    c1, c2, c3, delta = dispersion_shape(cc)
    # vertical extent: <z^2> about the mean height (identical particles, r = 1)
    zbar = loc[:, LOC_Z] / loc[:, LOC_COUNT]
    z2 = loc[:, LOC_Z2] / loc[:, LOC_COUNT] - zbar**2
    h_eff = np.sqrt(12.0 * np.maximum(z2, 0.0))
    return {
        "T": T,
        "p": p,
        "p_local": p_local,
        "p_nonlocal": p_nonlocal,
        "pl_over_p": p_local / p,
        "nu": nu,
        "nu_local": nu_local,
        "nu_nonlocal": nu_nonlocal,
        "wc_over_omega": 2.0 * coll[:, COLL_IMPACTS] / (n * np.asarray(duration)),
        "gamma_sim": gamma,
        "energy_balance": gamma / (2.25 * tau * nu),
        "c1": c1,
        "c2": c2,
        "c3": c3,
        "delta": delta,
        "q_local": 0.5 * tau * mom["q"],
        # in the frame of the box mean flow, like q_local (see transport.zone_profiles)
        "q_nonlocal": coll[:, COLL_QNL] * norm
        - np.einsum("kb,kb->k", pnl[:, 0, :], loc[:, LOC_C : LOC_C + 3] / loc[:, LOC_COUNT, None]),
        "H_eff": h_eff,
        "filling_factor": (4.0 / 3.0) * tau / h_eff,
    }


def steady_state(
    loc: np.ndarray,
    coll: np.ndarray,
    n: int,
    tau: float,
    interval_length: float,
    relax_intervals: int,
    block_intervals: int,
    about_zone_means: bool = False,
) -> dict[str, tuple[float, float]]:
    """Time averages after relaxation, with standard errors from block averages.

    ``about_zone_means`` is passed to :func:`block_quantities`.

    Returns
    -------
    dict name -> (mean, standard error of the mean over blocks); the error is NaN
    with fewer than two blocks.
    """
    loc = loc[relax_intervals:]
    coll = coll[relax_intervals:]
    if loc.shape[0] < block_intervals:
        raise ValueError(
            f"only {loc.shape[0]} intervals after relaxation; need at least one block of "
            f"{block_intervals}"
        )
    bl = _block_sums(loc, block_intervals)
    bc = _block_sums(coll, block_intervals)
    per_block = block_quantities(
        bl, bc, n, tau, block_intervals * interval_length, about_zone_means
    )
    # the mean is taken from the whole window (ratios of sums), the error from blocks
    whole = block_quantities(
        bl.sum(axis=0)[None],
        bc.sum(axis=0)[None],
        n,
        tau,
        bl.shape[0] * block_intervals * interval_length,
        about_zone_means,
    )
    nb = bl.shape[0]
    out = {}
    for name, values in per_block.items():
        err = float(np.std(values, ddof=1) / math.sqrt(nb)) if nb > 1 else math.nan
        out[name] = (float(whole[name][0]), err)
    return out


def temperature_series(loc: np.ndarray, intervals_per_orbit: int) -> np.ndarray:
    """Kinetic temperature per orbit, shape (n_orbits,) [(r Omega)^2]."""
    per_orbit = _block_sums(loc, intervals_per_orbit).sum(axis=1)
    cc = moments(per_orbit)["cc"]
    return np.trace(cc, axis1=1, axis2=2) / 3.0
