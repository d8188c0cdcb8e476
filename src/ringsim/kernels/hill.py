"""Closed-form free flight in Hill's equations (units Omega = 1).

Between impacts a particle (and any pair separation, since the equations are linear
and homogeneous) obeys

    x'' - 2 y' - 3 x = 0,   y'' + 2 x' = 0,   z'' + Omega_z^2 z = 0.

The exact solution from (x0, y0, z0, u0, v0, w0) at time 0 is, with c = cos s,
S = sin s and 1 - c computed as S^2 / (1 + c) to avoid cancellation:

    x(s) = x0 + u0 S + (3 x0 + 2 v0)(1 - c)
    y(s) = y0 - 2 u0 (1 - c) + (6 x0 + 4 v0) S - (6 x0 + 3 v0) s
    z(s) = z0 cos(Omega_z s) + (w0 / Omega_z) sin(Omega_z s)

The engine stores every particle's state *referred to the start of the current
frame*: the state a particle would have had at frame time 0 to arrive, in free
flight, at its present state.  The state at any frame time ``s`` is then
``propagate(ref, s)`` and a velocity change dv at time s shifts the reference by
``Phi(-s) (0, dv)`` (:func:`kick_reference_shift`).
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def one_minus_cos(c: float, sn: float) -> float:
    """1 - cos s from (cos s, sin s), accurate for small s (|s| < pi/2)."""
    return sn * sn / (1.0 + c)


@njit(cache=True, inline="always")
def propagate_trig(x0, y0, z0, u0, v0, w0, s, c, sn, cz, sz, omegaz):
    """Hill free flight over time ``s`` given its trigonometric factors.

    Parameters
    ----------
    x0, y0, z0, u0, v0, w0 : float
        State at time 0 [r, r Omega].
    s : float
        Elapsed time [1/Omega].
    c, sn : float
        cos(s), sin(s).
    cz, sz : float
        cos(Omega_z s), sin(Omega_z s).
    omegaz : float
        Vertical frequency Omega_z / Omega.

    Returns
    -------
    tuple of 6 floats
        (x, y, z, u, v, w) at time s.
    """
    omc = one_minus_cos(c, sn)
    a = 3.0 * x0 + 2.0 * v0  # = 2 c_y, twice the velocity relative to the shear flow
    b = 6.0 * x0 + 4.0 * v0
    x = x0 + u0 * sn + a * omc
    y = y0 - 2.0 * u0 * omc + b * sn - (6.0 * x0 + 3.0 * v0) * s
    z = z0 * cz + (w0 / omegaz) * sz
    u = u0 * c + a * sn
    v = -2.0 * u0 * sn - b * omc + v0
    w = -z0 * omegaz * sz + w0 * cz
    return x, y, z, u, v, w


@njit(cache=True)
def propagate(x0, y0, z0, u0, v0, w0, s, omegaz):
    """Hill free flight over time ``s`` (see :func:`propagate_trig`)."""
    return propagate_trig(
        x0,
        y0,
        z0,
        u0,
        v0,
        w0,
        s,
        math.cos(s),
        math.sin(s),
        math.cos(omegaz * s),
        math.sin(omegaz * s),
        omegaz,
    )


@njit(cache=True, inline="always")
def kick_reference_shift_trig(du, dv, dw, s, c, sn, cz, sz, omegaz):
    """:func:`kick_reference_shift` given cos s, sin s, cos(Omega_z s), sin(Omega_z s)."""
    omc = one_minus_cos(c, sn)
    return (
        -du * sn + 2.0 * dv * omc,
        -2.0 * du * omc - 4.0 * dv * sn + 3.0 * dv * s,
        -dw * sz / omegaz,
        du * c - 2.0 * dv * sn,
        2.0 * du * sn - 4.0 * dv * omc + dv,
        dw * cz,
    )


@njit(cache=True, inline="always")
def kick_reference_shift(du, dv, dw, s, omegaz):
    """Change of a frame-start reference state caused by a velocity change at time s.

    Equals ``Phi(-s) (0, 0, 0, du, dv, dw)``: the linear free-flight map run backwards.

    Returns
    -------
    tuple of 6 floats
        (dx, dy, dz, du, dv, dw) to add to the reference state.
    """
    return kick_reference_shift_trig(
        du, dv, dw, s, math.cos(s), math.sin(s), math.cos(omegaz * s), math.sin(omegaz * s), omegaz
    )


@njit(cache=True, inline="always")
def epicycle_amplitude_sq(x, u, v):
    """Squared horizontal epicyclic amplitude u^2 + (3x + 2v)^2, a free-flight invariant.

    It bounds |x'| <= A and |y'' | <= 2A, |x''| <= A for all times.
    """
    a = 3.0 * x + 2.0 * v
    return u * u + a * a


@njit(cache=True, inline="always")
def vertical_amplitude_sq(z, w, omegaz):
    """Squared vertical velocity amplitude w^2 + Omega_z^2 z^2, a free-flight invariant."""
    return w * w + omegaz * omegaz * z * z


@njit(cache=True, inline="always")
def relative_acceleration_bound_sq(x, u, v, z, w, omegaz):
    """Square of :func:`acceleration_bound` (no square root) [(r Omega^2)^2]."""
    return 5.0 * epicycle_amplitude_sq(x, u, v) + omegaz * omegaz * vertical_amplitude_sq(
        z, w, omegaz
    )


@njit(cache=True, inline="always")
def acceleration_bound(x, u, v, z, w, omegaz):
    """Upper bound of |r''| over all times of a free-flight (relative) orbit [r Omega^2]."""
    return math.sqrt(
        5.0 * epicycle_amplitude_sq(x, u, v) + omegaz * omegaz * vertical_amplitude_sq(z, w, omegaz)
    )
