"""Combine per-run steady-state results into datasets keyed by ``omegaz`` and ``tau``.

``ringsim combine --out OUT.nc [--raw-out RAW.nc] IN1.nc IN2.nc ...`` (:mod:`ringsim.cli.combine`,
over :func:`combine_files`) reads the small
netCDF files written by ``ringsim measure`` (or the raw run files of ``ringsim steady``;
only their scalar and 1-D series variables are used) and writes

* the *combined* dataset (``OUT.nc``): every measured scalar ``X`` (a 0-d variable with a
  companion ``X_err``) becomes a variable with dimensions ``(omegaz, tau)``, the runs with
  different seeds at the same ``(omegaz, tau)`` merged into one value;
* optionally the *raw* dataset (``RAW.nc``): the same variables with dimensions
  ``(omegaz, tau, seed)``, nothing merged.

Seed combination (one ``(omegaz, tau)`` point, ``n_s`` seeds with values ``X_i`` and
standard errors ``e_i``)::

    X            = mean_i X_i                         (unweighted)
    err_prop     = sqrt(sum_i e_i**2) / n_s           (propagated per-run errors)
    err_scatter  = std_i(X_i, ddof=1) / sqrt(n_s)     (seed scatter; only if n_s >= 2)
    X_err        = max(err_prop, err_scatter)

The mean is unweighted and the error is the larger of the two estimates because the
per-run block errors underestimate slow seed-to-seed variations (the vertical layering
makes T differ by a few per cent between seeds at the same tau, docs §2), while for
two or three seeds the scatter alone is a poor estimate of a small error. With a single
seed ``X_err = e_1``.

Other variables: ``n`` and ``vc_ratio`` must agree between the seeds of one point (a
ValueError otherwise); ``overlap_count``, ``n_impacts[_total]``, ``wall_time[_total]_s``
and the engine counters ``diag_*`` are summed over seeds, ``max_overlap_depth`` and
``diag_max*`` are maxima; any other scalar without an ``_err`` companion is averaged;
variables with dimensions (e.g. ``T_series(orbit)``) are kept per seed, with dimensions
``(omegaz, tau, seed, ...)``, in both datasets. ``n_seeds`` counts
the runs that went into each point. Points of the (omegaz, tau) grid without any run are
NaN.

Every variable keeps its ``units`` and ``long_name``; the global attributes record the
ringsim version and git commit that combined the runs, the input files and the commits,
versions and configs of the runs themselves.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import xarray as xr

from ringsim.provenance import git_commit, now

__all__ = ["SEED_COMBINATION", "atomic_to_netcdf", "combine_runs", "combine_files"]

#: one-line description of the seed combination, stored in the datasets
SEED_COMBINATION = (
    "X = unweighted mean over seeds; X_err = max(sqrt(sum e_i^2)/n_s, std(X_i, ddof=1)/sqrt(n_s))"
    " (the scatter term only for n_s >= 2)"
)

#: scalar variables that describe the point of the parameter grid
_GRID = ("omegaz", "tau")
#: scalars that must agree between the seeds of one point
_CONSTANT = ("n", "vc_ratio")
#: scalar diagnostics and how they are reduced over seeds
_REDUCE = {
    "overlap_count": "sum",
    "n_impacts": "sum",
    "n_impacts_total": "sum",
    "wall_time_s": "sum",
    "wall_time_total_s": "sum",
    "max_overlap_depth": "max",
}


def _reduction(name: str) -> str | None:
    """How a diagnostic scalar is reduced over seeds (None: not a diagnostic)."""
    if name in _REDUCE:
        return _REDUCE[name]
    if name.startswith("diag_"):  # engine counters; maxima stay maxima
        return "max" if name.startswith("diag_max") else "sum"
    return None


_COORD_ATTRS = {
    "omegaz": {"units": "1", "long_name": "vertical frequency ratio Omega_z/Omega"},
    "tau": {"units": "1", "long_name": "dynamical optical depth tau"},
    "seed": {"units": "1", "long_name": "random seed of the run"},
}


def _ringsim_version() -> str:
    from ringsim import __version__

    return __version__


def atomic_to_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Write ``ds`` to ``path`` atomically (temporary file in the same directory + rename).

    A reader never sees a half-written file, and an interrupted write leaves the old file
    (if any) in place. (Delegates to :func:`ringsim.io.write_netcdf`.)
    """
    from ringsim.io import write_netcdf

    write_netcdf(ds, path)


