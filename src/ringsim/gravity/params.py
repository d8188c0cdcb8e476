"""Physical parameters of a self-gravitating ring patch (SI units).

Conventions (docs §1 and §6.2): Omega = 1.945e-4 s^-1 (100,000 km from
Saturn), identical spheres of radius r and internal density rho.
"""

from __future__ import annotations

import math

#: gravitational constant [m^3 kg^-1 s^-2]
G_SI = 6.674e-11
#: orbital frequency at 100,000 km from Saturn [s^-1] (docs §1)
OMEGA_SATURN = 1.945e-4


def lambda_cr(sigma: float, omega: float = OMEGA_SATURN, g: float = G_SI) -> float:
    """Toomre's critical wavelength lambda_cr = 4 pi^2 G sigma / Omega^2 [m].

    ``sigma`` in kg m^-2, ``omega`` in s^-1 (58.3 m for 840 kg m^-2 at Saturn's
    Omega = 1.945e-4 s^-1).
    """
    return 4.0 * math.pi**2 * g * sigma / omega**2


def toomre_q(c_r: float, sigma: float, omega: float = OMEGA_SATURN, g: float = G_SI) -> float:
    """Toomre parameter in the paper's Eq. (3) form, Q_T = c_r Omega / (pi G sigma).

    ``c_r`` is the radial velocity dispersion [m s^-1].  (The stellar-disk form has
    3.36 in place of pi: multiply by pi / 3.36 to convert.)
    """
    return c_r * omega / (math.pi * g * sigma)


def particle_parameters(rho: float, tau: float, r_rho: float, lx: float, ly: float) -> dict:
    """Particle radius, mass, surface density and number from rho, tau and r rho.

    Parameters
    ----------
    rho : float
        Internal density [kg m^-3].
    tau : float
        Dynamical optical depth N pi r^2 / (L_x L_y).
    r_rho : float
        Product r rho [kg m^-2] (450 in the paper's runs).
    lx, ly : float
        Box sides [m].

    Returns
    -------
    dict
        radius [m], mass = (4/3) pi rho r^3 [kg], sigma = (4/3) rho r tau [kg m^-2],
        n = tau L_x L_y / (pi r^2) (rounded to the nearest integer).
    """
    r = r_rho / rho
    return {
        "radius": r,
        "mass": 4.0 / 3.0 * math.pi * rho * r**3,
        "sigma": 4.0 / 3.0 * rho * r * tau,
        "n": int(round(tau * lx * ly / (math.pi * r * r))),
    }
