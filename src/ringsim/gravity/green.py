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
#: mode kinds in :func:`apply_green`: dropped, the mean (k = 0), an ordinary wave
DEAD, MEAN, WAVE = 0, 1, 2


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
def _plane_sums(pj, dj, rr, a, sp, sd):
    """Plane a's sums over the planes b of one grid row, all columns at once.

    sp[m] = sum_b P(|a - b|)[m] rr[b, m], sd[m] = sum_b sign(a - b) D(|a - b|)[m]
    rr[b, m] (sign(0) = +1), each taken in the order b = 0 .. n_z - 1.
    """
    nz, m2 = rr.shape
    for m in range(m2):
        sp[m] = 0.0
        sd[m] = 0.0
    for b in range(a + 1):
        for m in range(m2):
            sp[m] += pj[a - b, m] * rr[b, m]
        for m in range(m2):
            sd[m] += dj[a - b, m] * rr[b, m]
    for b in range(a + 1, nz):
        for m in range(m2):
            sp[m] += pj[b - a, m] * rr[b, m]
        for m in range(m2):
            sd[m] -= dj[b - a, m] * rr[b, m]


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

    Notes
    -----
    The work is done one grid row (fixed kappa_x) at a time, with the modes of the
    row as the innermost loop: every mode of a row goes through the same plane sums,
    so that loop runs over contiguous memory in SIMD lanes.  Each mode's sums are
    still taken in plane order, so the result is bit for bit that of a loop over
    modes with the plane sums innermost.
    """
    nz, nx, nyh = rhohat.shape
    ny = 2 * (nyh - 1)
    hx = lx / nx
    hy = ly / ny
    pref = g * math.pi / (hx * hy)
    kmax = A_MAX / rs
    # per row, with real and imaginary parts side by side (column 2q, 2q + 1 for
    # mode q): the interpolated kernels P, D [plane separation, column], the plane
    # spectra [plane, column] and the plane sums; each inner loop touches only three
    # arrays, which is what lets LLVM vectorise it
    m2 = 2 * nyh
    pj = np.empty((nz, m2))
    dj = np.empty((nz, m2))
    rr = np.empty((nz, m2))
    sp = np.empty(m2)
    sd = np.empty(m2)
    fac = np.empty(nyh)
    cx = np.empty(nyh, dtype=np.complex128)
    cy = np.empty(nyh, dtype=np.complex128)
    kind = np.empty(nyh, dtype=np.int64)  # DEAD, MEAN or WAVE
    t0s = np.empty(nyh, dtype=np.int64)
    cw = np.empty((4, nyh))
    for p in range(nx):
        pp = p if p < nx // 2 else p - nx
        kapx = 2.0 * math.pi * pp / lx
        for q in range(nyh):
            kapy = 2.0 * math.pi * q / ly
            kx = kapx + s * kapy
            ky = kapy
            k = math.sqrt(kx * kx + ky * ky)
            # Nyquist rows (keep the ik gradient odd) and filtered-out modes vanish
            if p == nx // 2 or q == ny // 2 or k >= kmax:
                kind[q] = DEAD
                k = 0.0
            else:
                kind[q] = WAVE if k > 0.0 else MEAN
            f = pref
            if deconvolve:
                w = _sinc(0.5 * kapx * hx) * _sinc(0.5 * kapy * hy)
                w2 = w * w
                wp = 1.0
                for _ in range(order):
                    wp *= w2
                f /= wp
            fac[q] = f
            if kind[q] == WAVE:
                cx[q] = 1j * f * kx / k
                cy[q] = 1j * f * ky / k
            # cubic Lagrange weights of the K table at k
            u = k / h
            t0 = int(math.floor(u))
            if t0 < 1:
                t0 = 1
            t = u - t0
            t0s[q] = t0
            cw[0, q] = -t * (t - 1.0) * (t - 2.0) / 6.0
            cw[1, q] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
            cw[2, q] = -(t + 1.0) * t * (t - 2.0) / 2.0
            cw[3, q] = (t + 1.0) * t * (t - 1.0) / 6.0
        for j in range(nz):
            for q in range(nyh):
                t0 = t0s[q]
                pv = (
                    cw[0, q] * ptab[j, t0 - 1]
                    + cw[1, q] * ptab[j, t0]
                    + cw[2, q] * ptab[j, t0 + 1]
                    + cw[3, q] * ptab[j, t0 + 2]
                )
                dv = (
                    cw[0, q] * dtab[j, t0 - 1]
                    + cw[1, q] * dtab[j, t0]
                    + cw[2, q] * dtab[j, t0 + 1]
                    + cw[3, q] * dtab[j, t0 + 2]
                )
                pj[j, 2 * q] = pv
                pj[j, 2 * q + 1] = pv
                dj[j, 2 * q] = dv
                dj[j, 2 * q + 1] = dv
        for b in range(nz):
            for q in range(nyh):
                r = rhohat[b, p, q]
                rr[b, 2 * q] = r.real
                rr[b, 2 * q + 1] = r.imag
        for a in range(nz):
            _plane_sums(pj, dj, rr, a, sp, sd)
            for q in range(nyh):
                if kind[q] == WAVE:
                    phi = complex(sp[2 * q], sp[2 * q + 1])
                    out[0, a, p, q] = cx[q] * phi
                    out[1, a, p, q] = cy[q] * phi
                else:  # the mean field has no in-plane part
                    out[0, a, p, q] = 0.0
                    out[1, a, p, q] = 0.0
                if kind[q] == DEAD:
                    out[2, a, p, q] = 0.0
                else:
                    out[2, a, p, q] = complex(fac[q] * sd[2 * q], fac[q] * sd[2 * q + 1])
