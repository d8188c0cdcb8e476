"""Short-range pair accelerations over the sheared images (Numba cell list).

Pairs closer than r_cut interact with the complementary kernel of the Gaussian
split, a = -G m_j d S(|d| / (2 r_s)) / |d|^3 (:func:`ringsim.gravity.special.
short_range_factor`), or, for the "cut" variant, with plain Newton (S = 1).

The kernel is evaluated as G S / r^3 = G [1 / r^3 - Q(v)] with v = 2 r^2 / r_cut^2 - 1
in [-1, 1]: since 1 - S(u) = u^3 P(u^2) with P entire, Q(v) = P(u^2) / (8 r_s^3) is
smooth on the whole range and a fixed polynomial of degree :data:`DEGREE` (a Chebyshev
fit converted to powers of v, :func:`kernel_polynomial`) gives S to ~1e-13 for
r_cut / r_s <= 5.5 and better than :data:`MAX_KERNEL_ERROR` up to r_cut / r_s = 8.
(Plain Newton has Q = 0.)  A polynomial, unlike a table, needs no gathered loads, so
the candidate loop runs in SIMD lanes.

Particles are binned in (x, y) cells of r_cut / :data:`CELLS_X` by r_cut / :data:`CELLS_Y`
(at least) with :func:`ringsim.kernels.neighbours.build_grid`; partners in the radial images
n = -1, 0, 1 are found by shifting the query point by
:func:`ringsim.kernels.boundary.image_shift`.  In each x column of the stencil only the
cells within reach of the disk |d| < r_cut are taken, and since cells of one column
are consecutive in memory they are one contiguous run of the sorted arrays (two or
three across the azimuthal wrap, each with its own shift by L_y).  With
r_cut < min(L_x, L_y)/2 each pair has at most one image within r_cut, so every pair
(i, j, n) is visited once (j > i in cell order) and applied to both particles: the
pair part conserves momentum to round-off.

The driver (:func:`pair_accelerations`) is plain
Python over the kernels, with threads from a pool (the kernels release the GIL): the
candidate loops are compiled with ``fastmath`` (their sums reordered into SIMD lanes),
and a fastmath kernel called from another compiled function came out differently in the
process that compiled it than in the processes that loaded it from numba's cache
(differences of 1e-16 relative, enough to make two runs of one command part after a few
tenths of an orbit). Called from Python, each kernel runs the same machine code whether
just compiled or loaded (``tests/test_gravity.py`` checks this across processes).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import njit

from ringsim.gravity.special import short_range_factor
from ringsim.kernels.boundary import image_shift, minimal_image
from ringsim.kernels.neighbours import build_grid

#: degree of the kernel polynomial Q(v)
DEGREE = 20
#: largest accepted error of the fitted S(r) (absolute; S <= 1)
MAX_KERNEL_ERROR = 1e-9
#: cells per r_cut in the pair search, radially and azimuthally: a narrow azimuthal
#: cell lets a column's run follow the disk closely, a wide radial one makes it long
CELLS_X = 1
CELLS_Y = 8

#: kernels that allocate nothing: no reference counting; fastmath lets the sums of
#: the candidate loops be reordered into SIMD lanes
_pair_kernel = njit(cache=True, _nrt=False, fastmath=True, error_model="numpy", nogil=True)
_pair_inline = njit(cache=True, _nrt=False, fastmath=True, error_model="numpy", inline="always")


def kernel_polynomial(rcut: float, rs: float, newton: bool) -> tuple[float, ...]:
    """Coefficients c_0 .. c_DEGREE of Q(v) = sum_d c_d v^d [m^-3] (module docstring).

    Parameters
    ----------
    rcut, rs : float
        Cutoff and split scale [m].
    newton : bool
        Plain Newton within r_cut (the "cut" variant): all coefficients zero.

    Raises
    ------
    ValueError
        If r_cut / r_s is so large that the fit misses S by more than
        :data:`MAX_KERNEL_ERROR`.
    """
    if newton:
        return (0.0,) * (DEGREE + 1)
    from numpy.polynomial import chebyshev

    umax = rcut / (2.0 * rs)
    # P(u^2) = (1 - S(u)) / u^3 at Chebyshev points of v (series form near u = 0)
    nodes = np.cos(np.pi * (np.arange(4 * DEGREE) + 0.5) / (4 * DEGREE))
    p = np.array([_p_of_u(umax * math.sqrt(0.5 * (v + 1.0))) for v in nodes])
    coef = chebyshev.cheb2poly(chebyshev.chebfit(nodes, p, DEGREE)) / (8.0 * rs**3)
    # check S on a fine grid in r
    r = np.linspace(0.0, rcut, 4001)
    v = 2.0 * r**2 / rcut**2 - 1.0
    s_fit = 1.0 - (r**3) * np.polynomial.polynomial.polyval(v, coef)
    s_true = np.array([short_range_factor(x / (2.0 * rs)) for x in r])
    err = float(np.max(np.abs(s_fit - s_true)))
    if not err <= MAX_KERNEL_ERROR:
        raise ValueError(
            f"pair kernel: r_cut / r_s = {rcut / rs:.3g} is too large for the degree-{DEGREE}"
            f" fit (S off by {err:.1e} > {MAX_KERNEL_ERROR:g}); use r_cut / r_s <= 8"
        )
    return tuple(float(c) for c in coef)


def _p_of_u(u: float) -> float:
    """(1 - S(u)) / u^3, by its Taylor series where the difference would cancel."""
    if u < 0.05:
        # 1 - S(u) = (2/sqrt(pi)) (2u^3/3 - 2u^5/5 + u^7/7 - ...)
        return 2.0 / math.sqrt(math.pi) * (2.0 / 3.0 - 0.4 * u**2 + u**4 / 7.0 - u**6 / 27.0)
    return (1.0 - short_range_factor(u)) / u**3


def pair_accelerations(pos, mass, lx, ly, offset, rcut, g, poly, out, nthreads=1):
    """Add the pair accelerations of all pairs within ``rcut`` to ``out``.

    The particles are gathered in cell order so that the inner loops read contiguous
    memory; pair (i, j, n) is taken once, for j > i in that order, and applied to both.
    With ``nthreads`` > 1 the query particles are split into that many consecutive
    ranges of the cell order, one per thread; each range sums into its own copy of the
    accelerations (the reactions reach partners of other ranges), added up in range
    order afterwards, so the result is deterministic for a given ``nthreads`` and
    differs from one thread only by the order of the floating-point sums.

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
    poly : tuple of float
        :func:`kernel_polynomial` for this rcut.
    out : ndarray, shape (N, 3)
        Accelerations [m s^-2], incremented.
    nthreads : int
        Threads of the pair sum.

    Returns
    -------
    int
        Number of pairs within rcut.
    """
    n = pos.shape[0]
    start, order, ncx, ncy = _search_grid(pos, lx, ly, rcut)
    # structure of arrays in cell order: x, y, z, m; the accelerations beside it
    soa = np.empty((4, n))
    _gather(pos, mass, order, soa)
    nt = max(1, min(int(nthreads), n))
    acc = np.zeros((nt, 3, n))
    coef = np.empty((nt, n))  # each range's candidates' coefficients within one run
    bounds = [(n * c) // nt for c in range(nt + 1)]

    def pair_range(c: int) -> int:
        return _pair_sum(
            soa, acc[c], start, ncx, ncy, lx, ly, offset, rcut, g, poly, coef[c],
            bounds[c], bounds[c + 1],
        )  # fmt: skip

    if nt == 1:
        npairs = pair_range(0)
    else:
        npairs = sum(_pool(nt).map(pair_range, range(nt)))
    for c in range(nt):
        _scatter_add(acc[c], order, out)
    return int(npairs)


_POOLS: dict[int, ThreadPoolExecutor] = {}


def _pool(nthreads: int) -> ThreadPoolExecutor:
    """One pool per thread count, kept for the process (a kick every frame)."""
    if nthreads not in _POOLS:
        _POOLS[nthreads] = ThreadPoolExecutor(nthreads, thread_name_prefix="ringsim-pairs")
    return _POOLS[nthreads]


@njit(cache=True)
def _search_grid(pos, lx, ly, rcut):
    """The pair search's cells (r_cut / CELLS_X by r_cut / CELLS_Y at least) and the
    particles binned in them: ``(start, order, ncx, ncy)`` (:func:`build_grid`)."""
    ncx = max(1, int(lx * CELLS_X / rcut))
    ncy = max(1, int(ly * CELLS_Y / rcut))
    start, order = build_grid(pos, lx, ly, ncx, ncy)
    return start, order, ncx, ncy


@_pair_kernel
def _gather(pos, mass, order, soa):
    """soa[:, k] = (x, y, z, m) of particle order[k]: the cell-sorted copy."""
    for k in range(order.shape[0]):
        j = order[k]
        soa[0, k] = pos[j, 0]
        soa[1, k] = pos[j, 1]
        soa[2, k] = pos[j, 2]
        soa[3, k] = mass[j]


@_pair_kernel
def _scatter_add(acc, order, out):
    """out[order[k]] += the accelerations acc[:, k] summed in cell order."""
    for k in range(order.shape[0]):
        j = order[k]
        out[j, 0] += acc[0, k]
        out[j, 1] += acc[1, k]
        out[j, 2] += acc[2, k]


@_pair_kernel
def _pair_sum(soa, acc, start, ncx, ncy, lx, ly, offset, rcut, g, poly, coef, i_begin, i_end):
    """Pair sums of the query particles i_begin .. i_end - 1 over cell-sorted particles
    ``soa`` (rows x, y, z, m) into ``acc`` (rows a_x, a_y, a_z, same order).

    For particle i, each radial image n and each x column of cells within r_cut of
    the image point, the column's cells within reach of the disk are one to three
    contiguous runs of the sorted arrays (split where the stencil crosses the
    azimuthal wrap); :func:`_run_sum` does a run.  Only partners after i count.
    """
    px = soa[0]
    py = soa[1]
    pz = soa[2]
    pm = soa[3]
    cwx = lx / ncx
    cwy = ly / ncy
    rc2 = rcut * rcut
    npairs = 0
    for i in range(i_begin, i_end):
        zi = pz[i]
        mi = pm[i]
        axi = 0.0
        ayi = 0.0
        azi = 0.0
        for nimg in range(-1, 2):
            dxs, dys, _ = image_shift(nimg, lx, offset)
            qx = px[i] - dxs
            if qx + rcut < -0.5 * lx or qx - rcut >= 0.5 * lx:
                continue
            # the image point's y, brought back into [-L_y/2, L_y/2) (y is periodic),
            # so that the stencil reaches at most one box length past either edge
            qy = minimal_image(py[i] - dys, ly)
            ix0 = max(0, int(math.floor((qx - rcut + 0.5 * lx) / cwx)))
            ix1 = min(ncx - 1, int(math.floor((qx + rcut + 0.5 * lx) / cwx)))
            for ix in range(ix0, ix1 + 1):
                # the disk's azimuthal half-width over this column
                xlo = -0.5 * lx + ix * cwx
                gap = max(0.0, xlo - qx, qx - (xlo + cwx))
                if gap >= rcut:
                    continue
                reach = math.sqrt(rc2 - gap * gap)
                iy0 = int(math.floor((qy - reach + 0.5 * ly) / cwy))
                iy1 = int(math.floor((qy + reach + 0.5 * ly) / cwy))
                base = ix * ncy
                if iy1 - iy0 + 1 > ncy:
                    # the reach covers the whole column (r_cut near L_y / 2, as for the
                    # "cut" variant): take the one box length of cells from qy - L_y/2 to
                    # qy + L_y/2 instead, which holds every minimal image.  Its first and
                    # last cells are one cell seen twice, with shifts differing by L_y;
                    # at most one of the two images is within r_cut <= L_y / 2, so no
                    # pair is counted twice.
                    iy0 = int(math.floor(qy / cwy))
                    iy1 = iy0 + ncy
                # stencil cells iy < 0 are the column's top cells seen across the
                # azimuthal wrap (their particles at y - L_y), iy >= ncy its bottom ones
                for part in range(3):
                    if part == 0:
                        lo_c, hi_c, wrap, shift = iy0, min(iy1, -1), ly, ncy
                    elif part == 1:
                        lo_c, hi_c, wrap, shift = max(iy0, 0), min(iy1, ncy - 1), 0.0, 0
                    else:
                        lo_c, hi_c, wrap, shift = max(iy0, ncy), iy1, -ly, -ncy
                    if hi_c < lo_c:
                        continue
                    lo = max(start[base + lo_c + shift], i + 1)
                    hi = start[base + hi_c + shift + 1]
                    if hi <= lo:
                        continue
                    sx, sy, sz, cnt = _run_sum(
                        lo, hi, qx, qy + wrap, zi, mi, rc2, g, poly, soa, acc, coef
                    )
                    axi += sx
                    ayi += sy
                    azi += sz
                    npairs += cnt
        acc[0, i] += axi
        acc[1, i] += ayi
        acc[2, i] += azi
    return npairs


@_pair_inline
def _coefficient(r2, rc2, g, poly, newton):
    """G S(r) / r^3 [s^-2 kg^-1] at squared separation r2 < rc2, else 0 (also at r = 0).

    Branch-free: outside, the kernel is evaluated at r_cut and discarded.
    """
    inside = (r2 < rc2) & (r2 > 0.0)
    r2s = r2 if inside else rc2
    r = math.sqrt(r2s)
    v = 2.0 * r2s / rc2 - 1.0
    if newton:
        return g / (r2s * r) if inside else 0.0
    return g * (1.0 / (r2s * r) - _horner(v, poly)) if inside else 0.0


@_pair_inline
def _horner(v, c):
    """sum_d c[d] v^d for the DEGREE + 1 = 21 coefficients ``c`` (a tuple).

    Written out with constant indices: a loop over a tuple index would make numba
    copy the tuple to memory, and the candidate loop would no longer vectorise.
    """
    q = c[20]
    q = q * v + c[19]
    q = q * v + c[18]
    q = q * v + c[17]
    q = q * v + c[16]
    q = q * v + c[15]
    q = q * v + c[14]
    q = q * v + c[13]
    q = q * v + c[12]
    q = q * v + c[11]
    q = q * v + c[10]
    q = q * v + c[9]
    q = q * v + c[8]
    q = q * v + c[7]
    q = q * v + c[6]
    q = q * v + c[5]
    q = q * v + c[4]
    q = q * v + c[3]
    q = q * v + c[2]
    q = q * v + c[1]
    q = q * v + c[0]
    return q


@_pair_inline
def _run_sum(lo, hi, qx, qy, zi, mi, rc2, g, poly, soa, acc, coef):
    """:func:`_run_sum_kernel`, without the polynomial for plain Newton (Q = 0)."""
    if poly[DEGREE] == 0.0 and poly[0] == 0.0:
        return _run_sum_kernel(lo, hi, qx, qy, zi, mi, rc2, g, poly, True, soa, acc, coef)
    return _run_sum_kernel(lo, hi, qx, qy, zi, mi, rc2, g, poly, False, soa, acc, coef)


@_pair_inline
def _run_sum_kernel(lo, hi, qx, qy, zi, mi, rc2, g, poly, newton, soa, acc, coef):
    """Pairs of the query point (qx, qy, zi) with sorted particles lo .. hi - 1.

    Two branch-free passes that LLVM runs in SIMD lanes: the first gives every
    candidate its coefficient (zero outside r_cut) in ``coef`` and sums the query
    particle's acceleration, the second adds the partners' reactions, one component
    per loop.  (The loops index zero-based views: with ``a[lo + k]`` numba's
    negative-index handling keeps a store loop from vectorising.)

    Returns
    -------
    (sx, sy, sz, count) : the query particle's acceleration sums and the pairs found.
    """
    px = soa[0, lo:hi]
    py = soa[1, lo:hi]
    pz = soa[2, lo:hi]
    pm = soa[3, lo:hi]
    sx = 0.0
    sy = 0.0
    sz = 0.0
    cnt = 0
    for k in range(hi - lo):
        dx = qx - px[k]
        dy = qy - py[k]
        dz = zi - pz[k]
        c = _coefficient(dx * dx + dy * dy + dz * dz, rc2, g, poly, newton)
        cnt += 1 if c != 0.0 else 0
        coef[k] = c
        cj = c * pm[k]
        sx -= cj * dx
        sy -= cj * dy
        sz -= cj * dz
    if cnt > 0:
        _add_reaction(acc[0, lo:hi], coef, mi, qx, px)
        _add_reaction(acc[1, lo:hi], coef, mi, qy, py)
        _add_reaction(acc[2, lo:hi], coef, mi, zi, pz)
    return sx, sy, sz, cnt


@_pair_inline
def _add_reaction(acc, coef, mi, q, p):
    """acc[k] += coef[k] m_i (q - p[k]): the query particle's pull on each partner."""
    for k in range(acc.shape[0]):
        acc[k] += (coef[k] * mi) * (q - p[k])
