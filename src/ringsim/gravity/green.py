"""Per-mode Green's matrices of the isolated-z, sheared-periodic long-range field.

For an in-plane grid mode kappa = (kappa_x, kappa_y) at shear slope s the physical
wavevector is K = (kappa_x + s kappa_y, kappa_y).  With plane surface densities
sigma_l (Fourier coefficients) the long-range accelerations on plane k are
(docs/gravity.md §3; :mod:`ringsim.gravity.special`)

    a_x = i (K_x / K) G pi sum_l P(K, |z_k - z_l|) sigma_l,   a_y likewise with K_y,
    a_z = G pi sum_l sign(z_k - z_l) D(K, |z_k - z_l|) sigma_l,

P and D containing the Gaussian filter exp(-K^2 r_s^2).  P and D are tabulated on a
uniform K grid (for the n_z plane separations j dz) and interpolated with 4-point
cubic Lagrange weights (relative error < 1e-9 for the default table); modes with
K r_s > A_MAX (filter < 1e-16) are set to zero, and so are the Nyquist rows, which
keeps the ik gradient odd.  An optional deconvolution divides by the squared
assignment window W(kappa) = [sinc(kappa_x dx/2) sinc(kappa_y dy/2)]^order of the
*grid* wavenumbers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ringsim.gravity.special import sheet_kernels

#: modes with K r_s above this are dropped (exp(-A_MAX^2) ~ 2e-16)
A_MAX = 6.0
#: intervals of the K table
N_TABLE = 2048


@njit(cache=True)
def build_table(nz, dz, rs, nk):
    """Tables P[j, t], D[j, t] at zeta = j dz and K = t h, h = A_MAX / (r_s nk).

    Returns
    -------
    (P, D, h) : ndarray (n_z, nk + 3), ndarray (n_z, nk + 3), float [1/m]
    """
    h = A_MAX / (rs * nk)
    p = np.empty((nz, nk + 3))
    d = np.empty((nz, nk + 3))
    for j in range(nz):
        zeta = j * dz
        for t in range(nk + 3):
            pv, dv = sheet_kernels(t * h, zeta, rs)
            p[j, t] = pv
            d[j, t] = dv
    return p, d, h


@njit(cache=True)
def _sinc(x):
    if abs(x) < 1e-8:
        return 1.0
    return math.sin(x) / x


@njit(cache=True)
def apply_green(rhohat, lx, ly, s, rs, g, ptab, dtab, h, order, deconvolve, out):
    """Multiply the plane spectra by the Green's matrices.

    Parameters
    ----------
    rhohat : ndarray complex, shape (n_z, n_x, n_y // 2 + 1)
        Real 2-D FFT (unnormalised) of the deposited node masses [kg].
    lx, ly : float
        Box sides [m]; s the shear slope D / L_x; rs the split scale [m];
        g the gravitational constant.
    ptab, dtab, h : from :func:`build_table` for the current plane spacing.
    order : int
        In-plane assignment order (for the deconvolution).
    deconvolve : bool
    out : ndarray complex, shape (3, n_z, n_x, n_y // 2 + 1)
        Spectra of the accelerations, such that the unit-normalised inverse FFT
        gives them in m s^-2 on the grid nodes.
    """
    nz, nx, nyh = rhohat.shape
    ny = 2 * (nyh - 1)
    hx = lx / nx
    hy = ly / ny
    pref = g * math.pi / (hx * hy)
    kmax = A_MAX / rs
    pj = np.empty(nz)
    dj = np.empty(nz)
    phi = np.empty(nz, dtype=np.complex128)
    rre = np.empty(nz)
    rim = np.empty(nz)
    for p in range(nx):
        pp = p if p < nx // 2 else p - nx
        kapx = 2.0 * math.pi * pp / lx
        for q in range(nyh):
            kapy = 2.0 * math.pi * q / ly
            kx = kapx + s * kapy
            ky = kapy
            k = math.sqrt(kx * kx + ky * ky)
            if p == nx // 2 or q == ny // 2 or k >= kmax:
                for c in range(3):
                    for z in range(nz):
                        out[c, z, p, q] = 0.0
                continue
            fac = pref
            if deconvolve:
                w = _sinc(0.5 * kapx * hx) * _sinc(0.5 * kapy * hy)
                w2 = w * w
                wp = 1.0
                for _ in range(order):
                    wp *= w2
                fac /= wp
            # cubic Lagrange interpolation of the tables at k
            u = k / h
            t0 = int(math.floor(u))
            if t0 < 1:
                t0 = 1
            t = u - t0
            c0 = -t * (t - 1.0) * (t - 2.0) / 6.0
            c1 = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
            c2 = -(t + 1.0) * t * (t - 2.0) / 2.0
            c3 = (t + 1.0) * t * (t - 1.0) / 6.0
            for j in range(nz):
                pj[j] = (
                    c0 * ptab[j, t0 - 1]
                    + c1 * ptab[j, t0]
                    + c2 * ptab[j, t0 + 1]
                    + c3 * ptab[j, t0 + 2]
                )
                dj[j] = (
                    c0 * dtab[j, t0 - 1]
                    + c1 * dtab[j, t0]
                    + c2 * dtab[j, t0 + 1]
                    + c3 * dtab[j, t0 + 2]
                )
            for b in range(nz):
                r = rhohat[b, p, q]
                rre[b] = r.real
                rim[b] = r.imag
            for a in range(nz):
                spr = 0.0
                spi = 0.0
                sdr = 0.0
                sdi = 0.0
                for b in range(a + 1):
                    pv = pj[a - b]
                    dv = dj[a - b]
                    spr += pv * rre[b]
                    spi += pv * rim[b]
                    sdr += dv * rre[b]
                    sdi += dv * rim[b]
                for b in range(a + 1, nz):
                    pv = pj[b - a]
                    dv = dj[b - a]
                    spr += pv * rre[b]
                    spi += pv * rim[b]
                    sdr -= dv * rre[b]
                    sdi -= dv * rim[b]
                phi[a] = complex(spr, spi)
                out[2, a, p, q] = complex(fac * sdr, fac * sdi)
            if p == 0 and q == 0:
                for a in range(nz):
                    out[0, a, p, q] = 0.0
                    out[1, a, p, q] = 0.0
            else:
                cx = 1j * fac * kx / k
                cy = 1j * fac * ky / k
                for a in range(nz):
                    out[0, a, p, q] = cx * phi[a]
                    out[1, a, p, q] = cy * phi[a]
