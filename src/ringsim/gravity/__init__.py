"""Self-gravity of the sheared ring patch: FFT mesh + pairs (Gaussian split).

See :mod:`ringsim.gravity.solver` (the solver and its defaults),
:mod:`ringsim.gravity.ewald` (the exact reference) and ``docs/gravity.md``.
"""

from ringsim._numba_cache import install as _install_cache_lock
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

_install_cache_lock()  # before any kernel is compiled (see ringsim._numba_cache)
