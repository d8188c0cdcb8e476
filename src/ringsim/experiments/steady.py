"""Steady-state experiment (docs §5.1): relax, average, measure T, p, nu, w_c, Gamma.

``ringsim steady`` writes one netCDF file holding the measured scalars (each with a
``_err`` block-average standard error), the temperature per orbit, the overlap and
speed diagnostics, and the raw zone/interval sums; ``ringsim measure`` recomputes
the scalars from those raw sums (e.g. with another relaxation time or block size).
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import xarray as xr

from ringsim.config import TWO_PI, RunConfig
from ringsim.experiments.common import (
    DEFAULT_FRAMES_PER_ORBIT,
    HelpFormatter,
    Runner,
    add_simulation_parser,
    check_blocks,
    orbits_to_intervals,
    positive_float,
    publish_and_report,
    raw_dataset,
    run_attributes,
    run_config_from_args,
)
from ringsim.io import provenance, read_netcdf, write_netcdf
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
    ds, _ = _run(cfg, orbits, relax, block_orbits, checkpoint, checkpoint_every, progress)
    return ds


def _run(
    cfg: RunConfig, orbits, relax, block_orbits, checkpoint, checkpoint_every, progress
) -> tuple[xr.Dataset, Runner]:
    n_relax = orbits_to_intervals(cfg, relax, "--relax")
    n_avg = orbits_to_intervals(cfg, orbits, "--orbits")
    settings = {"experiment": "steady", "orbits": orbits, "relax": relax}
    runner = Runner(cfg, checkpoint, settings, checkpoint_every, progress, n_relax + n_avg)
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


def _steady_main(args: argparse.Namespace) -> int:
    cfg = run_config_from_args(args)
    # the command's result is its errors too: two blocks at least, checked before any work
    # (the library call allows shorter windows, e.g. for benchmarks, with NaN errors)
    orbits_to_intervals(cfg, args.relax, "--relax")
    orbits_to_intervals(cfg, args.orbits, "--orbits")
    check_blocks(args.orbits, args.block_orbits, cfg.intervals_per_orbit)
    checkpoint = args.checkpoint or f"{args.out}.ckpt.npz"
    ds, runner = _run(
        cfg,
        args.orbits,
        args.relax,
        args.block_orbits,
        checkpoint,
        args.checkpoint_every,
        args.progress,
    )
    summary = (
        f"T = {float(ds['T']):.4g} +- {float(ds['T_err']):.2g}, "
        f"w_c = {float(ds['wc_over_omega']):.4g}, nu = {float(ds['nu']):.4g}, "
        f"Gamma/(9/4 tau nu) = {float(ds['energy_balance']):.4f}"
    )
    return publish_and_report(runner, ds, args.out, summary)


def _measure_main(args: argparse.Namespace) -> int:
    raw = read_netcdf(args.run)
    if "loc_sums" not in raw or "config" not in raw.attrs:
        raise ValueError(f"{args.run} is not a `ringsim steady` run file (no raw sums)")
    config = json.loads(raw.attrs["config"])
    relax = config["relax"] if args.relax is None else args.relax
    block = args.block_orbits
    per_orbit = int(round(1.0 / float(raw.attrs["interval_length_orbits"])))
    run_orbits = raw.sizes["interval"] / per_orbit
    if relax >= run_orbits:
        raise ValueError(f"--relax = {relax} orbits leaves nothing of the {run_orbits:g}-orbit run")
    check_blocks(run_orbits - relax, block, per_orbit)
    ds = measured_variables(raw, int(raw["n"]), float(raw["tau"]), relax, block)
    keep = [v for v in raw.data_vars if raw[v].ndim == 0 and v not in ds]
    ds = xr.merge([ds, raw[keep]])
    ds.attrs = dict(raw.attrs)
    ds.attrs.update(
        provenance(
            {
                "measured_from": args.run,
                "relax": relax,
                "block_orbits": block,
                "run_config": config,
            },
            int(raw["seed"]),
        )
    )
    ds.attrs["law"] = raw.attrs.get("law", "")
    write_netcdf(ds, args.out)
    print(
        f"[ringsim] wrote {args.out}: T = {float(ds['T']):.4g} +- {float(ds['T_err']):.2g}, "
        f"nu = {float(ds['nu']):.4g} +- {float(ds['nu_err']):.2g}, "
        f"w_c = {float(ds['wc_over_omega']):.4g} (relax {relax:g}, blocks {block:g} orbits)"
    )
    return 0


def register(sub) -> None:
    p = add_simulation_parser(
        sub,
        "steady",
        help="steady-state run: relax, then average T, p, nu, w_c, Gamma (docs §5.1)",
        description=(
            "Run a shearing-box simulation of identical particles to a steady state and "
            "measure the kinetic temperature, local and nonlocal pressure and shear "
            "viscosity, impact frequency, dissipation and the velocity dispersion tensor "
            "(with block-average standard errors). Total simulated time = relax + orbits."
        ),
    )
    p.add_argument(
        "--block-orbits",
        type=positive_float,
        default=DEFAULT_BLOCK_ORBITS,
        help="block length for the standard errors [orbits]; --orbits must hold two",
    )
    p.set_defaults(func=_steady_main)

    m = sub.add_parser(
        "measure",
        help="recompute the steady-state scalars from a run file's raw zone sums",
        description="Recompute T, p, nu, w_c, Gamma, ... (with errors) from the raw "
        "interval/zone sums stored in a `ringsim steady` output file.",
        formatter_class=HelpFormatter,
    )
    m.add_argument("run", help="netCDF file written by `ringsim steady`")
    m.add_argument("--out", required=True, help="output netCDF file (scalars only)")
    m.add_argument(
        "--relax", type=float, default=None, help="orbits to skip (default: the run's own --relax)"
    )
    m.add_argument(
        "--block-orbits",
        type=positive_float,
        default=DEFAULT_BLOCK_ORBITS,
        help="block length for the standard errors [orbits]",
    )
    m.set_defaults(func=_measure_main)
