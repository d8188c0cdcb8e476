"""Fitting: linear fits (OLS and jackknife errors), block averages, interpolation and
logarithmic derivatives with propagated errors.

The numerical tools under every transport fit (:mod:`ringsim.transport`), the growth
rates of the large boxes (:mod:`ringsim.overstability_analysis`) and the density
derivatives of the combined datasets; nothing here knows about rings.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = [
    "block_average",
    "linear_fit",
    "linear_fit_columns",
    "log_derivative",
    "log_derivative_weights",
    "quadratic_interpolator",
]


def linear_fit(
    x: np.ndarray, y: np.ndarray, intercept: bool = True, groups: np.ndarray | None = None
) -> dict[str, float]:
    """Ordinary least-squares fit y = a + b x (or y = b x).

    Parameters
    ----------
    x, y : array_like, same shape (flattened)
    intercept : bool
        Fit the offset ``a`` too (otherwise a = 0).
    groups : array_like of int, optional
        Group label per point (e.g. the kick cycle or the run).  With at least three
        groups the standard errors are delete-one-group jackknife errors, which allow
        for correlations between points of a group; otherwise the usual OLS errors
        from the residual scatter (which assume independent points).

    Returns
    -------
    dict with ``slope``, ``slope_err``, ``intercept``, ``intercept_err``, ``n``
    (points used) and ``error_method`` ("ols" or "jackknife").
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    ok = np.isfinite(x) & np.isfinite(y)
    g = None if groups is None else np.asarray(groups).ravel()[ok]
    x, y = x[ok], y[ok]
    npar = 2 if intercept else 1
    if x.size <= npar:
        raise ValueError(f"need more than {npar} points for the fit, got {x.size}")

    def solve(xx, yy):
        if intercept:
            xm, ym = xx.mean(), yy.mean()
            sxx = np.sum((xx - xm) ** 2)
            b = np.sum((xx - xm) * (yy - ym)) / sxx
            return ym - b * xm, b
        return 0.0, np.sum(xx * yy) / np.sum(xx * xx)

    a, b = solve(x, y)
    labels = None if g is None else np.unique(g)
    if labels is not None and labels.size >= 3:
        est = np.array([solve(x[g != lab], y[g != lab]) for lab in labels])
        m = labels.size
        var = (m - 1) / m * np.sum((est - est.mean(axis=0)) ** 2, axis=0)
        a_err, b_err = np.sqrt(var)
        method = "jackknife"
    else:
        res = y - a - b * x
        s2 = np.sum(res**2) / (x.size - npar)
        if intercept:
            sxx = np.sum((x - x.mean()) ** 2)
            b_err = math.sqrt(s2 / sxx)
            a_err = math.sqrt(s2 * (1.0 / x.size + x.mean() ** 2 / sxx))
        else:
            b_err = math.sqrt(s2 / np.sum(x * x))
            a_err = 0.0
        method = "ols"
    if not intercept:
        a_err = 0.0
    return {
        "slope": float(b),
        "slope_err": float(b_err),
        "intercept": float(a),
        "intercept_err": float(a_err),
        "n": int(x.size),
        "error_method": method,
    }


def block_average(t: np.ndarray, y: np.ndarray, block_orbits: float | None):
    """Mean of t and of y (n_t, ...) over consecutive blocks of ``block_orbits``."""
    if block_orbits is None or t.size < 2:
        return t, y
    dt = float(np.median(np.diff(t)))
    per = max(1, int(round(block_orbits / dt)))
    nb = t.size // per
    if nb < 3:  # too short to block: fit the samples
        return t, y
    m = nb * per
    tb = t[:m].reshape(nb, per).mean(axis=1)
    yb = y[:m].reshape((nb, per) + y.shape[1:]).mean(axis=1)
    return tb, yb


def linear_fit_columns(t: np.ndarray, y: np.ndarray):
    """OLS y = a + b t per column of y (n_t, m); returns a, b, se_a, se_b."""
    n = t.size
    if n < 3:
        raise ValueError(f"need >= 3 points to fit a growth rate with errors, got {n}")
    tm = t.mean()
    dtt = t - tm
    sxx = float(np.sum(dtt**2))
    b = (dtt @ (y - y.mean(axis=0))) / sxx
    a = y.mean(axis=0) - b * tm
    resid = y - (a + np.outer(t, b))
    s2 = np.sum(resid**2, axis=0) / (n - 2)
    se_b = np.sqrt(s2 / sxx)
    se_a = np.sqrt(s2 * (1.0 / n + tm**2 / sxx))
    return a, b, se_a, se_b


