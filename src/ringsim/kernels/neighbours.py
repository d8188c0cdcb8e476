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

from ringsim.kernels.boundary import image_shift, minimal_image

#: pairs closer than sigma - OVERLAP_TOLERANCE [r] count as overlapping
OVERLAP_TOLERANCE = 1e-9

STATUS_OK = 0
STATUS_LIST_FULL = 1


@njit(cache=True)
def build_cells(r0, lx, ly, cell_size):
    """Bin frame-start positions into an ncx x ncy grid of columns (z unbounded).

    Returns
    -------
    head : ndarray, shape (ncx * ncy,)
        First particle of each cell (-1 if empty).
    nxt : ndarray, shape (N,)
        Next particle in the same cell (-1 at the end).
    ncx, ncy : int
    """
    ncx = max(1, int(lx / cell_size))
    ncy = max(1, int(ly / cell_size))
    head = np.full(ncx * ncy, -1, dtype=np.int64)
    nxt = np.full(r0.shape[0], -1, dtype=np.int64)
    for i in range(r0.shape[0]):
        ix = int((r0[i, 0] + 0.5 * lx) / lx * ncx)
        iy = int((r0[i, 1] + 0.5 * ly) / ly * ncy)
        ix = min(max(ix, 0), ncx - 1)
        iy = min(max(iy, 0), ncy - 1)
        c = ix * ncy + iy
        nxt[i] = head[c]
        head[c] = i
    return head, nxt, ncx, ncy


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
    head,
    nxt,
    ncx,
    ncy,
    nb,
    nbimg,
    nbcount,
    extend,
    diag,
):
    """Find every partner (j, image n) that particle i could touch during the frame.

    With ``extend`` False the partners are written to i's list (the frame build,
    where each particle searches for itself and lists come out symmetric).  With
    ``extend`` True, missing entries are appended to both i's and j's lists.
    diag[0] counts overlapping pairs and diag[1] keeps the deepest overlap (build only).

    Returns
    -------
    int
        STATUS_OK, or STATUS_LIST_FULL if a list ran out of capacity.
    """
    shrink = 1.0 - 1.5 * h
    reach = (radius[i] + radius_max + allowance[i] + allowance_max) / shrink
    cwx = lx / ncx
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
                iy = iyy % ncy
                j = head[ix * ncy + iy]
                while j >= 0:
                    if j != i or n != 0:
                        dx = r0[j, 0] + dxs - xi
                        dy = minimal_image(r0[j, 1] + dys - yi, ly)
                        dz = r0[j, 2] - zi
                        d = math.sqrt(dx * dx + dy * dy + dz * dz)
                        sigma = radius[i] + radius[j]
                        if d * shrink <= sigma + allowance[i] + allowance[j]:
                            if not extend:
                                if nbcount[i] >= cap:
                                    return STATUS_LIST_FULL
                                nb[i, nbcount[i]] = j
                                nbimg[i, nbcount[i]] = n
                                nbcount[i] += 1
                                depth = sigma - d
                                if depth > OVERLAP_TOLERANCE and i < j:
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
                    j = nxt[j]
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
    (status, head, nxt, ncx, ncy)
    """
    shrink = 1.0 - 1.5 * h
    amax = allowance.max()
    rmax = radius.max()
    cell = (2.0 * rmax + 2.0 * amax) / shrink
    head, nxt, ncx, ncy = build_cells(r0, lx, ly, cell)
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
            head,
            nxt,
            ncx,
            ncy,
            nb,
            nbimg,
            nbcount,
            False,
            diag,
        )
        if st != STATUS_OK:
            return st, head, nxt, ncx, ncy
    return STATUS_OK, head, nxt, ncx, ncy
