"""Steady-state experiment (docs §5.1): relax, average, measure T, p, nu, w_c, Gamma.

``ringsim steady`` (:mod:`ringsim.cli.steady`, over :func:`run_steady_full`) writes one
netCDF file holding the measured scalars (each with a ``_err`` block-average standard
error), the temperature per orbit, the overlap and speed diagnostics, and the raw
zone/interval sums; ``ringsim measure`` (:mod:`ringsim.cli.measure`, over
:func:`measure_run`) recomputes the scalars from those raw sums (e.g. with another
relaxation time or block size).
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ringsim.config import TWO_PI, RunConfig
from ringsim.experiments.common import (
    DEFAULT_FRAMES_PER_ORBIT,
    Runner,
    check_blocks,
    orbits_to_intervals,
    raw_dataset,
    run_attributes,
)
from ringsim.io import provenance
from ringsim.kernels.layout import DIAG_IMPACTS, DIAG_OVERLAP_PAIRS
from ringsim.measure import STEADY_VARIABLES, steady_state, temperature_series

DEFAULT_BLOCK_ORBITS = 2.0


def measured_variables(
    raw: xr.Dataset, n: int, tau: float, relax_orbits: float, block_orbits: float
) -> xr.Dataset:
    """The steady-state scalars (and T per orbit) from a run's raw sums."""
    per_orbit = int(round(1.0 / float(raw.attrs["interval_length_orbits"])))
    relax = int(round(relax_orbits * per_orbit))
    block = int(round(block_orbits * per_orbit))
    if block < 1:
        raise ValueError(f"block_orbits must be >= one interval, got {block_orbits}")
    loc = raw["loc_sums"].values
    coll = raw["coll_sums"].values
    res = steady_state(loc, coll, n, tau, TWO_PI / per_orbit, relax, block)
    out = xr.Dataset()
    for name, units, long_name in STEADY_VARIABLES:
        value, err = res[name]
        out[name] = ((), value, {"units": units, "long_name": long_name})
        out[f"{name}_err"] = (
            (),
            err,
            {"units": units, "long_name": f"standard error of {name} (block averages)"},
        )
    series = temperature_series(loc, per_orbit)
    out["T_series"] = (
        ("orbit",),
        series,
        {"units": "(r Omega)^2", "long_name": "kinetic temperature per orbit"},
    )
    out = out.assign_coords(orbit=np.arange(1, series.size + 1))
    out["orbit"].attrs = {"units": "orbit", "long_name": "end of the orbit averaged"}
    out["relax_orbits"] = ((), relax_orbits, {"units": "orbit", "long_name": "relaxation skipped"})
    out["block_orbits"] = ((), block_orbits, {"units": "orbit", "long_name": "error block length"})
    return out


def run_steady(
    omegaz: float,
    tau: float,
    n: int,
    orbits: float,
    relax: float,
    seed: int,
    law: str = "bridges",
    vc_ratio: float = 1.0,
    epsilon: float = 0.5,
    frames_per_orbit: int = DEFAULT_FRAMES_PER_ORBIT,
    block_orbits: float = DEFAULT_BLOCK_ORBITS,
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
    threads: int = 1,
) -> xr.Dataset:
    """Run the steady-state experiment and return its dataset (see module docstring).

    Parameters
    ----------
    omegaz, tau, n, law, vc_ratio, epsilon, seed, frames_per_orbit
        The system and integration (:class:`ringsim.config.RunConfig`).
    orbits : float
        Orbits averaged after the relaxation.
    relax : float
        Orbits of relaxation.
    threads : int
        Threads of the frame restarts' first predictions (:class:`ringsim.engine.Simulation`; the
        trajectory does not depend on it).

    Returns
    -------
    xarray.Dataset
        Scalars of :data:`ringsim.measure.STEADY_VARIABLES` with ``_err``, ``T_series``,
        ``wall_time_s`` (averaging window), ``n_impacts`` (averaging window),
        overlap diagnostics and the raw sums.
    """
    from ringsim.config import BoxConfig

    cfg = RunConfig(
        box=BoxConfig(omegaz=omegaz, tau=tau, n=n, law=law, vc_ratio=vc_ratio, epsilon=epsilon),
        seed=seed,
        frames_per_orbit=frames_per_orbit,
    )
    ds, _ = run_steady_full(
        cfg, orbits, relax, block_orbits, checkpoint, checkpoint_every, progress, threads
    )
    return ds


