"""Self-gravitating large-box runs (docs §6.2): the paper's Section 2.

``ringsim selfgravity`` sets up the paper's self-gravitating patch from physical
parameters -- internal density rho, optical depth tau, the product r rho (450 kg m^-2,
so that sigma = (4/3) rho r tau = 840 kg m^-2 at tau = 1.4) and the box in units of
Toomre's critical wavelength lambda_cr = 4 pi^2 G sigma / Omega^2 (58.3 m) -- and runs
the large-box overstability experiment of :mod:`ringsim.experiments.overstability` with
self-gravity (:mod:`ringsim.gravity`) applied as kicks at every frame boundary
(kick - event-driven drift - kick). Without a planet's vertical tide beyond Omega_z =
Omega, the layer's own gravity provides the vertical confinement.

Gravity variants: ``full`` (mesh + pairs), ``vertical`` (only F_z of the same field)
and ``cut`` (plain Newton between particles closer than r_cut, default lambda_cr).

Units: the engine measures length in the particle radius r (``radius_m`` metres), time
in 1/Omega and velocity in r Omega; the physical parameters are stored in SI units.
Besides the overstability variables (zone profiles, A_k(t), rms v_x) the file holds the
radial velocity dispersion c_r and Toomre's Q_T = c_r Omega / (pi G sigma) (the paper's
Eq. 3; the stellar-disk form has 3.36 in place of pi) per interval, and the particle
positions and velocities at the end of the run (Fig. 1's top and side views).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ringsim.experiments.common import DEFAULT_FRAMES_PER_ORBIT
from ringsim.experiments.overstability import (
    DEFAULT_KMAX,
    DEFAULT_SEED_AMPLITUDE_M_S,
    default_zones,
    run_overstability_full,
)
from ringsim.gravity.params import G_SI, OMEGA_SATURN, lambda_cr, toomre_q
from ringsim.gravity.solver import VARIANTS, SelfGravity, resolve_settings
from ringsim.kernels.layout import DIAG_IMPACTS, DIAG_TC_ELASTIC
from ringsim.kernels.restitution import V_BRIDGES, engine_vc_ratio
from ringsim.kernels.sampling import LOC_C, LOC_CC, LOC_COUNT
from ringsim.sizes import log_size_bins, moment

#: the paper's runs: r rho [kg m^-2], tau, box in lambda_cr
PAPER_R_RHO = 450.0
PAPER_TAU = 1.4
PAPER_LX_LAMBDA = 10.0
PAPER_LY_LAMBDA = 4.0


def patch_parameters(
    rho: float,
    tau: float = PAPER_TAU,
    r_rho: float = PAPER_R_RHO,
    lx_lambda: float = PAPER_LX_LAMBDA,
    ly_lambda: float = PAPER_LY_LAMBDA,
    omega: float = OMEGA_SATURN,
    g: float = G_SI,
    sizes: tuple[float, float, float] | None = None,
) -> dict:
    """Physical and engine parameters of a self-gravitating patch.

    Identical spheres of radius r = r_rho / rho (the engine's length unit), or, with
    ``sizes = (r_min, r_max, q)`` in metres, a power law n(r) ∝ r^-q of internal density
    rho (length unit 1 m; ``r_rho`` is then not used): sigma = (4/3) rho tau <r^3>/<r^2>.

    Returns
    -------
    dict
        ``radius_m`` (the length unit [m]), ``mass_kg`` (of a particle of radius 1 length
        unit), ``sigma`` [kg m^-2], ``lambda_cr_m``, ``lx_m``, ``ly_m``, ``n``, the box in
        engine units ``lx``, ``ly``, and ``sizes`` in engine units (or None).
    """
    if not (rho > 0 and tau > 0 and r_rho > 0 and lx_lambda > 0 and ly_lambda > 0):
        raise ValueError(
            f"rho, tau, r_rho and the box must be > 0, got rho={rho}, tau={tau}, "
            f"r_rho={r_rho}, box {lx_lambda} x {ly_lambda} lambda_cr"
        )
    if sizes is None:
        radius = r_rho / rho
        effective_radius = radius  # <r^3> / <r^2>
        mean_r2 = radius * radius
    else:
        r_min, r_max, q = sizes
        if not 0 < r_min < r_max:
            raise ValueError(f"a size distribution needs 0 < r_min < r_max, got {sizes}")
        radius = 1.0
        mean_r2 = moment(r_min, r_max, q, 2)
        effective_radius = moment(r_min, r_max, q, 3) / mean_r2
    sigma = 4.0 / 3.0 * rho * effective_radius * tau
    lam = lambda_cr(sigma, omega, g)
    lx_m, ly_m = lx_lambda * lam, ly_lambda * lam
    return {
        "radius_m": radius,
        "effective_radius_m": effective_radius,
        "mass_kg": 4.0 / 3.0 * math.pi * rho * radius**3,
        "sigma": sigma,
        "lambda_cr_m": lam,
        "lx_m": lx_m,
        "ly_m": ly_m,
        "n": int(round(tau * lx_m * ly_m / (math.pi * mean_r2))),
        "lx": lx_m / radius,
        "ly": ly_m / radius,
        "sizes": None if sizes is None else tuple(float(v) for v in sizes),
    }


def rms_vx_per_size_bin(
    vx: np.ndarray, radius: np.ndarray, edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Total rms radial velocity <v_x^2>^(1/2) per size bin (the paper's Fig. 5, lower).

    Parameters
    ----------
    vx : ndarray, shape (S, N)
        v_x of every particle at S snapshots (particle identity order).
    radius : ndarray, shape (N,)
        Radii in the same order.
    edges : ndarray, shape (B + 1,)
        Bin edges (the last bin includes its upper edge).

    Returns
    -------
    (rms, count) : ndarray shape (S, B), ndarray shape (B,)
    """
    b = np.clip(np.searchsorted(edges, radius, side="right") - 1, 0, edges.size - 2)
    nb = edges.size - 1
    count = np.bincount(b, minlength=nb)
    rms = np.empty((vx.shape[0], nb))
    for s in range(vx.shape[0]):
        sum2 = np.bincount(b, weights=vx[s].astype(np.float64) ** 2, minlength=nb)
        rms[s] = np.sqrt(sum2 / np.where(count > 0, count, 1))
    rms[:, count == 0] = np.nan
    return rms, count


def gravity_callback(solver: SelfGravity, radius_m: float, rho: float, omega: float):
    """``factory(sim) -> acceleration(t, state)`` for the engine, in r Omega^2.

    The field depends on the positions only, so the kick closing one frame and the
    kick opening the next share one evaluation (cached by time). It is evaluated in
    particle-identity order, so the result does not depend on the engine's memory order
    (which changes when it re-sorts): a resumed run is bit-identical.
    """
    unit_mass = 4.0 / 3.0 * math.pi * rho * radius_m**3
    acc_unit = radius_m * omega * omega

    def factory(sim):
        # "seconds": wall time spent in evaluations (for benchmarks; not in any output)
        cache = {
            "t": None,
            "acc_by_id": None,
            "net_force_max": 0.0,
            "evaluations": 0,
            "seconds": 0.0,
        }

        def acceleration(t: float, state: np.ndarray) -> np.ndarray:
            if cache["t"] != t:
                start = time.perf_counter()
                order = np.argsort(sim.ids)  # memory index of each identity
                pos = state[order, :3] * radius_m
                mass = sim.mass[order] * unit_mass
                acc = solver.accelerations(pos, mass, sim.offset * radius_m) / acc_unit
                cache["t"], cache["acc_by_id"] = t, acc
                # momentum diagnostic: the net force of the layer on itself vanishes
                force = mass[:, None] * acc
                net = float(np.linalg.norm(force.sum(axis=0)))
                total = float(np.sum(np.linalg.norm(force, axis=1)))
                if total > 0:
                    cache["net_force_max"] = max(cache["net_force_max"], net / total)
                cache["evaluations"] += 1
                cache["seconds"] += time.perf_counter() - start
            return cache["acc_by_id"][sim.ids]

        acceleration.diagnostics = cache
        return acceleration

    return factory


#: the energy budget's terms in the dataset: name, :func:`ringsim.energy.energy_budget` key,
#: long name
_BUDGET_VARIABLES = (
    ("energy_change", "energy_change", "change of the random energy E"),
    ("energy_shear_local", "shear_work_local", "shear work on the local stress (sampled)"),
    ("energy_shear_nonlocal", "shear_work_nonlocal", "shear work on the collisional stress"),
    ("energy_gravity", "kick_work", "work of the gravity kicks on the random motions"),
    ("energy_dissipated", "dissipation", "energy dissipated in impacts"),
)


def _energy_budget_variables(sim, ds, r_omega: float, identical: bool) -> dict:
    """The random-energy budget (:mod:`ringsim.energy`) from the interval after the seed's
    to the end, per particle [m^2 s^-2], and its residual as a fraction of the dissipation:
    the energy diagnostic of a run (NaN for a size distribution, whose local stress is
    sampled unweighted, or a run without two intervals after the seed)."""
    from ringsim.energy import energy_budget

    first = int(np.sum(ds["t"].values < 0)) + 1  # the seed changed v at interval n_relax's start
    ok = identical and first < len(sim.loc)
    budget = energy_budget(sim, first) if ok else {}
    unit = r_omega * r_omega
    out = {}
    for name, key, long_name in _BUDGET_VARIABLES:
        value = budget.get(key, math.nan) * unit
        out[name] = ((), value, "m2 s-2", f"{long_name}, per particle, after the seed")
    out["energy_budget_residual"] = (
        (),
        budget.get("relative_residual", math.nan),
        "1",
        "(change - shear works - gravity work + dissipation) / dissipation after the seed",
    )
    return out


def radial_dispersion(loc: np.ndarray) -> np.ndarray:
    """c_r per interval [r Omega]: zone-local <c_x^2> - <c_x>^2, count-weighted over zones.

    Local (per radial zone) so that a coherent wave's mean motion is not counted as
    random motion.
    """
    count = loc[..., LOC_COUNT]
    safe = np.where(count > 0, count, np.nan)
    var = loc[..., LOC_CC] / safe - (loc[..., LOC_C] / safe) ** 2
    w = count / count.sum(axis=1, keepdims=True)
    return np.sqrt(np.nansum(w * var, axis=1))


def run_selfgravity(
    rho: float = 225.0,
    tau: float = PAPER_TAU,
    r_rho: float = PAPER_R_RHO,
    lx_lambda: float = PAPER_LX_LAMBDA,
    ly_lambda: float = PAPER_LY_LAMBDA,
    variant: str = "full",
    grid: tuple[int, int, int] | None = None,
    rcut: float | None = None,
    threads: int = 1,
    orbits: float = 50.0,
    relax: float = 5.0,
    seed: int = 1,
    seed_amplitude_m_s: float = DEFAULT_SEED_AMPLITUDE_M_S,
    kmax: int | None = None,
    zones: int | None = None,
    law: str = "bridges",
    vc_ratio: float = 1.0,
    epsilon: float = 0.5,
    frames_per_orbit: int = DEFAULT_FRAMES_PER_ORBIT,
    omega: float = OMEGA_SATURN,
    sizes: tuple[float, float, float] | None = None,
    size_bins: int = 6,
    size_snapshot_every: float = 0.5,
    snapshot_every: float | None = None,
    elastic_below: float = 1.0,
    contact_time_s: float = 0.0,
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
):
    """Run a seeded self-gravitating patch (module docstring); returns (dataset, runner).

    Parameters
    ----------
    rho : float
        Internal density [kg m^-3]; the radius is r = r_rho / rho [m].
    tau, r_rho, lx_lambda, ly_lambda
        Optical depth, r rho [kg m^-2], box sides in lambda_cr.
    variant : {"full", "vertical", "cut"}
        Self-gravity variant (:mod:`ringsim.gravity.solver`).
    grid, rcut, threads
        Solver settings (defaults: :func:`ringsim.gravity.solver.resolve_settings`,
        which meet the force-accuracy contract); threads of the FFTs, the gravity
        pair sum (its order changes the forces at round-off) and the first predictions
        of the engine's frame restarts (the same trajectory for any number).
    frames_per_orbit : int
        Frames per orbit; one gravity evaluation per frame (the kick interval).
    seed_amplitude_m_s : float
        Amplitude of each seed mode k = 1..kmax [m s^-1] (paper: 2e-4).
    kmax : int, optional
        Highest seeded and recorded k (default: 30, or half the zones in a small box).
    law, vc_ratio, epsilon
        Restitution law; ``vc_ratio`` is the physical v_c / v_B (v_B = 0.077 mm/s),
        converted to the engine's units for the run's particle radius and Omega.
    elastic_below : float
        With the constant law, impacts slower than ``elastic_below`` v_B are elastic
        (against inelastic collapse; :mod:`ringsim.kernels.restitution`).
    contact_time_s : float
        Contact time t_c [s] of the TC model for any law: an impact is elastic when
        either partner had another impact less than t_c before (0: off). Bounds the
        dissipation rate in dense clumps (:mod:`ringsim.kernels.restitution`).
    sizes : (r_min, r_max, q), optional
        Power-law size distribution [m] (default: identical particles r = r_rho / rho).
        The run then also records the rms v_x of ``size_bins`` logarithmic size bins
        every ``size_snapshot_every`` orbits after the seed.
    snapshot_every : float, optional
        With identical particles: store x, y, v_x of every particle every
        ``snapshot_every`` orbits after the seed (``snap_x``, ``snap_y``, ``snap_vx`` in
        the engine's units, as :func:`ringsim.experiments.overstability.run_overstability_full`),
        e.g. for the wakes' history. Taking them does not change the run.
    """
    if variant not in VARIANTS:
        raise ValueError(f"--gravity must be one of {VARIANTS}, got {variant!r}")
    if snapshot_every is not None and sizes is not None:
        raise ValueError(
            "--snapshots is for identical particles (a size distribution takes its own)"
        )
    par = patch_parameters(rho, tau, r_rho, lx_lambda, ly_lambda, omega, sizes=sizes)
    if zones is None:
        # radial zones about 4 particle radii wide (of the mass-weighted radius for a
        # size distribution, so that both kinds of run resolve the same wavelengths)
        zones = default_zones(par["lx_m"] / par["effective_radius_m"])
    settings = resolve_settings(
        par["lx_m"], par["ly_m"], par["sigma"], omega, grid=grid, rcut=rcut, variant=variant
    )
    solver = SelfGravity.from_settings(
        par["lx_m"], par["ly_m"], settings, variant=variant, threads=threads
    )
    r_omega = par["radius_m"] * omega  # velocity unit [m/s]
    if kmax is None:
        kmax = min(DEFAULT_KMAX, zones // 2)
    gravity_settings = {
        "rho": rho,
        "r_rho": r_rho,
        "lx_lambda": lx_lambda,
        "ly_lambda": ly_lambda,
        "gravity": variant,
        "grid": list(settings.grid),
        "rs_m": settings.rs,
        "rcut_m": settings.rcut,
        "omega": omega,
        "vc_ratio_physical": vc_ratio,
        "elastic_below_vb": elastic_below if law == "constant" else 0.0,
        "contact_time_s": contact_time_s,
        "sizes_m": None if sizes is None else list(par["sizes"]),
    }
    ds, runner = run_overstability_full(
        omegaz=1.0,  # the planet's vertical tide only; the layer's gravity does the rest
        tau=tau,
        lx=par["lx"],
        ly=par["ly"],
        orbits=orbits,
        relax=relax,
        seed=seed,
        seed_amplitude=seed_amplitude_m_s / r_omega,
        kmax=kmax,
        zones=zones,
        n=par["n"],
        law=law,
        vc_ratio=engine_vc_ratio(vc_ratio, par["radius_m"], omega),
        epsilon=epsilon,
        frames_per_orbit=frames_per_orbit,
        keep_raw=False,
        sizes=par["sizes"],
        snapshot_every=snapshot_every if sizes is None else size_snapshot_every,
        v_elastic=(
            elastic_below * engine_vc_ratio(1.0, par["radius_m"], omega) * V_BRIDGES
            if law == "constant"
            else 0.0
        ),
        contact_time=contact_time_s * omega,
        checkpoint=checkpoint,
        checkpoint_every=checkpoint_every,
        progress=progress,
        acceleration=gravity_callback(solver, par["radius_m"], rho, omega),
        settings={"experiment": "selfgravity", **gravity_settings},
        threads=threads,
    )
    sim = runner.sim
    radius_by_id = np.empty_like(sim.radius)
    radius_by_id[sim.ids] = sim.radius
    if sizes is not None:
        edges = log_size_bins(sizes[0], sizes[1], size_bins)
        rms_bin, count = rms_vx_per_size_bin(ds["snap_vx"].values, radius_by_id, edges)
        ds = ds.drop_vars(["snap_x", "snap_y", "snap_vx", "snap_offset"])
        ds = ds.assign_coords(size_bin=np.arange(size_bins))
        r_omega_bin = par["radius_m"] * omega
        ds["size_edges_m"] = (("size_edge",), edges, {"units": "m", "long_name": "size bin edges"})
        ds["size_bin_count"] = (("size_bin",), count, {"units": "1", "long_name": "particles"})
        ds["rms_vx_size_bin"] = (
            ("snapshot", "size_bin"),
            rms_bin * r_omega_bin,
            {"units": "m s-1", "long_name": "total rms radial velocity per size bin"},
        )
    loc = np.array(sim.loc)
    c_r = radial_dispersion(loc) * r_omega
    q_t = np.array([toomre_q(c, par["sigma"], omega) for c in c_r])
    state = sim.state_by_id()
    ds = ds.assign_coords(particle=np.arange(state.shape[0]))
    ds["particle"].attrs = {"units": "1", "long_name": "particle identity"}
    variables = {
        "c_r": (("interval",), c_r, "m s-1", "radial velocity dispersion (zone-local)"),
        "Q_T": (("interval",), q_t, "1", "Toomre parameter c_r Omega / (pi G sigma) (Eq. 3)"),
        "rho": ((), rho, "kg m-3", "internal density of the particles"),
        "radius_m": ((), par["radius_m"], "m", "length unit r (identical particles: the radius)"),
        "mass_kg": ((), par["mass_kg"], "kg", "mass of a particle of radius r"),
        "sigma": ((), par["sigma"], "kg m-2", "surface density (4/3) rho tau <r^3>/<r^2>"),
        "effective_radius_m": (
            (),
            par["effective_radius_m"],
            "m",
            "<r^3>/<r^2> (the radius of identical particles of the same tau and sigma)",
        ),
        "vc_ratio_physical": ((), vc_ratio, "1", "physical v_c / v_B of the Bridges law"),
        "elastic_below_vb": (
            (),
            elastic_below if law == "constant" else 0.0,
            "1",
            "constant law: impacts below this many v_B are elastic",
        ),
        "contact_time_s": (
            (),
            contact_time_s,
            "s",
            "contact time of the TC model: impacts within it of a partner's last are elastic",
        ),
        "tc_elastic_fraction": (
            (),
            sim.diag[DIAG_TC_ELASTIC] / max(sim.diag[DIAG_IMPACTS], 1.0),
            "1",
            "fraction of impacts made elastic by the contact-time model",
        ),
        "radius_final": (("particle",), radius_by_id, "r", "particle radius"),
        "lambda_cr_m": ((), par["lambda_cr_m"], "m", "Toomre wavelength 4 pi^2 G sigma/Omega^2"),
        "lx_m": ((), par["lx_m"], "m", "radial box size"),
        "ly_m": ((), par["ly_m"], "m", "azimuthal box size"),
        "omega_s": ((), omega, "s-1", "orbital frequency Omega"),
        "rs_m": ((), settings.rs, "m", "split scale of the mesh/pair gravity"),
        "rcut_m": ((), settings.rcut, "m", "pair cutoff of the gravity"),
        "x_final": (("particle",), state[:, 0], "r", "radial position at the end"),
        "y_final": (("particle",), state[:, 1], "r", "azimuthal position at the end"),
        "z_final": (("particle",), state[:, 2], "r", "vertical position at the end"),
        "vx_final": (("particle",), state[:, 3], "r Omega", "radial velocity at the end"),
        "offset_final": ((), sim.offset, "r", "shear offset at the end (images: y - n D)"),
        "gravity_net_force_max": (
            (),
            sim.acceleration.diagnostics["net_force_max"],
            "1",
            "max over the gravity evaluations of |sum m a| / sum m |a| (since the last resume)",
        ),
    }
    variables.update(_energy_budget_variables(sim, ds, r_omega, identical=sizes is None))
    for name, (dims, value, units, long_name) in variables.items():
        ds[name] = (dims, value, {"units": units, "long_name": long_name})
    config = {
        "experiment": "selfgravity",
        "run": sim.cfg.to_dict(),
        "orbits": orbits,
        "relax": relax,
        "seed_amplitude_m_s": seed_amplitude_m_s,
        "kmax": kmax,
        **gravity_settings,
    }
    import json

    ds.attrs["config"] = json.dumps(config, sort_keys=True)
    ds.attrs["gravity"] = variant
    ds.attrs["size_distribution"] = (
        "identical" if sizes is None else f"power law q={sizes[2]:g}, {sizes[0]:g}-{sizes[1]:g} m"
    )
    ds.attrs["gravity_solver"] = settings.describe()
    return ds, runner