# --------------------------------------------------------------------------- combining
def _scalar(ds: xr.Dataset, name: str, path) -> float:
    if name not in ds.variables:
        raise ValueError(f"{path}: variable '{name}' is missing (needed to place the run)")
    value = np.asarray(ds[name].values)
    if value.size != 1:
        raise ValueError(f"{path}: variable '{name}' must be a scalar, has shape {value.shape}")
    return value.item()


def _attrs_of(var: xr.Variable | xr.DataArray) -> dict:
    return {k: var.attrs[k] for k in ("units", "long_name") if k in var.attrs}


def _key(value: float) -> float:
    """Grid value used for grouping (robust to float noise in the files)."""
    return float(round(float(value), 9))


def _load(path) -> xr.Dataset:
    from ringsim.io import read_netcdf

    return read_netcdf(path)


def _raw_dataset(
    runs: list[tuple[str, xr.Dataset]], scalars_only: bool = False
) -> tuple[xr.Dataset, dict]:
    """Stack the runs into one dataset with dims (omegaz, tau, seed [, series dims])."""
    placed: dict[tuple[float, float, int], str] = {}
    pieces = []
    var_attrs: dict[str, dict] = {}
    info = {"law": set(), "commits": set(), "versions": set(), "configs": []}
    for path, ds in runs:
        oz = _key(_scalar(ds, "omegaz", path))
        tau = _key(_scalar(ds, "tau", path))
        if "seed" in ds.variables:
            seed = int(_scalar(ds, "seed", path))
        elif "seed" in ds.attrs:
            seed = int(ds.attrs["seed"])
        else:
            raise ValueError(f"{path}: no 'seed' variable or attribute")
        key = (oz, tau, seed)
        if key in placed:
            raise ValueError(
                f"duplicate run omegaz={oz:g}, tau={tau:g}, seed={seed}: {placed[key]} and {path}"
            )
        placed[key] = str(path)
        for name, var in ds.variables.items():
            var_attrs.setdefault(name, _attrs_of(var))
        info["law"].add(str(ds.attrs.get("law", "unknown")))
        info["commits"].add(str(ds.attrs.get("git_commit", "unknown")))
        info["versions"].add(str(ds.attrs.get("ringsim_version", "unknown")))
        cfg = ds.attrs.get("config")
        if cfg is not None:
            try:
                info["configs"].append(json.loads(cfg))
            except (TypeError, ValueError):
                info["configs"].append(str(cfg))

        keep = [
            n
            for n in ds.data_vars
            if n not in (*_GRID, "seed")
            and ds[n].dtype.kind in "biuf"
            and not (scalars_only and ds[n].ndim > 0)
        ]
        piece = ds[keep].drop_vars([c for c in ds.coords], errors="ignore")
        for name in piece.data_vars:
            if piece[name].dtype.kind in "biu":
                piece[name] = piece[name].astype("float64")  # NaN where a run is missing
            for dim in piece[name].dims:
                if dim not in piece.coords:
                    piece = piece.assign_coords({dim: np.arange(piece.sizes[dim])})
        # series coordinates from the file (e.g. orbit numbers) are kept
        for cname, coord in ds.coords.items():
            if cname in piece.dims and coord.ndim == 1:
                piece = piece.assign_coords({cname: coord.values})
        piece.attrs = {}
        piece = piece.expand_dims(omegaz=[oz], tau=[tau], seed=[seed])
        pieces.append(piece)
    raw = xr.merge(pieces, join="outer", compat="no_conflicts", combine_attrs="drop")
    raw = raw.sortby(["omegaz", "tau", "seed"])
    raw = raw.transpose("omegaz", "tau", "seed", ...)
    for name in raw.variables:
        attrs = dict(var_attrs.get(name, {}))
        attrs.update(_COORD_ATTRS.get(name, {}))
        if name in raw.coords and not attrs:  # an index coordinate added here
            attrs = {"units": "1", "long_name": f"{name} index"}
        raw[name].attrs = attrs
    info["inputs"] = [placed[k] for k in sorted(placed)]
    return raw, info