def quadratic_interpolator(xg: np.ndarray, yg: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """Piecewise quadratic (Lagrange through the three nearest grid points)."""
    order = np.argsort(xg)
    xg = np.asarray(xg, dtype=float)[order]
    yg = np.asarray(yg, dtype=float)[order]
    m = xg.size
    if m < 2:
        raise ValueError("need at least two tabulated points")

    def f(x):
        x = np.asarray(x, dtype=float)
        if m == 2:
            return yg[0] + (yg[1] - yg[0]) * (x - xg[0]) / (xg[1] - xg[0])
        # centre index of the 3-point stencil: nearest grid point, kept off the ends
        k = np.clip(np.searchsorted(xg, x), 1, m - 1)
        nearest = np.where(np.abs(x - xg[k - 1]) < np.abs(x - xg[k]), k - 1, k)
        c = np.clip(nearest, 1, m - 2)
        x0, x1, x2 = xg[c - 1], xg[c], xg[c + 1]
        y0, y1, y2 = yg[c - 1], yg[c], yg[c + 1]
        l0 = (x - x1) * (x - x2) / ((x0 - x1) * (x0 - x2))
        l1 = (x - x0) * (x - x2) / ((x1 - x0) * (x1 - x2))
        l2 = (x - x0) * (x - x1) / ((x2 - x0) * (x2 - x1))
        return y0 * l0 + y1 * l1 + y2 * l2

    return f


def log_derivative_weights(lx: np.ndarray, method: str) -> np.ndarray:
    """Weights W (m, m) with d ln y / d ln x at grid point k = sum_j W[k, j] ln y_j."""
    m = lx.size
    w = np.zeros((m, m))
    if m < 2:
        raise ValueError("need at least two tau values for density derivatives")
    if method not in ("quadratic", "centred"):
        raise ValueError(f"unknown method {method!r}; use 'quadratic' or 'centred'")
    if m == 2 or method == "centred":
        for k in range(m):
            i, j = max(k - 1, 0), min(k + 1, m - 1)  # one-sided at the ends
            w[k, i] -= 1.0 / (lx[j] - lx[i])
            w[k, j] += 1.0 / (lx[j] - lx[i])
        return w
    for k in range(m):
        c = min(max(k, 1), m - 2)
        s = [c - 1, c, c + 1]
        x = lx[k]
        for a in range(3):
            others = [s[b] for b in range(3) if b != a]
            xa = lx[s[a]]
            denom = (xa - lx[others[0]]) * (xa - lx[others[1]])
            # derivative of the Lagrange basis polynomial at x
            w[k, s[a]] += ((x - lx[others[0]]) + (x - lx[others[1]])) / denom
    return w


def log_derivative(
    x: np.ndarray, y: np.ndarray, err: np.ndarray | None = None, method: str = "quadratic"
) -> tuple[np.ndarray, np.ndarray]:
    """d ln y / d ln x on a grid of x > 0, and its error from independent errors of y.

    At each grid point the derivative is that of the quadratic in (ln x, ln y) through
    the point and its two neighbours (the three end points at the ends;
    ``method="quadratic"``), or the centred difference (one-sided at the ends;
    ``method="centred"``). Either is a linear combination sum_j W_j ln y_j
    (:func:`log_derivative_weights`), so the variance is sum_j W_j^2 (err_j / y_j)^2.
    The results are in the order of ``x`` as given (sorted internally).
    """
    x = np.asarray(x, dtype=float)
    order = np.argsort(x)
    w = log_derivative_weights(np.log(x[order]), method)
    y = np.asarray(y, dtype=float)[order]
    rel = np.zeros_like(y) if err is None else np.asarray(err, dtype=float)[order] / y
    d, d_err = np.empty_like(y), np.empty_like(y)
    d[order], d_err[order] = w @ np.log(y), np.sqrt((w**2) @ (rel**2))
    return d, d_err
