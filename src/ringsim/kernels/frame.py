"""The event loop over one frame: every impact located in time and taken in order.

Per frame (length h): allowances and neighbour lists are built at frame time 0; each
particle's earliest contact with its listed partners is predicted and kept in an
indexed heap; events are popped in time order.  A popped event whose partner has
had an impact since the prediction is re-predicted (not dropped).  After an impact
only the two partners are re-predicted; other particles whose events named them
find out through the partner's impact counter.  States are stored as frame-start
reference states (:mod:`ringsim.kernels.hill`), so particles are never advanced one
by one; at frame end everybody is brought to time h.

Collisional sums per radial zone (contact midpoint) are accumulated into
``coll[zone, :]`` with the columns ``COLL_*``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ringsim.kernels.boundary import image_shift, minimal_image
from ringsim.kernels.heap import heap_build, heap_update
from ringsim.kernels.hill import acceleration_bound, kick_reference_shift_trig, propagate_trig
from ringsim.kernels.impact import resolve_impact
from ringsim.kernels.neighbours import (
    STATUS_FRAME_TOO_LONG,
    STATUS_OK,
    allowance_limit,
    build_neighbour_lists,
    frame_allowance,
    search_neighbours,
)
from ringsim.kernels.predict import CONTACT_TOLERANCE, predict_contact_time
from ringsim.kernels.restitution import restitution_coefficient

# columns of the collisional zone accumulator
COLL_IMPACTS = 0
COLL_PNL = 1  # 9 columns: sum R_a dv2_b (a, b in x, y, z; row-major)
COLL_ELOSS = 10  # sum of the energy lost per unit mean mass
COLL_QNL = 11  # 3 columns: sum R_a dE^s_2 (transported energy)
COLL_EPS = 14  # sum of eps_n (mean restitution coefficient)
N_COLL = 15

# diagnostics counters
DIAG_OVERLAP_PAIRS = 0
DIAG_MAX_OVERLAP = 1
DIAG_IMPACTS = 2
DIAG_STALE = 3
DIAG_ROOT_ITER = 4
DIAG_RECHECK = 5
DIAG_EXTENSIONS = 6
DIAG_PREDICTIONS = 7
DIAG_MAX_IMPACT_DEPTH = 8
DIAG_SPLITS = 9
N_DIAG = 10

#: accepted contact at an event: gap below this (a few times the predictor tolerance)
ACCEPT_GAP = 4.0 * CONTACT_TOLERANCE
#: allowance growth factor when an impact exceeds a particle's allowance
ALLOWANCE_GROWTH = 1.5


@njit(cache=True, inline="always")
def _relative_reference(ref, i, j, n, lx, ly, offset0):
    """Reference state of (image n of j) minus i, minimal image in y."""
    dxs, dys, dvs = image_shift(n, lx, offset0)
    return (
        ref[j, 0] + dxs - ref[i, 0],
        minimal_image(ref[j, 1] + dys - ref[i, 1], ly),
        ref[j, 2] - ref[i, 2],
        ref[j, 3] - ref[i, 3],
        ref[j, 4] + dvs - ref[i, 4],
        ref[j, 5] - ref[i, 5],
    )


@njit(cache=True)
def predict_particle(
    i,
    s,
    c0,
    sn0,
    cz0,
    sz0,
    h,
    ref,
    radius,
    nb,
    nbimg,
    nbcount,
    lx,
    ly,
    offset0,
    omegaz,
    ev_time,
    ev_partner,
    ev_img,
    ev_pcount,
    count,
    diag,
):
    """Predict particle i's earliest contact in [s, h) over its neighbour list.

    (c0, sn0, cz0, sz0) are cos s, sin s, cos(Omega_z s), sin(Omega_z s).
    """
    best = h
    partner = -1
    img = 0
    diag[DIAG_PREDICTIONS] += 1.0
    for k in range(nbcount[i]):
        j = nb[i, k]
        n = nbimg[i, k]
        x, y, z, u, v, w = _relative_reference(ref, i, j, n, lx, ly, offset0)
        t = predict_contact_time(
            x, y, z, u, v, w, radius[i] + radius[j], s, best, c0, sn0, cz0, sz0, omegaz, diag
        )
        if t < best:
            best = t
            partner = j
            img = n
    if partner >= 0:
        ev_time[i] = best
        ev_partner[i] = partner
        ev_img[i] = img
        ev_pcount[i] = count[partner]
    else:
        ev_time[i] = math.inf
        ev_partner[i] = -1


@njit(cache=True)
def predict_all_pairs(
    h, ref, radius, nb, nbimg, nbcount, lx, ly, offset0, omegaz, ev_time, ev_partner, ev_img, diag
):
    """First events of all particles at frame start, every listed pair examined once.

    ``ev_time`` must hold h (no event) on entry; a pair's search window ends at the
    later of its two partners' current best times, beyond which it can help neither.
    """
    n_part = ref.shape[0]
    for i in range(n_part):
        for k in range(nbcount[i]):
            j = nb[i, k]
            if j < i:
                continue
            n = nbimg[i, k]
            x, y, z, u, v, w = _relative_reference(ref, i, j, n, lx, ly, offset0)
            limit = max(ev_time[i], ev_time[j])
            t = predict_contact_time(
                x,
                y,
                z,
                u,
                v,
                w,
                radius[i] + radius[j],
                0.0,
                limit,
                1.0,
                0.0,
                1.0,
                0.0,
                omegaz,
                diag,
            )
            if t < ev_time[i]:
                ev_time[i] = t
                ev_partner[i] = j
                ev_img[i] = n
            if t < ev_time[j]:
                ev_time[j] = t
                ev_partner[j] = i
                ev_img[j] = -n
    for i in range(n_part):
        if ev_partner[i] < 0:
            ev_time[i] = math.inf


@njit(cache=True, inline="always")
def _state_at(ref, i, s, c, sn, cz, sz, omegaz):
    return propagate_trig(
        ref[i, 0], ref[i, 1], ref[i, 2], ref[i, 3], ref[i, 4], ref[i, 5], s, c, sn, cz, sz, omegaz
    )


@njit(cache=True, inline="always")
def _apply_kick(ref, i, du, dv, dw, s, c, sn, cz, sz, omegaz):
    a0, a1, a2, a3, a4, a5 = kick_reference_shift_trig(du, dv, dw, s, c, sn, cz, sz, omegaz)
    ref[i, 0] += a0
    ref[i, 1] += a1
    ref[i, 2] += a2
    ref[i, 3] += a3
    ref[i, 4] += a4
    ref[i, 5] += a5


@njit(cache=True)
def _displacement_bound(ref, r0, i, s, h, c, sn, cz, sz, omegaz):
    """Bound of particle i's displacement (relative to its starting shear flow) by time h."""
    x, y, z, u, v, w = _state_at(ref, i, s, c, sn, cz, sz, omegaz)
    shear0 = -1.5 * r0[i, 0]
    dx = x - r0[i, 0]
    dy = y - r0[i, 1] - s * shear0
    dz = z - r0[i, 2]
    done = math.sqrt(dx * dx + dy * dy + dz * dz)
    cy = v - shear0
    speed = math.sqrt(u * u + cy * cy + w * w)
    rem = h - s
    return done + speed * rem + 0.5 * acceleration_bound(x, u, v, z, w, omegaz) * rem * rem