def _combine_seeds(raw: xr.Dataset) -> xr.Dataset:
    """Merge the seed dimension of the stacked dataset (see the module docstring)."""
    series = [n for n in raw.data_vars if set(raw[n].dims) - {"omegaz", "tau", "seed"}]
    measured, diagnostic, other = [], [], []
    for name in raw.data_vars:
        if name in series or name in _CONSTANT:
            continue
        if name.endswith("_err") and name[: -len("_err")] in raw.data_vars:
            continue  # handled together with its variable
        if f"{name}_err" in raw.data_vars:
            measured.append(name)
        elif _reduction(name):
            diagnostic.append(name)
        else:
            other.append(name)

    present = None
    out = xr.Dataset(coords={"omegaz": raw.omegaz, "tau": raw.tau})
    for name in measured:
        x = raw[name]
        e = raw[f"{name}_err"]
        count = x.notnull().sum("seed")
        present = count if present is None else np.maximum(present, count)
        mean = x.mean("seed", skipna=True)
        prop = np.sqrt((e**2).sum("seed", skipna=True)) / count.where(count > 0)
        scatter = (x.std("seed", ddof=1, skipna=True) / np.sqrt(count)).where(count >= 2, 0.0)
        err = xr.where(count > 0, np.fmax(prop, scatter), np.nan)
        out[name] = mean.assign_attrs(raw[name].attrs)
        out[f"{name}_err"] = err.assign_attrs(
            raw[f"{name}_err"].attrs or {"units": raw[name].attrs.get("units", "1")}
        )
        out[f"{name}_err"].attrs["long_name"] = raw[f"{name}_err"].attrs.get(
            "long_name", f"standard error of {raw[name].attrs.get('long_name', name)}"
        )
        out[f"{name}_err"].attrs["comment"] = "combined over seeds: " + SEED_COMBINATION
    for name in _CONSTANT:
        if name not in raw.data_vars:
            continue
        v = raw[name]
        lo, hi = v.min("seed", skipna=True), v.max("seed", skipna=True)
        bad = (hi - lo) > 1e-9 * np.maximum(abs(hi), 1.0)
        if bool(bad.any()):
            where = bad.where(bad, drop=True)
            raise ValueError(
                f"runs at the same (omegaz, tau) differ in '{name}' "
                f"(e.g. omegaz={float(where.omegaz[0]):g}, tau={float(where.tau[0]):g}); "
                "combine them separately"
            )
        out[name] = lo.assign_attrs(v.attrs)
    for name in diagnostic:
        how = _reduction(name)
        v = raw[name]
        if how == "sum":
            reduced = v.sum("seed", skipna=True, min_count=1)
        else:
            reduced = v.max("seed", skipna=True)
        out[name] = reduced.assign_attrs(v.attrs)
        out[name].attrs["comment"] = f"{how} over seeds"
    for name in other:
        v = raw[name]
        out[name] = v.mean("seed", skipna=True).assign_attrs(v.attrs)
        out[name].attrs["comment"] = "mean over seeds"
    for name in series:
        out[name] = raw[name]
    count_src = raw[measured[0]] if measured else raw[next(iter(raw.data_vars))]
    if present is None:
        present = count_src.notnull().sum("seed")
    out["n_seeds"] = present.astype("int32").assign_attrs(
        units="1", long_name="number of runs (seeds) combined"
    )
    for name in out.coords:
        out[name].attrs = dict(_COORD_ATTRS.get(name, raw[name].attrs))
    return out


def _jsonable_attrs(info: dict, label: str | None) -> dict:
    attrs = {
        "ringsim_version": _ringsim_version(),
        "git_commit": git_commit(),
        "created": now(),
        "law": ",".join(sorted(info["law"])),
        "inputs": json.dumps(info["inputs"]),
        "n_inputs": len(info["inputs"]),
        "input_git_commits": ",".join(sorted(info["commits"])),
        "input_ringsim_versions": ",".join(sorted(info["versions"])),
        "input_configs": json.dumps(info["configs"]),
        "seed_combination": SEED_COMBINATION,
    }
    if label:
        attrs["label"] = label
    return attrs


