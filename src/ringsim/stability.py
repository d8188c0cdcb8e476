"""The old import path of the linear theory: :mod:`ringsim.theory.linear`.

Kept for code that still imports ``ringsim.stability`` (``workflow/scripts/fig03sg.py``);
the command ``ringsim stability`` is :mod:`ringsim.cli.stability`.
"""

from ringsim.theory.linear import *  # noqa: F403
from ringsim.theory.linear import (  # noqa: F401
    LAMBDA_MAX_DEFAULT,
    LAMBDA_MIN_DEFAULT,
    __all__,  # noqa: F401
    _thermal_long_wave_term,
)
