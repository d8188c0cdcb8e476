"""Helpers of the single-run example figures (Figs. 7-10): loading, labels, block errors.

The example figures read one file of one run (not a combined dataset): Figs. 7, 8 and 10
the run's fit file (``ringsim bulk-fit|heat-fit|tderiv-fit``, with the fitted lines they
draw), Fig. 9 the ``ringsim heat`` run file. They fit nothing. Units are r (particle
radius) and Omega throughout, with the paper's "simulation quantities" (sigma replaced
by tau).
"""

from __future__ import annotations

import json
import math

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
    """The run's configuration (JSON attribute ``config``; of a fit file, the run's own,
    recorded as ``run_config``), {} when absent."""
    try:
        cfg = json.loads(str(ds.attrs.get("config", "{}")))
    except ValueError:
        return {}
    return cfg["run_config"] if "fitted_from" in cfg and "run_config" in cfg else cfg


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


def panel_label(ax, text: str, loc: str = "upper left") -> None:
    """Bold panel label '(a)' inside a corner of the axes."""
    x, ha = (0.03, "left") if "left" in loc else (0.97, "right")
    y, va = (0.96, "top") if "upper" in loc else (0.04, "bottom")
    ax.text(x, y, text, transform=ax.transAxes, ha=ha, va=va, fontweight="bold", fontsize=9)


def heat_profiles(ds: xr.Dataset) -> dict[str, np.ndarray] | None:
    """Per-block zone profiles of a heat run or fit file
    (:func:`ringsim.experiments.heat.block_profiles`: stored as ``<name>_zone_blocks``,
    recomputed from the raw sums for run files written before).

    The blocks are the run's error blocks (``block_orbits`` after the relaxation, as in
    ``ringsim heat``). Returns a dict of arrays (n_blocks, n_zones) (``tau``, ``T``,
    ``du_y``, ``pxy``, ``gamma``, ``q``, ``q_local``, ``q_nonlocal``, ``dTdx``) plus the
    zone width ``dx``, or None when the file has no such profiles or fewer than two blocks.
    """
    from ringsim.experiments.heat import block_profiles

    try:
        prof = block_profiles(ds)
    except ValueError:
        return None
    if prof["T"].shape[0] < 2:
        return None
    prof["dx"] = float(ds.attrs["lx"]) / prof["T"].shape[-1]
    return prof


def block_error(values: np.ndarray) -> np.ndarray:
    """Standard error of the mean over the leading (block) axis."""
    values = np.asarray(values, float)
    return np.std(values, axis=0, ddof=1) / math.sqrt(values.shape[0])
