"""Mass assignment onto the sheared grid and interpolation back (Numba kernels).

The grid is n_z x n_x x n_y nodes in (z, xi, eta) with xi = x and eta = y + s x,
s = D / L_x the reduced shear slope; in (xi, eta) the system is exactly doubly
periodic with periods L_x, L_y.  In-plane nodes sit at xi_i = -L_x/2 + i dx and
eta_j = -L_y/2 + j dy.  In-plane weights are CIC (order 2) or TSC (order 3), periodic;
the z planes z_k = z0 + k dz are isolated, with interpolating weights: linear
(z order 2) or 4-point cubic Lagrange (z order 4), so that the vertical Green's
matrix, exact at the planes, is interpolated rather than smoothed.

Deposit and interpolation use the same weights, which makes the mesh force
momentum conserving (the Green's matrices are real, even in K, and the z-derivative
matrix is antisymmetric).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ringsim.kernels.jit import no_refcount


@njit(cache=True, inline="always")
def _plane_weights(u, order, w):
    """In-plane weights at grid coordinate ``u`` [cells]; returns the first node index."""
    if order == 3:
        i0 = int(math.floor(u + 0.5))
        d = u - i0
        w[0] = 0.5 * (0.5 - d) * (0.5 - d)
        w[1] = 0.75 - d * d
        w[2] = 0.5 * (0.5 + d) * (0.5 + d)
        return i0 - 1
    i0 = int(math.floor(u))
    t = u - i0
    w[0] = 1.0 - t
    w[1] = t
    w[2] = 0.0
    return i0


@njit(cache=True, inline="always")
def _z_weights(u, zorder, w):
    """z weights at plane coordinate ``u`` [planes]; returns the first plane index."""
    k0 = int(math.floor(u))
    t = u - k0
    if zorder == 4:
        w[0] = -t * (t - 1.0) * (t - 2.0) / 6.0
        w[1] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
        w[2] = -(t + 1.0) * t * (t - 2.0) / 2.0
        w[3] = (t + 1.0) * t * (t - 1.0) / 6.0
        return k0 - 1
    w[0] = 1.0 - t
    w[1] = t
    w[2] = 0.0
    w[3] = 0.0
    return k0


@njit(cache=True, inline="always")
def _particle_weights(pos, i, lx, ly, hx, hy, s, z0, dz, order, zorder, wx, wy, wz):
    """First node (ix0, iy0, iz0) of particle i on the sheared grid; fills wx, wy, wz.

    One place for deposit and interpolation, so both use the same weights, which is
    what makes the mesh force conserve momentum. ``hx``, ``hy`` are the cell sizes.
    """
    x = pos[i, 0]
    eta = pos[i, 1] + s * x  # sheared coordinate: the grid is periodic in (x, eta)
    ix0 = _plane_weights((x + 0.5 * lx) / hx, order, wx)
    iy0 = _plane_weights((eta + 0.5 * ly) / hy, order, wy)
    iz0 = _z_weights((pos[i, 2] - z0) / dz, zorder, wz)
    return ix0, iy0, iz0


@njit(cache=True)
def deposit(pos, mass, lx, ly, s, z0, dz, order, zorder, rho):
    """Deposit masses on the sheared grid.

    Parameters
    ----------
    pos : ndarray, shape (N, 3)
        Positions [m], x in [-L_x/2, L_x/2) (y and eta are wrapped here).
    mass : ndarray, shape (N,)
        Masses [kg].
    s : float
        Shear slope D / L_x.
    z0, dz : float
        Position of plane 0 and plane spacing [m]; every particle must have its
        z weights inside the planes (the caller chooses them).
    order, zorder : int
        In-plane order (2 CIC, 3 TSC) and z order (2 linear, 4 cubic Lagrange).
    rho : ndarray, shape (n_z, n_x, n_y)
        Output: mass per node [kg] (overwritten).
    """
    rho[:] = 0.0
    _deposit_particles(
        pos, mass, lx, ly, s, z0, dz, order, zorder, rho, np.empty(3), np.empty(3), np.empty(4)
    )


@no_refcount
def _deposit_particles(pos, mass, lx, ly, s, z0, dz, order, zorder, rho, wx, wy, wz):
    nz, nx, ny = rho.shape
    hx = lx / nx
    hy = ly / ny
    npx = 3 if order == 3 else 2
    npz = 4 if zorder == 4 else 2
    for i in range(pos.shape[0]):
        ix0, iy0, iz0 = _particle_weights(
            pos, i, lx, ly, hx, hy, s, z0, dz, order, zorder, wx, wy, wz
        )
        m = mass[i]
        for c in range(npz):
            k = iz0 + c
            mz = m * wz[c]
            for a in range(npx):
                ix = (ix0 + a) % nx
                mzx = mz * wx[a]
                for b in range(npx):
                    iy = (iy0 + b) % ny
                    rho[k, ix, iy] += mzx * wy[b]


@njit(cache=True)
def interpolate(pos, lx, ly, s, z0, dz, order, zorder, field, out):
    """Interpolate the three grid force fields at the particles (same weights as deposit).

    Parameters
    ----------
    field : ndarray, shape (3, n_z, n_x, n_y)
        Acceleration components (x, y, z) on the grid [m s^-2].
    out : ndarray, shape (N, 3)
        Output accelerations [m s^-2] (overwritten).
    """
    _interpolate_particles(
        pos, lx, ly, s, z0, dz, order, zorder, field, out, np.empty(3), np.empty(3), np.empty(4)
    )


@no_refcount
def _interpolate_particles(pos, lx, ly, s, z0, dz, order, zorder, field, out, wx, wy, wz):
    nx, ny = field.shape[2], field.shape[3]
    hx = lx / nx
    hy = ly / ny
    npx = 3 if order == 3 else 2
    npz = 4 if zorder == 4 else 2
    for i in range(pos.shape[0]):
        ix0, iy0, iz0 = _particle_weights(
            pos, i, lx, ly, hx, hy, s, z0, dz, order, zorder, wx, wy, wz
        )
        fx = 0.0
        fy = 0.0
        fz = 0.0
        for c in range(npz):
            k = iz0 + c
            for a in range(npx):
                ix = (ix0 + a) % nx
                wxz = wz[c] * wx[a]
                for b in range(npx):
                    iy = (iy0 + b) % ny
                    w = wxz * wy[b]
                    fx += w * field[0, k, ix, iy]
                    fy += w * field[1, k, ix, iy]
                    fz += w * field[2, k, ix, iy]
        out[i, 0] = fx
        out[i, 1] = fy
        out[i, 2] = fz


def z_margin(zorder: int) -> tuple[int, int]:
    """Planes needed below and above a particle's cell: (1, 2) for cubic, (0, 1) linear."""
    return (1, 2) if zorder == 4 else (0, 1)
