"""Heat-conductivity experiment (docs §5.3): steady non-uniform T from a varying v_c(x).

``ringsim heat`` runs the Bridges law with a radially varying velocity scale
``v_c(x) = v_c [1 + A_eps cos(2 pi x / L_x)]`` (law ``bridges_x``, ``--amplitude`` A_eps,
default 0.2).  After the relaxation the zone profiles of tau, T, q_local, q_nonlocal,
du_y, P_xy and Gamma_sim are time-averaged (ratios of sums; both heat fluxes in the frame
of the zone's mean flow, see :func:`ringsim.reduce.zone_profiles`) and kappa, kappa_local,
kappa_nonlocal are fitted to q = -kappa tau d_x T with d_x T from periodic centred
differences (:func:`ringsim.transport.fit_heat_conductivity`); the errors are the
standard errors of the same fits made on consecutive blocks of ``--block-orbits``.
The per-zone energy balance tau nu [-(3/2) Omega + d_x du_y]^2 + d_x(tau kappa d_x T)
- Gamma_sim is stored with its terms, and also with the exchange W with vertical
potential energy (:func:`potential_energy_terms`), which the kinetic-only balance of
docs §5.3 leaves out; ``balance_closure`` and ``balance_closure_potential`` give the
fraction of the k = 1 net gain that the measured heat flux removes without and with W.

The paper's variant for a constant eps_n (a small sinusoidal variation of eps_n) is not
available: the restitution kernels have no position-dependent constant law.
"""

from __future__ import annotations

import json
import warnings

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
from ringsim.kernels.sampling import LOC_C, LOC_COUNT, LOC_Z2, LOC_Z2CX, LOC_ZCZ
from ringsim.reduce import periodic_derivative, time_averaged_profiles
from ringsim.transport import fit_heat_conductivity

DEFAULT_AMPLITUDE = 0.2
DEFAULT_BLOCK_ORBITS = 2.0


#: zone profiles stored per error block as ``<name>_zone_blocks`` (names of
#: :func:`ringsim.reduce.zone_profiles`) and their units
BLOCK_PROFILES = dict(
    zip(
        ("tau", "T", "du_y", "pxy", "gamma", "q", "q_local", "q_nonlocal"),
        ("1", "(r Omega)^2", "r Omega", "(r Omega)^2", "r^2 Omega^3", *["(r Omega)^3"] * 3),
        strict=True,
    )
)


def potential_energy_terms(
    loc: np.ndarray, tau_zone: np.ndarray, omegaz: float, dx: float
) -> dict[str, np.ndarray]:
    """Vertical potential-energy terms of the per-zone energy balance.

    In a vertically confined layer the kinetic energy exchanges with the potential energy
    Omega_z^2 z^2 / 2, which is comparable to T per particle in a dense layer, and hot
    zones are thicker. The kinetic-energy balance of a zone is then
    G - Gamma - d_x q - W = 0 with the conversion rate W = Omega_z^2 tau <z c_z>; in a
    steady state W = d_x q_pot with q_pot = (tau / 2) Omega_z^2 <z^2 c_x> (central in c_x).

    Parameters
    ----------
    loc : ndarray, shape (n_zones, N_LOC)
        Zone sums over the averaging window.
    tau_zone : ndarray, shape (n_zones,)
        Time-averaged zone optical depth.
    omegaz, dx : float
        Vertical frequency [Omega] and zone width [r].
    """
    count = loc[:, LOC_COUNT]
    zcz = loc[:, LOC_ZCZ] / count
    z2cx = loc[:, LOC_Z2CX] / count - (loc[:, LOC_Z2] / count) * (loc[:, LOC_C] / count)
    w = omegaz**2 * tau_zone * zcz
    q_pot = 0.5 * omegaz**2 * tau_zone * z2cx
    return {"W": w, "q_pot": q_pot, "dqpot_dx": periodic_derivative(q_pot, dx)}


def first_harmonic(profile: np.ndarray) -> complex:
    """Complex amplitude of the k = 1 Fourier component of a periodic zone profile."""
    return complex(np.fft.rfft(profile)[1] * 2.0 / profile.size)


