"""Normal coefficient of restitution laws, selected by name.

Laws (``LAWS`` maps names to integer ids used inside kernels):

- ``bridges``   : eps_n = min(1, (v_n / v_c)^-0.234), v_c = vc_ratio * v_B
                  (Bridges et al. 1984; v_B = 0.077 mm/s = 0.3959 r Omega).
- ``constant``  : eps_n = const for v_n >= v_elastic, 1 below (v_elastic = 0 by
                  default). A small v_elastic prevents inelastic collapse: with a
                  constant eps_n << 1 three particles in a row can collide infinitely
                  often in a finite time (each impact slower by eps_n), which an
                  event-driven engine cannot pass; the self-gravity runs use
                  v_elastic = v_B, the elastic limit of Bridges' law (0.01 and 0.1 v_B
                  still stall in their dense gravitating clumps).
- ``bridges_x`` : Bridges with a position-dependent scale
                  v_c(x) = v_c [1 + A_eps cos(2 pi x / L_x)] (heat-conductivity runs).

Any law can be combined with a *contact time* t_c (the TC model of Luding & McNamara
1998, Granular Matter 1, 113): an impact is elastic when either partner had another
impact less than t_c before it. Real impacts last a finite time, so a particle cannot
dissipate energy in impacts faster than one per contact duration; hard spheres with a
constant eps_n << 1 can, and a tightly packed group then collides ever more often
(inelastic collapse), which stops an event-driven code. With t_c the dissipation rate
of such a group is bounded by one dissipative impact per t_c per particle and the
event rate stays finite. t_c = 0 (the default) switches the model off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: v_B of Bridges et al. (1984) [m/s]
V_BRIDGES_SI = 0.077e-3
#: the orbital frequency of the paper's runs (100,000 km from Saturn) [1/s]
OMEGA_REFERENCE = 1.945e-4
#: v_B in units of r Omega for r = 1 m, Omega = 1.945e-4 1/s (the non-gravitating runs)
V_BRIDGES = V_BRIDGES_SI / (1.0 * OMEGA_REFERENCE)
BRIDGES_EXPONENT = -0.234

LAW_BRIDGES = 0
LAW_CONSTANT = 1
LAW_BRIDGES_X = 2
LAWS = {"bridges": LAW_BRIDGES, "constant": LAW_CONSTANT, "bridges_x": LAW_BRIDGES_X}


def law_parameters(
    law: str,
    vc_ratio: float = 1.0,
    epsilon: float = 0.5,
    amplitude: float = 0.0,
    lx: float = 1.0,
    v_elastic: float = 0.0,
    contact_time: float = 0.0,
) -> tuple[int, np.ndarray]:
    """Translate a law name and its parameters into (law_id, params) for the kernels.

    Raises
    ------
    ValueError
        For an unknown law name or parameters out of range.
    """
    if law not in LAWS:
        raise ValueError(f"unknown restitution law {law!r}; choose one of {sorted(LAWS)}")
    if law in ("bridges", "bridges_x") and not vc_ratio > 0:
        raise ValueError(f"vc_ratio must be > 0, got {vc_ratio}")
    if law == "constant" and not 0.0 <= epsilon <= 1.0:
        raise ValueError(f"constant epsilon must be in [0, 1], got {epsilon}")
    if law == "bridges_x" and not 0.0 <= amplitude < 1.0:
        raise ValueError(f"bridges_x amplitude must be in [0, 1), got {amplitude}")
    if not v_elastic >= 0.0:
        raise ValueError(f"v_elastic must be >= 0, got {v_elastic}")
    if not (contact_time >= 0.0 and math.isfinite(contact_time)):
        raise ValueError(f"contact_time must be finite and >= 0, got {contact_time}")
    params = np.array(
        [vc_ratio * V_BRIDGES, epsilon, amplitude, lx, v_elastic, contact_time], dtype=np.float64
    )
    return LAWS[law], params


def engine_vc_ratio(vc_ratio: float, length_m: float, omega: float = OMEGA_REFERENCE) -> float:
    """The ``vc_ratio`` to give the engine for a physical v_c = vc_ratio v_B.

    The engine's Bridges law uses v_c = vc_ratio V_BRIDGES in its own units; V_BRIDGES is
    v_B for a length unit of 1 m at Omega = 1.945e-4 1/s. A run whose length unit is
    ``length_m`` metres at ``omega`` must scale the ratio by 1 m Omega_ref /
    (length_m omega) to keep the physical v_c (2 m particles: half the ratio).
    """
    return vc_ratio * (1.0 * OMEGA_REFERENCE) / (length_m * omega)


def engine_to_physical_vc(
    engine_ratio: float, length_m: float, omega: float = OMEGA_REFERENCE
) -> float:
    """Inverse of :func:`engine_vc_ratio`: the physical v_c / v_B of an engine ratio."""
    return engine_ratio * (length_m * omega) / (1.0 * OMEGA_REFERENCE)


@njit(cache=True, inline="always")
def bridges(vn, vc):
    """Bridges et al. (1984): eps_n = min(1, (v_n / v_c)^-0.234)."""
    if vn <= vc:
        return 1.0
    return (vn / vc) ** BRIDGES_EXPONENT


@njit(cache=True)
def restitution_coefficient(law_id, params, vn, x):
    """Normal coefficient of restitution for impact speed ``vn`` at radial position ``x``.

    Parameters
    ----------
    law_id : int
        One of ``LAWS.values()``.
    params : ndarray, shape (6,)
        (v_c [r Omega], constant eps, A_eps, L_x [r], v_elastic [r Omega], t_c
        [1/Omega]) from :func:`law_parameters` (t_c is used by
        :func:`within_contact_time`, not here).
    vn : float
        Normal impact speed |g . n| [r Omega].
    x : float
        Radial position of the contact point, inside the box [r].
    """
    if law_id == LAW_BRIDGES:
        return bridges(vn, params[0])
    if law_id == LAW_CONSTANT:
        return params[1] if vn >= params[4] else 1.0
    # LAW_BRIDGES_X
    vc = params[0] * (1.0 + params[2] * math.cos(2.0 * math.pi * x / params[3]))
    return bridges(vn, vc)


#: index of the contact time t_c [1/Omega] in the law parameters
PARAM_CONTACT_TIME = 5


@njit(cache=True, inline="always")
def within_contact_time(params, s, last_i, last_j):
    """TC model: True if an impact at time s must be elastic.

    Parameters
    ----------
    params : ndarray, shape (6,)
        Law parameters; ``params[PARAM_CONTACT_TIME]`` is t_c [1/Omega] (0: never).
    s : float
        Time of the impact [1/Omega].
    last_i, last_j : float
        Times of the partners' previous impacts, same origin as s (-inf: none).
    """
    tc = params[PARAM_CONTACT_TIME]
    return tc > 0.0 and (s - last_i < tc or s - last_j < tc)
