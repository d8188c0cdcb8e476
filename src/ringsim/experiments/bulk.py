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
    run_attributes,
    run_diagnostics,
)
from ringsim.io import read_netcdf
from ringsim.reduce import zone_profiles
from ringsim.transport import fit_bulk_viscosity, steady_pressure_relation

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

    def fit(**options):
        return fit_bulk_viscosity(
            prof["tau"][sel],
            prof["p_local"][sel],
            prof["p_nonlocal"][sel],
            prof["du_x"][sel],
            dx,
            pcl,
            pcnl,
            groups=kick_index[sel],
            **options,
        )

    plain = fit()

    raw = raw_dataset(sim)
    config = {"run": cfg.to_dict(), **settings, "steady_source": steady_source}
    raw.attrs = run_attributes(sim, cfg.seed, config)
    ds = raw
    smoothed = fit(smooth_modes=SMOOTH_MODES)
    units = "r^2 Omega"
    low_passed = f"du_x low-passed to harmonics <= {SMOOTH_MODES}"
    for name in ("zeta", "zeta_local", "zeta_nonlocal"):
        what = name.replace("zeta", "kinematic bulk viscosity").replace("_", " ")
        ds[f"{name}_plain"] = (
            (),
            plain[name],
            {"units": units, "long_name": f"{what}, plain fit (diluted by zone noise)"},
        )
        ds[f"{name}_plain_err"] = (
            (),
            plain[f"{name}_err"],
            {"units": units, "long_name": f"standard error of {name}_plain"},
        )
    add_fit_results(
        ds,
        smoothed,
        {
            "zeta": (units, f"kinematic bulk viscosity ({low_passed})"),
            "zeta_local": (units, f"local kinematic bulk viscosity ({low_passed})"),
            "zeta_nonlocal": (units, f"nonlocal kinematic bulk viscosity ({low_passed})"),
        },
    )
    ds["smooth_modes"] = ((), SMOOTH_MODES, {"units": "1", "long_name": "harmonics kept in zeta*"})
    for name in ("offset_local", "offset_nonlocal"):
        ds[name] = (
            (),
            plain[name],
            {"units": "(r Omega)^2", "long_name": f"fitted constant of p - p_c ({name[7:]})"},
        )
    zone_vars = {
        "tau_zone": (prof["tau"], "1", "zone optical depth"),
        "T_zone": (prof["T"], "(r Omega)^2", "zone temperature (zone's own mean velocity)"),
        "p_local_zone": (prof["p_local"], "(r Omega)^2", "zone local pressure"),
        "p_nonlocal_zone": (prof["p_nonlocal"], "(r Omega)^2", "zone nonlocal pressure"),
        "du_x_zone": (prof["du_x"], "r Omega", "zone mean radial velocity"),
        "du_y_zone": (prof["du_y"], "r Omega", "zone mean azimuthal velocity minus shear"),
        "compression": (
            np.concatenate([np.full((n_relax, cfg.n_zones), np.nan), plain["compression"]]),
            "Omega",
            "compression d du_x / dx (periodic centred differences)",
        ),
        "compression_smoothed": (
            np.concatenate([np.full((n_relax, cfg.n_zones), np.nan), smoothed["compression"]]),
            "Omega",
            f"compression of the estimate zeta*: du_x low-passed to harmonics <= {SMOOTH_MODES}",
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
        "n_points": (plain["n_points"], "1", "zone-interval points in the fit"),
        "T_mean": (
            float(np.nanmean(prof["T"][sel])),
            "(r Omega)^2",
            "mean zone temperature after the relaxation",
        ),
        **run_diagnostics(sim),
    }
    add_variables(ds, scalars)
    return ds, runner