def combine_runs(
    paths: Iterable[str | os.PathLike],
    *,
    raw: bool = False,
    label: str | None = None,
    scalars_only: bool = False,
) -> xr.Dataset:
    """Combine run files into one dataset with dimensions ``omegaz`` and ``tau``.

    Parameters
    ----------
    paths
        netCDF files of single runs (``ringsim measure`` output), each with scalar
        variables ``omegaz``, ``tau`` and ``seed`` (or a ``seed`` global attribute).
    raw
        If true, return the uncombined dataset with dimensions ``(omegaz, tau, seed)``.
    label
        Free text stored as the global attribute ``label`` (e.g. which configuration
        produced the runs and whether it is paper quality).
    scalars_only
        Keep only the 0-d variables of the runs (e.g. the fitted coefficients of
        ``ringsim bulk``/``heat``/``tderiv`` files, leaving out their raw zone sums).

    The seed combination is described in the module docstring.
    """
    combined, stacked = combine_files(paths, label, scalars_only)
    return stacked if raw else combined


def add_density_derivatives(ds: xr.Dataset) -> xr.Dataset:
    """Add Dp_Dtau = dln p/dln tau, beta = dln nu/dln tau and dln Gamma/dln tau (docs §5.1).

    Computed per Omega_z along the tau grid of the seed-combined steady states (local
    quadratic in log-log through each point and its neighbours, errors propagated) when
    the grid has at least three values; ``beta_check`` = dln Gamma/dln tau - (beta + 1)
    should vanish because Gamma_sim = (9/4) Omega^2 tau nu. ``DT_Dtau`` = dln T/dln tau
    converts these derivatives along the steady states into constant-T ones.
    """
    from ringsim.transport import density_derivatives

    if ds.sizes.get("tau", 0) < 3 or not all(v in ds for v in ("p", "nu", "gamma_sim", "T")):
        return ds
    names = {
        "Dp_Dtau": ("1", "density derivative of the pressure, dln p / dln tau"),
        "beta": ("1", "density derivative of the shear viscosity, dln nu / dln tau"),
        "Dgamma_Dtau": ("1", "dln Gamma_sim / dln tau (should equal beta + 1)"),
        "beta_check": ("1", "dln Gamma_sim / dln tau - (beta + 1)"),
        "DT_Dtau": ("1", "dln T / dln tau along the steady states"),
    }
    out = {k: np.full((ds.sizes["omegaz"], ds.sizes["tau"]), np.nan) for k in names}
    errs = {k: np.full_like(v, np.nan) for k, v in out.items()}
    order = np.argsort(ds.tau.values)
    for a in range(ds.sizes["omegaz"]):
        row = ds.isel(omegaz=a)
        res = density_derivatives(
            row.tau.values,
            row.p.values,
            row.nu.values,
            row.p_err.values,
            row.nu_err.values,
            gamma=row.gamma_sim.values,
            gamma_err=row.gamma_sim_err.values,
        )
        # dln T / dln tau with the same estimator (p -> T); it converts the steady-state
        # (total) derivatives into constant-T partial ones: Dp_Dtau|_T = Dp_Dtau - Dp_DT DT_Dtau
        t_res = density_derivatives(
            row.tau.values, row["T"].values, row.nu.values, row["T_err"].values, row.nu_err.values
        )
        res["DT_Dtau"], res["DT_Dtau_err"] = t_res["Dp_Dtau"], t_res["Dp_Dtau_err"]
        for k in names:
            out[k][a, order] = res[k]
            if f"{k}_err" in res:
                errs[k][a, order] = res[f"{k}_err"]
    ds = ds.copy()
    for k, (units, long_name) in names.items():
        ds[k] = (("omegaz", "tau"), out[k], {"units": units, "long_name": long_name})
        ds[f"{k}_err"] = (
            ("omegaz", "tau"),
            errs[k],
            {"units": units, "long_name": f"standard error of {k}"},
        )
    return ds


def combine_files(
    paths: Iterable[str | os.PathLike], label: str | None, scalars_only: bool = False
):
    """(combined, raw) datasets of the runs in ``paths``, both with provenance attrs."""
    paths = [str(p) for p in paths]
    if not paths:
        raise ValueError("no input files to combine")
    for p in paths:
        if not Path(p).is_file():
            raise FileNotFoundError(f"input file not found: {p}")
    runs = [(p, _load(p)) for p in paths]
    stacked, info = _raw_dataset(runs, scalars_only)
    combined = add_density_derivatives(_combine_seeds(stacked))
    seeds = json.dumps(sorted(int(s) for s in stacked.seed.values))
    for ds, title in (
        (combined, "ringsim results, seeds combined"),
        (stacked, "ringsim results, per seed"),
    ):
        ds.attrs = _jsonable_attrs(info, label)
        ds.attrs["title"] = title
        ds.attrs["seeds"] = seeds
    return combined, stacked
