"""Shared helpers of the overstability products (Figs. 2c, 3, 4b, onset, beta_cr).

Reading ``ringsim onset`` analysis files, the linear-stability predictions of
:mod:`ringsim.theory.linear` for a shearing box (discrete wavelengths L_x / k), the onset
bracket of a tau survey, and small Markdown/LaTeX table writers.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ringsim.theory import linear
from ringsim.theory.linear import smooth_interpolate

#: the three theory variants of docs §7: (key, label, isothermal, zeta_equals_nu)
VARIANTS = [
    ("i", "(i) isothermal, zeta = nu", True, True),
    ("ii", "(ii) isothermal, measured zeta", True, False),
    ("iii", "(iii) non-isothermal, measured coefficients", False, False),
]
#: short labels of the variants for figure legends (mathtext; (iii) uses every measured
#: coefficient)
VARIANT_TEX = {
    "i": r"(i) isothermal, $\zeta=\nu$",
    "ii": r"(ii) isothermal, measured $\zeta$",
    "iii": "(iii) non-isothermal",
}


def load_analyses(paths: Sequence[str | os.PathLike]) -> list[xr.Dataset]:
    """The analysis datasets, sorted by (omegaz, lx, tau)."""
    out = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            d = ds.load()
        d.attrs["path"] = str(p)
        out.append(d)
    return sorted(out, key=lambda d: (float(d["omegaz"]), float(d["lx"]), float(d["tau"])))


def by_omegaz(analyses: Sequence[xr.Dataset]) -> dict[float, list[xr.Dataset]]:
    groups: dict[float, list[xr.Dataset]] = {}
    for d in analyses:
        groups.setdefault(round(float(d["omegaz"]), 6), []).append(d)
    return groups


def fastest_mode(d: xr.Dataset, window: str = "early") -> dict[str, float]:
    """The k with the largest fitted growth rate of |A_k| in a window of one run."""
    rate = d[f"rate_{window}"].values
    err = d[f"rate_err_{window}"].values
    j = int(np.nanargmax(rate))
    return {
        "k": int(d["k"].values[j]),
        "wavelength": float(d["wavelength"].values[j]),
        "rate": float(rate[j]),
        "rate_err": float(err[j]),
    }


#: runs longer than this [orbits] are characterised by their second half, not 5-50 orbits
LONG_RUN_ORBITS = 150.0


def run_window(d: xr.Dataset) -> str:
    """The fit window that characterises a run: ``early`` (5-50 orbits after the seed)
    for runs up to :data:`LONG_RUN_ORBITS`, ``late`` (second half) for longer ones, whose
    slow modes only emerge from the noise late (e.g. 500-orbit runs at Omega_z/Omega = 1)."""
    return "early" if float(d["t_end"]) <= LONG_RUN_ORBITS else "late"


def onset_bracket(runs: Sequence[xr.Dataset]) -> dict[str, float | str]:
    """Onset tau of a survey: between the last non-growing and the first growing run.

    Returns ``tau_low`` (largest tau not growing below the first growing one), ``tau_high``
    (smallest growing tau), ``tau`` (their midpoint) and ``status``: ``bracketed``,
    ``all growing`` (tau_high only), ``none growing`` (tau_low only) or ``non-monotonic``
    (a non-growing run above a growing one; the bracket uses the first growing tau).
    """
    taus = np.array([float(d["tau"]) for d in runs])
    grow = np.array([bool(int(d["growing"])) for d in runs])
    order = np.argsort(taus)
    taus, grow = taus[order], grow[order]
    nan = math.nan
    if not grow.any():
        return {"tau_low": float(taus.max()), "tau_high": nan, "tau": nan, "status": "none growing"}
    first = int(np.argmax(grow))
    if first == 0:
        return {"tau_low": nan, "tau_high": float(taus[0]), "tau": nan, "status": "all growing"}
    low, high = float(taus[first - 1]), float(taus[first])
    status = "bracketed" if grow[first:].all() else "non-monotonic"
    return {"tau_low": low, "tau_high": high, "tau": 0.5 * (low + high), "status": status}


def load_table(path: str | os.PathLike, omegaz: float) -> list[linear.Coefficients] | None:
    """Coefficient rows of one Omega_z/Omega from a Table-I-style CSV (None if absent)."""
    try:
        rows = linear.load_coefficients(path, omegaz)
    except ValueError:
        return None
    return rows if len(rows) >= 2 else None


def clamp_tau(table: Sequence[linear.Coefficients], tau: float) -> float:
    """A realised box tau (N rounded) within 1 % outside the table is moved to its end."""
    lo, hi = min(r.tau for r in table), max(r.tau for r in table)
    if lo * 0.99 <= tau < lo or hi < tau <= hi * 1.01:
        return min(max(tau, lo), hi)
    return tau


def box_modes(
    table: Sequence[linear.Coefficients],
    tau: float,
    lx: float,
    kmax: int,
    isothermal: bool = False,
    zeta_equals_nu: bool = False,
    smooth: bool = False,
) -> dict[str, np.ndarray] | None:
    """Predicted growth rate and frequency of the box modes lambda = L_x / k, k = 1..kmax.

    None when ``tau`` is outside the table (no extrapolation; a realised tau within 1 %
    of an end of the table uses that end). The coefficients at ``tau`` are interpolated
    linearly in tau (:func:`ringsim.theory.linear.interpolate`, as for the tables) or, with
    ``smooth``, by :func:`smooth_interpolate` (for curves against tau).
    """
    interpolate = smooth_interpolate if smooth else linear.interpolate
    try:
        c = interpolate(table, clamp_tau(table, tau))
    except ValueError:
        return None
    k = np.arange(1, kmax + 1)
    wavenumber = 2.0 * np.pi * k / lx
    growth, freq = linear.growth_rate(c, wavenumber, isothermal, zeta_equals_nu)
    return {"k": k, "wavelength": lx / k, "growth": growth, "frequency": freq}


def fastest_box_mode(modes: dict[str, np.ndarray] | None) -> dict[str, float]:
    if modes is None:
        return {"k": math.nan, "wavelength": math.nan, "growth": math.nan, "frequency": math.nan}
    j = int(np.argmax(modes["growth"]))
    return {name: float(values[j]) for name, values in modes.items()}


def fmt_num(value: float, digits: int = 3, signed: bool = False) -> str:
    if value is None or not np.isfinite(value):
        return "—"
    return f"{value:+.{digits}g}" if signed else f"{value:.{digits}g}"


def fmt_err(value: float, err: float, decimals: int = 4) -> str:
    if not np.isfinite(value):
        return "—"
    if not np.isfinite(err):
        return f"{value:.{decimals}f}"
    return f"{value:+.{decimals}f} ± {err:.{decimals}f}"


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def latex_table(header: Sequence[str], rows: Sequence[Sequence[str]], caption: str) -> str:
    def esc(text: str) -> str:
        text = str(text).replace("±", r"$\pm$").replace("—", "--")
        for a, b in (("_", r"\_"), ("%", r"\%"), ("&", r"\&"), ("#", r"\#")):
            text = text.replace(a, b)
        return text

    cols = "l" * len(header)
    body = [" & ".join(esc(c) for c in row) + r" \\" for row in rows]
    return "\n".join(
        [
            r"\begin{table}",
            r"\centering",
            rf"\caption{{{esc(caption)}}}",
            rf"\begin{{tabular}}{{{cols}}}",
            r"\hline",
            " & ".join(esc(h) for h in header) + r" \\",
            r"\hline",
            *body,
            r"\hline",
            r"\end{tabular}",
            r"\end{table}",
        ]
    )


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write a text product atomically."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    tmp.write_text(text if text.endswith("\n") else text + "\n")
    os.replace(tmp, out)


def plain_log_ticks(ax, axis: str = "y") -> None:
    """Plain-number labels (2, 3, 5, ...) on a logarithmic axis spanning little range.

    Call it after plotting: within less than a decade the labels are picked from 1,
    1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 7, 8 times a power of ten, so that the data's whole
    range is labelled (the default log ticks may label nothing between 1 and 2).
    """
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    target = ax.yaxis if axis == "y" else ax.xaxis
    plain = FuncFormatter(lambda v, _pos: f"{v:g}")
    lo, hi = ax.get_ylim() if axis == "y" else ax.get_xlim()
    if lo > 0 and hi / lo < 10.0:
        nice = np.array([1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 7, 8])
        decades = 10.0 ** np.arange(np.floor(np.log10(lo)) - 1, np.ceil(np.log10(hi)) + 1)
        ticks = np.outer(decades, nice).ravel()
        ticks = ticks[(ticks >= lo) & (ticks <= hi)]
        while ticks.size > 7:
            ticks = ticks[::2]
        if ticks.size >= 2:
            target.set_major_locator(FixedLocator(ticks))
            target.set_major_formatter(plain)
            target.set_minor_formatter(NullFormatter())
            return
    target.set_major_formatter(plain)
    target.set_minor_formatter(plain)


def plain_log_axis(ax, values) -> None:
    """Logarithmic x axis with plain-number labels (10, 20, 50, 100)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    ax.set_xscale("log")
    plain = FuncFormatter(lambda x, _pos: f"{x:g}")
    ax.xaxis.set_major_formatter(plain)
    v = np.asarray(values, float)
    if v.max() / v.min() < 100:
        ax.xaxis.set_minor_locator(LogLocator(base=10, subs=(2.0, 3.0, 5.0)))
        ax.xaxis.set_minor_formatter(plain)
    else:
        ax.xaxis.set_minor_formatter(NullFormatter())
