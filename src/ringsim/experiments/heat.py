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
    # the quoted values come from the whole window (ratios of sums), errors from blocks
    fit, whole = (
        fit_heat_conductivity(
            prof["tau"],
            prof["T"],
            prof["q_local"],
            prof["q_nonlocal"],
            dx,
            du_y=prof["du_y"],
            pxy=prof["pxy"],
            gamma=prof["gamma"],
        )
        for prof in (blocks, mean)
    )

    raw = raw_dataset(sim)
    config = {"run": cfg.to_dict(), **settings, "block_orbits": block_orbits}
    raw.attrs = run_attributes(sim, cfg.seed, config)
    ds = raw
    # values from the whole window (ratios of sums), errors from the blocks
    units = "r^2 Omega"
    names = ("kappa", "kappa_local", "kappa_nonlocal")
    quoted = {**{n: whole[n] for n in names}, **{f"{n}_err": fit[f"{n}_err"] for n in names}}
    add_fit_results(
        ds,
        {**quoted, "error_method": fit["error_method"]},
        {
            "kappa": (units, "kinematic heat conductivity"),
            "kappa_local": (units, "local kinematic heat conductivity"),
            "kappa_nonlocal": (units, "nonlocal kinematic heat conductivity"),
        },
    )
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
    for key, units in BLOCK_PROFILES.items():
        ds[f"{key}_zone_blocks"] = (
            ("block", "zone"),
            blocks[key],
            {"units": units, "long_name": f"zone profile {key} per error block"},
        )
    ds["dTdx_zone_blocks"] = (
        ("block", "zone"),
        periodic_derivative(blocks["T"], dx),
        {"units": "r Omega^2", "long_name": "d_x T per error block (periodic centred)"},
    )
    ds = ds.assign_coords(block=np.arange(blocks["T"].shape[0]))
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
    return ds, runner
