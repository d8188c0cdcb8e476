"""Bulk-viscosity experiment (docs §5.2): kick a standing compression wave, fit zeta.

``ringsim bulk`` relaxes the system, then adds ``dv_x = A_v cos(2 pi x / L_x)`` to every
particle (its particle mean removed, so that no undamped centre-of-mass epicycle is
excited) and repeats the kick every ``--kick-every`` orbits.  For each 0.05-orbit
collection interval and each of the radial zones it records tau, p_local, p_nonlocal
and the mean radial velocity du_x; the compression Delta = d du_x / dx comes from
periodic centred differences across the zones.  The equilibrium pressure p_c(tau) at
the zone's instantaneous tau is interpolated (quadratic) from steady-state p_local(tau),
p_nonlocal(tau) relations: from ``--steady FILE.nc`` (a combined steady dataset with
dimensions ``(omegaz, tau)``) or, without it, from short auxiliary steady runs at
tau (1 - s), tau, tau (1 + s) made by the command itself (``--aux-spread`` s, default
0.2).  The bulk viscosities come from least-squares fits of p - p_c = -tau zeta Delta
over all zones and intervals after the relaxation (see
:func:`ringsim.transport.fit_bulk_viscosity`); with three or more kicks the errors are
jackknife errors over the kick cycles, otherwise OLS errors (too small: neighbouring
points are correlated).  The estimate, ``zeta``, ``zeta_local`` and ``zeta_nonlocal``,
fits with du_x low-passed to the lowest harmonics; ``zeta*_plain`` fit the zone values
as they are, which in small boxes (few particles per zone) the noise of the zone means
dilutes (:func:`ringsim.transport.zeta_variables` names both, for old files too).
Both fits are stored as lines, slopes and intercepts (``offset_local``,
``offset_nonlocal`` of the plain fit, ``offset_*_smoothed`` of the smoothed one), with
the compressions they fit (:func:`fit_variables`); ``ringsim bulk-fit``
(:func:`refit_run`) recomputes them from an existing run file, Fig. 7's input.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ringsim.config import TWO_PI, RunConfig
from ringsim.experiments.common import (
    Runner,
    add_fit_results,
    add_variables,
    orbits_to_intervals,
    raw_dataset,
    refit_dataset,
    run_attributes,
    run_diagnostics,
)
from ringsim.io import read_netcdf
from ringsim.reduce import zone_profiles
from ringsim.transport import (
    ZETA_VARIANTS,
    bulk_compression,
    fit_pressure_response,
    offset_variables,
    steady_pressure_relation,
    zeta_variables,
)

DEFAULT_AMPLITUDE = 2.0
DEFAULT_KICK_EVERY = 5.0
DEFAULT_AUX_SPREAD = 0.2
DEFAULT_AUX_ORBITS = 10.0
#: harmonics kept in the low-passed diagnostic fit (``zeta*_smoothed``)
SMOOTH_MODES = 1


def compression_kick(amplitude: float, lx: float):
    """Velocity perturbation ``state -> velocities`` adding A_v cos(2 pi x / L_x) to v_x.

    The particle mean of the increment is subtracted (momentum is conserved by
    impacts, so a net radial velocity would persist as a centre-of-mass epicycle).
    """

    def kick(state: np.ndarray) -> np.ndarray:
        dv = amplitude * np.cos(TWO_PI * state[:, 0] / lx)
        v = state[:, 3:].copy()
        v[:, 0] += dv - dv.mean()
        return v

    return kick


def steady_relation_from_dataset(
    path: str, omegaz: float, vc_ratio: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(taus, p_local, p_nonlocal) at ``omegaz`` from a combined steady dataset."""
    ds = read_netcdf(path)
    for name in ("p_local", "p_nonlocal"):
        if name not in ds:
            raise ValueError(f"{path} has no variable {name!r}; need a combined steady dataset")
    if "omegaz" in ds.dims:
        values = ds["omegaz"].values
        k = int(np.argmin(np.abs(values - omegaz)))
        if abs(values[k] - omegaz) > 1e-6:
            raise ValueError(f"{path} has no omegaz = {omegaz} (has {list(values)})")
        ds = ds.isel(omegaz=k)
    if "vc_ratio" in ds.dims:
        target = 1.0 if vc_ratio is None else vc_ratio
        ds = ds.sel(vc_ratio=target, method="nearest")
    for dim in [d for d in ds["p_local"].dims if d != "tau"]:
        ds = ds.mean(dim)  # e.g. seeds of a raw dataset
    taus = ds["tau"].values.astype(float)
    pl = ds["p_local"].values.astype(float)
    pnl = ds["p_nonlocal"].values.astype(float)
    ok = np.isfinite(pl) & np.isfinite(pnl)
    if np.count_nonzero(ok) < 2:
        raise ValueError(f"{path}: fewer than two tau values with p_local, p_nonlocal")
    return taus[ok], pl[ok], pnl[ok]