def run_heat(
    cfg: RunConfig,
    orbits: float,
    relax: float,
    block_orbits: float = DEFAULT_BLOCK_ORBITS,
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
) -> tuple[xr.Dataset, Runner]:
    """Run the heat-conductivity experiment (module docstring) and fit kappa.

    Parameters
    ----------
    cfg : RunConfig
        Its box must use the law ``bridges_x`` (A_eps = ``cfg.box.amplitude`` > 0).
    orbits, relax : float
        Orbits averaged after the relaxation, and of relaxation.
    block_orbits : float
        Block length for the errors [orbits].

    Returns
    -------
    (dataset, runner): ``kappa``, ``kappa_local``, ``kappa_nonlocal`` with ``_err``
    [r^2 Omega], time-averaged zone profiles, energy-balance terms, raw sums.
    """
    if cfg.box.law != "bridges_x" or not cfg.box.amplitude > 0:
        raise ValueError(
            f"the heat experiment needs law 'bridges_x' with amplitude > 0, got law "
            f"{cfg.box.law!r}, amplitude {cfg.box.amplitude}"
        )
    n_relax = orbits_to_intervals(cfg, relax, "--relax")
    n_avg = orbits_to_intervals(cfg, orbits, "--orbits")
    n_block = orbits_to_intervals(cfg, block_orbits, "--block-orbits")
    if n_block < 1 or n_block > n_avg:
        raise ValueError(f"--block-orbits = {block_orbits} must be within (0, --orbits]")
    settings = {"experiment": "heat", "orbits": orbits, "relax": relax}
    runner = Runner(cfg, checkpoint, settings, checkpoint_every, progress, n_relax + n_avg)
    sim = runner.sim
    runner.run_to(n_relax + n_avg)

    dt = TWO_PI / cfg.intervals_per_orbit
    n = cfg.box.n
    args = (np.array(sim.loc), np.array(sim.coll), np.array(sim.samples), n, sim.lx, sim.ly, dt)
    mean = time_averaged_profiles(*args, start=n_relax, tau_box=sim.tau)
    blocks = time_averaged_profiles(*args, start=n_relax, block_intervals=n_block, tau_box=sim.tau)
    dx = sim.lx / cfg.n_zones
    # the energy balance of the whole window's profiles with its kappa (the fit that
    # fit_variables stores)
    whole = fit_heat_conductivity(
        mean["tau"],
        mean["T"],
        mean["q_local"],
        mean["q_nonlocal"],
        dx,
        du_y=mean["du_y"],
        pxy=mean["pxy"],
        gamma=mean["gamma"],
    )

    raw = raw_dataset(sim)
    config = {"run": cfg.to_dict(), **settings, "block_orbits": block_orbits}
    raw.attrs = run_attributes(sim, cfg.seed, config)
    ds = raw
    window = np.array(sim.loc)[n_relax:].sum(axis=0)
    pot = potential_energy_terms(window, mean["tau"], cfg.box.omegaz, dx)
    net1 = first_harmonic(whole["balance_gain"] - mean["gamma"])
    dq1 = -first_harmonic(whole["balance_heat_direct"])
    closure = (dq1 / net1).real if net1 != 0 else float("nan")
    closure_pot = (dq1 / (net1 - first_harmonic(pot["W"]))).real if net1 != 0 else float("nan")
    zone_vars = {
        "tau_zone": (mean["tau"], "1", "time-averaged zone optical depth"),
        "T_zone": (mean["T"], "(r Omega)^2", "time-averaged zone temperature"),
        "dTdx_zone": (whole["dTdx"], "r Omega^2", "d_x T (periodic centred differences)"),
        "q_local_zone": (mean["q_local"], "(r Omega)^3", "zone local radial heat flux"),
        "q_nonlocal_zone": (mean["q_nonlocal"], "(r Omega)^3", "zone nonlocal radial heat flux"),
        "du_x_zone": (mean["du_x"], "r Omega", "zone mean radial velocity"),
        "du_y_zone": (mean["du_y"], "r Omega", "zone mean azimuthal velocity minus shear"),
        "p_zone": (mean["p"], "(r Omega)^2", "zone pressure"),
        "nu_zone": (mean["nu"], "r^2 Omega", "zone shear viscosity (2/3) P_xy / tau"),
        "gamma_zone": (mean["gamma"], "r^2 Omega^3", "zone dissipation rate Gamma_sim"),
        "balance_gain": (
            whole["balance_gain"],
            "r^2 Omega^3",
            "viscous gain P_xy (3/2 Omega - d_x du_y) = tau nu [-(3/2) Omega + d_x du_y]^2",
        ),
        "balance_heat": (
            whole["balance_heat"],
            "r^2 Omega^3",
            "heat conduction d_x(tau kappa d_x T) with the fitted kappa",
        ),
        "balance_heat_direct": (
            whole["balance_heat_direct"],
            "r^2 Omega^3",
            "heat conduction -d_x q from the measured flux",
        ),
        "balance_residual": (
            whole["balance_residual"],
            "r^2 Omega^3",
            "gain + d_x(tau kappa d_x T) - Gamma_sim (docs §5.3; should vanish)",
        ),
        "balance_residual_direct": (
            whole["balance_residual_direct"],
            "r^2 Omega^3",
            "gain - d_x q - Gamma_sim",
        ),
        "balance_potential": (
            pot["W"],
            "r^2 Omega^3",
            "conversion to vertical potential energy W = Omega_z^2 tau <z c_z>",
        ),
        "q_potential_zone": (
            pot["q_pot"],
            "(r Omega)^3",
            "radial flux of vertical potential energy (tau/2) Omega_z^2 <z^2 c_x>",
        ),
        "balance_residual_potential": (
            whole["balance_residual_direct"] - pot["W"],
            "r^2 Omega^3",
            "gain - d_x q - Gamma_sim - W (kinetic-energy balance with the potential exchange)",
        ),
    }
    add_variables(ds, zone_vars, ("zone",))
    # the zone profiles per error block, as the example figures (Figs. 8, 9) plot them
    blocks["dTdx"] = periodic_derivative(blocks["T"], dx)
    ds = ds.merge(block_variables(blocks))
    scalars = {
        "balance_closure": (
            closure,
            "1",
            "k = 1 part of d_x q / (gain - Gamma_sim): 1 if the kinetic balance closes",
        ),
        "balance_closure_potential": (
            closure_pot,
            "1",
            "k = 1 part of d_x q / (gain - Gamma_sim - W), with the potential-energy exchange",
        ),
        "tau": (sim.tau, "1", "dynamical optical depth"),
        "omegaz": (cfg.box.omegaz, "1", "vertical frequency Omega_z / Omega"),
        "vc_ratio": (cfg.box.vc_ratio, "1", "v_c / v_B of the Bridges law"),
        "amplitude": (cfg.box.amplitude, "1", "A_eps of v_c(x) = v_c [1 + A_eps cos(2 pi x/L_x)]"),
        "n": (n, "1", "number of particles"),
        "seed": (cfg.seed, "1", "random seed"),
        "orbits": (orbits, "orbit", "orbits averaged"),
        "T_mean": (float(np.mean(mean["T"])), "(r Omega)^2", "mean zone temperature"),
        **run_diagnostics(sim),
    }
    add_variables(ds, scalars)
    ds.update(fit_variables(ds))
    return ds, runner