@njit(cache=True)
def _impact_if_touching(
    i,
    j,
    s,
    c,
    sn,
    cz,
    sz,
    ref,
    radius,
    mass,
    lx,
    ly,
    omegaz,
    offset0,
    law_id,
    law_params,
    coll,
    mean_mass,
    diag,
    count,
    ev_img,
):
    """Resolve the impact of i with (the image ev_img[i] of) j at time s, if they touch.

    Updates both reference states, the impact counters and the collisional zone sums.
    Returns False (and counts a re-check) when the root finder stopped short of contact.
    """
    n = ev_img[i]
    xi, yi, zi, ui, vi, wi = _state_at(ref, i, s, c, sn, cz, sz, omegaz)
    xj, yj, zj, uj, vj, wj = _state_at(ref, j, s, c, sn, cz, sz, omegaz)
    dxs, dys, dvs = image_shift(n, lx, offset0)
    # image of j at time s: x + n Lx, y - n offset(s), v - 1.5 n Lx
    rx = xj + dxs - xi
    ry = minimal_image(yj + dys - 1.5 * n * lx * s - yi, ly)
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
    eps = restitution_coefficient(law_id, law_params, -gn, xm)
    mi = mass[i]
    mj = mass[j]
    d1x, d1y, d1z, d2x, d2y, d2z, eloss_mu = resolve_impact(nx, ny, nz, gn, eps, mi, mj)
    _apply_kick(ref, i, d1x, d1y, d1z, s, c, sn, cz, sz, omegaz)
    _apply_kick(ref, j, d2x, d2y, d2z, s, c, sn, cz, sz, omegaz)
    count[i] += 1
    count[j] += 1
    diag[DIAG_IMPACTS] += 1.0

    # collisional fluxes, partner 2 = j (its image): R points from i to j
    n_zones = coll.shape[0]
    zone = int((xm + 0.5 * lx) / lx * n_zones)
    zone = min(max(zone, 0), n_zones - 1)
    w2 = mj / mean_mass
    mt = mi + mj
    ccx = (mi * ui + mj * gx + mj * ui) / mt
    ccy = (mi * vi + mj * (gy + vi)) / mt + 1.5 * xmu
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


