"""Temperature derivatives (docs §5.4): relaxation after a uniform velocity scaling.

``ringsim tderiv`` relaxes the system for ``--relax`` orbits, averages an unperturbed
steady segment of ``--steady-orbits`` (giving T_st, p_st, nu_st), and then, for each
factor f of ``--factors`` (default 11 values from 0.5 to 2.0) in turn, repeats
``--perturbations`` times (default 8):

* multiply every particle's shear-corrected velocity (v_x, v_y + (3/2) Omega x, v_z),
  taken relative to its radial zone's mean, by f (:func:`velocity_scaling`), which
  multiplies T by f^2 and keeps the orientation of the dispersion tensor;
* follow the relaxation back towards T_st for ``--cycle-orbits`` orbits, recording the
  box T, p, nu and Gamma_sim in each 0.05-orbit collection interval (velocity
  dispersions about the zone means, so that a density wave does not count as heat).

The derivatives come from linear fits of p, nu and the net cooling
Gamma_sim - (9/4) Omega^2 tau nu against Delta T = T - T_st over the intervals with
``lower < |Delta T / T_st| < upper`` (default 0.05 and 0.2; the upper limit keeps the
fit near the steady state, the lower one drops the noise around it):
Dp_DT = d ln p / d ln T, Dnu_DT = d ln nu / d ln T and the per-unit-mass net-cooling
derivative E_T = (2 / (3 Omega)) d(Gamma_sim - (9/4) Omega^2 tau nu)/dT / tau
(:func:`ringsim.transport.fit_temperature_derivatives`). With ``--samples relaxation``
(the default) each relaxation is used only up to its first interval inside the steady
band ``|Delta T / T_st| < lower``: the later intervals sample steady-state fluctuations,
which are nearly isochoric and would bias the slopes in dense layers, where the
relaxation lasts only a few intervals (:func:`ringsim.transport.relaxation_samples`);
``--samples all`` uses every interval inside the window. The errors are jackknife errors
over the perturbation index (each jackknife group holds the j-th perturbation of every
factor), since successive intervals of one relaxation are correlated.

The scaling of v_z without z excites a vertical breathing oscillation; as in the paper,
averaging over the different f (with different oscillation phases and amplitudes) is
what suppresses it.
"""

from __future__ import annotations

import math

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
from ringsim.reduce import box_values
from ringsim.transport import fit_temperature_derivatives, fitted_samples, relaxation_samples

DEFAULT_FACTORS = tuple(float(f) for f in np.round(np.linspace(0.5, 2.0, 11), 6))
DEFAULT_PERTURBATIONS = 8
DEFAULT_CYCLE_ORBITS = 2.0
DEFAULT_STEADY_ORBITS = 10.0
DEFAULT_WINDOW = (0.05, 0.2)
SAMPLE_CHOICES = ("relaxation", "all")


def velocity_scaling(factor: float, lx: float, n_zones: int):
    """Velocity perturbation ``state -> velocities`` scaling the random velocities by f.

    With the shear flow v_y = -(3/2) Omega x of the rotating frame (Omega = 1), the
    shear-corrected velocity is c = (v_x, v_y + 1.5 x, v_z). The scaling acts on the
    deviation of c from its radial-zone mean u_z (``n_zones`` zones across ``lx``):
    c -> u_z + f (c - u_z). This multiplies T by f^2 but leaves any coherent mean flow
    (a density wave present in the box) unchanged; scaling c itself would multiply the
    wave amplitude by f at every perturbation and, with f > 1 repeated, ratchet a
    weakly damped box mode up to amplitudes of several r Omega (seen at tau = 1,
    Omega_z/Omega = 3.6, N = 1000). Momentum is conserved zone by zone.
    """

    def scale(state: np.ndarray) -> np.ndarray:
        x = state[:, 0]
        c = state[:, 3:].copy()
        c[:, 1] += 1.5 * x
        zone = np.clip(((x / lx + 0.5) * n_zones).astype(np.int64), 0, n_zones - 1)
        counts = np.bincount(zone, minlength=n_zones).astype(float)
        mean = np.zeros((n_zones, 3))
        for k in range(3):
            mean[:, k] = np.bincount(zone, weights=c[:, k], minlength=n_zones)
        mean /= np.maximum(counts, 1.0)[:, None]
        u = mean[zone]
        c = u + factor * (c - u)
        c[:, 1] -= 1.5 * x
        return c

    return scale


