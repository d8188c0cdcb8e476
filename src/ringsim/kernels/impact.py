"""Resolution of one frictionless, spin-free hard-sphere impact."""

from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def resolve_impact(nx, ny, nz, gn, eps, m1, m2):
    """Velocity changes of both partners of an impact.

    The relative velocity g = v2 - v1 changes to g' = g - (1 + eps)(g.n) n, with n the
    unit normal from particle 1 to 2; each particle takes its mass-weighted share, so
    the total momentum is conserved exactly.

    Parameters
    ----------
    nx, ny, nz : float
        Unit normal from 1 to 2.
    gn : float
        Normal relative velocity g.n (< 0 for an approaching pair) [r Omega].
    eps : float
        Normal coefficient of restitution.
    m1, m2 : float
        Masses (any common unit).

    Returns
    -------
    (dv1x, dv1y, dv1z, dv2x, dv2y, dv2z, e_loss_per_reduced_mass) : floats
        Velocity changes [r Omega] and the kinetic energy lost per unit reduced mass,
        (1 - eps^2) (g.n)^2 / 2 [(r Omega)^2].
    """
    mt = m1 + m2
    j = (1.0 + eps) * gn
    f1 = (m2 / mt) * j
    f2 = -(m1 / mt) * j
    return (f1 * nx, f1 * ny, f1 * nz, f2 * nx, f2 * ny, f2 * nz, 0.5 * (1.0 - eps * eps) * gn * gn)