@njit(cache=True)
def _keep_lists_complete(
    i,
    j,
    s,
    c,
    sn,
    cz,
    sz,
    h,
    ref,
    r0,
    radius,
    radius_max,
    allowance,
    allowance_max,
    max_allowance,
    lx,
    ly,
    offset0,
    omegaz,
    start,
    order,
    ncx,
    ncy,
    nb,
    nbimg,
    nbcount,
    diag,
):
    """Enlarge the allowances of impact partners whose new orbits can go further.

    Returns
    -------
    (status, allowance_max)
        STATUS_OK, STATUS_FRAME_TOO_LONG or STATUS_LIST_FULL, and the updated largest
        allowance of the frame.
    """
    for p in (i, j):
        bound = _displacement_bound(ref, r0, p, s, h, c, sn, cz, sz, omegaz)
        if bound > allowance[p]:
            diag[DIAG_EXTENSIONS] += 1.0
            allowance[p] = ALLOWANCE_GROWTH * bound
            if allowance[p] > max_allowance:
                return STATUS_FRAME_TOO_LONG, allowance_max
            if allowance[p] > allowance_max:
                allowance_max = allowance[p]
            st = search_neighbours(
                p,
                r0,
                radius,
                radius_max,
                allowance,
                allowance_max,
                lx,
                ly,
                offset0,
                h,
                start,
                order,
                ncx,
                ncy,
                nb,
                nbimg,
                nbcount,
                True,
                diag,
            )
            if st != STATUS_OK:
                return st, allowance_max
    return STATUS_OK, allowance_max


