"""Exact slab-Ewald sum over the sheared image lattice: the reference for checks.

Sources at r_j have images at r_j + p a1 + q a2 with a1 = (L_x, -D, 0) and
a2 = (0, L_y, 0) (D the shear offset); the box is periodic in the plane and isolated
in z.  The acceleration of particle i is (docs/gravity.md §5), with
d = r_i - r_j, A = L_x L_y and the reciprocal vectors K = (2 pi p / L_x + (D/L_x) K_y,
2 pi q / L_y),

    a_i = -sum_j sum_n G m_j (d - n) S(|d - n| / (2 r_e)) / |d - n|^3
          + sum_j (G m_j / A) sum_{K != 0} [-g(K, zeta) K sin(K.d), dg/dzeta cos(K.d)]
          - sum_j (2 pi G m_j / A) erf(zeta / (2 r_e)) e_z,

g = (pi / K) P(K, zeta) and dg/dzeta = pi D(K, zeta) (:mod:`ringsim.gravity.special`).
The result does not depend on the Ewald parameter r_e (a test checks it); the sums
are truncated where their terms fall below ~1e-16 of the leading ones.  O(N^2 M)
with M the number of reciprocal vectors: for checks on a few hundred particles.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ringsim.gravity.special import sheet_kernels, short_range_factor

#: truncation of both sums: S(u) and exp(-K^2 r_e^2) below ~1e-16
_U_MAX = 6.0
_A_MAX = 6.2


def reduce_offset(offset: float, ly: float) -> float:
    """Shear offset reduced to [-L_y/2, L_y/2) (the lattice depends on it mod L_y)."""
    return float(offset - ly * math.floor(offset / ly + 0.5))


@njit(cache=True)
def _ewald_kernel(pos, mass, lx, ly, offset, re, g, kvec, out):
    n = pos.shape[0]
    area = lx * ly
    rmax = 2.0 * re * _U_MAX
    nxi = int(math.ceil(rmax / lx)) + 1
    nyi = int(math.ceil(rmax / ly)) + 2
    nk = kvec.shape[0]
    for i in range(n):
        ax = 0.0
        ay = 0.0
        az = 0.0
        for j in range(n):
            dx0 = pos[i, 0] - pos[j, 0]
            dy0 = pos[i, 1] - pos[j, 1]
            dz = pos[i, 2] - pos[j, 2]
            gm = g * mass[j]
            # real-space part over lattice vectors n = p a1 + q a2
            for p in range(-nxi, nxi + 1):
                dx = dx0 - p * lx
                if abs(dx) > rmax:
                    continue
                # centre the q range on the nearest image in y
                dyp = dy0 + p * offset
                q0 = int(math.floor(dyp / ly + 0.5))
                for q in range(q0 - nyi, q0 + nyi + 1):
                    if p == 0 and q == 0 and i == j:
                        continue
                    dy = dyp - q * ly
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 > rmax * rmax:
                        continue
                    r = math.sqrt(r2)
                    f = gm * short_range_factor(r / (2.0 * re)) / (r2 * r)
                    ax -= f * dx
                    ay -= f * dy
                    az -= f * dz
            # reciprocal part, K and -K together
            zeta = abs(dz)
            sgn = 1.0 if dz >= 0.0 else -1.0
            pref = 2.0 * gm / area
            for m in range(nk):
                kx = kvec[m, 0]
                ky = kvec[m, 1]
                k = math.sqrt(kx * kx + ky * ky)
                pk, dk = sheet_kernels(k, zeta, re)
                phase = kx * dx0 + ky * dy0
                c = math.cos(phase)
                s = math.sin(phase)
                # -g K sin with g = pi P / K: the K cancels
                ax -= pref * math.pi * pk * (kx / k) * s
                ay -= pref * math.pi * pk * (ky / k) * s
                az += pref * math.pi * sgn * dk * c
            # K = 0: the uniform sheet
            az -= 2.0 * math.pi * gm / area * math.erf(dz / (2.0 * re))
        out[i, 0] = ax
        out[i, 1] = ay
        out[i, 2] = az


def reciprocal_vectors(lx: float, ly: float, offset: float, kmax: float) -> np.ndarray:
    """Half of the nonzero reciprocal vectors K with |K| <= kmax (one of each +-K pair).

    Returns
    -------
    ndarray, shape (M, 2)
        (K_x, K_y) [1/m], K_x = 2 pi p / L_x + (offset / L_x) K_y, K_y = 2 pi q / L_y.
    """
    s = reduce_offset(offset, ly) / lx
    qmax = int(math.ceil(kmax * ly / (2.0 * math.pi)))
    out = []
    for q in range(0, qmax + 1):
        ky = 2.0 * math.pi * q / ly
        pc = -s * ky * lx / (2.0 * math.pi)
        pw = kmax * lx / (2.0 * math.pi) + 1.0
        for p in range(int(math.floor(pc - pw)), int(math.ceil(pc + pw)) + 1):
            kx = 2.0 * math.pi * p / lx + s * ky
            if q == 0 and p <= 0:
                continue  # keep one of each +-K pair (and skip K = 0)
            if kx * kx + ky * ky <= kmax * kmax:
                out.append((kx, ky))
    return np.array(out, dtype=np.float64).reshape(-1, 2)


def ewald_accelerations(
    pos: np.ndarray,
    mass: np.ndarray,
    lx: float,
    ly: float,
    offset: float,
    g: float,
    re: float | None = None,
) -> np.ndarray:
    """Exact accelerations of every particle in the sheared-periodic, z-isolated box.

    Parameters
    ----------
    pos : ndarray, shape (N, 3)
        Positions [m] (any origin: only differences enter).
    mass : ndarray, shape (N,)
        Masses [kg].
    lx, ly : float
        Box sides [m].
    offset : float
        Shear offset D [m]: images at (x + n L_x, y - n D + m L_y, z).
    g : float
        Gravitational constant [m^3 kg^-1 s^-2].
    re : float, optional
        Ewald split parameter [m]; default sqrt(L_x L_y) / 8.  The result does not
        depend on it (to ~1e-13).

    Returns
    -------
    ndarray, shape (N, 3)
        Accelerations [m s^-2].
    """
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    mass = np.ascontiguousarray(mass, dtype=np.float64)
    if re is None:
        re = math.sqrt(lx * ly) / 8.0
    off = reduce_offset(offset, ly)
    kvec = reciprocal_vectors(lx, ly, off, _A_MAX / re)
    out = np.empty_like(pos)
    _ewald_kernel(pos, mass, float(lx), float(ly), off, float(re), float(g), kvec, out)
    return out
