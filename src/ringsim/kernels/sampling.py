"""Zone-resolved instantaneous sums of particle quantities (the 'local' part).

At each frame end (all particles synchronised and inside the box) the random
velocity c = v - (0, -1.5 Omega x, 0) of every particle is binned by radial zone.
Column layout of ``loc[zone, :]`` (sums over particles and samples): ``LOC_*`` of
:mod:`ringsim.kernels.layout`.
"""

from __future__ import annotations

import math

from numba import njit

from ringsim.kernels.boundary import shear_velocity
from ringsim.kernels.jit import no_refcount
from ringsim.kernels.layout import (  # noqa: F401  (re-exported: the layout's old home)
    LOC_AREA,
    LOC_C,
    LOC_C2C,
    LOC_CC,
    LOC_COUNT,
    LOC_MASS,
    LOC_Z,
    LOC_Z2,
    LOC_Z2CX,
    LOC_ZCZ,
    N_LOC,
)


@no_refcount
def sample_local(state, radius, mass, lx, loc):
    """Add one sample of every particle to the zone sums ``loc`` (shape (n_zones, N_LOC))."""
    n_zones = loc.shape[0]
    mean_mass = mass.mean()
    for i in range(state.shape[0]):
        x = state[i, 0]
        zone = int((x + 0.5 * lx) / lx * n_zones)
        zone = min(max(zone, 0), n_zones - 1)
        cx = state[i, 3]
        cy = state[i, 4] - shear_velocity(x)
        cz = state[i, 5]
        c2 = cx * cx + cy * cy + cz * cz
        row = loc[zone]
        row[LOC_COUNT] += 1.0
        row[LOC_AREA] += math.pi * radius[i] * radius[i]
        row[LOC_C + 0] += cx
        row[LOC_C + 1] += cy
        row[LOC_C + 2] += cz
        row[LOC_CC + 0] += cx * cx
        row[LOC_CC + 1] += cy * cy
        row[LOC_CC + 2] += cz * cz
        row[LOC_CC + 3] += cx * cy
        row[LOC_CC + 4] += cx * cz
        row[LOC_CC + 5] += cy * cz
        row[LOC_C2C + 0] += c2 * cx
        row[LOC_C2C + 1] += c2 * cy
        row[LOC_C2C + 2] += c2 * cz
        row[LOC_Z] += state[i, 2]
        row[LOC_Z2] += state[i, 2] * state[i, 2]
        row[LOC_MASS] += mass[i] / mean_mass
        row[LOC_ZCZ] += state[i, 2] * cz
        row[LOC_Z2CX] += state[i, 2] * state[i, 2] * cx


@njit(cache=True, inline="always")
def random_velocity(state, i):
    """Particle i's velocity relative to the shear flow, c = v - (0, -1.5 Omega x, 0)."""
    return state[i, 3], state[i, 4] - shear_velocity(state[i, 0]), state[i, 5]


@no_refcount
def random_energy(state, mass, omegaz):
    """Energy of the random motions, sum_i (m_i / <m>) (|c_i|^2 + Omega_z^2 z_i^2) / 2.

    c = v - (0, -1.5 Omega x, 0) is the velocity relative to the shear flow. Between
    impacts and kicks Hill's equations give d/dt of it exactly as 1.5 Omega
    sum (m_i / <m>) c_x c_y (the work of the shear on the local stress), so it is the
    quantity whose budget a run can close (:mod:`ringsim.energy`).

    Parameters
    ----------
    state : ndarray, shape (N, 6)
        Synchronised states [r, r Omega].
    mass : ndarray, shape (N,)
    omegaz : float
        Omega_z / Omega.

    Returns
    -------
    float
        [r^2 Omega^2 per mean particle mass, summed over particles]
    """
    mean_mass = mass.mean()
    total = 0.0
    for i in range(state.shape[0]):
        cx, cy, cz = random_velocity(state, i)
        z = state[i, 2]
        total += (
            (mass[i] / mean_mass) * 0.5 * (cx * cx + cy * cy + cz * cz + omegaz * omegaz * z * z)
        )
    return total


@no_refcount
def kick_energy_change(state, dv, mass):
    """Change of :func:`random_energy` by the velocity kick ``dv`` (N, 3), exactly:
    sum_i (m_i / <m>) (c_i . dv_i + |dv_i|^2 / 2) [r^2 Omega^2 per mean particle mass]."""
    mean_mass = mass.mean()
    total = 0.0
    for i in range(state.shape[0]):
        cx, cy, cz = random_velocity(state, i)
        du, dvy, dw = dv[i, 0], dv[i, 1], dv[i, 2]
        total += (mass[i] / mean_mass) * (
            cx * du + cy * dvy + cz * dw + 0.5 * (du * du + dvy * dvy + dw * dw)
        )
    return total
