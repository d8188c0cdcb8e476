"""Theory: what the measured coefficients predict (docs §5.6, §7).

- :mod:`ringsim.theory.linear`: hydrodynamic linear stability of the uniform ground
  state (growth rates, τ_cr, β_cr, long-wave limits) and the interpolation of the
  coefficient table in τ;
- :mod:`ringsim.theory.kinetic`: dense-gas kinetic theories (Enskog, Lun et al.,
  Jenkins & Richman, Garzó & Dufty) of κ/ν and ζ/ν;
- :mod:`ringsim.theory.table`: the coefficient table in the layout of the published
  Table I (read and written in one place).
"""
