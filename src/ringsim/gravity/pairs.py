"""Short-range pair accelerations over the sheared images (Numba cell list).

Pairs closer than r_cut interact with the complementary kernel of the Gaussian
split, a = -G m_j d S(|d| / (2 r_s)) / |d|^3 (:func:`ringsim.gravity.special.
short_range_factor`), or, for the "cut" variant, with plain Newton (S = 1).  S is
tabulated on a uniform grid in r and interpolated linearly (relative error ~1e-8).

Particles are binned in (x, y) columns of side >= r_cut with
:func:`ringsim.kernels.neighbours.build_cells`; partners in the radial images
n = -1, 0, 1 are found by shifting the query point by
:func:`ringsim.kernels.boundary.image_shift`, and the azimuthal separation is reduced
to its minimal image.  With r_cut < min(L_x, L_y)/2 each pair has at most one image
within r_cut, so every pair (i, j, n) is visited once (j > i) and applied to both
particles: the pair part conserves momentum exactly.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ringsim.gravity.special import short_range_factor
from ringsim.kernels.boundary import image_shift, minimal_image
from ringsim.kernels.neighbours import build_cells

#: intervals of the S(r) table
N_TABLE = 4096


@njit(cache=True)
def kernel_table(rcut, rs, newton, nt):
    """S(r) on r = t rcut / nt, t = 0..nt+1 (all ones for plain Newton)."""
    tab = np.empty(nt + 2)
    for t in range(nt + 2):
        r = t * rcut / nt
        tab[t] = 1.0 if newton else short_range_factor(r / (2.0 * rs))
    return tab


@njit(cache=True, fastmath=True, error_model="numpy")
def pair_accelerations(pos, mass, lx, ly, offset, rcut, g, tab, out):
    """Add the pair accelerations of all pairs within ``rcut`` to ``out``.

    The particles are gathered in cell order (cells of side >= r_cut / 2) so that
    the inner loops read contiguous memory; pair (i, j, n) is taken once, for
    j > i in that order, and applied to both.

    Parameters
    ----------
    pos : ndarray, shape (N, 3)
        Positions [m] inside the box (x in [-L_x/2, L_x/2), y in [-L_y/2, L_y/2)).
    mass : ndarray, shape (N,)
        Masses [kg].
    offset : float
        Shear offset [m].
    rcut : float
        Cutoff [m], <= min(L_x, L_y) / 2.
    g : float
        Gravitational constant.
    tab : ndarray
        :func:`kernel_table` for this rcut.
    out : ndarray, shape (N, 3)
        Accelerations [m s^-2], incremented.

    Returns
    -------
    int
        Number of pairs within rcut.
    """
    n = pos.shape[0]
    start, order, ncx, ncy = build_cells(pos, lx, ly, 0.5 * rcut)
    px = np.empty(n)
    py = np.empty(n)
    pz = np.empty(n)
    pm = np.empty(n)
    for k in range(n):
        j = order[k]
        px[k] = pos[j, 0]
        py[k] = pos[j, 1]
        pz[k] = pos[j, 2]
        pm[k] = mass[j]
    ax = np.zeros(n)
    ay = np.zeros(n)
    az = np.zeros(n)
    cwx = lx / ncx
    cwy = ly / ncy
    rc2 = rcut * rcut
    nt = tab.shape[0] - 2
    inv_h = nt / rcut
    npairs = 0
    for i in range(n):
        xi = px[i]
        yi = py[i]
        zi = pz[i]
        mi = pm[i]
        axi = 0.0
        ayi = 0.0
        azi = 0.0
        for nimg in range(-1, 2):
            dxs, dys, _ = image_shift(nimg, lx, offset)
            qx = xi - dxs
            if qx + rcut < -0.5 * lx or qx - rcut >= 0.5 * lx:
                continue
            qy = yi - dys
            ix0 = max(0, int(math.floor((qx - rcut + 0.5 * lx) / cwx)))
            ix1 = min(ncx - 1, int(math.floor((qx + rcut + 0.5 * lx) / cwx)))
            iy0 = int(math.floor((qy - rcut + 0.5 * ly) / cwy))
            iy1 = int(math.floor((qy + rcut + 0.5 * ly) / cwy))
            distinct = iy1 - iy0 + 1 <= ncy
            if not distinct:
                iy1 = iy0 + ncy - 1
            for ix in range(ix0, ix1 + 1):
                for iyy in range(iy0, iy1 + 1):
                    wrap = (iyy // ncy) * ly
                    c = ix * ncy + (iyy - (iyy // ncy) * ncy)
                    k0 = start[c]
                    if k0 <= i:
                        k0 = i + 1
                    for j in range(k0, start[c + 1]):
                        dx = qx - px[j]
                        dy = qy - py[j] - wrap
                        if not distinct:
                            dy = minimal_image(dy, ly)
                        dz = zi - pz[j]
                        r2 = dx * dx + dy * dy + dz * dz
                        if r2 >= rc2 or r2 == 0.0:
                            continue
                        r = math.sqrt(r2)
                        u = r * inv_h
                        t = int(u)
                        sr = tab[t] + (u - t) * (tab[t + 1] - tab[t])
                        coef = g * sr / (r2 * r)
                        cj = coef * pm[j]
                        ci = coef * mi
                        axi -= cj * dx
                        ayi -= cj * dy
                        azi -= cj * dz
                        ax[j] += ci * dx
                        ay[j] += ci * dy
                        az[j] += ci * dz
                        npairs += 1
        ax[i] += axi
        ay[i] += ayi
        az[i] += azi
    for k in range(n):
        j = order[k]
        out[j, 0] += ax[k]
        out[j, 1] += ay[k]
        out[j, 2] += az[k]
    return npairs
