"""Particle size distributions: identical spheres or a power law n(r) ∝ r^-q.

The radii are not drawn at random: particle i gets the radius at the cumulative
fraction (i + 1/2)/N of the distribution (largest first, which also makes the random
sequential placement of the initial state easiest). A run's optical depth
tau = sum(pi r_i^2) / (L_x L_y) is therefore fixed by (N, r_min, r_max, q) alone, and
the same configuration always has the same particles. Lengths are in the engine's unit
(the radius of the identical particles, or 1 m for a size distribution).
"""

from __future__ import annotations

import math

import numpy as np


def power_law_radii(n: int, r_min: float, r_max: float, q: float) -> np.ndarray:
    """Radii of ``n`` particles with n(r) dr ∝ r^-q dr on [r_min, r_max].

    Parameters
    ----------
    n : int
        Number of particles.
    r_min, r_max : float
        Smallest and largest radius (``r_min == r_max``: identical particles).
    q : float
        Power-law exponent (the paper's size-distribution runs: q = 3).

    Returns
    -------
    ndarray, shape (n,)
        Radii at the mid-quantiles (i + 1/2)/n, in decreasing order.
    """
    if not (0.0 < r_min <= r_max) or not math.isfinite(r_max):
        raise ValueError(f"need 0 < r_min <= r_max < inf, got r_min={r_min}, r_max={r_max}")
    if r_min == r_max:
        return np.full(n, float(r_min))
    if not math.isfinite(q):
        raise ValueError(f"the size exponent q must be finite, got {q}")
    u = (np.arange(n) + 0.5) / n
    if q == 1.0:
        r = r_min * (r_max / r_min) ** u
    else:
        a = 1.0 - q  # F(r) = (r^a - r_min^a) / (r_max^a - r_min^a)
        r = (r_min**a + u * (r_max**a - r_min**a)) ** (1.0 / a)
    return np.ascontiguousarray(r[::-1])


def moment(r_min: float, r_max: float, q: float, p: int) -> float:
    """<r^p> of the continuous power law n(r) ∝ r^-q on [r_min, r_max]."""
    if r_min == r_max:
        return float(r_min) ** p

    def integral(s: float) -> float:  # int_{r_min}^{r_max} r^s dr
        if abs(s + 1.0) < 1e-12:
            return math.log(r_max / r_min)
        return (r_max ** (s + 1.0) - r_min ** (s + 1.0)) / (s + 1.0)

    return integral(p - q) / integral(-q)


def log_size_bins(r_min: float, r_max: float, bins: int = 6) -> np.ndarray:
    """Edges of ``bins`` logarithmic size bins spanning [r_min, r_max], shape (bins + 1,)."""
    return np.geomspace(r_min, r_max, bins + 1)