def block_variables(blocks: dict[str, np.ndarray]) -> xr.Dataset:
    """The per-block zone profiles ``<name>_zone_blocks`` (dims block, zone) of
    :data:`BLOCK_PROFILES` and ``dTdx`` from ``blocks`` (arrays (n_blocks, n_zones))."""
    units = {**BLOCK_PROFILES, "dTdx": "r Omega^2"}
    out = xr.Dataset(coords={"block": np.arange(blocks["T"].shape[0])})
    for key, unit in units.items():
        long_name = f"zone profile {key} per error block"
        if key == "dTdx":
            long_name = "d_x T per error block (periodic centred)"
        out[f"{key}_zone_blocks"] = (
            ("block", "zone"),
            np.asarray(blocks[key], dtype=float),
            {"units": unit, "long_name": long_name},
        )
    return out


def block_profiles(ds: xr.Dataset) -> dict[str, np.ndarray]:
    """The zone profiles of a heat dataset per error block (arrays (n_blocks, n_zones)).

    The :data:`BLOCK_PROFILES` and ``dTdx``: stored as ``<name>_zone_blocks`` by
    :func:`run_heat`; for files written before, the same reduction of the raw sums
    (:func:`ringsim.reduce.time_averaged_profiles` over blocks of ``block_orbits`` after
    the relaxation, from the run's configuration). ValueError when the file has neither.
    """
    names = (*BLOCK_PROFILES, "dTdx")
    if all(f"{key}_zone_blocks" in ds for key in names):
        return {key: ds[f"{key}_zone_blocks"].values.astype(float) for key in names}
    try:
        cfg = json.loads(str(ds.attrs.get("config", "{}")))
    except ValueError:
        cfg = {}
    ipo = cfg.get("run", {}).get("intervals_per_orbit")
    if "loc_sums" not in ds or "coll_sums" not in ds or not ipo or "relax" not in cfg:
        raise ValueError("no block profiles: neither <name>_zone_blocks nor the raw sums")
    lx, ly = float(ds.attrs["lx"]), float(ds.attrs["ly"])
    prof = time_averaged_profiles(
        ds["loc_sums"].values,
        ds["coll_sums"].values,
        ds["samples"].values,
        int(ds["n"]),
        lx,
        ly,
        TWO_PI / ipo,
        start=int(round(float(cfg["relax"]) * ipo)),
        block_intervals=int(round(float(cfg.get("block_orbits", DEFAULT_BLOCK_ORBITS)) * ipo)),
        tau_box=float(ds["tau"]),
    )
    if "T_zone_blocks" in ds and ds["T_zone_blocks"].shape == prof["T"].shape:
        if not np.allclose(ds["T_zone_blocks"].values, prof["T"], rtol=1e-8):
            warnings.warn("recomputed block temperatures differ from T_zone_blocks", stacklevel=2)
    prof["dTdx"] = periodic_derivative(prof["T"], lx / prof["T"].shape[-1])
    return {key: prof[key] for key in names}


