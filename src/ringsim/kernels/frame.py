"""The event loop over one frame: every impact located in time and taken in order.

Per frame (length h), :func:`start_frame` builds allowances and neighbour lists at
frame time 0, predicts each particle's earliest contact with its listed partners
and puts it into the event queue; :func:`advance_frame` then pops events in time
order.  A popped event whose partner has had an impact since the prediction is
re-predicted (not dropped).  After an impact only the two partners are
re-predicted; other particles whose events named them find out through the
partner's impact counter.  States are stored as frame-start reference states
(:mod:`ringsim.kernels.hill`), so particles are never advanced one by one; at frame
end everybody is brought to time h.

Everything a kernel touches is passed in a few named bundles (numba named tuples,
free at run time): :class:`Box` (geometry of the frame, from
:mod:`ringsim.kernels.boundary`), :class:`Clock` (a frame time with its trigonometric
factors), :class:`Lists` and :class:`Grid` (neighbour lists and the cell grid, from
:mod:`ringsim.kernels.neighbours`, whose build and search take the same bundles),
:class:`Events` (per-particle predictions) and :class:`Frame` (what
:func:`start_frame` sets up).

Collisional sums per radial zone (contact midpoint) are accumulated into
``coll[zone, :]`` with the columns ``COLL_*`` of :mod:`ringsim.kernels.layout`.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from ringsim.kernels.boundary import (
    Box,
    advance_offset,
    image_shift,
    image_y_drift,
    minimal_image,
    shear_velocity,
    wrap_state,
)
from ringsim.kernels.heap import queue_build, queue_update
from ringsim.kernels.hill import (
    acceleration_bound,
    kick_reference_shift_trig,
    propagate_trig,
    relative_acceleration_bound_sq,
)
from ringsim.kernels.impact import resolve_impact
from ringsim.kernels.jit import no_refcount
from ringsim.kernels.layout import (  # noqa: F401  (re-exported: the layout's old home)
    COLL_ELOSS,
    COLL_EPS,
    COLL_IMPACTS,
    COLL_PNL,
    COLL_QNL,
    DIAG_EXTENSIONS,
    DIAG_IMPACTS,
    DIAG_MAX_IMPACT_DEPTH,
    DIAG_MAX_OVERLAP,
    DIAG_OVERLAP_PAIRS,
    DIAG_PREDICTIONS,
    DIAG_RECHECK,
    DIAG_ROOT_ITER,
    DIAG_SPLITS,
    DIAG_STALE,
    DIAG_TC_ELASTIC,
    N_COLL,
    N_DIAG,
)
from ringsim.kernels.neighbours import (
    STATUS_FRAME_TOO_LONG,
    STATUS_OK,
    Grid,
    Lists,  # noqa: F401  (re-exported: the bundles' old home)
    allowance_limit,
    build_neighbour_lists,
    build_work,
    fill_allowance,
    search_neighbours,
)
from ringsim.kernels.predict import CONTACT_TOLERANCE, contact_time, no_contact_within
from ringsim.kernels.prefetch import prefetch_row
from ringsim.kernels.restitution import restitution_coefficient, within_contact_time
from ringsim.kernels.sampling import sample_local

#: a frame left a non-finite particle state (run_frames)
STATUS_NON_FINITE = 3

#: accepted contact at an event: gap below this (a few times the predictor tolerance)
ACCEPT_GAP = 4.0 * CONTACT_TOLERANCE
#: allowance growth factor when an impact exceeds a particle's allowance
ALLOWANCE_GROWTH = 1.5

#: a frame time s with cos s, sin s, cos(Omega_z s), sin(Omega_z s)
Clock = namedtuple("Clock", ["s", "c", "sn", "cz", "sz"])
#: per particle: predicted event time, partner, partner's image, partner's impact
#: count at prediction time, and the particle's own impact count in this frame
Events = namedtuple("Events", ["time", "partner", "img", "pcount", "count"])
#: the event queue (heap.queue_build): keys and ids in the slots, slot of each id
Queue = namedtuple("Queue", ["time", "id", "where"])
#: what start_frame sets up: frame-start positions, allowances and their bounds, grid,
#: first predictions and the queue
Frame = namedtuple(
    "Frame",
    ["r0", "allowance", "radius_max", "max_allowance", "grid", "events", "queue", "prefetch"],
)
#: private best events of each of T threads' ranges of the first predictions
#: (:func:`predict_all_pairs_split`): time, partner, image, each (T, N)
Split = namedtuple("Split", ["time", "partner", "img"])
#: work arrays of a frame, allocated once per particle number and reused by every frame
#: (:func:`frame_work`): frame-start positions (N, 3), allowances (N,), the per-particle
#: predictions, the event queue, the build's work arrays and the threads' split; and
#: whether the event loop prefetches (a hint to the CPU that does not change results)
FrameWork = namedtuple(
    "FrameWork", ["r0", "allowance", "events", "queue", "build", "split", "prefetch"]
)

#: from this many particles on, the event loop prefetches the next events' data: below it
#: everything sits in the core's cache and the hints only cost instructions
PREFETCH_MIN_N = 10_000


def frame_work(n: int, capacity: int, threads: int = 1, prefetch: bool | None = None) -> FrameWork:
    """Work arrays of :func:`start_frame` and :func:`advance_frame`: ``n`` particles,
    neighbour lists of ``capacity``, first predictions on ``threads`` threads (1: serial;
    the trajectories do not depend on it), the event loop's prefetching on or off
    (default: on from ``PREFETCH_MIN_N`` particles; the trajectories do not depend on it
    either).  The integer fields are 32-bit (the image 8-bit): at large N the event loop
    waits on memory, and narrower fields keep more of its data in cache (0.90-0.92 of the
    time per orbit at N = 1e5 in two paired runs, no change at 1e3)."""
    if prefetch is None:
        prefetch = n >= PREFETCH_MIN_N
    if threads < 1:
        raise ValueError(f"threads must be >= 1, got {threads}")
    rows = threads if threads > 1 else 0
    return FrameWork(
        np.empty((n, 3)),
        np.empty(n),
        Events(
            np.empty(n),
            np.empty(n, dtype=np.int32),
            np.empty(n, dtype=np.int8),
            np.empty(n, dtype=np.int32),
            np.empty(n, dtype=np.int32),
        ),
        Queue(np.empty(n), np.empty(n, dtype=np.int32), np.empty(n, dtype=np.int32)),
        build_work(n, capacity),
        Split(
            np.empty((rows, n)),
            np.empty((rows, n), dtype=np.int64),
            np.empty((rows, n), dtype=np.int64),
        ),
        bool(prefetch),
    )


@njit(cache=True, inline="always")
def clock_at(s, omegaz):
    """The :class:`Clock` of frame time s."""
    return Clock(s, math.cos(s), math.sin(s), math.cos(omegaz * s), math.sin(omegaz * s))


@njit(cache=True, inline="always")
def _relative_reference(ref, i, j, n, box):
    """Reference state of (image n of j) minus i, minimal image in y."""
    dxs, dys, dvs = image_shift(n, box.lx, box.offset0)
    return (
        ref[j, 0] + dxs - ref[i, 0],
        minimal_image(ref[j, 1] + dys - ref[i, 1], box.ly),
        ref[j, 2] - ref[i, 2],
        ref[j, 3] - ref[i, 3],
        ref[j, 4] + dvs - ref[i, 4],
        ref[j, 5] - ref[i, 5],
    )


@njit(cache=True, inline="always")
def predict_particle(i, clk, h, ref, radius, lists, box, ev):
    """Predict particle i's earliest contact in [clk.s, h) over its neighbour list.

    Parameters
    ----------
    i : int
        The particle.
    clk : Clock
        The current frame time and its trigonometric factors.
    h : float
        Frame length [1/Omega]: the end of every search window.
    ref, radius : ndarrays
        Reference states (N, 6) and radii (N,).
    lists : Lists
    box : Box
    ev : Events
        Receives i's event: time (``inf`` if none), partner, image, and the
        partner's impact count now.

    Returns
    -------
    int
        Root-finder steps taken (rejections count one).
    """
    best = h
    partner = -1
    img = 0
    steps = 0
    nb, nbimg, nbcount = lists
    for k in range(nbcount[i]):
        j = nb[i, k]
        n = nbimg[i, k]
        x0, y0, z0, u0, v0, w0 = _relative_reference(ref, i, j, n, box)
        x, y, z, u, v, w = propagate_trig(
            x0, y0, z0, u0, v0, w0, clk.s, clk.c, clk.sn, clk.cz, clk.sz, box.omegaz
        )
        sigma = radius[i] + radius[j]
        amax2 = relative_acceleration_bound_sq(x0, u0, v0, z0, w0, box.omegaz)
        if no_contact_within(x, y, z, u, v, w, amax2, sigma, best - clk.s):
            steps += 1  # most pairs: rejected here, without a call
            continue
        t, it = contact_time(
            x0, y0, z0, u0, v0, w0, x, y, z, u, v, w, sigma, clk.s, best, box.omegaz
        )
        steps += it
        if t < best:
            best = t
            partner = j
            img = n
    if partner >= 0:
        ev.time[i] = best
        ev.partner[i] = partner
        ev.img[i] = img
        ev.pcount[i] = ev.count[partner]
    else:
        ev.time[i] = math.inf
        ev.partner[i] = -1
    return steps


@no_refcount
def predict_all_pairs(h, ref, radius, pairs, box, ev):
    """First events of all particles at frame start, every listed pair examined once.

    ``ev.time`` must hold h (no event) on entry; a pair's search window ends at the
    later of its two partners' current best times, beyond which it can help neither.
    At frame time 0 the relative state is the relative reference state itself.

    Parameters
    ----------
    h : float
        Frame length [1/Omega].
    ref, radius : ndarrays
        Frame-start states (N, 6) and radii (N,).
    pairs : BuildWork
        The build's record of the listed pairs (``pair_i``, ``pair_j``, ``pair_img``,
        ``pair_count``; :func:`ringsim.kernels.neighbours.build_neighbour_lists`), read
        in one sequential pass.
    box : Box
    ev : Events
        Receives every particle's first event (time ``inf``, partner -1 if none).

    Returns
    -------
    int
        Root-finder steps taken (rejections count one).
    """
    steps = _predict_pair_range(
        0, pairs.pair_count[0], ref, radius, pairs, box, ev.time, ev.partner, ev.img
    )
    for i in range(ref.shape[0]):
        if ev.partner[i] < 0:
            ev.time[i] = math.inf
    return steps


@no_refcount
def _predict_pair_range(k0, k1, ref, radius, pairs, box, best_time, best_partner, best_img):
    """Pairs k0 .. k1 - 1 of the pair record, in order, into the best events so far.

    ``best_time[i]`` (h if none yet) bounds the search window of every pair of i: a
    contact later than both partners' best cannot become either's first event.  A
    pair replaces a particle's event only if strictly earlier, so among equal times
    the pair earliest in the record wins.
    """
    steps = 0
    for k in range(k0, k1):
        i = pairs.pair_i[k]
        j = pairs.pair_j[k]
        n = pairs.pair_img[k]
        x, y, z, u, v, w = _relative_reference(ref, i, j, n, box)
        limit = max(best_time[i], best_time[j])
        sigma = radius[i] + radius[j]
        amax2 = relative_acceleration_bound_sq(x, u, v, z, w, box.omegaz)
        if no_contact_within(x, y, z, u, v, w, amax2, sigma, limit):
            steps += 1
            continue
        t, it = contact_time(x, y, z, u, v, w, x, y, z, u, v, w, sigma, 0.0, limit, box.omegaz)
        steps += it
        if t < best_time[i]:
            best_time[i] = t
            best_partner[i] = j
            best_img[i] = n
        if t < best_time[j]:
            best_time[j] = t
            best_partner[j] = i
            best_img[j] = -n
    return steps


@no_refcount
def _predict_private_range(r, k0, k1, h, ref, radius, pairs, box, split):
    """Range r of :func:`predict_all_pairs_split`: its pairs into its private bests."""
    best_time = split.time[r]
    best_partner = split.partner[r]
    for i in range(ref.shape[0]):
        best_time[i] = h
        best_partner[i] = -1
    return _predict_pair_range(k0, k1, ref, radius, pairs, box, best_time, best_partner,
                               split.img[r])  # fmt: skip


@no_refcount
def _merge_private_bests(i0, i1, h, split, ev):
    """Particles i0 .. i1 - 1: the strictly earliest of the ranges' bests, in range order."""
    for i in range(i0, i1):
        t_best = h
        p_best = -1
        img_best = 0
        for r in range(split.time.shape[0]):
            if split.time[r, i] < t_best:
                t_best = split.time[r, i]
                p_best = split.partner[r, i]
                img_best = split.img[r, i]
        ev.partner[i] = p_best
        ev.img[i] = img_best
        ev.time[i] = t_best if p_best >= 0 else math.inf


