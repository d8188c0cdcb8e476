"""Zone-resolved instantaneous sums of particle quantities (the 'local' part).

At each frame end (all particles synchronised and inside the box) the random
velocity c = v - (0, -1.5 Omega x, 0) of every particle is binned by radial zone.
Column layout of ``loc[zone, :]`` (sums over particles and samples):
"""

from __future__ import annotations

import math

from numba import njit

LOC_COUNT = 0  # number of particle samples
LOC_AREA = 1  # sum of pi r_i^2 (for the zone optical depth)
LOC_C = 2  # 3 columns: sum c_x, c_y, c_z
LOC_CC = 5  # 6 columns: sum c_x c_x, c_y c_y, c_z c_z, c_x c_y, c_x c_z, c_y c_z
LOC_C2C = 11  # 3 columns: sum |c|^2 c_x, |c|^2 c_y, |c|^2 c_z
LOC_Z = 14  # sum z
LOC_Z2 = 15  # sum z^2
LOC_MASS = 16  # sum m_i / mean mass (mass-weighted counts)
LOC_ZCZ = 17  # sum z c_z (exchange of kinetic and vertical potential energy)
LOC_Z2CX = 18  # sum z^2 c_x (radial transport of vertical potential energy)
N_LOC = 19


@njit(cache=True)
def sample_local(state, radius, mass, lx, loc):
    """Add one sample of every particle to the zone sums ``loc`` (shape (n_zones, N_LOC))."""
    n_zones = loc.shape[0]
    mean_mass = mass.mean()
    for i in range(state.shape[0]):
        x = state[i, 0]
        zone = int((x + 0.5 * lx) / lx * n_zones)
        zone = min(max(zone, 0), n_zones - 1)
        cx = state[i, 3]
        cy = state[i, 4] + 1.5 * x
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
