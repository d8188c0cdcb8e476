"""The energy budget of the random motions over a run: what a run can check of itself.

With c = v - (0, -1.5 Omega x, 0) the velocity relative to the shear flow, the random
energy E = sum_i (m_i / <m>) (|c_i|^2 + Omega_z^2 z_i^2) / 2
(:func:`ringsim.kernels.sampling.random_energy`) changes by four things only:

* between impacts, Hill's equations give dE/dt = 1.5 Omega sum (m_i / <m>) c_x c_y
  exactly: the shear's work on the *local* (kinetic) stress;
* an impact of i with j at R = r_j - r_i that gives j the momentum Delta p loses the
  dissipated energy and gains 1.5 Omega R_x Delta p_y: the shear's work on the *nonlocal*
  (collisional) stress, since the two partners sit at different shear velocities;
* a velocity kick dv (self-gravity, any external force) changes it by
  sum (m_i / <m>) (c_i . dv_i + |dv_i|^2 / 2), recorded exactly at every kick;
* nothing else: c is continuous across the shear-periodic boundary.

So over intervals a .. b

    E(b) - E(a - 1) = W_local + W_nonlocal + W_kicks - D,

where only W_local is estimated (from the frame-end samples of c_x c_y, one per frame);
the rest is summed exactly. The relative residual against the dissipation D measures how
well a run conserves energy (a wrong kick, a missed impact, a broken boundary shows up
here), and the terms say where the energy of the random motions comes from: in a
self-gravitating layer, W_kicks is the gravity's share (the wakes' heating). The local
term uses number-weighted samples, so the budget is exact for identical particles only.
"""

from __future__ import annotations

import math

import numpy as np

from ringsim.kernels.boundary import SHEAR_RATE
from ringsim.kernels.layout import COLL_ELOSS, COLL_PNL, LOC_CC

#: the budget's terms, in the order :func:`energy_budget` returns them
BUDGET_TERMS = (
    "energy_change",
    "shear_work_local",
    "shear_work_nonlocal",
    "kick_work",
    "dissipation",
    "residual",
)


def energy_budget(sim, first: int, last: int | None = None) -> dict[str, float]:
    """The random-energy budget of a simulation over its intervals ``first`` .. ``last``.

    Parameters
    ----------
    sim : ringsim.engine.Simulation
        With its per-interval records (``loc``, ``coll``, ``energy``, ``kick_work_at``).
    first, last : int
        First and last interval (0-based, inclusive; default last: the last finished).
        ``first`` must be >= 1: the budget starts at the end of interval ``first - 1``.

    Returns
    -------
    dict
        Each of :data:`BUDGET_TERMS` per particle [(r Omega)^2 per mean particle mass],
        ``relative_residual`` (residual / dissipation) and ``intervals`` (how many).
        NaN where the run has no record (a run resumed from an older checkpoint).
    """
    n = len(sim.loc)
    last = n - 1 if last is None else last
    if not 1 <= first <= last < n:
        raise ValueError(f"intervals {first}..{last} are not within 1..{n - 1}")
    h = sim.cfg.frame_length
    loc = np.asarray(sim.loc[first : last + 1])
    coll = np.asarray(sim.coll[first : last + 1])
    terms = {
        "energy_change": sim.energy[last] - sim.energy[first - 1],
        # one frame-end sample per frame stands for that frame's time h
        "shear_work_local": SHEAR_RATE * h * float(np.sum(loc[..., LOC_CC + 3])),
        "shear_work_nonlocal": SHEAR_RATE * float(np.sum(coll[..., COLL_PNL + 1])),
        "kick_work": sim.kick_work_at[last] - sim.kick_work_at[first - 1],
        "dissipation": float(np.sum(coll[..., COLL_ELOSS])),
    }
    terms["residual"] = terms["energy_change"] - (
        terms["shear_work_local"]
        + terms["shear_work_nonlocal"]
        + terms["kick_work"]
        - terms["dissipation"]
    )
    n_part = sim.state.shape[0]
    out = {key: float(terms[key]) / n_part for key in BUDGET_TERMS}
    out["relative_residual"] = (
        terms["residual"] / terms["dissipation"] if terms["dissipation"] > 0 else math.nan
    )
    out["intervals"] = last - first + 1
    return out