@njit(cache=True, parallel=True)
def predict_all_pairs_split(h, ref, radius, pairs, box, ev, split):
    """:func:`predict_all_pairs` on threads, with the same events bit for bit.

    The pair record is cut into T consecutive ranges (T = ``split.time.shape[0]``),
    each predicted by :func:`_predict_pair_range` into its own best events, which
    are then merged per particle in range order, taking the strictly earliest.

    Why this is the serial result exactly: a contact time does not depend on the
    search window as long as it lies inside it (the root finder's steps depend on
    the pair only), and a range's private windows are never shorter than the serial
    ones (its bests have seen fewer pairs).  So every event the serial pass finds is
    found, with the same time; what a range finds beyond the serial window is no
    earlier than the particle's final event, and on equal times the pair earlier in
    the record (an earlier range, or earlier in the same range) wins, as in the serial
    pass.  Only the root-finder step count may differ (longer private windows).

    Parameters
    ----------
    h, ref, radius, pairs, box, ev
        As in :func:`predict_all_pairs`.
    split : Split
        Per-range work arrays, each (T, N).

    Returns
    -------
    int
        Root-finder steps taken.
    """
    n_ranges = split.time.shape[0]
    n_part = ref.shape[0]
    n_pairs = pairs.pair_count[0]
    steps = np.zeros(n_ranges, dtype=np.int64)
    # plain helpers inside the prange bodies: numba's parfor passes leave them alone
    for r in prange(n_ranges):
        steps[r] = _predict_private_range(
            r, n_pairs * r // n_ranges, n_pairs * (r + 1) // n_ranges, h, ref, radius, pairs,
            box, split,
        )  # fmt: skip
    for r in prange(n_ranges):
        _merge_private_bests(n_part * r // n_ranges, n_part * (r + 1) // n_ranges, h, split, ev)
    return steps.sum()


@njit(cache=True, inline="always")
def _state_at(ref, i, clk, omegaz):
    return propagate_trig(
        ref[i, 0], ref[i, 1], ref[i, 2], ref[i, 3], ref[i, 4], ref[i, 5],
        clk.s, clk.c, clk.sn, clk.cz, clk.sz, omegaz,
    )  # fmt: skip


@njit(cache=True, inline="always")
def _apply_kick(ref, i, du, dv, dw, clk, omegaz):
    a0, a1, a2, a3, a4, a5 = kick_reference_shift_trig(
        du, dv, dw, clk.s, clk.c, clk.sn, clk.cz, clk.sz, omegaz
    )
    ref[i, 0] += a0
    ref[i, 1] += a1
    ref[i, 2] += a2
    ref[i, 3] += a3
    ref[i, 4] += a4
    ref[i, 5] += a5


@njit(cache=True, inline="always")
def _displacement_bound(ref, r0, i, clk, h, omegaz):
    """Bound of particle i's displacement (relative to its starting shear flow) by time h."""
    x, y, z, u, v, w = _state_at(ref, i, clk, omegaz)
    shear0 = shear_velocity(r0[i, 0])
    s = clk.s
    dx = x - r0[i, 0]
    dy = y - r0[i, 1] - s * shear0
    dz = z - r0[i, 2]
    done = math.sqrt(dx * dx + dy * dy + dz * dz)
    cy = v - shear0
    speed = math.sqrt(u * u + cy * cy + w * w)
    rem = h - s
    return done + speed * rem + 0.5 * acceleration_bound(x, u, v, z, w, omegaz) * rem * rem


@njit(cache=True, inline="always")
def _impact_if_touching(
    i, j, clk, ref, radius, mass, box, law_id, law_params, last_impact, coll, mean_mass, diag, ev
):
    """Resolve the impact of i with (the image ev.img[i] of) j at time clk.s, if they touch.

    Updates both reference states, the impact counters, both partners' last impact
    times (frame time) and the collisional zone sums.
    Returns False (and counts a re-check) when the root finder stopped short of contact.
    """
    lx = box.lx
    omegaz = box.omegaz
    n = ev.img[i]
    xi, yi, zi, ui, vi, wi = _state_at(ref, i, clk, omegaz)
    xj, yj, zj, uj, vj, wj = _state_at(ref, j, clk, omegaz)
    dxs, dys, dvs = image_shift(n, lx, box.offset0)
    # image of j at time s: x + n Lx, y - n offset(s), v - 1.5 n Lx
    rx = xj + dxs - xi
    ry = minimal_image(yj + dys + image_y_drift(n, lx, clk.s) - yi, box.ly)
    rz = zj - zi
    gx = uj - ui
    gy = vj + dvs - vi
    gz = wj - wi
    d = math.sqrt(rx * rx + ry * ry + rz * rz)
    sigma = radius[i] + radius[j]
    nx = rx / d
    ny = ry / d
    nz = rz / d
    gn = gx * nx + gy * ny + gz * nz
    if d - sigma > ACCEPT_GAP or gn >= 0.0:
        # the root finder stopped short of contact: look again from here
        diag[DIAG_RECHECK] += 1.0
        return False
    if sigma - d > diag[DIAG_MAX_IMPACT_DEPTH]:
        diag[DIAG_MAX_IMPACT_DEPTH] = sigma - d

    # contact midpoint, wrapped radially into the box
    xmu = xi + 0.5 * rx  # in i's (unwrapped) frame coordinates
    xm = xmu - lx * math.floor(xmu / lx + 0.5)
    if within_contact_time(law_params, clk.s, last_impact[i], last_impact[j]):
        eps = 1.0  # TC model: a partner is still within the contact time of its last impact
        diag[DIAG_TC_ELASTIC] += 1.0
    else:
        eps = restitution_coefficient(law_id, law_params, -gn, xm)
    last_impact[i] = clk.s
    last_impact[j] = clk.s
    mi = mass[i]
    mj = mass[j]
    d1x, d1y, d1z, d2x, d2y, d2z, eloss_mu = resolve_impact(nx, ny, nz, gn, eps, mi, mj)
    _apply_kick(ref, i, d1x, d1y, d1z, clk, omegaz)
    _apply_kick(ref, j, d2x, d2y, d2z, clk, omegaz)
    ev.count[i] += 1
    ev.count[j] += 1
    diag[DIAG_IMPACTS] += 1.0

    # collisional fluxes, partner 2 = j (its image): R points from i to j
    n_zones = coll.shape[0]
    zone = int((xm + 0.5 * lx) / lx * n_zones)
    zone = min(max(zone, 0), n_zones - 1)
    w2 = mj / mean_mass
    mt = mi + mj
    # velocity of the centre of mass relative to the shear flow at the contact point
    ccx = (mi * ui + mj * gx + mj * ui) / mt
    ccy = (mi * vi + mj * (gy + vi)) / mt - shear_velocity(xmu)
    ccz = (mi * wi + mj * (gz + wi)) / mt
    de2 = w2 * (ccx * d2x + ccy * d2y + ccz * d2z)
    row = coll[zone]
    row[COLL_IMPACTS] += 1.0
    row[COLL_PNL + 0] += rx * w2 * d2x
    row[COLL_PNL + 1] += rx * w2 * d2y
    row[COLL_PNL + 2] += rx * w2 * d2z
    row[COLL_PNL + 3] += ry * w2 * d2x
    row[COLL_PNL + 4] += ry * w2 * d2y
    row[COLL_PNL + 5] += ry * w2 * d2z
    row[COLL_PNL + 6] += rz * w2 * d2x
    row[COLL_PNL + 7] += rz * w2 * d2y
    row[COLL_PNL + 8] += rz * w2 * d2z
    row[COLL_ELOSS] += eloss_mu * (mi * mj / mt) / mean_mass
    row[COLL_QNL + 0] += rx * de2
    row[COLL_QNL + 1] += ry * de2
    row[COLL_QNL + 2] += rz * de2
    row[COLL_EPS] += eps
    return True


@njit(cache=True, inline="always")
def _keep_lists_complete(i, j, clk, h, ref, radius, box, lists, fr, allowance_max, diag):
    """Enlarge the allowances of impact partners whose new orbits can go further.

    Returns
    -------
    (status, allowance_max)
        STATUS_OK, STATUS_FRAME_TOO_LONG or STATUS_LIST_FULL, and the updated largest
        allowance of the frame.
    """
    allowance = fr.allowance
    for p in (i, j):
        bound = _displacement_bound(ref, fr.r0, p, clk, h, box.omegaz)
        if bound > allowance[p]:
            diag[DIAG_EXTENSIONS] += 1.0
            allowance[p] = ALLOWANCE_GROWTH * bound
            if allowance[p] > fr.max_allowance:
                return STATUS_FRAME_TOO_LONG, allowance_max
            if allowance[p] > allowance_max:
                allowance_max = allowance[p]
            st = search_neighbours(
                p, fr.r0, radius, fr.radius_max, allowance, allowance_max, box, h, fr.grid,
                lists, True, diag,
            )  # fmt: skip
            if st != STATUS_OK:
                return st, allowance_max
    return STATUS_OK, allowance_max


@njit(cache=True)
def start_frame(ref, radius, box, h, lists, work, diag):
    """Set up a frame from the states at its start: the whole cost of a frame restart.

    Allowances, cell grid and neighbour lists (which also count overlapping pairs),
    the first prediction of every listed pair, and the event queue.  This is all
    that depends on the velocities at frame start, so it is what any change of the
    velocities between frames (an external kick) costs on top of the events.

    Parameters
    ----------
    ref : ndarray, shape (N, 6)
        States at frame start, positions inside the box [r, r Omega].
    radius : ndarray, shape (N,)
        Radii [r].
    box : Box
    h : float
        Frame length [1/Omega].
    lists : Lists
        Work arrays, filled with the frame's neighbour lists.
    work : FrameWork
        Work arrays (:func:`frame_work`), filled with the frame's set-up.
    diag : ndarray, shape (N_DIAG,)
        Diagnostics: overlaps found and root-finder steps are added.

    Returns
    -------
    (status, Frame)
        STATUS_OK, or STATUS_FRAME_TOO_LONG / STATUS_LIST_FULL (then the frame is
        unusable; see :func:`advance_frame`).  The Frame's arrays are those of ``work``.
    """
    n_part = ref.shape[0]
    r0 = work.r0
    allowance = work.allowance
    ev = work.events
    queue = work.queue
    _reset_frame(ref, h, box.omegaz, r0, allowance, ev)
    radius_max = radius.max()
    max_allowance = allowance_limit(box.lx, box.ly, h, radius_max)
    if allowance.max() > max_allowance:
        status = STATUS_FRAME_TOO_LONG
        order = work.build.order
        for i in range(n_part):
            order[i] = i
        grid = Grid(np.zeros(2, dtype=np.int64), order, 1, 1)
    else:
        status, grid = build_neighbour_lists(r0, radius, allowance, box, h, lists, diag,
                                             work.build)  # fmt: skip
    fr = Frame(r0, allowance, radius_max, max_allowance, grid, ev, queue, work.prefetch)
    if status != STATUS_OK:
        return status, fr
    if work.split.time.shape[0] > 1:
        diag[DIAG_ROOT_ITER] += predict_all_pairs_split(
            h, ref, radius, work.build, box, ev, work.split
        )
    else:
        diag[DIAG_ROOT_ITER] += predict_all_pairs(h, ref, radius, work.build, box, ev)
    queue_build(queue.time, queue.id, queue.where, ev.time)
    return STATUS_OK, fr


@no_refcount
def _reset_frame(ref, h, omegaz, r0, allowance, ev):
    """Frame-start positions, allowances, and every particle without an event yet."""
    for i in range(ref.shape[0]):
        r0[i, 0] = ref[i, 0]
        r0[i, 1] = ref[i, 1]
        r0[i, 2] = ref[i, 2]
        ev.time[i] = h
        ev.partner[i] = -1
        ev.img[i] = 0
        ev.pcount[i] = 0
        ev.count[i] = 0
    fill_allowance(ref, h, omegaz, ALLOWANCE_GROWTH, allowance)


@njit(cache=True)
def advance_frame(ref, radius, mass, box, h, law_id, law_params, last_impact, lists, coll, diag,
                  work):  # fmt: skip
    """Advance all particles by one frame of length ``h`` with every impact in time order.

    Parameters
    ----------
    ref : ndarray, shape (N, 6)
        State at frame start, positions inside the box [r, r Omega]; on return the
        state at frame time h (not yet wrapped into the box).
    radius, mass : ndarray, shape (N,)
        Radii [r] and masses (any unit).
    box : Box
        Box size [r], shear offset at frame start in [0, Ly) [r], Omega_z / Omega.
    h : float
        Frame length [1/Omega].
    law_id, law_params
        Restitution law (see :mod:`ringsim.kernels.restitution`).
    last_impact : ndarray, shape (N,)
        Time of each particle's last impact relative to the frame start [1/Omega]
        (-inf: none yet), for the contact-time model; updated, and shifted by -h on
        return so that it refers to the next frame's start.
    lists : Lists
        Neighbour-list work arrays, shapes (N, cap), (N, cap), (N,).
    coll : ndarray, shape (n_zones, N_COLL)
        Collisional zone sums, accumulated.
    diag : ndarray, shape (N_DIAG,)
        Diagnostic counters, accumulated.
    work : FrameWork
        Work arrays (:func:`frame_work`).

    Returns
    -------
    int
        STATUS_OK; STATUS_LIST_FULL: the neighbour capacity was too small; or
        STATUS_FRAME_TOO_LONG: some particle can move too far within h for the
        nearest-image bookkeeping.  In both failure cases ``ref``, ``coll`` and
        ``diag`` are undefined and the caller must redo the frame from a saved copy
        (with larger lists, or as two half frames).
    """
    status, fr = start_frame(ref, radius, box, h, lists, work, diag)
    if status != STATUS_OK:
        return status
    status = _run_events(
        ref, radius, mass, box, h, law_id, law_params, last_impact, lists, fr, coll, diag
    )
    if status != STATUS_OK:
        return status
    _finish_frame(ref, last_impact, h, box.omegaz)
    return STATUS_OK


@no_refcount
def _finish_frame(ref, last_impact, h, omegaz):
    """Bring everybody to the frame end; last impact times refer to the next frame."""
    for i in range(last_impact.shape[0]):
        last_impact[i] -= h
    clk = clock_at(h, omegaz)
    for i in range(ref.shape[0]):
        x, y, z, u, v, w = _state_at(ref, i, clk, omegaz)
        ref[i, 0] = x
        ref[i, 1] = y
        ref[i, 2] = z
        ref[i, 3] = u
        ref[i, 4] = v
        ref[i, 5] = w


@no_refcount
def _run_events(ref, radius, mass, box, h, law_id, law_params, last_impact, lists, fr, coll, diag):
    """Pop and process the events of a started frame up to frame time h.

    The busy counters (root-finder steps, re-predictions, stale events) are kept in
    locals and added to ``diag`` once at the end.
    """
    mean_mass = mass.mean()
    ev = fr.events
    queue = fr.queue
    allowance_max = fr.allowance.max()
    steps = 0
    predictions = 0
    stale = 0
    status = STATUS_OK
    n_slots = queue.id.shape[0]
    while True:
        i = queue.id[0]
        s = queue.time[0]
        if not s < h:
            break
        j = ev.partner[i]
        if fr.prefetch:
            # the next event is most likely one of the root's four children's: ask for
            # what it will read first, so that its cache misses overlap with this event
            for slot in range(1, min(5, n_slots)):
                q = queue.id[slot]
                prefetch_row(ref, q)
                prefetch_row(ref[:, 5], q)  # a 48-byte row may straddle two lines
                prefetch_row(ev.partner, q)
                prefetch_row(ev.pcount, q)
                prefetch_row(lists.nb, q)
                prefetch_row(lists.nbimg, q)
                prefetch_row(lists.nbcount, q)
                prefetch_row(last_impact, q)
        clk = clock_at(s, box.omegaz)
        collided = False
        if ev.count[j] != ev.pcount[i]:
            # the partner's orbit changed since the prediction: predict again from now
            stale += 1
        else:
            collided = _impact_if_touching(
                i, j, clk, ref, radius, mass, box, law_id, law_params, last_impact, coll,
                mean_mass, diag, ev,
            )  # fmt: skip
        if collided:
            status, allowance_max = _keep_lists_complete(
                i, j, clk, h, ref, radius, box, lists, fr, allowance_max, diag
            )
            if status != STATUS_OK:
                break
        # re-predict the particle of the event, and its partner after an impact
        steps += predict_particle(i, clk, h, ref, radius, lists, box, ev)
        queue_update(queue.time, queue.id, queue.where, i, ev.time[i])
        predictions += 1
        if collided:
            steps += predict_particle(j, clk, h, ref, radius, lists, box, ev)
            queue_update(queue.time, queue.id, queue.where, j, ev.time[j])
            predictions += 1
    diag[DIAG_ROOT_ITER] += steps
    diag[DIAG_PREDICTIONS] += predictions
    diag[DIAG_STALE] += stale
    return status


#: what a run of frames accumulates: collisional zone sums (n_zones, N_COLL), sampled
#: local zone sums (n_zones, N_LOC) and the diagnostics (N_DIAG,)
Sums = namedtuple("Sums", ["coll", "loc", "diag"])
#: copies of what a frame changes, to undo a failed frame: state, coll, diag, last impacts
Backup = namedtuple("Backup", ["state", "coll", "diag", "last_impact"])


def frame_backup(n: int, n_zones: int) -> Backup:
    """Backup arrays for :func:`run_frames`: N particles, ``n_zones`` radial zones."""
    return Backup(np.empty((n, 6)), np.empty((n_zones, N_COLL)), np.empty(N_DIAG), np.empty(n))


@njit(cache=True)
def run_frames(n_frames, ref, radius, mass, box, h, law_id, law_params, last_impact, lists, sums,
               work, backup):  # fmt: skip
    """Up to ``n_frames`` frames in a row without external forces, each one then wrapped
    into the box and sampled: the engine's loop for runs without self-gravity, in one call.

    Parameters
    ----------
    n_frames : int
    ref : ndarray, shape (N, 6)
        State at the start, inside the box; on return the state after the frames done.
    radius, mass, last_impact, law_id, law_params, h
        As in :func:`advance_frame`.
    box : Box
        Geometry at the start (``box.offset0``: the shear offset now).
    lists : Lists
    sums : Sums
        Accumulated: ``coll`` by the impacts, ``loc`` by one sample after every frame,
        ``diag``.
    work : FrameWork
    backup : Backup
        Scratch copies (:func:`frame_backup`).

    Returns
    -------
    (status, frames_done, offset)
        STATUS_OK after all frames; otherwise the status of the frame that failed,
        which has been undone (the caller redoes it with split frames or longer lists),
        or STATUS_NON_FINITE after a frame that left a non-finite state (counted as done).
        ``offset`` is the shear offset after the frames done.
    """
    lx, ly, offset, omegaz = box
    for k in range(n_frames):
        _copy_into(ref, sums.coll, sums.diag, last_impact, backup)
        status = advance_frame(
            ref, radius, mass, Box(lx, ly, offset, omegaz), h, law_id, law_params, last_impact,
            lists, sums.coll, sums.diag, work,
        )  # fmt: skip
        if status != STATUS_OK:
            _copy_back(ref, sums.coll, sums.diag, last_impact, backup)
            return status, k, offset
        offset = advance_offset(offset, lx, ly, h)
        wrap_state(ref, lx, ly, offset)
        if not _all_finite(ref):
            return STATUS_NON_FINITE, k + 1, offset
        sample_local(ref, radius, mass, lx, sums.loc)
    return STATUS_OK, n_frames, offset


@no_refcount
def _copy_into(ref, coll, diag, last_impact, backup):
    _copy_frame(ref, coll, diag, last_impact, backup.state, backup.coll, backup.diag,
                backup.last_impact)  # fmt: skip


@no_refcount
def _copy_back(ref, coll, diag, last_impact, backup):
    _copy_frame(backup.state, backup.coll, backup.diag, backup.last_impact, ref, coll, diag,
                last_impact)  # fmt: skip


@njit(cache=True, inline="always")
def _copy_frame(ref, coll, diag, last_impact, ref_to, coll_to, diag_to, last_to):
    for i in range(ref.shape[0]):
        for c in range(6):
            ref_to[i, c] = ref[i, c]
        last_to[i] = last_impact[i]
    for z in range(coll.shape[0]):
        for c in range(coll.shape[1]):
            coll_to[z, c] = coll[z, c]
    for k in range(diag.shape[0]):
        diag_to[k] = diag[k]


@no_refcount
def _all_finite(ref):
    for i in range(ref.shape[0]):
        for c in range(6):
            if not math.isfinite(ref[i, c]):
                return False
    return True
