"""Special functions and split kernels shared by the mesh, pair and Ewald parts.

The Gaussian (Ewald) split with scale r_s divides Newton's pair force into a
short-range part ``S(u) / r^2`` and a long-range part ``(1 - S(u)) / r^2``, with
u = r / (2 r_s) and

    S(u) = erfc(u) + (2 u / sqrt(pi)) exp(-u^2).

The long-range part of a periodic sheet of sources, per in-plane Fourier mode K and
vertical separation zeta, is built from

    P(K, zeta) = exp(K zeta) erfc(a + b) + exp(-K zeta) erfc(a - b),
    D(K, zeta) = exp(K zeta) erfc(a + b) - exp(-K zeta) erfc(a - b),

with a = K r_s, b = zeta / (2 r_s), zeta >= 0 (docs/gravity.md §3):
the Green's function is G_L = -G pi P / K and its zeta-derivative -G pi D.  The first
term is evaluated as exp(-a^2 - b^2) erfcx(a + b) so that it cannot overflow.
"""

from __future__ import annotations

import math

from numba import njit

SQRT_PI = math.sqrt(math.pi)


@njit(cache=True)
def erfcx(x: float) -> float:
    """Scaled complementary error function exp(x^2) erfc(x), for x >= 0.

    exp(x^2) erfc(x) directly below x = 26 (no overflow or underflow there), the
    asymptotic series beyond (relative truncation error < 1e-13).
    """
    if x < 26.0:
        return math.exp(x * x) * math.erfc(x)
    t = 1.0 / (2.0 * x * x)
    return (1.0 - t * (1.0 - 3.0 * t * (1.0 - 5.0 * t * (1.0 - 7.0 * t)))) / (x * SQRT_PI)


@njit(cache=True)
def short_range_factor(u: float) -> float:
    """S(u) = erfc(u) + (2u/sqrt(pi)) exp(-u^2), the short-range share of Newton's force."""
    return math.erfc(u) + (2.0 / SQRT_PI) * u * math.exp(-u * u)


@njit(cache=True)
def sheet_kernels(k: float, zeta: float, rs: float) -> tuple[float, float]:
    """(P, D) of the module docstring at wavenumber ``k`` >= 0 [1/m] and ``zeta`` >= 0 [m].

    At k = 0 these are P = 2 and D = -2 erf(zeta / (2 r_s)).
    """
    a = k * rs
    b = zeta / (2.0 * rs)
    first = math.exp(-a * a - b * b) * erfcx(a + b)
    second = math.exp(-k * zeta) * math.erfc(a - b)
    return first + second, first - second