def run_steady_full(
    cfg: RunConfig,
    orbits: float,
    relax: float,
    block_orbits: float = DEFAULT_BLOCK_ORBITS,
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
    threads: int = 1,
) -> tuple[xr.Dataset, Runner]:
    """:func:`run_steady` for a :class:`~ringsim.config.RunConfig`; returns (dataset, runner)
    (the runner publishes the result and removes the checkpoint)."""
    n_relax = orbits_to_intervals(cfg, relax, "--relax")
    n_avg = orbits_to_intervals(cfg, orbits, "--orbits")
    settings = {"experiment": "steady", "orbits": orbits, "relax": relax}
    runner = Runner(cfg, checkpoint, settings, checkpoint_every, progress, n_relax + n_avg, threads)
    sim = runner.sim
    runner.run_to(n_relax)
    runner.run_to(n_relax + n_avg)
    raw = raw_dataset(sim)
    config = {
        "experiment": "steady",
        "run": cfg.to_dict(),
        "orbits": orbits,
        "relax": relax,
        "block_orbits": block_orbits,
    }
    raw.attrs = run_attributes(sim, cfg.seed, config)
    ds = measured_variables(raw, cfg.box.n, sim.tau, relax, block_orbits)
    ds = xr.merge([ds, raw], combine_attrs="override")
    ds.attrs = raw.attrs
    # speed of the averaging window only (the relaxation starts from a dilute layer)
    impacts_window = float(raw["coll_sums"].values[n_relax:, :, 0].sum())
    wall_window = float(np.sum(sim.interval_wall[n_relax:]))
    scalars = {
        "tau": (sim.tau, "1", "dynamical optical depth"),
        "omegaz": (cfg.box.omegaz, "1", "vertical frequency Omega_z / Omega"),
        "vc_ratio": (cfg.box.vc_ratio, "1", "v_c / v_B of the Bridges law"),
        "n": (cfg.box.n, "1", "number of particles"),
        "seed": (cfg.seed, "1", "random seed"),
        "orbits": (orbits, "orbit", "orbits averaged"),
        "overlap_count": (
            sim.diag[DIAG_OVERLAP_PAIRS],
            "1",
            "pairs found overlapping at frame starts",
        ),
        "max_overlap_depth": (sim.max_overlap_depth, "r", "deepest overlap seen"),
        "n_impacts": (impacts_window, "1", "impacts in the averaging window"),
        "n_impacts_total": (sim.diag[DIAG_IMPACTS], "1", "impacts in the whole run"),
        "wall_time_s": (wall_window, "s", "wall time of the averaging window"),
        "wall_time_total_s": (sim.wall_time, "s", "wall time of the whole run"),
    }
    for name, (value, units, long_name) in scalars.items():
        ds[name] = ((), value, {"units": units, "long_name": long_name})
    for key, value in sim.diagnostics().items():
        ds[f"diag_{key}"] = ((), value, {"units": "1", "long_name": f"engine counter {key}"})
    return ds, runner


def measure_run(
    raw: xr.Dataset,
    relax: float | None = None,
    block_orbits: float = DEFAULT_BLOCK_ORBITS,
    source: str = "",
) -> xr.Dataset:
    """The steady-state scalars recomputed from a ``ringsim steady`` run's raw sums.

    Parameters
    ----------
    raw : xarray.Dataset
        A steady run file (with ``loc_sums`` and the ``config`` attribute).
    relax : float, optional
        Orbits to skip (default: the run's own relaxation).
    block_orbits : float
        Error block length [orbits]; the window after ``relax`` must hold two.
    source : str
        The run file's name, recorded as ``measured_from`` in the provenance.

    Returns
    -------
    xarray.Dataset
        The scalars of :func:`measured_variables`, the run's other scalars and its
        attributes with this measurement's provenance.
    """
    if "loc_sums" not in raw or "config" not in raw.attrs:
        raise ValueError(f"{source or 'the file'} is not a `ringsim steady` run file (no raw sums)")
    config = json.loads(raw.attrs["config"])
    relax = config["relax"] if relax is None else relax
    per_orbit = int(round(1.0 / float(raw.attrs["interval_length_orbits"])))
    run_orbits = raw.sizes["interval"] / per_orbit
    if relax >= run_orbits:
        raise ValueError(f"--relax = {relax} orbits leaves nothing of the {run_orbits:g}-orbit run")
    check_blocks(run_orbits - relax, block_orbits, per_orbit)
    ds = measured_variables(raw, int(raw["n"]), float(raw["tau"]), relax, block_orbits)
    keep = [v for v in raw.data_vars if raw[v].ndim == 0 and v not in ds]
    ds = xr.merge([ds, raw[keep]])
    ds.attrs = dict(raw.attrs)
    ds.attrs.update(
        provenance(
            {
                "measured_from": source,
                "relax": relax,
                "block_orbits": block_orbits,
                "run_config": config,
            },
            int(raw["seed"]),
        )
    )
    ds.attrs["law"] = raw.attrs.get("law", "")
    return ds
