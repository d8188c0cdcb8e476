"""Self-gravity of the sheared ring patch: FFT mesh + pairs (Gaussian split).

See :mod:`ringsim.gravity.solver` (the solver and its defaults),
:mod:`ringsim.gravity.ewald` (the exact reference) and ``docs/gravity.md``.
"""

from ringsim.gravity.params import G_SI, OMEGA_SATURN, lambda_cr, particle_parameters, toomre_q
from ringsim.gravity.solver import (
    SelfGravity,
    engine_acceleration,
    exact_accelerations,
    resolve_settings,
)

__all__ = [
    "G_SI",
    "OMEGA_SATURN",
    "SelfGravity",
    "engine_acceleration",
    "exact_accelerations",
    "lambda_cr",
    "particle_parameters",
    "resolve_settings",
    "toomre_q",
]
