"""The steady-state measurement of docs §3: time averages of the box values with errors.

The reduction of the raw sums is :mod:`ringsim.reduce` (:func:`ringsim.reduce.box_values`);
this module averages its blocks after the relaxation (:func:`steady_state`) and names the
steady-state scalars (:data:`STEADY_VARIABLES`).
"""

from __future__ import annotations

import math

import numpy as np

from ringsim.reduce import block_sums, box_values, moments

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

    ``about_zone_means`` is passed to :func:`ringsim.reduce.box_values`.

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
    bl = block_sums(loc, block_intervals)
    bc = block_sums(coll, block_intervals)
    per_block = box_values(bl, bc, n, tau, block_intervals * interval_length, about_zone_means)
    # the mean is taken from the whole window (ratios of sums), the error from blocks
    whole = box_values(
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
    per_orbit = block_sums(loc, intervals_per_orbit).sum(axis=1)
    cc = moments(per_orbit)["cc"]
    return np.trace(cc, axis1=1, axis2=2) / 3.0