@njit(cache=True)
def advance_frame(
    ref,
    radius,
    mass,
    lx,
    ly,
    omegaz,
    offset0,
    h,
    law_id,
    law_params,
    nb,
    nbimg,
    nbcount,
    coll,
    diag,
):
    """Advance all particles by one frame of length ``h`` with every impact in time order.

    Parameters
    ----------
    ref : ndarray, shape (N, 6)
        State at frame start, positions inside the box [r, r Omega]; on return the
        state at frame time h (not yet wrapped into the box).
    radius, mass : ndarray, shape (N,)
        Radii [r] and masses (any unit).
    lx, ly : float
        Box size [r].
    omegaz : float
        Omega_z / Omega.
    offset0 : float
        Shear offset at frame start, in [0, Ly) [r].
    h : float
        Frame length [1/Omega].
    law_id, law_params
        Restitution law (see :mod:`ringsim.kernels.restitution`).
    nb, nbimg, nbcount : ndarrays
        Neighbour-list work arrays, shapes (N, cap), (N, cap), (N,).
    coll : ndarray, shape (n_zones, N_COLL)
        Collisional zone sums, accumulated.
    diag : ndarray, shape (N_DIAG,)
        Diagnostic counters, accumulated.

    Returns
    -------
    int
        STATUS_OK; STATUS_LIST_FULL: the neighbour capacity was too small; or
        STATUS_FRAME_TOO_LONG: some particle can move too far within h for the
        nearest-image bookkeeping.  In both failure cases ``ref``, ``coll`` and
        ``diag`` are undefined and the caller must redo the frame from a saved copy
        (with larger lists, or as two half frames).
    """
    n_part = ref.shape[0]
    mean_mass = mass.mean()
    r0 = ref[:, 0:3].copy()
    allowance = frame_allowance(ref, h, omegaz, ALLOWANCE_GROWTH)
    allowance_max = allowance.max()
    radius_max = radius.max()
    max_allowance = allowance_limit(lx, ly, h, radius_max)
    if allowance_max > max_allowance:
        return STATUS_FRAME_TOO_LONG
    status, start, order, ncx, ncy = build_neighbour_lists(
        r0, radius, allowance, lx, ly, offset0, h, nb, nbimg, nbcount, diag
    )
    if status != STATUS_OK:
        return status

    ev_time = np.full(n_part, h)
    ev_partner = np.full(n_part, -1, dtype=np.int64)
    ev_img = np.zeros(n_part, dtype=np.int64)
    ev_pcount = np.zeros(n_part, dtype=np.int64)
    count = np.zeros(n_part, dtype=np.int64)
    predict_all_pairs(
        h,
        ref,
        radius,
        nb,
        nbimg,
        nbcount,
        lx,
        ly,
        offset0,
        omegaz,
        ev_time,
        ev_partner,
        ev_img,
        diag,
    )
    heap = np.empty(n_part, dtype=np.int64)
    where = np.empty(n_part, dtype=np.int64)
    heap_build(heap, where, ev_time)

    while True:
        i = heap[0]
        s = ev_time[i]
        if not s < h:
            break
        j = ev_partner[i]
        c = math.cos(s)
        sn = math.sin(s)
        cz = math.cos(omegaz * s)
        sz = math.sin(omegaz * s)
        collided = False
        if count[j] != ev_pcount[i]:
            # the partner's orbit changed since the prediction: predict again from now
            diag[DIAG_STALE] += 1.0
        else:
            collided = _impact_if_touching(
                i,
                j,
                s,
                c,
                sn,
                cz,
                sz,
                ref,
                radius,
                mass,
                lx,
                ly,
                omegaz,
                offset0,
                law_id,
                law_params,
                coll,
                mean_mass,
                diag,
                count,
                ev_img,
            )
        if collided:
            status, allowance_max = _keep_lists_complete(
                i,
                j,
                s,
                c,
                sn,
                cz,
                sz,
                h,
                ref,
                r0,
                radius,
                radius_max,
                allowance,
                allowance_max,
                max_allowance,
                lx,
                ly,
                offset0,
                omegaz,
                start,
                order,
                ncx,
                ncy,
                nb,
                nbimg,
                nbcount,
                diag,
            )
            if status != STATUS_OK:
                return status
        # re-predict the particle of the event, and its partner after an impact
        for p in (i, j if collided else -1):
            if p >= 0:
                predict_particle(
                    p,
                    s,
                    c,
                    sn,
                    cz,
                    sz,
                    h,
                    ref,
                    radius,
                    nb,
                    nbimg,
                    nbcount,
                    lx,
                    ly,
                    offset0,
                    omegaz,
                    ev_time,
                    ev_partner,
                    ev_img,
                    ev_pcount,
                    count,
                    diag,
                )
                heap_update(heap, where, ev_time, p)

    # bring everybody to the frame end
    c = math.cos(h)
    sn = math.sin(h)
    cz = math.cos(omegaz * h)
    sz = math.sin(omegaz * h)
    for i in range(n_part):
        x, y, z, u, v, w = _state_at(ref, i, h, c, sn, cz, sz, omegaz)
        ref[i, 0] = x
        ref[i, 1] = y
        ref[i, 2] = z
        ref[i, 3] = u
        ref[i, 4] = v
        ref[i, 5] = w
    return STATUS_OK