def auxiliary_steady_relation(
    cfg: RunConfig, spread: float, orbits: float, relax: float, progress: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Short steady runs at tau (1 - spread), tau, tau (1 + spread) (same N and seed)."""
    from ringsim.experiments.steady import run_steady

    box = cfg.box
    taus, pl, pnl = [], [], []
    for f in (1.0 - spread, 1.0, 1.0 + spread):
        ds = run_steady(
            omegaz=box.omegaz,
            tau=box.tau * f,
            n=box.n,
            orbits=orbits,
            relax=relax,
            seed=cfg.seed,
            law=box.law,
            vc_ratio=box.vc_ratio,
            epsilon=box.epsilon,
            frames_per_orbit=cfg.frames_per_orbit,
            block_orbits=min(2.0, orbits),
            progress=progress,
        )
        taus.append(float(ds["tau"]))
        pl.append(float(ds["p_local"]))
        pnl.append(float(ds["p_nonlocal"]))
    return np.array(taus), np.array(pl), np.array(pnl)


def run_bulk(
    cfg: RunConfig,
    orbits: float,
    relax: float,
    amplitude: float = DEFAULT_AMPLITUDE,
    kick_every: float = DEFAULT_KICK_EVERY,
    steady: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    aux_spread: float = DEFAULT_AUX_SPREAD,
    aux_orbits: float = DEFAULT_AUX_ORBITS,
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
) -> tuple[xr.Dataset, Runner]:
    """Run the bulk-viscosity experiment (module docstring) and fit zeta.

    Parameters
    ----------
    cfg : RunConfig
    orbits : float
        Orbits after the relaxation (kicked every ``kick_every`` orbits, the first kick
        at the end of the relaxation).
    relax : float
        Orbits of relaxation before the first kick.
    amplitude : float
        A_v [r Omega].
    kick_every : float
        Orbits between kicks.
    steady : (taus, p_local, p_nonlocal), optional
        Steady-state relations for p_c; default auxiliary runs
        (:func:`auxiliary_steady_relation` with ``aux_spread``, ``aux_orbits`` and the
        same relaxation).

    Returns
    -------
    (dataset, runner): ``zeta``, ``zeta_local``, ``zeta_nonlocal`` with ``_err``
    [r^2 Omega], zone profiles per interval and the raw sums.
    """
    n_relax = orbits_to_intervals(cfg, relax, "--relax")
    n_avg = orbits_to_intervals(cfg, orbits, "--orbits")
    n_kick = orbits_to_intervals(cfg, kick_every, "--kick-every")
    if n_kick < 1:
        raise ValueError(f"--kick-every must be at least one interval, got {kick_every}")
    if steady is None:
        steady = auxiliary_steady_relation(cfg, aux_spread, aux_orbits, relax, progress)
        steady_source = f"auxiliary steady runs at tau x (1 -+ {aux_spread})"
    else:
        steady_source = "given steady-state relation"
    taus_st, pl_st, pnl_st = (np.asarray(a, dtype=float) for a in steady)
    pcl, pcnl = steady_pressure_relation(taus_st, pl_st, pnl_st)

    settings = {
        "experiment": "bulk",
        "orbits": orbits,
        "relax": relax,
        "amplitude": amplitude,
        "kick_every": kick_every,
    }
    runner = Runner(cfg, checkpoint, settings, checkpoint_every, progress, n_relax + n_avg)
    sim = runner.sim
    runner.run_to(n_relax)
    kick = compression_kick(amplitude, sim.lx)
    start = n_relax
    total = n_relax + n_avg
    while start < total:
        if sim.n_intervals == start:  # not yet kicked (also right after a resume here)
            sim.perturb_velocities(kick)
        stop = min(start + n_kick, total)
        runner.run_to(stop)
        start = stop

    dt = TWO_PI / cfg.intervals_per_orbit
    loc = np.array(sim.loc)
    coll = np.array(sim.coll)
    samples = np.array(sim.samples)
    n = cfg.box.n
    prof = zone_profiles(loc, coll, samples, n, sim.lx, sim.ly, dt, tau_box=sim.tau)
    dx = sim.lx / cfg.n_zones
    sel = slice(n_relax, total)
    kick_index = np.full(total, -1, dtype=np.int64)
    kick_index[sel] = (np.arange(n_avg)) // n_kick
    relaxation = np.full((n_relax, cfg.n_zones), np.nan)

    raw = raw_dataset(sim)
    config = {"run": cfg.to_dict(), **settings, "steady_source": steady_source}
    raw.attrs = run_attributes(sim, cfg.seed, config)
    ds = raw
    zone_vars = {
        "tau_zone": (prof["tau"], "1", "zone optical depth"),
        "T_zone": (prof["T"], "(r Omega)^2", "zone temperature (zone's own mean velocity)"),
        "p_local_zone": (prof["p_local"], "(r Omega)^2", "zone local pressure"),
        "p_nonlocal_zone": (prof["p_nonlocal"], "(r Omega)^2", "zone nonlocal pressure"),
        "du_x_zone": (prof["du_x"], "r Omega", "zone mean radial velocity"),
        "du_y_zone": (prof["du_y"], "r Omega", "zone mean azimuthal velocity minus shear"),
        "compression": (
            np.concatenate([relaxation, bulk_compression(prof["du_x"][sel], dx)]),
            "Omega",
            "compression d du_x / dx (periodic centred differences)",
        ),
        "p_c_local_zone": (pcl(prof["tau"]), "(r Omega)^2", "steady p_local at zone tau"),
        "p_c_nonlocal_zone": (pcnl(prof["tau"]), "(r Omega)^2", "steady p_nonlocal at zone tau"),
    }
    add_variables(ds, zone_vars, ("interval", "zone"))
    ds["kick_index"] = (
        ("interval",),
        kick_index,
        {"units": "1", "long_name": "kick cycle of the interval (-1: relaxation)"},
    )
    ds = ds.assign_coords(steady_tau=("steady_tau", taus_st))
    ds["steady_tau"].attrs = {"units": "1", "long_name": "optical depth of the p_c relation"}
    ds["steady_p_local"] = (("steady_tau",), pl_st, {"units": "(r Omega)^2", "long_name": ""})
    ds["steady_p_nonlocal"] = (("steady_tau",), pnl_st, {"units": "(r Omega)^2", "long_name": ""})
    ds["steady_p_local"].attrs["long_name"] = "steady-state p_local used for p_c"
    ds["steady_p_nonlocal"].attrs["long_name"] = "steady-state p_nonlocal used for p_c"
    scalars = {
        "tau": (sim.tau, "1", "dynamical optical depth"),
        "omegaz": (cfg.box.omegaz, "1", "vertical frequency Omega_z / Omega"),
        "vc_ratio": (cfg.box.vc_ratio, "1", "v_c / v_B of the Bridges law"),
        "n": (n, "1", "number of particles"),
        "seed": (cfg.seed, "1", "random seed"),
        "amplitude": (amplitude, "r Omega", "A_v of the kicks dv_x = A_v cos(2 pi x / L_x)"),
        "kick_every": (kick_every, "orbit", "orbits between kicks"),
        "n_kicks": (int(kick_index.max()) + 1, "1", "number of kicks"),
        "T_mean": (
            float(np.nanmean(prof["T"][sel])),
            "(r Omega)^2",
            "mean zone temperature after the relaxation",
        ),
        **run_diagnostics(sim),
    }
    add_variables(ds, scalars)
    ds.update(fit_variables(ds))
    return ds, runner


def fit_variables(ds: xr.Dataset) -> xr.Dataset:
    """The bulk-viscosity fits of a bulk dataset's zone data, as variables.

    Both variants of :data:`ringsim.transport.ZETA_VARIANTS`, each the least-squares lines
    p - p_c = offset - tau zeta Delta (:func:`ringsim.transport.fit_pressure_response`)
    over the zones of the intervals after the relaxation (``kick_index`` >= 0; jackknife
    groups = the kick cycle), with p - p_c = ``p_*_zone`` - ``p_c_*_zone``, tau =
    ``tau_zone`` and Delta the variant's compression: ``compression`` for the plain
    fit; for the smoothed one ``compression_smoothed``, or,
    for a file written before it was stored, the same compression rebuilt from
    ``du_x_zone`` (low-passed to ``smooth_modes``, default :data:`SMOOTH_MODES`,
    harmonics). The run (:func:`run_bulk`) and its refit (:func:`refit_run`) store the
    same.

    Returns
    -------
    xarray.Dataset
        The slopes with their ``_err`` under the file's own names
        (:func:`ringsim.transport.zeta_variables`: ``zeta*`` the smoothed fit,
        ``zeta*_plain`` the plain one; an old file's names are kept), the intercepts
        (:func:`ringsim.transport.offset_variables`: ``offset_local``,
        ``offset_nonlocal`` of the plain fit, ``offset_*_smoothed`` of the smoothed one),
        ``n_points``, ``smooth_modes`` and ``compression_smoothed``.
    """
    kick = ds["kick_index"].values
    sel = kick >= 0
    modes = int(ds["smooth_modes"]) if "smooth_modes" in ds else SMOOTH_MODES
    low_passed = f"du_x low-passed to harmonics <= {modes}"
    if "compression_smoothed" in ds:
        smoothed = ds["compression_smoothed"].values.astype(float)
    else:
        dx = float(ds.attrs["lx"]) / ds.sizes["zone"]
        smoothed = np.full(ds["compression"].shape, np.nan)
        smoothed[sel] = bulk_compression(ds["du_x_zone"].values[sel], dx, modes)
    compression = {"plain": ds["compression"].values.astype(float), "smoothed": smoothed}
    tau = ds["tau_zone"].values[sel].astype(float)
    dp = {
        c: (ds[f"p_{c}_zone"].values - ds[f"p_c_{c}_zone"].values)[sel].astype(float)
        for c in ("local", "nonlocal")
    }
    fits = {
        variant: fit_pressure_response(
            tau, compression[variant][sel], dp["local"], dp["nonlocal"], groups=kick[sel]
        )
        for variant in ZETA_VARIANTS
    }
    what = {"smoothed": f" ({low_passed})", "plain": ", plain fit (diluted by zone noise)"}
    out = xr.Dataset()
    for variant, fit in fits.items():
        for comp, name in zeta_variables(ds, variant).items():
            key = "zeta" if comp == "total" else f"zeta_{comp}"
            long_name = "kinematic bulk viscosity" + what[variant]
            if comp != "total":
                long_name = f"{comp} {long_name}"
            values = {name: fit[key], f"{name}_err": fit[f"{key}_err"]}
            values["error_method"] = fit["error_method"]
            add_fit_results(out, values, {name: ("r^2 Omega", long_name)})
        for comp, name in offset_variables(variant).items():
            long_name = f"fitted constant of p - p_c ({comp}), {variant} fit"
            out[name] = (
                (),
                fit[f"offset_{comp}"],
                {"units": "(r Omega)^2", "long_name": long_name},
            )
    out["n_points"] = (
        (),
        fits["plain"]["n_points"],
        {"units": "1", "long_name": "zone-interval points in the fit"},
    )
    out["smooth_modes"] = ((), modes, {"units": "1", "long_name": "harmonics kept in zeta*"})
    out["compression_smoothed"] = (
        ("interval", "zone"),
        smoothed,
        {"units": "Omega", "long_name": f"compression of the estimate zeta*: {low_passed}"},
    )
    return out


def refit_run(run: xr.Dataset, source: str = "") -> xr.Dataset:
    """A ``ringsim bulk`` run file's fits, recomputed from its zone data.

    The run's variables without its raw sums, with the fits of :func:`fit_variables`
    (for a run written before the smoothed fit's intercepts and compression were stored,
    these are added; the rest is recomputed to the same values); provenance as
    :func:`ringsim.experiments.common.refit_dataset`.

    Parameters
    ----------
    run : xarray.Dataset
        A bulk run file (``compression``, ``p_local_zone`` and the other zone data).
    source : str
        The run file's name, recorded as ``fitted_from``.
    """
    if "compression" not in run or "p_c_local_zone" not in run or "kick_index" not in run:
        raise ValueError(f"{source or 'the file'} is not a `ringsim bulk` run file")
    return refit_dataset(run, "bulk", fit_variables(run), source)
