"""Sheared-periodic boundary geometry: the one place that knows about images.

A particle at (x, y, z) with velocity (u, v, w) has images at
(x + n Lx, y + m Ly - n * offset(t), z) with velocity (u, v - 1.5 n Lx, w), where
offset(t) = 1.5 Omega Lx t (mod Ly) is the shear offset.  Every image is itself a
solution of Hill's equations, so pair predictions across the boundary use the
image's state directly.  Everybody else asks this module for image shifts.
"""

from __future__ import annotations

import math
from collections import namedtuple

from numba import njit

from ringsim.kernels.jit import no_refcount

#: Keplerian shear rate q = -dln Omega/dln r: the mean flow is v_y = -q Omega x
SHEAR_RATE = 1.5

#: geometry of a frame: box sides [r], shear offset at frame start [r], Omega_z/Omega
Box = namedtuple("Box", ["lx", "ly", "offset0", "omegaz"])


@njit(cache=True, inline="always")
def shear_speed(lx):
    """Velocity jump 1.5 Omega Lx between the two radial edges [r Omega]."""
    return SHEAR_RATE * lx


@njit(cache=True, inline="always")
def shear_velocity(x):
    """Azimuthal velocity -1.5 Omega x of the mean shear flow at radius x [r Omega]."""
    return -SHEAR_RATE * x


@njit(cache=True, inline="always")
def pair_shrink(h):
    """Factor 1 - 1.5 Omega h by which shear can shorten a pair separation within h.

    Two guiding centres a distance d0 apart separate azimuthally at up to 1.5 Omega d0,
    so their distance stays above d0 (1 - 1.5 Omega h) over a frame of length h.
    """
    return 1.0 - SHEAR_RATE * h


@njit(cache=True, inline="always")
def sheared_closest_sq(dx, dy, dz, h):
    """Smallest squared length, over 0 <= s <= h, of a separation carried by the shear.

    Two guiding centres a separation (dx, dy, dz) apart drift azimuthally at
    -1.5 Omega dx relative to each other, so the separation of their shear-flow points
    is (dx, dy - 1.5 dx s, dz) at time s; this is its minimum over the frame.  Never
    less than the bound (d0 (1 - 1.5 Omega h))^2 of :func:`pair_shrink`, and for a pair
    that the shear pulls apart it is d0^2 itself.
    """
    vy = -SHEAR_RATE * dx
    closing = -dy * vy  # > 0 while |dy + vy s| shrinks; the minimum is at s = closing / vy^2
    if closing <= 0.0:
        ey = dy
    elif closing >= h * vy * vy:
        ey = dy + vy * h
    else:
        ey = 0.0
    return dx * dx + ey * ey + dz * dz


@njit(cache=True, inline="always")
def sheared_out_of_reach(dx, dy, dz, d2, reach, h):
    """True if the shear keeps a pair's shear-flow points farther than ``reach`` apart
    for the whole frame; ``d2`` = dx^2 + dy^2 + dz^2.  A pair within reach at frame start
    is in reach (no need for the minimum)."""
    return d2 > reach * reach and sheared_closest_sq(dx, dy, dz, h) > reach * reach


@njit(cache=True, inline="always")
def image_y_drift(n, lx, s):
    """Azimuthal displacement -1.5 Omega n Lx s of radial image ``n`` after time s [r]."""
    return -SHEAR_RATE * n * lx * s


@njit(cache=True, inline="always")
def advance_offset(offset, lx, ly, dt):
    """Shear offset after time ``dt``, reduced to [0, Ly)."""
    off = (offset + shear_speed(lx) * dt) % ly
    if off < 0.0:
        off += ly
    return off


@njit(cache=True, inline="always")
def minimal_image(d, length):
    """Periodic difference reduced to [-length/2, length/2)."""
    # times the reciprocal (hoisted out of loops) rather than a division per call: the
    # floor, hence the result, differs only for d within rounding of an odd multiple
    # of length / 2
    return d - length * math.floor(d * (1.0 / length) + 0.5)


@njit(cache=True, inline="always")
def image_shift(n, lx, offset):
    """Shift (dx, dy, dv) of the radial image ``n`` (n = -1, 0, 1) at a given shear offset.

    Returns
    -------
    (dx, dy, dv) : floats
        Add to x, y and the azimuthal velocity of a particle to get its image.
    """
    return n * lx, -n * offset, -n * shear_speed(lx)


@no_refcount
def wrap_state(state, lx, ly, offset):
    """Put every particle back into the box at a time whose shear offset is ``offset``.

    A particle leaving at x >= Lx/2 re-enters as its n = -1 image, one leaving at
    x < -Lx/2 as its n = +1 image; y is then reduced to [-Ly/2, Ly/2).

    Parameters
    ----------
    state : ndarray, shape (N, 6)
        Positions and velocities [r, r Omega], modified in place.
    """
    half = 0.5 * lx
    for i in range(state.shape[0]):
        n = 0
        if state[i, 0] >= half:
            n = -1
        elif state[i, 0] < -half:
            n = 1
        if n != 0:
            dx, dy, dv = image_shift(n, lx, offset)
            state[i, 0] += dx
            state[i, 1] += dy
            state[i, 4] += dv
        state[i, 1] = minimal_image(state[i, 1], ly)
        # guard against x == Lx/2 after rounding
        if state[i, 0] >= half:
            state[i, 0] -= lx
