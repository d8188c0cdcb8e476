"""The old import path of the linear theory: :mod:`ringsim.theory.linear`.

Kept for user code that still imports ``ringsim.stability`` (nothing in the project
does); the command ``ringsim stability`` is :mod:`ringsim.cli.stability`.
"""

from ringsim.theory.linear import *  # noqa: F403
from ringsim.theory.linear import (  # noqa: F401
    LAMBDA_MAX_DEFAULT,
    LAMBDA_MIN_DEFAULT,
    __all__,  # noqa: F401
    _thermal_long_wave_term,
)