def fit_variables(ds: xr.Dataset) -> xr.Dataset:
    """The heat-conductivity fits of a heat dataset's zone profiles, as variables.

    :func:`ringsim.transport.fit_heat_conductivity` of the time-averaged ``tau_zone``,
    ``T_zone``, ``q_local_zone``, ``q_nonlocal_zone`` (the quoted values and the fitted
    lines), with the errors of the same fits made on the error blocks
    (:func:`block_profiles`). The run (:func:`run_heat`) and its refit
    (:func:`refit_run`) store the same.

    Returns
    -------
    xarray.Dataset
        ``kappa``, ``kappa_local``, ``kappa_nonlocal`` with ``_err`` (the slopes) and
        ``offset_local``, ``offset_nonlocal`` (the intercepts: q_local and q_nonlocal
        of the fitted lines at tau d_x T = 0, uniform flux offsets).
    """
    dx = float(ds.attrs["lx"]) / ds.sizes["zone"]
    whole = fit_heat_conductivity(
        *(ds[f"{key}_zone"].values.astype(float) for key in ("tau", "T", "q_local", "q_nonlocal")),
        dx,
    )
    blocks = block_profiles(ds)
    per_block = fit_heat_conductivity(
        *(blocks[key] for key in ("tau", "T", "q_local", "q_nonlocal")), dx
    )
    # values from the whole window (ratios of sums), errors from the blocks
    units = "r^2 Omega"
    names = ("kappa", "kappa_local", "kappa_nonlocal")
    quoted = {n: whole[n] for n in names}
    quoted.update({f"{n}_err": per_block[f"{n}_err"] for n in names})
    out = xr.Dataset()
    add_fit_results(
        out,
        {**quoted, "error_method": per_block["error_method"]},
        {
            "kappa": (units, "kinematic heat conductivity"),
            "kappa_local": (units, "local kinematic heat conductivity"),
            "kappa_nonlocal": (units, "nonlocal kinematic heat conductivity"),
        },
    )
    for comp in ("local", "nonlocal"):
        out[f"offset_{comp}"] = (
            (),
            whole[f"offset_{comp}"],
            {
                "units": "(r Omega)^3",
                "long_name": f"fitted uniform offset of q_{comp} (intercept of kappa_{comp})",
            },
        )
    return out


def refit_run(run: xr.Dataset, source: str = "") -> xr.Dataset:
    """A ``ringsim heat`` run file's fits, recomputed from its zone profiles.

    The run's variables without its raw sums, with the fits of :func:`fit_variables`
    (for a run written before the intercepts were stored, these are added; the rest is
    recomputed to the same values) and, for a run written before they were stored, the
    per-block profiles (:func:`block_profiles`, :func:`block_variables`); provenance as
    :func:`ringsim.experiments.common.refit_dataset`.

    Parameters
    ----------
    run : xarray.Dataset
        A heat run file (``q_local_zone`` and the other time-averaged zone profiles).
    source : str
        The run file's name, recorded as ``fitted_from``.
    """
    if "q_local_zone" not in run or "T_zone" not in run or "dTdx_zone" not in run:
        raise ValueError(f"{source or 'the file'} is not a `ringsim heat` run file")
    fit = fit_variables(run)
    blocks = block_variables(block_profiles(run))
    missing = [v for v in blocks.data_vars if v not in run]
    fit = fit.merge(blocks[missing]) if missing else fit
    return refit_dataset(run, "heat", fit, source)
