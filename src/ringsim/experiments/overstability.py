"""Large-box overstability runs (docs §6.1): seed, then follow the radial profiles.

``ringsim overstability`` relaxes a long radial box (default L_x x L_y = 310 r x 20 r,
no self-gravity, vertical frequency Omega_z) for ``--relax`` orbits, adds the seed

    dv_x(x) = sum_{k=1..kmax} A cos(2 pi k x / L_x - theta_k)

to every particle's radial velocity (random phases theta_k from
``numpy.random.default_rng(seed)``; the particle mean of the added dv_x is removed so
that no centre-of-mass epicycle is excited), then runs ``--orbits`` orbits and records
per 0.05-orbit collection interval:

* the radial zone profiles of tau (zone area sums), H = sqrt(6 <z^2>), the mean v_x and
  the mean v_y + 1.5 x (the zone mean of c = v - shear flow);
* the whole-box rms <v_x^2>^(1/2) about the box mean;
* the Fourier amplitudes A_k(t), k = 1..kmax, of the mean-v_x zone profile.

Snapshots (``--snapshots EVERY``, off by default): every EVERY orbits from the seed on,
the particles' x, y and v_x (float32) are stored as ``snap_x``, ``snap_y``, ``snap_vx``
(dims ``snapshot``, ``particle``; coordinate ``snap_t`` in orbits since the seed) with the
shear offset of each as ``snap_offset``, e.g. for an animation of the waves. They do not
change the run (the same intervals, bit for bit) and survive an interruption: they are
written beside the checkpoint
(``CHECKPOINT.snapshots.npz``) whenever it is written, and a resumed run keeps those
taken up to the checkpoint.

Box size and N: the box is given by ``--lx`` and ``--ly``, and by default N is computed
from them and ``--tau`` as N = round(tau L_x L_y / pi) (the realised tau = N pi/(L_x L_y)
is stored as ``tau``). An explicit ``--n`` is accepted only if it gives the requested
tau within 1 % (otherwise it is an error).

Fourier normalisation: with zone centres x_j (j = 0..n_zones-1) and zone profile u_j,

    A_k = (2 / n_zones) sum_j u_j exp(-2 pi i k x_j / L_x),

so that a profile u(x) = a cos(2 pi k x / L_x - theta) gives A_k = a exp(-i theta), i.e.
``amp_k`` = a and ``phase_k`` = theta. Zone binning attenuates a mode of the
continuous profile by sinc(k / n_zones) = sin(pi k / n_zones) / (pi k / n_zones)
(``zone_window`` in the file); the stored amplitudes are *not* corrected for it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import xarray as xr

from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Acceleration, Simulation
from ringsim.experiments.common import (
    DEFAULT_FRAMES_PER_ORBIT,
    Runner,
    orbits_to_intervals,
    raw_dataset,
    run_attributes,
)
from ringsim.kernels.layout import DIAG_IMPACTS, DIAG_OVERLAP_PAIRS
from ringsim.kernels.sampling import LOC_AREA, LOC_C, LOC_CC, LOC_COUNT, LOC_Z2
from ringsim.sizes import moment, power_law_radii

#: r Omega in m/s for r = 1 m at Saturn's A/B ring (Omega = 1.945e-4 s^-1)
R_OMEGA_M_PER_S = 1.945e-4
DEFAULT_LX = 310.0
DEFAULT_LY = 20.0
DEFAULT_SEED_AMPLITUDE_M_S = 2e-4
DEFAULT_KMAX = 30
#: raw sums are kept in the output when they are smaller than this (``keep_raw=None``)
RAW_AUTO_LIMIT_BYTES = 64 * 2**20


def default_zones(lx: float) -> int:
    """Default number of radial zones: L_x / 4 rounded (zones about 4 r wide)."""
    return max(1, int(round(lx / 4.0)))


def particle_number(tau: float, lx: float, ly: float, mean_square_radius: float = 1.0) -> int:
    """N = round(tau L_x L_y / (pi <r^2>)) (identical particles of radius r = 1: <r^2> = 1)."""
    return max(2, int(round(tau * lx * ly / (math.pi * mean_square_radius))))


def seed_phases(seed: int, kmax: int) -> np.ndarray:
    """Random phases theta_k (k = 1..kmax) in [0, 2 pi) from ``default_rng(seed)``."""
    return np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, size=kmax)


def seed_velocity(x: np.ndarray, lx: float, amplitude: float, phases: np.ndarray) -> np.ndarray:
    """dv_x(x) = sum_k amplitude cos(2 pi k x / lx - theta_k), particle mean removed."""
    k = np.arange(1, phases.size + 1)
    dv = amplitude * np.cos(2.0 * math.pi * np.outer(x, k) / lx - phases).sum(axis=1)
    return dv - dv.mean()


def fourier_modes(profile: np.ndarray, lx: float, kmax: int) -> np.ndarray:
    """Complex A_k (k = 1..kmax) of zone profiles (..., n_zones) (module docstring)."""
    n_zones = profile.shape[-1]
    if kmax > n_zones // 2:
        raise ValueError(f"kmax = {kmax} needs n_zones >= {2 * kmax}, got {n_zones}")
    f = np.fft.rfft(profile, axis=-1)[..., 1 : kmax + 1]
    k = np.arange(1, kmax + 1)
    # rfft refers phases to x = -lx/2 + 0 (zone edge); shift to the zone centres
    x0 = -0.5 * lx + 0.5 * lx / n_zones
    return (2.0 / n_zones) * f * np.exp(-2j * math.pi * k * x0 / lx)


def instant_modes(state: np.ndarray, lx: float, n_zones: int, kmax: int) -> np.ndarray:
    """Complex A_k of the zone-mean v_x profile of one particle state (N, 6)."""
    zone = np.clip(((state[:, 0] / lx + 0.5) * n_zones).astype(np.int64), 0, n_zones - 1)
    count = np.bincount(zone, minlength=n_zones)
    vx = np.bincount(zone, state[:, 3], minlength=n_zones) / np.maximum(count, 1)
    return fourier_modes(vx, lx, kmax)


def profiles_from_loc(loc: np.ndarray, samples: np.ndarray, lx: float, ly: float) -> dict:
    """Zone profiles and box rms from loc sums (n_int, n_zones, N_LOC)."""
    n_zones = loc.shape[1]
    count = loc[..., LOC_COUNT]
    safe = np.where(count > 0, count, np.nan)
    zone_area = lx * ly / n_zones
    tau = loc[..., LOC_AREA] / (samples[:, None] * zone_area)
    h = np.sqrt(6.0 * loc[..., LOC_Z2] / safe)
    vx = loc[..., LOC_C] / safe
    vy = loc[..., LOC_C + 1] / safe
    n_box = count.sum(axis=1)
    mean_vx = loc[..., LOC_C].sum(axis=1) / n_box
    vxx = loc[..., LOC_CC].sum(axis=1) / n_box
    rms = np.sqrt(np.maximum(vxx - mean_vx**2, 0.0))
    return {"tau": tau, "H": h, "vx": vx, "vy": vy, "rms_vx": rms, "mean_vx": mean_vx}


def run_overstability(**kwargs) -> xr.Dataset:
    """Run a seeded large-box overstability experiment; see :func:`run_overstability_full`."""
    ds, _ = run_overstability_full(**kwargs)
    return ds


def run_overstability_full(
    omegaz: float = 3.6,
    tau: float = 1.0,
    lx: float = DEFAULT_LX,
    ly: float = DEFAULT_LY,
    orbits: float = 20.0,
    relax: float = 5.0,
    seed: int = 1,
    seed_amplitude: float = DEFAULT_SEED_AMPLITUDE_M_S / R_OMEGA_M_PER_S,
    kmax: int = DEFAULT_KMAX,
    zones: int | None = None,
    n: int | None = None,
    law: str = "bridges",
    vc_ratio: float = 1.0,
    epsilon: float = 0.5,
    frames_per_orbit: int = DEFAULT_FRAMES_PER_ORBIT,
    keep_raw: bool | None = None,
    checkpoint: str | None = None,
    checkpoint_every: float = 120.0,
    progress: float = 0.0,
    acceleration: Callable[[Simulation], Acceleration] | None = None,
    settings: dict | None = None,
    snapshot_every: float | None = None,
    sizes: tuple[float, float, float] | None = None,
    v_elastic: float = 0.0,
    contact_time: float = 0.0,
    threads: int = 1,
) -> tuple[xr.Dataset, Runner]:
    """Run a seeded large-box overstability experiment (see module docstring).

    Parameters
    ----------
    omegaz, tau, law, vc_ratio, epsilon, seed, frames_per_orbit
        System and integration (:class:`ringsim.config.RunConfig`).
    lx, ly : float
        Box size [r].
    orbits, relax : float
        Orbits recorded after the seed, and orbits of relaxation before it.
    seed_amplitude : float
        A of every seed mode [r Omega] (default 2e-4 m/s / 1.945e-4 m/s = 1.028).
    kmax : int
        Highest seeded and recorded radial wavenumber k (wavelength L_x / k).
    zones : int, optional
        Radial zones (default ``round(lx / 4)``); must be >= 2 kmax.
    n : int, optional
        Particle number (default ``round(tau lx ly / pi)``); must match tau within 1 %.
    keep_raw : bool, optional
        Include the raw interval/zone sums; ``None`` = only if under 64 MiB.
    acceleration : callable, optional
        ``acceleration(sim)`` returns the external acceleration callback of the engine
        (e.g. self-gravity, :mod:`ringsim.experiments.selfgravity`), applied as kicks
        at frame boundaries from the start of the relaxation.
    settings : dict, optional
        Further settings that key the checkpoint (those of the acceleration).
    snapshot_every : float, optional
        Store x, y, v_x of every particle every this many orbits after the seed.
    sizes : (r_min, r_max, q), optional
        A power-law size distribution n(r) ∝ r^-q on [r_min, r_max] [length unit]
        (:mod:`ringsim.sizes`); default identical particles of radius 1.
    v_elastic : float
        Impact speed below which the constant law is elastic [r Omega] (BoxConfig).
    contact_time : float
        t_c [1/Omega] of the contact-time model (BoxConfig; 0: off).
    threads : int
        Threads of the frame restarts' first predictions (:class:`ringsim.engine.Simulation`; the
        trajectory does not depend on it).

    Returns
    -------
    (xarray.Dataset, Runner)
        The dataset has dims ``interval`` (all intervals, relaxation included; coordinate ``t`` =
        interval mid-time in orbits since the seed), ``zone``, ``k``.
    """
    zones = default_zones(lx) if zones is None else int(zones)
    if kmax < 1:
        raise ValueError(f"kmax must be >= 1, got {kmax}")
    if zones < 2 * kmax:
        raise ValueError(f"zones = {zones} must be >= 2 kmax = {2 * kmax}")
    if not seed_amplitude >= 0:
        raise ValueError(f"seed_amplitude must be >= 0, got {seed_amplitude}")
    r_min, r_max, q = (1.0, 1.0, 3.0) if sizes is None else map(float, sizes)
    n_req = particle_number(tau, lx, ly, moment(r_min, r_max, q, 2))
    if n is None:
        n = n_req
    tau_n = math.pi * float(np.sum(power_law_radii(int(n), r_min, r_max, q) ** 2)) / (lx * ly)
    if abs(tau_n - tau) > 0.01 * tau:
        raise ValueError(
            f"n = {n} gives tau = {tau_n:.4g} in a {lx:g} x {ly:g} r box, "
            f"not the requested tau = {tau:g}; omit --n (it follows from tau, lx, ly: {n_req})"
        )
    box = BoxConfig(
        omegaz=omegaz,
        tau=tau,
        n=int(n),
        lx=float(lx),
        ly=float(ly),
        law=law,
        vc_ratio=vc_ratio,
        epsilon=epsilon,
        r_min=r_min,
        r_max=r_max,
        size_exponent=q,
        v_elastic=v_elastic,
        contact_time=contact_time,
    )
    cfg = RunConfig(box=box, seed=seed, frames_per_orbit=frames_per_orbit, n_zones=zones)
    n_relax = orbits_to_intervals(cfg, relax, "--relax")
    n_run = orbits_to_intervals(cfg, orbits, "--orbits")
    settings = {
        "experiment": "overstability",
        "orbits": orbits,
        "relax": relax,
        "seed_amplitude": seed_amplitude,
        "kmax": kmax,
        **(settings or {}),
    }
    snap_step = None
    if snapshot_every is not None:
        snap_step = orbits_to_intervals(cfg, snapshot_every, "--snapshots")
        if snap_step < 1:
            raise ValueError(f"--snapshots {snapshot_every} is shorter than one interval")
        settings["snapshot_every"] = snapshot_every
    runner = Runner(cfg, checkpoint, settings, checkpoint_every, progress, n_relax + n_run, threads)
    sim = runner.sim
    if acceleration is not None:
        sim.acceleration = acceleration(sim)
    snaps = None if snap_step is None else _Snapshots(runner, n_relax)
    phases = seed_phases(seed, kmax)
    runner.run_to(n_relax)
    if sim.n_intervals == n_relax:
        # checkpoints are only written after whole intervals, before this seed, so a run
        # resumed at exactly n_relax is still unseeded; later ones are already seeded
        def _seed(state: np.ndarray) -> np.ndarray:
            v = state[:, 3:].copy()
            v[:, 0] += seed_velocity(state[:, 0], sim.lx, seed_amplitude, phases)
            return v

        pre = instant_modes(sim.state, sim.lx, cfg.n_zones, kmax)
        sim.perturb_velocities(_seed)
        instant = (pre, instant_modes(sim.state, sim.lx, cfg.n_zones, kmax))
    else:
        instant = (np.full(kmax, np.nan + 0j), np.full(kmax, np.nan + 0j))
    if snaps is not None:
        for target in range(n_relax, n_relax + n_run + 1, snap_step):
            if target >= sim.n_intervals:  # earlier ones came with the checkpoint
                runner.run_to(target)
                snaps.take(sim)
    runner.run_to(n_relax + n_run)
    ds = _dataset(sim, cfg, relax, orbits, seed_amplitude, kmax, phases, keep_raw, instant)
    if snaps is not None:
        ds = snaps.add_to(ds)
    return ds, runner


class _Snapshots:
    """x, y, v_x of every particle at chosen intervals, kept across checkpoints.

    The list is written to ``CHECKPOINT.snapshots.npz`` just before each checkpoint (the
    runner's ``save`` is wrapped) and removed with it; on resume the snapshots taken
    after the checkpoint's interval are dropped (they will be taken again).
    """

    def __init__(self, runner: Runner, n_relax: int) -> None:
        self.n_relax = n_relax
        self.per_orbit = runner.cfg.intervals_per_orbit
        self.path = (
            None
            if runner.path is None
            else runner.path.with_name(runner.path.name + ".snapshots.npz")
        )
        self.interval: list[int] = []
        self.data: list[np.ndarray] = []
        self.offset: list[float] = []  # shear offset D at each snapshot [r]
        if runner.resumed and self.path is not None and self.path.exists():
            with np.load(self.path) as f:
                keep = f["interval"] <= runner.sim.n_intervals
                self.interval = [int(i) for i in f["interval"][keep]]
                self.data = list(f["data"][keep])
                # (checkpoints written before the offsets were kept have none)
                offsets = f["offset"][keep] if "offset" in f else np.full(keep.sum(), np.nan)
                self.offset = [float(d) for d in offsets]
        save, finish = runner.save, runner.finish

        def save_with_snapshots() -> None:
            self.write()
            save()

        def finish_with_snapshots() -> None:
            finish()
            if self.path is not None and self.path.exists():
                self.path.unlink()

        runner.save = save_with_snapshots
        runner.finish = finish_with_snapshots

    def take(self, sim) -> None:
        if sim.n_intervals in self.interval:
            return  # taken before the checkpoint this run resumed from
        state = sim.state_by_id()  # particle axis = identity (memory order changes)
        self.interval.append(int(sim.n_intervals))
        self.data.append(np.stack([state[:, 0], state[:, 1], state[:, 3]]).astype(np.float32))
        self.offset.append(float(sim.offset))

    def write(self) -> None:
        if self.path is None or not self.data:
            return
        tmp = self.path.with_name(self.path.name + ".tmp.npz")
        np.savez(
            tmp,
            interval=np.array(self.interval),
            data=np.stack(self.data),
            offset=np.array(self.offset),
        )
        tmp.replace(self.path)

    def add_to(self, ds: xr.Dataset) -> xr.Dataset:
        data = np.stack(self.data) if self.data else np.zeros((0, 3, int(ds["n"])), np.float32)
        t = (np.array(self.interval, dtype=float) - self.n_relax) / self.per_orbit
        ds = ds.assign_coords(
            snap_t=("snapshot", t, {"units": "orbit", "long_name": "snapshot time since the seed"})
        )
        for i, (name, units, long_name) in enumerate(
            [
                ("snap_x", "r", "radial position x of every particle at snap_t"),
                ("snap_y", "r", "azimuthal position y of every particle at snap_t"),
                ("snap_vx", "r Omega", "radial velocity v_x of every particle at snap_t"),
            ]
        ):
            ds[name] = (
                ("snapshot", "particle"),
                data[:, i, :],
                {"units": units, "long_name": long_name},
            )
        ds["snap_offset"] = (
            ("snapshot",),
            np.array(self.offset, dtype=float),
            {"units": "r", "long_name": "shear offset D at snap_t (images at y - n D)"},
        )
        return ds


def _dataset(
    sim, cfg, relax, orbits, seed_amplitude, kmax, phases, keep_raw, instant
) -> xr.Dataset:
    raw = raw_dataset(sim)
    loc = raw["loc_sums"].values
    samples = raw["samples"].values.astype(float)
    prof = profiles_from_loc(loc, samples, sim.lx, sim.ly)
    modes = fourier_modes(np.nan_to_num(prof["vx"]), sim.lx, kmax)
    k = np.arange(1, kmax + 1)
    n_int = loc.shape[0]
    dt = 1.0 / cfg.intervals_per_orbit
    t_mid = (np.arange(n_int) + 0.5) * dt - relax
    config = {
        "experiment": "overstability",
        "run": cfg.to_dict(),
        "orbits": orbits,
        "relax": relax,
        "seed_amplitude": seed_amplitude,
        "kmax": kmax,
    }
    ds = xr.Dataset(
        coords={
            "interval": raw["interval"],
            "t": (
                ("interval",),
                t_mid,
                {"units": "orbit", "long_name": "interval mid-time since the seed perturbation"},
            ),
            "t_end": raw["t_end"],
            "zone": raw["zone"],
            "x_zone": raw["x_zone"],
            "k": ("k", k, {"units": "1", "long_name": "radial wavenumber index (2 pi k / Lx)"}),
            "wavelength": (("k",), sim.lx / k, {"units": "r", "long_name": "wavelength Lx / k"}),
        }
    )
    ds["interval"].attrs = {"units": "1", "long_name": "0.05-orbit collection interval index"}
    ds["zone"].attrs = {"units": "1", "long_name": "radial zone index"}
    add = {
        "tau_zone": (("interval", "zone"), prof["tau"], "1", "zone dynamical optical depth"),
        "H_zone": (
            ("interval", "zone"),
            prof["H"],
            "r",
            "local vertical thickness sqrt(6 <z^2>) per zone",
        ),
        "vx_zone": (("interval", "zone"), prof["vx"], "r Omega", "zone mean radial velocity v_x"),
        "vy_zone": (
            ("interval", "zone"),
            prof["vy"],
            "r Omega",
            "zone mean of v_y + 1.5 Omega x (azimuthal velocity minus shear flow)",
        ),
        "rms_vx": (
            ("interval",),
            prof["rms_vx"],
            "r Omega",
            "whole-box rms <(v_x - <v_x>)^2>^(1/2) (box mean removed only)",
        ),
        "mean_vx": (("interval",), prof["mean_vx"], "r Omega", "whole-box mean v_x"),
        "amp_k": (
            ("interval", "k"),
            np.abs(modes),
            "r Omega",
            "|A_k| of the mean-v_x zone profile, profile = sum_k |A_k| cos(2 pi k x/Lx - phase_k)",
        ),
        "phase_k": (
            ("interval", "k"),
            -np.angle(modes),
            "rad",
            "phase theta_k of A_k (A_k = |A_k| exp(-i theta_k))",
        ),
        "re_k": (("interval", "k"), modes.real, "r Omega", "Re A_k"),
        "im_k": (("interval", "k"), modes.imag, "r Omega", "Im A_k"),
        "zone_window": (
            ("k",),
            np.sinc(k / cfg.n_zones),
            "1",
            "attenuation of mode k by the zone binning, sinc(k / n_zones) (not corrected)",
        ),
        "amp_k_pre_seed": (
            ("k",),
            np.abs(instant[0]),
            "r Omega",
            "|A_k| of the instantaneous v_x zone profile just before the seed "
            "(NaN if resumed from a checkpoint taken after the seed)",
        ),
        "amp_k_seed": (
            ("k",),
            np.abs(instant[1]),
            "r Omega",
            "|A_k| of the instantaneous v_x zone profile just after the seed "
            "(NaN if resumed from a checkpoint taken after the seed)",
        ),
        "phase_k_seed": (
            ("k",),
            -np.angle(instant[1]),
            "rad",
            "phase of A_k of the instantaneous v_x zone profile just after the seed",
        ),
        "seed_phase": (("k",), phases, "rad", "phase theta_k of the seed perturbation"),
        "seed_amplitude": ((), seed_amplitude, "r Omega", "amplitude A of every seed mode"),
        "seed_amplitude_m_s": (
            (),
            seed_amplitude * R_OMEGA_M_PER_S,
            "m s-1",
            "seed amplitude for r = 1 m, r Omega = 1.945e-4 m/s",
        ),
        "tau": ((), sim.tau, "1", "dynamical optical depth N pi r^2/(Lx Ly) (realised)"),
        "omegaz": ((), cfg.box.omegaz, "1", "vertical frequency Omega_z / Omega"),
        "n": ((), cfg.box.n, "1", "number of particles"),
        "lx": ((), sim.lx, "r", "radial box size"),
        "ly": ((), sim.ly, "r", "azimuthal box size"),
        "relax": ((), relax, "orbit", "orbits of relaxation before the seed"),
        "orbits": ((), orbits, "orbit", "orbits recorded after the seed"),
        "seed": ((), cfg.seed, "1", "random seed (initial state and seed phases)"),
        "overlap_count": (
            (),
            sim.diag[DIAG_OVERLAP_PAIRS],
            "1",
            "pairs found overlapping at frame starts",
        ),
        "n_impacts_total": ((), sim.diag[DIAG_IMPACTS], "1", "impacts in the whole run"),
        "wall_time_total_s": ((), sim.wall_time, "s", "wall time of the whole run"),
    }
    for name, (dims, value, units, long_name) in add.items():
        ds[name] = (dims, value, {"units": units, "long_name": long_name})
    raw_bytes = sum(raw[v].nbytes for v in raw.data_vars)
    if keep_raw or (keep_raw is None and raw_bytes <= RAW_AUTO_LIMIT_BYTES):
        ds = xr.merge([ds, raw], combine_attrs="override")
    ds.attrs = run_attributes(sim, cfg.seed, config)
    ds.attrs["raw_sums_kept"] = int("loc_sums" in ds)
    ds.attrs["fourier_normalisation"] = (
        "A_k = (2/n_zones) sum_j vx_zone_j exp(-2 pi i k x_j/Lx): a profile "
        "a cos(2 pi k x/Lx - theta) gives amp_k = a, phase_k = theta (times zone_window)"
    )
    return ds
