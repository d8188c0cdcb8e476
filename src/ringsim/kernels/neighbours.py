"""Cell grid and per-frame neighbour lists in the sheared frame.

At the start of a frame of length h every particle i gets a *displacement
allowance* l_i: a bound on how far it can move, relative to the shear flow at its
starting radius, during the frame.  The separation of a pair then obeys

    |R(s)| >= d0 (1 - 1.5 h) - l_i - l_j        (0 <= s <= h),

so only pairs with d0 (1 - 1.5 h) <= sigma_ij + l_i + l_j can touch; those are
listed.  When an impact leaves a particle able to move further than its allowance
the allowance is enlarged and the particle's list extended (symmetrically), so no
contact can be missed.  The grid is binned on the frame-start positions; radial
images are searched by shifting the query point by one box length and the shear
offset (:func:`ringsim.kernels.boundary.image_shift`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ringsim.kernels.boundary import image_shift

#: pairs closer than sigma - OVERLAP_TOLERANCE [r] count as overlapping
OVERLAP_TOLERANCE = 1e-9

STATUS_OK = 0
STATUS_LIST_FULL = 1
STATUS_FRAME_TOO_LONG = 2


@njit(cache=True)
def allowance_limit(lx, ly, h, radius_max):
    """Largest displacement allowance for which every pair has one nearest image.

    A pair can only touch within the frame if d0 (1 - 1.5 h) <= sigma + l_i + l_j;
    keeping that below half the shorter box side makes the periodic image of each
    candidate pair unique.  Particles needing more call for a shorter frame.
    """
    return 0.45 * (0.5 * min(lx, ly) * (1.0 - 1.5 * h) - 2.0 * radius_max)


@njit(cache=True)
def build_cells(r0, lx, ly, cell_size):
    """Sort frame-start positions into an ncx x ncy grid of columns (z unbounded).

    Returns
    -------
    start : ndarray, shape (ncx * ncy + 1,)
        Particles of cell c are ``order[start[c]:start[c + 1]]``.
    order : ndarray, shape (N,)
        Particle ids sorted by cell.
    ncx, ncy : int
    """
    n = r0.shape[0]
    ncx = max(1, int(lx / cell_size))
    ncy = max(1, int(ly / cell_size))
    cell_of = np.empty(n, dtype=np.int64)
    start = np.zeros(ncx * ncy + 1, dtype=np.int64)
    for i in range(n):
        ix = int((r0[i, 0] + 0.5 * lx) / lx * ncx)
        iy = int((r0[i, 1] + 0.5 * ly) / ly * ncy)
        ix = min(max(ix, 0), ncx - 1)
        iy = min(max(iy, 0), ncy - 1)
        c = ix * ncy + iy
        cell_of[i] = c
        start[c + 1] += 1
    for c in range(ncx * ncy):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1
    return start, order, ncx, ncy


@njit(cache=True)
def _has_entry(nb, nbimg, nbcount, i, j, n):
    for k in range(nbcount[i]):
        if nb[i, k] == j and nbimg[i, k] == n:
            return True
    return False


@njit(cache=True)
def search_neighbours(
    i,
    r0,
    radius,
    radius_max,
    allowance,
    allowance_max,
    lx,
    ly,
    offset,
    h,
    start,
    order,
    ncx,
    ncy,
    nb,
    nbimg,
    nbcount,
    extend,
    diag,
):
    """Find every partner (j, image n) that particle i could touch during the frame.

    With ``extend`` False (the frame build) only partners j > i are considered and
    each pair is appended to both lists, so every pair is examined once.  With
    ``extend`` True all partners are considered and missing entries are appended to
    both i's and j's lists.
    diag[0] counts overlapping pairs and diag[1] keeps the deepest overlap (build only).

    Returns
    -------
    int
        STATUS_OK, or STATUS_LIST_FULL if a list ran out of capacity.
    """
    inv_shrink = 1.0 / (1.0 - 1.5 * h)
    reach = (radius[i] + radius_max + allowance[i] + allowance_max) * inv_shrink
    base = radius[i] + allowance[i]
    cwx = lx / ncx
    half_ly = 0.5 * ly
    cwy = ly / ncy
    xi = r0[i, 0]
    yi = r0[i, 1]
    zi = r0[i, 2]
    cap = nb.shape[1]
    for n in range(-1, 2):
        dxs, dys, _ = image_shift(n, lx, offset)
        qx = xi - dxs
        qy = yi - dys
        if qx + reach < -0.5 * lx or qx - reach >= 0.5 * lx:
            continue
        ix0 = max(0, int(math.floor((qx - reach + 0.5 * lx) / cwx)))
        ix1 = min(ncx - 1, int(math.floor((qx + reach + 0.5 * lx) / cwx)))
        iy0 = int(math.floor((qy - reach + 0.5 * ly) / cwy))
        iy1 = int(math.floor((qy + reach + 0.5 * ly) / cwy))
        if iy1 - iy0 + 1 > ncy:
            iy1 = iy0 + ncy - 1
        for ix in range(ix0, ix1 + 1):
            for iyy in range(iy0, iy1 + 1):
                # cells past the y edges are periodic copies: shift their y instead
                # of reducing every separation to the minimal image
                wrap = (iyy // ncy) * ly
                c = ix * ncy + (iyy - (iyy // ncy) * ncy)
                for k in range(start[c], start[c + 1]):
                    j = order[k]
                    if not extend and j <= i:
                        continue
                    if j == i and n == 0:
                        continue
                    dx = r0[j, 0] + dxs - xi
                    lim = (base + radius[j] + allowance[j]) * inv_shrink
                    if dx > lim or dx < -lim:
                        continue
                    dy = r0[j, 1] + wrap - qy
                    if dy > half_ly or dy < -half_ly:
                        # the search window is wider than the box (very hot particles):
                        # take the nearest periodic copy, as the predictions do
                        dy -= ly * math.floor(dy / ly + 0.5)
                    if dy > lim or dy < -lim:
                        continue
                    dz = r0[j, 2] - zi
                    d2 = dx * dx + dy * dy + dz * dz
                    if d2 > lim * lim:
                        continue
                    sigma = radius[i] + radius[j]
                    if not extend:
                        # the pair (i, j, n) is the pair (j, i, -n): list it once
                        if nbcount[i] >= cap or nbcount[j] >= cap:
                            return STATUS_LIST_FULL
                        nb[i, nbcount[i]] = j
                        nbimg[i, nbcount[i]] = n
                        nbcount[i] += 1
                        nb[j, nbcount[j]] = i
                        nbimg[j, nbcount[j]] = -n
                        nbcount[j] += 1
                        if d2 < sigma * sigma:
                            depth = sigma - math.sqrt(d2)
                            if depth > OVERLAP_TOLERANCE:
                                diag[0] += 1.0
                            if depth > diag[1]:
                                diag[1] = depth
                    elif not _has_entry(nb, nbimg, nbcount, i, j, n):
                        if nbcount[i] >= cap or nbcount[j] >= cap:
                            return STATUS_LIST_FULL
                        nb[i, nbcount[i]] = j
                        nbimg[i, nbcount[i]] = n
                        nbcount[i] += 1
                        nb[j, nbcount[j]] = i
                        nbimg[j, nbcount[j]] = -n
                        nbcount[j] += 1
    return STATUS_OK


@njit(cache=True)
def frame_allowance(state, h, omegaz, growth):
    """Per-particle displacement allowances l_i for a frame of length h [r].

    Relative to the shear flow at its starting radius a particle moves at most
    |c| h + a_max h^2 / 2, with c its velocity relative to that flow and a_max its
    acceleration bound; the allowance is ``growth`` times that, floored at the mean,
    so that most impacts do not force a list extension.
    """
    n = state.shape[0]
    out = np.empty(n)
    total = 0.0
    for i in range(n):
        x = state[i, 0]
        u = state[i, 3]
        cy = state[i, 4] + 1.5 * x
        w = state[i, 5]
        speed = math.sqrt(u * u + cy * cy + w * w)
        a = math.sqrt(
            5.0 * (u * u + 4.0 * cy * cy)
            + omegaz * omegaz * (w * w + omegaz * omegaz * state[i, 2] * state[i, 2])
        )
        out[i] = speed * h + 0.5 * a * h * h
        total += out[i]
    mean = total / n
    for i in range(n):
        out[i] = max(growth * out[i], mean)
    return out


@njit(cache=True)
def build_neighbour_lists(r0, radius, allowance, lx, ly, offset, h, nb, nbimg, nbcount, diag):
    """Neighbour lists of all particles for one frame; also checks all pairs for overlap.

    Parameters
    ----------
    r0 : ndarray, shape (N, 3)
        Frame-start positions, inside the box [r].
    nb, nbimg, nbcount : ndarrays, shapes (N, cap), (N, cap), (N,)
        Output: partner ids, their radial image index n, list lengths.

    Returns
    -------
    (status, start, order, ncx, ncy)
    """
    shrink = 1.0 - 1.5 * h
    amax = allowance.max()
    rmax = radius.max()
    cell = (2.0 * rmax + 2.0 * amax) / shrink
    start, order, ncx, ncy = build_cells(r0, lx, ly, cell)
    nbcount[:] = 0
    for i in range(r0.shape[0]):
        st = search_neighbours(
            i,
            r0,
            radius,
            rmax,
            allowance,
            amax,
            lx,
            ly,
            offset,
            h,
            start,
            order,
            ncx,
            ncy,
            nb,
            nbimg,
            nbcount,
            False,
            diag,
        )
        if st != STATUS_OK:
            return st, start, order, ncx, ncy
    return STATUS_OK, start, order, ncx, ncy
