"""Helpers of the single-run example figures (Figs. 7-10): loading, labels, fit lines.

The example figures read one run file written by ``ringsim bulk|heat|tderiv`` (not a
combined dataset; Fig. 10 the tderiv run's fit file, ``ringsim tderiv-fit``). Units are r
(particle radius) and Omega throughout, with the paper's "simulation quantities" (sigma
replaced by tau).
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import xarray as xr

TWO_PI = 2.0 * math.pi


def load_run(paths, experiment: str) -> xr.Dataset:
    """The single run file of an example figure, loaded into memory.

    ``input_git_commits`` is set from the run's own ``git_commit`` (when missing) so that
    the provenance footer names the simulation commit.
    """
    if len(paths) != 1:
        raise SystemExit(f"expected exactly one {experiment} run file, got {len(paths)}")
    with xr.open_dataset(paths[0]) as ds:
        ds = ds.load()
    cfg = run_config(ds)
    found = cfg.get("experiment")
    if found is not None and found != experiment:
        raise SystemExit(f"{paths[0]}: a {found!r} run, expected {experiment!r}")
    if not ds.attrs.get("input_git_commits") and ds.attrs.get("git_commit"):
        ds.attrs["input_git_commits"] = str(ds.attrs["git_commit"])
    return ds


def run_config(ds: xr.Dataset) -> dict:
    """The run's configuration (JSON attribute ``config``), {} when absent."""
    try:
        return json.loads(str(ds.attrs.get("config", "{}")))
    except ValueError:
        return {}


def scalar(ds: xr.Dataset, name: str, default: float = math.nan) -> float:
    return float(ds[name]) if name in ds else default


def run_text(ds: xr.Dataset) -> str:
    """'Omega_z/Omega = 3.6, tau = 0.5, N = 1000' (mathtext)."""
    parts = [rf"$\Omega_z/\Omega = {scalar(ds, 'omegaz'):g}$", rf"$\tau = {scalar(ds, 'tau'):.3g}$"]
    if "n" in ds:
        parts.append(rf"$N = {int(scalar(ds, 'n'))}$")
    vc = scalar(ds, "vc_ratio")
    if math.isfinite(vc) and abs(vc - 1.0) > 1e-9:
        parts.append(rf"$v_c/v_B = {vc:g}$")
    return ", ".join(parts)


def pm(value: float, err: float | None = None, digits: int = 2) -> str:
    """'value +- err' (mathtext body) rounded to ``digits`` significant digits of err."""
    if err is None or not math.isfinite(err) or err <= 0:
        return f"{value:.3g}"
    exp = math.floor(math.log10(err)) - (digits - 1)
    decimals = max(0, -exp)
    if decimals == 0:
        return rf"{round(value, -exp):.0f} \pm {round(err, -exp):.0f}"
    return rf"{value:.{decimals}f} \pm {err:.{decimals}f}"


def ols_intercept(x, y, slope: float) -> float:
    """Intercept of a least-squares line with given slope: mean(y) - slope mean(x).

    For the slope of an ordinary least-squares fit with intercept this is exactly the
    fitted intercept of the same points.
    """
    x = np.asarray(x, float).ravel()
    y = np.asarray(y, float).ravel()
    ok = np.isfinite(x) & np.isfinite(y)
    return float(y[ok].mean() - slope * x[ok].mean())


def check_slope(name: str, x, y, stored: float, rtol: float = 1e-6) -> float:
    """Refit the OLS slope of (x, y) (:func:`ringsim.fitting.linear_fit`); warn on stderr
    when it differs from the stored one."""
    from ringsim.fitting import linear_fit

    slope = linear_fit(x, y)["slope"]
    if not math.isclose(slope, stored, rel_tol=rtol, abs_tol=1e-12):
        print(
            f"warning: refitted {name} slope {slope:.6g} differs from the stored {stored:.6g}",
            file=sys.stderr,
        )
    return slope


def panel_label(ax, text: str, loc: str = "upper left") -> None:
    """Bold panel label '(a)' inside a corner of the axes."""
    x, ha = (0.03, "left") if "left" in loc else (0.97, "right")
    y, va = (0.96, "top") if "upper" in loc else (0.04, "bottom")
    ax.text(x, y, text, transform=ax.transAxes, ha=ha, va=va, fontweight="bold", fontsize=9)


def heat_profiles(ds: xr.Dataset) -> dict[str, np.ndarray] | None:
    """Per-block zone profiles of a heat run (stored as ``<name>_zone_blocks``; recomputed
    from the raw sums for files written before).

    The blocks are the run's error blocks (``block_orbits`` after the relaxation, as in
    ``ringsim heat``). Returns the :func:`ringsim.reduce.time_averaged_profiles`
    dict (arrays (n_blocks, n_zones)) plus ``dTdx``, or None when the file has no raw
    sums or fewer than two blocks.
    """
    stored = [
        str(v)[: -len("_zone_blocks")] for v in ds.data_vars if str(v).endswith("_zone_blocks")
    ]
    if {"tau", "T", "du_y", "pxy", "gamma", "q", "q_local", "q_nonlocal", "dTdx"} <= set(stored):
        # ringsim heat stores them: load
        prof = {key: np.asarray(ds[f"{key}_zone_blocks"].values, float) for key in stored}
        if prof["T"].shape[0] < 2:
            return None
        prof["dx"] = float(ds.attrs["lx"]) / prof["T"].shape[-1]
        return prof
    # files written before ringsim heat stored them: the same reduction of the raw sums
    from ringsim.reduce import periodic_derivative, time_averaged_profiles

    cfg = run_config(ds)
    run = cfg.get("run", {})
    ipo = run.get("intervals_per_orbit")
    if "loc_sums" not in ds or "coll_sums" not in ds or not ipo or "relax" not in cfg:
        return None
    n_relax = int(round(float(cfg["relax"]) * ipo))
    n_block = int(round(float(cfg.get("block_orbits", 2.0)) * ipo))
    lx, ly = float(ds.attrs["lx"]), float(ds.attrs["ly"])
    prof = time_averaged_profiles(
        ds["loc_sums"].values,
        ds["coll_sums"].values,
        ds["samples"].values,
        int(scalar(ds, "n")),
        lx,
        ly,
        TWO_PI / ipo,
        start=n_relax,
        block_intervals=n_block,
        tau_box=scalar(ds, "tau"),
    )
    if prof["T"].shape[0] < 2:
        return None
    if "T_zone_blocks" in ds and ds["T_zone_blocks"].shape == prof["T"].shape:
        if not np.allclose(ds["T_zone_blocks"].values, prof["T"], rtol=1e-8):
            print(
                "warning: recomputed block temperatures differ from T_zone_blocks", file=sys.stderr
            )
    prof["dTdx"] = periodic_derivative(prof["T"], lx / prof["T"].shape[-1])
    prof["dx"] = lx / prof["T"].shape[-1]
    return prof


def block_error(values: np.ndarray) -> np.ndarray:
    """Standard error of the mean over the leading (block) axis."""
    values = np.asarray(values, float)
    return np.std(values, axis=0, ddof=1) / math.sqrt(values.shape[0])
