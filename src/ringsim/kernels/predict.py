"""Contact-time prediction on the exact relative Hill motion.

The separation R = r2 - r1 of two particles (or of a particle and an image) obeys
Hill's equations itself, so R(s) is known in closed form.  The first root of
|R(s)| = sigma is found by *conservative advancement*: the distance d = |R| satisfies

    d'' = (|R'|^2 - d'^2) / d + (R/d) . R''  >=  -|R''|  >=  -a_max,

with a_max a bound of the relative acceleration built from the free-flight
invariants (:func:`ringsim.kernels.hill.acceleration_bound`).  Hence
d(s + h) >= d(s) + d'(s) h - a_max h^2 / 2, and stepping to the first root of that
parabola can never pass a contact.  Convergence near a contact is quadratic.  A pair
that is receding now but curves back under the vertical tide is handled naturally.
"""

from __future__ import annotations

import math

from numba import njit

from ringsim.kernels.hill import propagate_trig, relative_acceleration_bound_sq
from ringsim.kernels.layout import DIAG_ROOT_ITER

#: a pair closer than this to contact [r] counts as touching
CONTACT_TOLERANCE = 1e-10
#: root-finder iterations before the event is returned as a "re-check" at that time
MAX_ITERATIONS = 60


@njit(cache=True, inline="always")
def _advance_step(gap, ddot, amax):
    """Largest step h that the parabolic lower bound of the distance allows."""
    if gap < 0.0:
        gap = 0.0
    disc = math.sqrt(ddot * ddot + 2.0 * amax * gap)
    if ddot <= 0.0:
        den = disc - ddot
        if den <= 0.0:
            return 0.0
        return 2.0 * gap / den
    if amax <= 0.0:
        return math.inf
    return (ddot + disc) / amax


@njit(cache=True, inline="always")
def _lands_in_contact(step, u, v, w, amax, sigma):
    """True if a step to the root of the lower bound ends within CONTACT_TOLERANCE of contact.

    At the step's end the lower bound d + d' t - a_max t^2 / 2 is exactly sigma, and
    d'' <= |R'|^2 / d + a_max <= (|G| + a_max t)^2 / sigma + a_max as long as d >= sigma,
    so the true gap there is at most ((|G| + a_max t)^2 / sigma + 2 a_max) t^2 / 2: when
    that is below the tolerance the last evaluation (trigonometry, a square root) can
    be skipped. Saves about one of the four to five iterations of a found contact.
    """
    g = math.sqrt(u * u + v * v + w * w) + amax * step
    return (g * g / sigma + 2.0 * amax) * step * step <= 2.0 * CONTACT_TOLERANCE


@njit(cache=True, inline="always")
def no_contact_within(x, y, z, u, v, w, amax2, sigma, window):
    """True if a pair at (x, y, z, u, v, w) cannot touch within ``window``.

    The cheap rejection: the parabolic lower bound d + d' t - a_max t^2 / 2 of the
    distance stays above sigma up to the window's end, i.e. the gap is open and

        gap + d' W > a_max W^2 / 2,

    tested multiplied by d and squared, with one square root and no division
    (``amax2`` = a_max^2 from :func:`relative_acceleration_bound_sq`).
    """
    d2 = x * x + y * y + z * z
    d = math.sqrt(d2)
    gap = d - sigma
    rg = x * u + y * v + z * w  # d d'
    if gap <= CONTACT_TOLERANCE:
        # touching (the partners of the impact just resolved): if separating, the
        # distance stays above contact until 2 d' / a_max at least
        return rg > 0.0 and 4.0 * rg * rg >= amax2 * window * window * d2
    p = gap * d + rg * window  # (gap + d' W) d
    if p <= 0.0:
        return False
    w2 = window * window
    return p * p > 0.25 * amax2 * w2 * w2 * d2


