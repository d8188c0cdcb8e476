"""The linear theory's uncertainty from the measured coefficients' errors (docs §7).

Every prediction of :mod:`ringsim.theory.linear` (τ_cr, β_cr, the growth rate of a box
mode) is a function of the coefficient table. Its uncertainty is estimated by sampling:
each coefficient of each row, the τ-derivatives β and Dp_Dτ and the temperature
derivatives included, is drawn independently from a normal distribution with the row's
value and standard error (the ``_err`` columns of the table, :func:`ringsim.theory.table.
load_errors`), the prediction is recomputed for every sampled table, and the band is the
central 68 % (16th to 84th percentile) of the sampled predictions. The positive
quantities (p, T, ν, ζ, κ) are kept above :data:`POSITIVE_FLOOR` times their value so
that a sample is always a physical state. A table without errors (the published Table I)
has a band of zero width.

Independent draws per row ignore the correlation between neighbouring rows (β and
Dp_Dτ are differences of the steady τ grid), so the bands are an estimate, not a
rigorous interval; with ``seed`` fixed they are reproducible.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import fields, replace
from typing import Any

import numpy as np

from ringsim.theory.linear import critical_tau, smooth_interpolator
from ringsim.theory.table import Coefficients

#: quantities that must stay positive in a sampled table
POSITIVE: tuple[str, ...] = ("p", "T", "nu", "zeta", "kappa")
#: the smallest value a positive quantity may take, as a fraction of its measured value
POSITIVE_FLOOR: float = 0.05
#: percentiles of the band (the central 68 %, ±1σ for a normal distribution)
BAND_PERCENTILES: tuple[float, float] = (15.865, 84.135)
#: default number of sampled tables
N_SAMPLES: int = 100

_SAMPLED = tuple(f.name for f in fields(Coefficients) if f.name != "tau")


def sample_tables(
    table: Sequence[Coefficients],
    errors: Sequence[Coefficients],
    n_samples: int = N_SAMPLES,
    seed: int = 0,
) -> list[list[Coefficients]]:
    """``n_samples`` tables with every coefficient drawn within its error.

    Parameters
    ----------
    table, errors : sequences of Coefficients, the same τ rows
        Values and standard errors (:func:`ringsim.theory.table.load_coefficients` and
        :func:`~ringsim.theory.table.load_errors` of one Ω_z/Ω block).
    n_samples : int
        Number of sampled tables.
    seed : int
        Seed of the random generator (the same seed gives the same tables).
    """
    if len(table) != len(errors) or any(
        not math.isclose(a.tau, b.tau) for a, b in zip(table, errors, strict=True)
    ):
        raise ValueError("the error rows must be the coefficient rows' (same tau)")
    if n_samples < 1:
        raise ValueError(f"n_samples must be >= 1, got {n_samples}")
    rng = np.random.default_rng(seed)
    values = np.array([[getattr(r, f) for f in _SAMPLED] for r in table], float)
    sigma = np.array([[abs(getattr(e, f)) for f in _SAMPLED] for e in errors], float)
    draws = values + sigma * rng.standard_normal((n_samples, *values.shape))
    for j, name in enumerate(_SAMPLED):
        if name in POSITIVE:
            draws[:, :, j] = np.maximum(draws[:, :, j], POSITIVE_FLOOR * values[:, j])
    return [
        [
            replace(row, **{f: float(draws[s, i, j]) for j, f in enumerate(_SAMPLED)})
            for i, row in enumerate(table)
        ]
        for s in range(n_samples)
    ]


def band(samples: Sequence[float] | np.ndarray) -> dict[str, float]:
    """Median and central 68 % of the finite samples, and the finite fraction.

    Returns ``median``, ``low``, ``high`` (NaN when no sample is finite) and
    ``finite_fraction``.
    """
    x = np.asarray(samples, float).ravel()
    ok = np.isfinite(x)
    if not ok.any():
        nan = math.nan
        return {"median": nan, "low": nan, "high": nan, "finite_fraction": 0.0}
    lo, hi = np.percentile(x[ok], BAND_PERCENTILES)
    return {
        "median": float(np.median(x[ok])),
        "low": float(lo),
        "high": float(hi),
        "finite_fraction": float(ok.mean()),
    }


def critical_tau_band(
    samples: Sequence[Sequence[Coefficients]], **options: Any
) -> dict[str, float]:
    """Band of τ_cr and β_cr over sampled tables (:func:`sample_tables`).

    ``options`` go to :func:`ringsim.theory.linear.critical_tau` (variant, wavelength
    range, grids, ``smooth``). Returns ``tau_low``, ``tau_high``, ``tau_median``,
    ``beta_low``, ``beta_high``, ``beta_median`` and ``crossing_fraction`` (the share of
    sampled tables with an onset inside the table's τ range; the band is over those).
    """
    results = [critical_tau(t, **options) for t in samples]
    tau = band([r["tau"] for r in results])
    beta = band([r["beta"] for r in results])
    return {
        "tau_low": tau["low"],
        "tau_high": tau["high"],
        "tau_median": tau["median"],
        "beta_low": beta["low"],
        "beta_high": beta["high"],
        "beta_median": beta["median"],
        "crossing_fraction": tau["finite_fraction"],
    }


def prediction_band(
    samples: Sequence[Sequence[Coefficients]],
    taus: Sequence[float] | np.ndarray,
    predict: Callable[[Coefficients], float],
) -> dict[str, np.ndarray]:
    """Band of a prediction ``predict(coefficients)`` along τ over sampled tables.

    Each sampled table is interpolated smoothly in τ (:func:`smooth_interpolator`, PCHIP
    in ln τ: no kinks at the rows); a τ outside a table gives NaN. Returns ``tau``,
    ``median``, ``low`` and ``high`` (arrays over ``taus``) and ``values`` (samples × τ).
    """
    taus = np.atleast_1d(np.asarray(taus, float))
    values = np.full((len(samples), taus.size), math.nan)
    for s, table in enumerate(samples):
        at = smooth_interpolator(table)
        for j, t in enumerate(taus):
            try:
                values[s, j] = predict(at(t))
            except ValueError:
                pass
    out: dict[str, np.ndarray] = {"tau": taus, "values": values}
    stats = [band(values[:, j]) for j in range(taus.size)]
    for key in ("median", "low", "high"):
        out[key] = np.array([b[key] for b in stats])
    return out