def run_tderiv(
    cfg: RunConfig,
    relax: float,
    steady_orbits: float = DEFAULT_STEADY_ORBITS,
    factors: tuple[float, ...] = DEFAULT_FACTORS,
    perturbations: int = DEFAULT_PERTURBATIONS,
    cycle_orbits: float = DEFAULT_CYCLE_ORBITS,
    window: tuple[float, float] = DEFAULT_WINDOW,
    samples: str = "relaxation",
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
) -> tuple[xr.Dataset, Runner]:
    """Run the temperature-derivative experiment (module docstring).

    Parameters
    ----------
    cfg : RunConfig
    relax : float
        Orbits of relaxation before the steady segment.
    steady_orbits : float
        Orbits of the unperturbed steady segment giving T_st, p_st and nu_st.
    factors : tuple of float
        Velocity scaling factors f (one "run" of ``perturbations`` cycles each).
    perturbations : int
        Perturbations per factor.
    cycle_orbits : float
        Orbits followed after each perturbation.
    window : (lower, upper)
        Window on |Delta T| / T_st used by the fits.
    samples : {"relaxation", "all"}
        Fit only the intervals of each relaxation before its first passage into the
        steady band (module docstring), or every interval inside the window.

    Returns
    -------
    (dataset, runner): ``Dp_DT``, ``Dnu_DT``, ``E_T`` with ``_err``, the per-interval
    relaxation data with dimensions (factor, perturbation, step) and the raw sums.
    """
    lower, upper = window
    if samples not in SAMPLE_CHOICES:
        raise ValueError(f"samples must be one of {SAMPLE_CHOICES}, got {samples!r}")
    if not 0.0 <= lower < upper:
        raise ValueError(f"--window must satisfy 0 <= lower < upper, got {lower} {upper}")
    if perturbations < 2:
        raise ValueError(f"--perturbations must be at least 2 (jackknife), got {perturbations}")
    factors = tuple(float(f) for f in factors)
    if not factors or any(not (f > 0.0 and math.isfinite(f)) for f in factors):
        raise ValueError(f"--factors must be positive numbers, got {factors}")
    n_relax = orbits_to_intervals(cfg, relax, "--relax")
    n_steady = orbits_to_intervals(cfg, steady_orbits, "--steady-orbits")
    n_cycle = orbits_to_intervals(cfg, cycle_orbits, "--cycle-orbits")
    if n_steady < 2 or n_cycle < 1:
        raise ValueError("--steady-orbits needs >= 2 and --cycle-orbits >= 1 intervals")
    settings = {
        "experiment": "tderiv",
        "relax": relax,
        "steady_orbits": steady_orbits,
        "factors": list(factors),
        "perturbations": perturbations,
        "cycle_orbits": cycle_orbits,
    }
    total = n_relax + n_steady + len(factors) * perturbations * n_cycle
    runner = Runner(cfg, checkpoint, settings, checkpoint_every, progress, total)
    sim = runner.sim
    start = n_relax + n_steady
    runner.run_to(start)
    for f in factors:
        for _ in range(perturbations):
            if sim.n_intervals == start:  # not yet perturbed (also right after a resume)
                sim.perturb_velocities(velocity_scaling(f, sim.lx, cfg.n_zones))
            runner.run_to(start + n_cycle)
            start += n_cycle

    n = cfg.box.n
    tau = sim.tau
    dt = TWO_PI / cfg.intervals_per_orbit
    loc = np.array(sim.loc).reshape(sim.n_intervals, cfg.n_zones, -1)
    coll = np.array(sim.coll).reshape(sim.n_intervals, cfg.n_zones, -1)
    # Per-interval box quantities with dispersions about the zone means (a density
    # wave's kinetic energy is not heat). The steady reference is the mean of the same
    # per-interval quantities over the unperturbed segment: the zone means of a single
    # interval carry sampling noise whose energy is removed from T, so T_st must be
    # measured on the same interval length as the relaxation data.
    per = box_values(loc, coll, n, tau, dt, about_zone_means=True)
    seg = slice(n_relax, n_relax + n_steady)
    block = max(1, min(cfg.intervals_per_orbit, n_steady // 2))
    nb = n_steady // block

    def steady_mean(values: np.ndarray) -> tuple[float, float]:
        v = np.asarray(values)[seg]
        means = v[: nb * block].reshape(nb, block).mean(axis=1)
        err = float(np.std(means, ddof=1) / math.sqrt(nb)) if nb > 1 else math.nan
        return float(v.mean()), err

    st = {name: steady_mean(per[name]) for name in ("T", "p", "nu", "gamma_sim")}
    T_st, p_st, nu_st = st["T"][0], st["p"][0], st["nu"][0]
    shape = (len(factors), perturbations, n_cycle)
    after = slice(n_relax + n_steady, sim.n_intervals)

    def cube(values: np.ndarray) -> np.ndarray:
        return np.asarray(values)[after].reshape(shape)

    T = cube(per["T"])
    p = cube(per["p"])
    nu = cube(per["nu"])
    gamma = cube(per["gamma_sim"])
    cooling = gamma - 2.25 * tau * nu
    if samples == "relaxation":
        eligible = relaxation_samples(T, T_st, lower)
    else:
        eligible = np.ones(shape, dtype=bool)

    raw = raw_dataset(sim)
    config = {"run": cfg.to_dict(), **settings, "window": [lower, upper], "samples": samples}
    raw.attrs = run_attributes(sim, cfg.seed, config)
    ds = raw.assign_coords(
        factor=("factor", np.asarray(factors)),
        perturbation=("perturbation", np.arange(perturbations)),
        step=("step", np.arange(n_cycle)),
        t_since=(
            ("step",),
            (np.arange(n_cycle) + 0.5) / cfg.intervals_per_orbit,
            {"units": "orbit", "long_name": "interval midpoint after the perturbation"},
        ),
    )
    ds["factor"].attrs = {"units": "1", "long_name": "velocity scaling factor f"}
    cubes = {
        "T_relax": (T, "(r Omega)^2", "box temperature after the scaling"),
        "p_relax": (p, "(r Omega)^2", "box pressure after the scaling"),
        "nu_relax": (nu, "r^2 Omega", "box shear viscosity after the scaling"),
        "gamma_relax": (gamma, "r^2 Omega^3", "collisional dissipation after the scaling"),
        "cooling_relax": (
            cooling,
            "r^2 Omega^3",
            "net cooling Gamma_sim - (9/4) Omega^2 tau nu after the scaling",
        ),
        "eligible_relax": (
            eligible.astype(np.int8),
            "1",
            f"1 where the interval may enter the fit (samples = {samples})",
        ),
    }
    add_variables(ds, cubes, ("factor", "perturbation", "step"))
    scalars = {
        "tau": (tau, "1", "dynamical optical depth"),
        "omegaz": (cfg.box.omegaz, "1", "vertical frequency Omega_z / Omega"),
        "vc_ratio": (cfg.box.vc_ratio, "1", "v_c / v_B of the Bridges law"),
        "n": (n, "1", "number of particles"),
        "seed": (cfg.seed, "1", "random seed"),
        "T_st": (T_st, "(r Omega)^2", "steady temperature (unperturbed segment)"),
        "T_st_err": (st["T"][1], "(r Omega)^2", "standard error of T_st"),
        "p_st": (p_st, "(r Omega)^2", "steady pressure (unperturbed segment)"),
        "nu_st": (nu_st, "r^2 Omega", "steady shear viscosity (unperturbed segment)"),
        "gamma_st": (st["gamma_sim"][0], "r^2 Omega^3", "steady dissipation"),
        "window_lower": (lower, "1", "lower limit of |Delta T / T_st| used"),
        "window_upper": (upper, "1", "upper limit of |Delta T / T_st| used"),
        **run_diagnostics(sim),
    }
    add_variables(ds, scalars)
    ds.update(fit_variables(ds))
    return ds, runner


#: the three fitted lines against Delta T = T - T_st: quantity -> (relaxation data,
#: slope, intercept, units of the slope and of the intercept, what the slope is)
FIT_LINES = {
    "p": ("p_relax", "dp_dT", "p_intercept", "Omega^0", "(r Omega)^2", "dp/dT"),
    "nu": ("nu_relax", "dnu_dT", "nu_intercept", "r^2 Omega / (r Omega)^2", "r^2 Omega", "dnu/dT"),
    "cooling": (
        "cooling_relax",
        "dcooling_dT",
        "cooling_intercept",
        "Omega",
        "r^2 Omega^3",
        "of the net cooling",
    ),
}


def fit_variables(ds: xr.Dataset) -> xr.Dataset:
    """The temperature-derivative fit of a tderiv dataset's relaxation data, as variables.

    :func:`ringsim.transport.fit_temperature_derivatives` of ``T_relax``, ``p_relax``,
    ``nu_relax`` and ``cooling_relax`` (dims factor, perturbation, step) against
    Delta T = T - ``T_st``, over the intervals of :func:`ringsim.transport.fitted_samples`
    (``eligible_relax``, every interval when absent, inside ``window_lower``,
    ``window_upper``), with jackknife groups = the perturbation index and the logarithmic
    derivatives referred to ``p_st``, ``nu_st``. The run (:func:`run_tderiv`) and its
    refit (:func:`refit_run`) store the same.

    Returns
    -------
    xarray.Dataset
        ``Dp_DT``, ``Dnu_DT``, ``E_T`` with ``_err``; the fitted lines
        (:data:`FIT_LINES`: slopes ``dp_dT``, ``dnu_dT``, ``dcooling_dT`` and intercepts
        ``p_intercept``, ``nu_intercept``, ``cooling_intercept``, the least-squares lines
        through the fitted intervals); ``fitted_relax`` (1 where the interval is one of
        them) and ``n_points``.
    """
    T = ds["T_relax"].values.astype(float)
    T_st = float(ds["T_st"])
    lower, upper = float(ds["window_lower"]), float(ds["window_upper"])
    if "eligible_relax" in ds:
        eligible = ds["eligible_relax"].values.astype(bool)
    else:
        eligible = np.ones(T.shape, dtype=bool)
    groups = np.broadcast_to(np.arange(T.shape[1])[None, :, None], T.shape)
    fit = fit_temperature_derivatives(
        T.ravel(),
        *(ds[FIT_LINES[q][0]].values.astype(float).ravel() for q in ("p", "nu", "cooling")),
        T_st,
        float(ds["tau"]),
        p_st=float(ds["p_st"]),
        nu_st=float(ds["nu_st"]),
        lower=lower,
        upper=upper,
        groups=groups.ravel(),
        eligible=eligible.ravel(),
    )
    out = xr.Dataset(coords={d: ds[d] for d in ("factor", "perturbation", "step")})
    add_fit_results(
        out,
        fit,
        {
            "Dp_DT": ("1", "d ln p / d ln T"),
            "Dnu_DT": ("1", "d ln nu / d ln T"),
            "E_T": ("1", "(2/(3 Omega)) d(Gamma_sim - (9/4) Omega^2 tau nu)/dT / tau"),
        },
    )
    lines = {}
    for q, (_, slope, intercept, slope_units, units, what) in FIT_LINES.items():
        lines[slope] = (fit[slope], slope_units, f"fitted slope {what}")
        name = "net cooling" if q == "cooling" else q
        lines[intercept] = (fit[intercept], units, f"fitted {name} at Delta T = 0 (intercept)")
    lines["n_points"] = (fit["n_points"], "1", "intervals inside the window")
    add_variables(out, lines)
    fitted = fitted_samples(T, T_st, lower, upper, eligible)
    out["fitted_relax"] = (
        ("factor", "perturbation", "step"),
        fitted.astype(np.int8),
        {"units": "1", "long_name": "1 where the interval entered the fit"},
    )
    return out


#: the raw-sum dimensions a refit leaves out (:func:`refit_run`)
RAW_DIMS = ("interval", "zone", "loc_column", "coll_column")


def refit_run(run: xr.Dataset, source: str = "") -> xr.Dataset:
    """A ``ringsim tderiv`` run file's fit, recomputed from its relaxation data.

    The run's variables without its raw sums (dims :data:`RAW_DIMS`), with the fit of
    :func:`fit_variables` (for a run written before the fitted lines and ``fitted_relax``
    were stored, these are added; the rest is recomputed to the same values). The
    attributes are the run's with this refit's provenance
    (:func:`ringsim.experiments.common.refit_dataset`); ``input_git_commits`` names the
    run's commit.

    Parameters
    ----------
    run : xarray.Dataset
        A tderiv run file (``T_relax`` and the other relaxation data).
    source : str
        The run file's name, recorded as ``fitted_from``.
    """
    if "T_relax" not in run or "window_lower" not in run:
        raise ValueError(f"{source or 'the file'} is not a `ringsim tderiv` run file")
    return refit_dataset(run, "tderiv", fit_variables(run), source, drop_dims=RAW_DIMS)