@njit(cache=True, inline="always")
def advance_bound(x, y, z, u, v, w, amax, sigma):
    """One conservative-advancement step from a pair's relative state now.

    Parameters
    ----------
    x, y, z, u, v, w : float
        Relative state R, R' now [r, r Omega].
    amax : float
        Bound of the relative acceleration [r Omega^2].
    sigma : float
        Contact distance [r].

    Returns
    -------
    (step, lands) : (float, bool)
        The pair cannot touch before now + step [1/Omega]; ``lands``: it touches then
        (within CONTACT_TOLERANCE), so that now + step is the contact time itself
        (step 0: in contact now and approaching).  A touching pair that separates (the
        partners of an impact just resolved) steps to where it could first return.
    """
    d = math.sqrt(x * x + y * y + z * z)
    ddot = (x * u + y * v + z * w) / d
    gap = d - sigma
    if gap <= CONTACT_TOLERANCE:
        if ddot < 0.0:
            return 0.0, True
        if amax <= 0.0:
            return math.inf, False
        step = 2.0 * ddot / amax
        if step <= 0.0:
            step = 1e-12
        return step, False
    step = _advance_step(gap, ddot, amax)
    return step, _lands_in_contact(step, u, v, w, amax, sigma)


@njit(cache=True)
def contact_time(x0, y0, z0, u0, v0, w0, x, y, z, u, v, w, sigma, s_start, s_limit, omegaz):
    """Earliest time in [s_start, s_limit) at which a pair comes into contact.

    The kernel of :func:`predict_contact_time` for callers that already hold the
    relative state at ``s_start`` (at frame start it is the reference state itself).
    Each step is one :func:`advance_bound` from the pair's state at the current time.

    Parameters
    ----------
    x0, y0, z0, u0, v0, w0 : float
        Relative state R, R' referred to frame time 0 [r, r Omega].
    x, y, z, u, v, w : float
        The same relative state at frame time ``s_start``.
    sigma, s_start, s_limit, omegaz
        As in :func:`predict_contact_time`.

    Returns
    -------
    (t, iterations) : (float, int)
        The contact time (``math.inf`` if none before ``s_limit``, or rarely a time
        before contact at which to re-check) and the root-finder steps taken.
    """
    window = s_limit - s_start
    if window <= 0.0:
        return math.inf, 0
    amax2 = relative_acceleration_bound_sq(x0, u0, v0, z0, w0, omegaz)
    if no_contact_within(x, y, z, u, v, w, amax2, sigma, window):
        return math.inf, 1
    amax = math.sqrt(amax2)
    s = s_start
    for it in range(MAX_ITERATIONS):
        if it > 0:
            c = math.cos(s)
            sn = math.sin(s)
            cz = math.cos(omegaz * s)
            sz = math.sin(omegaz * s)
            x, y, z, u, v, w = propagate_trig(x0, y0, z0, u0, v0, w0, s, c, sn, cz, sz, omegaz)
        step, lands = advance_bound(x, y, z, u, v, w, amax, sigma)
        if lands and s + step < s_limit:
            return s + step, it + 1
        s += step
        if s >= s_limit:
            return math.inf, it + 1
    return s, MAX_ITERATIONS


@njit(cache=True)
def predict_contact_time(
    x0, y0, z0, u0, v0, w0, sigma, s_start, s_limit, c0, sn0, cz0, sz0, omegaz, diag
):
    """Earliest time in [s_start, s_limit) at which a pair comes into contact.

    Parameters
    ----------
    x0, y0, z0, u0, v0, w0 : float
        Relative state R, R' referred to frame time 0 [r, r Omega].
    sigma : float
        Contact distance r1 + r2 [r].
    s_start, s_limit : float
        Search window in frame time [1/Omega].
    c0, sn0, cz0, sz0 : float
        cos, sin of s_start and of Omega_z s_start (shared by all pairs of a particle).
    omegaz : float
        Omega_z / Omega.
    diag : ndarray, shape (>= 8,)
        Counters; diag[DIAG_ROOT_ITER] accumulates root-finder iterations.

    Returns
    -------
    float
        The contact time, ``math.inf`` if none before ``s_limit``, or (rarely, after
        MAX_ITERATIONS) a time before contact at which the pair must be re-checked.
    """
    x, y, z, u, v, w = propagate_trig(x0, y0, z0, u0, v0, w0, s_start, c0, sn0, cz0, sz0, omegaz)
    t, iterations = contact_time(
        x0, y0, z0, u0, v0, w0, x, y, z, u, v, w, sigma, s_start, s_limit, omegaz
    )
    diag[DIAG_ROOT_ITER] += iterations
    return t
