"""Cell grid and per-frame neighbour lists in the sheared frame.

At the start of a frame of length h every particle i gets a *displacement
allowance* l_i: a bound on how far it can move, relative to the shear flow at its
starting radius, during the frame.  The separation of a pair then obeys

    |R(s)| >= |R0 + s (0, -1.5 dx, 0)| - l_i - l_j  >=  d0 (1 - 1.5 h) - l_i - l_j

for 0 <= s <= h (dx: the radial component of R0), so only pairs whose shear-flow
separation comes within sigma_ij + l_i + l_j during the frame can touch
(:func:`ringsim.kernels.boundary.sheared_closest_sq`); those are listed.  The looser
d0 (1 - 1.5 h) bound sizes the cells and filters candidates first; the sheared one
drops the pairs that the shear pulls apart, 15-18 % of the candidates in a dense layer.

When an impact leaves a particle able to move further than its allowance, the
allowance is enlarged and the particle's list extended (symmetrically), so no contact
can be missed.  The grid is binned on the frame-start positions; radial
images are searched by shifting the query point by one box length and the shear
offset (:func:`ringsim.kernels.boundary.image_shift`).

The frame build (:func:`build_neighbour_lists`) works in two passes:

1. a *half stencil* over a cell-sorted structure-of-arrays copy of the positions:
   cells are as wide as the largest reach of an ordinary pair, so each pair of
   ordinary particles sits in the same or in adjacent cells and is met exactly once
   by visiting, for every cell, itself and four of its eight neighbours;
2. the few *outliers* (allowance above ``OUTLIER_FACTOR`` times the mean: hot
   particles) are searched on their own with their full reach, so that one hot
   particle does not widen everybody's cells.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from ringsim.kernels.boundary import image_shift, pair_shrink, shear_velocity, sheared_out_of_reach
from ringsim.kernels.jit import no_refcount
from ringsim.kernels.layout import DIAG_MAX_OVERLAP, DIAG_OVERLAP_PAIRS

#: pairs closer than sigma - OVERLAP_TOLERANCE [r] count as overlapping
OVERLAP_TOLERANCE = 1e-9
#: particles whose allowance exceeds this multiple of the mean are searched alone
OUTLIER_FACTOR = 2.0

#: neighbour lists: partner ids (N, cap), their radial images (N, cap), lengths (N,)
Lists = namedtuple("Lists", ["nb", "nbimg", "nbcount"])
#: the cell grid of the frame-start positions (:func:`build_cells`): particles of cell
#: c are ``order[start[c]:start[c + 1]]``, on ncx x ncy cells
Grid = namedtuple("Grid", ["start", "order", "ncx", "ncy"])

#: work arrays of the frame build, allocated once per particle number (:func:`build_work`):
#: cell of each particle and particle ids sorted by cell (N,), the cell-sorted copy
#: of positions and b = r + l (N,) each
#: of positions and b = r + l (N,) each; and every listed pair once, in the order the
#: build found it (partner ids i, j and the image n of j, capacity N cap / 2), with
#: ``pair_count[0]`` pairs, for a first prediction in one sequential pass
BuildWork = namedtuple(
    "BuildWork",
    ["cell_of", "order", "xs", "ys", "zs", "bs", "full_b", "pair_i", "pair_j", "pair_img",
     "pair_count"],
)  # fmt: skip

STATUS_OK = 0
STATUS_LIST_FULL = 1
STATUS_FRAME_TOO_LONG = 2


def build_work(n: int, capacity: int) -> BuildWork:
    """Work arrays for :func:`build_neighbour_lists`: ``n`` particles, lists of ``capacity``."""
    n_pairs = n * capacity // 2 + 1  # every pair takes a slot in two lists
    return BuildWork(
        np.empty(n, dtype=np.int64),
        np.empty(n, dtype=np.int64),
        *(np.empty(n) for _ in range(5)),
        np.empty(n_pairs, dtype=np.int32),
        np.empty(n_pairs, dtype=np.int32),
        np.empty(n_pairs, dtype=np.int8),
        np.zeros(1, dtype=np.int64),
    )


@njit(cache=True)
def allowance_limit(lx, ly, h, radius_max):
    """Largest displacement allowance for which every pair has one nearest image.

    A pair can only touch within the frame if d0 (1 - 1.5 h) <= sigma + l_i + l_j;
    keeping that below half the shorter box side makes the periodic image of each
    candidate pair unique.  Particles needing more call for a shorter frame.
    """
    return 0.45 * (0.5 * min(lx, ly) * pair_shrink(h) - 2.0 * radius_max)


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
    order = np.empty(n, dtype=np.int64)
    start, ncx, ncy = sort_into_cells(r0, lx, ly, cell_size, np.empty(n, dtype=np.int64), order)
    return start, order, ncx, ncy


@njit(cache=True)
def build_grid(r0, lx, ly, ncx, ncy):
    """:func:`build_cells` on a given ncx x ncy grid (cells need not be square).

    Returns
    -------
    (start, order) as in :func:`build_cells`.
    """
    n = r0.shape[0]
    order = np.empty(n, dtype=np.int64)
    start = np.zeros(ncx * ncy + 1, dtype=np.int64)
    _count_into_cells(r0, lx, ly, ncx, ncy, np.empty(n, dtype=np.int64), order, start)
    return start, order


@njit(cache=True)
def sort_into_cells(r0, lx, ly, cell_size, cell_of, order):
    """:func:`build_cells` into given work arrays ``cell_of`` and ``order`` (shape (N,)).

    Returns
    -------
    (start, ncx, ncy)
        ``start`` (shape (ncx * ncy + 1,)) is the one array allocated.
    """
    ncx = max(1, int(lx / cell_size))
    ncy = max(1, int(ly / cell_size))
    start = np.zeros(ncx * ncy + 1, dtype=np.int64)
    _count_into_cells(r0, lx, ly, ncx, ncy, cell_of, order, start)
    return start, ncx, ncy


@no_refcount
def _count_into_cells(r0, lx, ly, ncx, ncy, cell_of, order, start):
    n = r0.shape[0]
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
    # stable counting sort, start[c] as the fill pointer of cell c ...
    for i in range(n):
        c = cell_of[i]
        order[start[c]] = i
        start[c] += 1
    # ... which leaves start[c] at the old start[c + 1]: shift back
    for c in range(ncx * ncy - 1, -1, -1):
        start[c + 1] = start[c]
    start[0] = 0


@no_refcount
def _has_entry(lists, i, j, n):
    nb, nbimg, nbcount = lists
    for k in range(nbcount[i]):
        if nb[i, k] == j and nbimg[i, k] == n:
            return True
    return False


@njit(cache=True, inline="always")
def _list_pair(lists, i, j, n):
    """Append the pair (i, image n of j) to both lists; False if one of them is full.

    The pair (i, j, n) is the pair (j, i, -n): j's list gets the opposite image.
    """
    nb, nbimg, nbcount = lists
    cap = nb.shape[1]
    if nbcount[i] >= cap or nbcount[j] >= cap:
        return False
    nb[i, nbcount[i]] = j
    nbimg[i, nbcount[i]] = n
    nbcount[i] += 1
    nb[j, nbcount[j]] = i
    nbimg[j, nbcount[j]] = -n
    nbcount[j] += 1
    return True


@no_refcount
def search_neighbours(
    i, r0, radius, radius_max, allowance, allowance_max, box, h, grid, lists, extend, diag,
    ordinary_max=-1.0,
):  # fmt: skip
    """Find every partner (j, image n) that particle i could touch during the frame.

    With ``extend`` False (the frame build) a partner j is taken if it is an
    *ordinary* particle (allowance <= ``ordinary_max``, listed by the half stencil
    with everybody but the outliers) or if j > i, and each pair is appended to both
    lists, so every pair is examined once.  With the default ``ordinary_max`` every
    particle counts as an outlier: only j > i.  With ``extend`` True all partners are
    considered and missing entries are appended to both i's and j's lists.
    diag[DIAG_OVERLAP_PAIRS] counts overlapping pairs and diag[DIAG_MAX_OVERLAP]
    keeps the deepest overlap (build only).

    Returns
    -------
    int
        STATUS_OK, or STATUS_LIST_FULL if a list ran out of capacity.
    """
    lx, ly, offset = box.lx, box.ly, box.offset0
    start, order, ncx, ncy = grid
    inv_shrink = 1.0 / pair_shrink(h)
    reach = (radius[i] + radius_max + allowance[i] + allowance_max) * inv_shrink
    base = radius[i] + allowance[i]
    cwx = lx / ncx
    half_ly = 0.5 * ly
    cwy = ly / ncy
    xi = r0[i, 0]
    yi = r0[i, 1]
    zi = r0[i, 2]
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
                    if not extend and j <= i and allowance[j] > ordinary_max:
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
                    b = base + radius[j] + allowance[j]
                    if sheared_out_of_reach(dx, dy, dz, d2, b, h):
                        continue  # the shear keeps them apart
                    sigma = radius[i] + radius[j]
                    if not extend:
                        if not _list_pair(lists, i, j, n):
                            return STATUS_LIST_FULL
                        if d2 < sigma * sigma:
                            _record_overlap(sigma - math.sqrt(d2), diag)
                    elif not _has_entry(lists, i, j, n):
                        if not _list_pair(lists, i, j, n):
                            return STATUS_LIST_FULL
    return STATUS_OK


@njit(cache=True, inline="always")
def _record_pair(work, i, j, n):
    """Append the listed pair (i, image n of j) to the build's pair record.

    Stored from the smaller id, (j, image -n of i) if j < i: a pair's relative state is
    then computed in the same floating-point order whichever particle found it.
    """
    k = work.pair_count[0]
    if j < i:
        i, j, n = j, i, -n
    work.pair_i[k] = i
    work.pair_j[k] = j
    work.pair_img[k] = n
    work.pair_count[0] = k + 1


@njit(cache=True, inline="always")
def _record_overlap(depth, diag):
    if depth > OVERLAP_TOLERANCE:
        diag[DIAG_OVERLAP_PAIRS] += 1.0
    if depth > diag[DIAG_MAX_OVERLAP]:
        diag[DIAG_MAX_OVERLAP] = depth


@njit(cache=True)
def frame_allowance(state, h, omegaz, growth):
    """Per-particle displacement allowances l_i for a frame of length h [r].

    Relative to the shear flow at its starting radius a particle moves at most
    |c| h + a_max h^2 / 2, with c its velocity relative to that flow and a_max its
    acceleration bound; the allowance is ``growth`` times that, floored at the mean,
    so that most impacts do not force a list extension.
    """
    out = np.empty(state.shape[0])
    fill_allowance(state, h, omegaz, growth, out)
    return out


@no_refcount
def fill_allowance(state, h, omegaz, growth, out):
    """:func:`frame_allowance` into a given array ``out`` (shape (N,))."""
    n = state.shape[0]
    total = 0.0
    for i in range(n):
        x = state[i, 0]
        u = state[i, 3]
        cy = state[i, 4] - shear_velocity(x)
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


@no_refcount
def _half_stencil(work, grid, box, inv_shrink, h, radius, lists, diag):
    """Pass 1 of the build: all ordinary pairs, each met once (module docstring).

    The cell-sorted copy is ``work``'s ``xs, ys, zs, bs`` and ``order``: positions,
    b = r + l (NaN for an outlier) and particle id.  For cell (ix, iy) the partners
    are the later entries of the same cell, cell (ix, iy + 1) and the three cells
    (ix + 1, iy - 1 .. iy + 1).
    Away from the box edges these are two runs of consecutive entries (cells of one
    column follow each other in memory), scanned as such.  Past the radial edge
    column ix + 1 is column 0 seen as its image n = +1, shifted azimuthally by the
    shear offset, so it is not cell-aligned: four cells cover the window there.
    Needs ncx >= 3 and ncy >= 3 (distinct neighbour cells).
    """
    start, _, ncx, ncy = grid
    lx, ly, offset = box.lx, box.ly, box.offset0
    bs = work.bs
    cwy = ly / ncy
    shift_cells = int(math.floor(offset / cwy))
    edge_dx, edge_dy, _ = image_shift(1, lx, offset)
    for ix in range(ncx):
        at_edge = ix + 1 == ncx
        for iy in range(ncy):
            c = ix * ncy + iy
            c0 = start[c]
            c1 = start[c + 1]
            if c0 == c1:
                continue
            if not at_edge and 1 <= iy and iy + 2 <= ncy:
                # interior: (later entries of c, then cell c + 1) and the three cells
                # (ix + 1, iy - 1 .. iy + 1), each one run of the sorted arrays
                a1 = start[c + 2]
                b0 = start[c + ncy - 1]
                b1 = start[c + ncy + 2]
                for k in range(c0, c1):
                    if math.isnan(bs[k]):
                        continue  # outlier: pass 2
                    st = _scan_run(k, k + 1, a1, 0, 0.0, 0.0, work, inv_shrink, h, radius, lists,
                                   diag)  # fmt: skip
                    if st != STATUS_OK:
                        return st
                    st = _scan_run(k, b0, b1, 0, 0.0, 0.0, work, inv_shrink, h, radius, lists,
                                   diag)  # fmt: skip
                    if st != STATUS_OK:
                        return st
                continue
            for q in range(6):
                # the q-th partner cell of the half stencil, its shift and image n
                n = 0
                dxs = 0.0
                if q == 0:  # the same cell, later entries
                    k0 = c0
                    k1 = c1
                    dys = 0.0
                else:
                    if q == 1:  # (ix, iy + 1)
                        jyy = iy + 1
                        cx = ix
                    elif not at_edge:  # (ix + 1, iy - 1 .. iy + 1)
                        if q == 5:
                            continue
                        jyy = iy + q - 3
                        cx = ix + 1
                    else:  # column 0 as image n = +1, four cells
                        jyy = iy + q - 3 + shift_cells
                        cx = 0
                        n = 1
                        dxs = edge_dx
                    m = jyy // ncy
                    cj = cx * ncy + (jyy - m * ncy)
                    k0 = start[cj]
                    k1 = start[cj + 1]
                    dys = m * ly + (edge_dy if n == 1 else 0.0)
                if k0 == k1:
                    continue
                for k in range(c0, c1):
                    if math.isnan(bs[k]):
                        continue  # outlier: pass 2
                    kk0 = k + 1 if q == 0 else k0
                    st = _scan_run(k, kk0, k1, n, dxs, dys, work, inv_shrink, h, radius, lists,
                                   diag)  # fmt: skip
                    if st != STATUS_OK:
                        return st
    return STATUS_OK


@no_refcount
def _scan_run(k, kk0, kk1, n, dxs, dys, work, inv_shrink, h, radius, lists, diag):
    """List every partner kk in kk0 .. kk1 - 1 of sorted entry k that can touch.

    The partners are seen as image ``n``, i.e. entry k is shifted by (-dxs, -dys).
    """
    xs, ys, zs, bs, ids = work.xs, work.ys, work.zs, work.bs, work.order
    bi = bs[k]
    i = ids[k]
    xi = xs[k] - dxs
    yi = ys[k] - dys
    zi = zs[k]
    for kk in range(kk0, kk1):
        lim = (bi + bs[kk]) * inv_shrink
        dx = xs[kk] - xi
        dy = ys[kk] - yi
        dz = zs[kk] - zi
        d2 = dx * dx + dy * dy + dz * dz
        # one rarely taken branch per candidate; NaN b (outlier): never
        if not d2 <= lim * lim:
            continue
        b = bi + bs[kk]
        if sheared_out_of_reach(dx, dy, dz, d2, b, h):
            continue  # the shear keeps them apart
        if not _enter_pair(i, ids[kk], n, d2, radius, lists, diag, work):
            return STATUS_LIST_FULL
    return STATUS_OK


@no_refcount
def _enter_pair(i, j, n, d2, radius, lists, diag, work):
    """:func:`_list_pair` of the build: also into the pair record, with an overlap check.

    ``d2`` is the pair's squared distance at frame start.  False if a list is full.
    """
    if not _list_pair(lists, i, j, n):
        return False
    _record_pair(work, i, j, n)
    sigma = radius[i] + radius[j]
    if d2 < sigma * sigma:
        _record_overlap(sigma - math.sqrt(d2), diag)
    return True


@no_refcount
def _outlier_pairs(work, grid, box, inv_shrink, h, b_max, radius, lists, diag):
    """Pass 2 of the build: every pair with an outlier, searched from the outlier.

    Each outlier (NaN in ``bs``) is searched with its own reach against the whole
    cell-sorted copy (``full_b`` = r + l of everybody, ``b_max`` its maximum), in all
    three radial images.  A pair of two outliers is listed from the one with the
    smaller id.
    """
    xs, ys, zs, bs, full_b, ids = work.xs, work.ys, work.zs, work.bs, work.full_b, work.order
    start, _, ncx, ncy = grid
    lx, ly, offset = box.lx, box.ly, box.offset0
    n_part = xs.shape[0]
    cwx = lx / ncx
    cwy = ly / ncy
    half_ly = 0.5 * ly
    for k in range(n_part):
        if not math.isnan(bs[k]):
            continue
        i = ids[k]
        xi = xs[k]
        yi = ys[k]
        zi = zs[k]
        bi = full_b[k]
        reach = (bi + b_max) * inv_shrink
        for n in range(-1, 2):
            dxs, dys, _ = image_shift(n, lx, offset)
            qx = xi - dxs
            qy = yi - dys
            if qx + reach < -0.5 * lx or qx - reach >= 0.5 * lx:
                continue
            ix0 = max(0, int(math.floor((qx - reach + 0.5 * lx) / cwx)))
            ix1 = min(ncx - 1, int(math.floor((qx + reach + 0.5 * lx) / cwx)))
            iy0 = int(math.floor((qy - reach + 0.5 * ly) / cwy))
            iy1 = min(int(math.floor((qy + reach + 0.5 * ly) / cwy)), iy0 + ncy - 1)
            for ix in range(ix0, ix1 + 1):
                for iyy in range(iy0, iy1 + 1):
                    m = iyy // ncy
                    c = ix * ncy + (iyy - m * ncy)
                    for kk in range(start[c], start[c + 1]):
                        j = ids[kk]
                        if math.isnan(bs[kk]) and j <= i:
                            continue  # outlier pairs from the smaller id; not itself
                        lim = (bi + full_b[kk]) * inv_shrink
                        dx = xs[kk] + dxs - xi
                        dy = ys[kk] + m * ly + dys - yi
                        if dy > half_ly or dy < -half_ly:
                            # window wider than the box: the nearest periodic copy
                            dy -= ly * math.floor(dy / ly + 0.5)
                        dz = zs[kk] - zi
                        d2 = dx * dx + dy * dy + dz * dz
                        if not d2 <= lim * lim:
                            continue
                        b = bi + full_b[kk]
                        if sheared_out_of_reach(dx, dy, dz, d2, b, h):
                            continue  # the shear keeps them apart
                        if not _enter_pair(i, j, n, d2, radius, lists, diag, work):
                            return STATUS_LIST_FULL
    return STATUS_OK


@njit(cache=True)
def build_neighbour_lists(r0, radius, allowance, box, h, lists, diag, work):
    """Neighbour lists of all particles for one frame; also checks all pairs for overlap.

    Parameters
    ----------
    r0 : ndarray, shape (N, 3)
        Frame-start positions, inside the box [r].
    radius, allowance : ndarray, shape (N,)
        Radii and displacement allowances [r].
    box : Box
        Box sides and the shear offset at frame start.
    h : float
        Frame length [1/Omega].
    lists : Lists
        Output: partner ids, their radial image index n, list lengths.
    diag : ndarray, shape (N_DIAG,)
        Overlapping pairs found are counted, the deepest overlap kept.
    work : BuildWork
        Work arrays (:func:`build_work`); ``work.order`` is the grid's id order.

    Returns
    -------
    (status, grid)
        STATUS_OK or STATUS_LIST_FULL; the :class:`Grid` (:func:`build_cells`) stays
        valid for list extensions in the frame.
    """
    shrink = pair_shrink(h)
    amax = allowance.max()
    rmax = radius.max()
    ordinary_max = min(amax, OUTLIER_FACTOR * allowance.mean())
    cell = (2.0 * rmax + 2.0 * ordinary_max) / shrink
    order = work.order
    start, ncx, ncy = sort_into_cells(r0, box.lx, box.ly, cell, work.cell_of, order)
    grid = Grid(start, order, ncx, ncy)
    st = _build_lists(r0, radius, allowance, amax, rmax, ordinary_max, box, h, grid, lists, diag,
                      work)  # fmt: skip
    return st, grid


@no_refcount
def _build_lists(r0, radius, allowance, amax, rmax, ordinary_max, box, h, grid, lists, diag,
                 work):  # fmt: skip
    n_part = r0.shape[0]
    nb, nbimg, nbcount = lists
    order = grid.order
    inv_shrink = 1.0 / pair_shrink(h)
    for i in range(n_part):
        nbcount[i] = 0
    work.pair_count[0] = 0
    if grid.ncx < 3 or grid.ncy < 3:
        # tiny box: no distinct neighbour cells, every particle searches on its own
        for i in range(n_part):
            st = search_neighbours(
                i, r0, radius, rmax, allowance, amax, box, h, grid, lists, False, diag
            )
            if st != STATUS_OK:
                return st
        for i in range(n_part):
            for k in range(nbcount[i]):
                if nb[i, k] >= i:  # each pair once (i's own images never get listed)
                    _record_pair(work, i, nb[i, k], nbimg[i, k])
        return STATUS_OK
    # cell-sorted copy: positions and b = r + l (NaN marks an outlier in bs)
    xs, ys, zs, bs, full_b = work.xs, work.ys, work.zs, work.bs, work.full_b
    n_out = 0
    b_max = 0.0
    for k in range(n_part):
        i = order[k]
        xs[k] = r0[i, 0]
        ys[k] = r0[i, 1]
        zs[k] = r0[i, 2]
        full_b[k] = radius[i] + allowance[i]
        b_max = max(b_max, full_b[k])
        if allowance[i] <= ordinary_max:
            bs[k] = full_b[k]
        else:
            bs[k] = math.nan
            n_out += 1
    st = _half_stencil(work, grid, box, inv_shrink, h, radius, lists, diag)
    if st == STATUS_OK and n_out > 0:
        st = _outlier_pairs(work, grid, box, inv_shrink, h, b_max, radius, lists, diag)
    return st
