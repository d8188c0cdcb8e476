"""The event-driven engine's driver: one plain-Python loop over frames calling kernels.

Runs without external forces hand each interval's frames to one kernel call
(:func:`ringsim.kernels.frame.run_frames`, bit-identical to stepping frame by frame);
runs with them (self-gravity) step frame by frame, a Python force call in between.

A :class:`Simulation` holds the state at a frame boundary (all particles at the same
time, inside the box) and everything accumulated so far.  That is the whole state:
a checkpoint written at a frame boundary and resumed gives bit-identical results.

External accelerations (e.g. self-gravity) enter as half kicks at frame boundaries
around the event-driven drift of each frame (kick-drift-kick).  Velocity
perturbations are applied to the state between frames with
:meth:`Simulation.perturb_velocities`.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable

import numpy as np
from numba import njit

from ringsim.config import TWO_PI, RunConfig
from ringsim.kernels.boundary import advance_offset, minimal_image, shear_velocity, wrap_state
from ringsim.kernels.frame import (
    STATUS_NON_FINITE,
    Box,
    Lists,
    Sums,
    advance_frame,
    frame_backup,
    frame_work,
    run_frames,
)
from ringsim.kernels.layout import (
    DIAG_IMPACTS,
    DIAG_MAX_IMPACT_DEPTH,
    DIAG_MAX_OVERLAP,
    DIAG_NAMES,
    DIAG_OVERLAP_PAIRS,
    DIAG_SPLITS,
    N_COLL,
    N_DIAG,
    N_LOC,
)
from ringsim.kernels.neighbours import STATUS_FRAME_TOO_LONG, STATUS_OK
from ringsim.kernels.restitution import law_parameters
from ringsim.kernels.sampling import kick_energy_change, random_energy, sample_local

Acceleration = Callable[[float, np.ndarray], np.ndarray]


@njit(cache=True)
def _place_without_overlap(candidates, radius, lx, ly):
    """Random sequential placement: accept candidates that overlap nobody placed so far.

    Parameters
    ----------
    candidates : ndarray, shape (M, 3)
        Uniform random positions in the (vertically extended) box [r].

    Returns
    -------
    positions : ndarray, shape (N, 3), and the number placed (< N if M ran out).
    """
    n = radius.shape[0]
    rmax = radius.max()
    cell = 2.0 * rmax
    ncx = max(1, int(lx / cell))
    ncy = max(1, int(ly / cell))
    zmin = candidates[:, 2].min()
    ncz = max(1, int((candidates[:, 2].max() - zmin) / cell) + 1)
    head = np.full(ncx * ncy * ncz, -1, dtype=np.int64)
    nxt = np.full(n, -1, dtype=np.int64)
    out = np.empty((n, 3))
    placed = 0
    for k in range(candidates.shape[0]):
        if placed == n:
            break
        x, y, z = candidates[k, 0], candidates[k, 1], candidates[k, 2]
        ix = min(int((x + 0.5 * lx) / lx * ncx), ncx - 1)
        iy = min(int((y + 0.5 * ly) / ly * ncy), ncy - 1)
        iz = min(int((z - zmin) / cell), ncz - 1)
        ok = True
        for ddx in range(-1, 2):
            for ddy in range(-1, 2):
                for ddz in range(-1, 2):
                    jz = iz + ddz
                    if jz < 0 or jz >= ncz:
                        continue
                    jx = (ix + ddx) % ncx
                    jy = (iy + ddy) % ncy
                    j = head[(jx * ncy + jy) * ncz + jz]
                    while j >= 0:
                        dx = minimal_image(out[j, 0] - x, lx)
                        dy = minimal_image(out[j, 1] - y, ly)
                        dz = out[j, 2] - z
                        s = radius[j] + radius[placed]
                        if dx * dx + dy * dy + dz * dz < s * s:
                            ok = False
                        j = nxt[j]
        if ok:
            out[placed, 0] = x
            out[placed, 1] = y
            out[placed, 2] = z
            c = (ix * ncy + iy) * ncz + iz
            nxt[placed] = head[c]
            head[c] = placed
            placed += 1
    return out, placed


def initial_state(cfg: RunConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Uniform, overlap-free positions and shear flow plus Gaussian random velocities.

    The layer is spread vertically so that its volume filling factor is
    ``cfg.init_filling``; it settles within a few orbits.

    Returns
    -------
    state : ndarray, shape (N, 6)  [r, r Omega]
    radius : ndarray, shape (N,)   [r]
    mass : ndarray, shape (N,)     [mass of an r = 1 particle]
    """
    box = cfg.box
    rng = np.random.default_rng(cfg.seed)
    lx, ly = box.box_size
    radius = box.radii()
    mass = radius**3
    volume = (4.0 / 3.0) * math.pi * float(np.sum(radius**3))
    hz = max(volume / (lx * ly * cfg.init_filling), 4.0 * radius.max())
    positions = np.empty((0, 3))
    placed = 0
    while placed < box.n:
        m = 4 * box.n
        cand = rng.uniform(size=(m, 3)) - 0.5
        cand *= np.array([lx, ly, hz])
        cand = np.concatenate([positions[:placed], cand])
        positions, placed = _place_without_overlap(cand, radius, lx, ly)
        hz *= 1.2  # should not be needed at the default filling factor
    state = np.empty((box.n, 6))
    state[:, :3] = positions
    state[:, 3:] = rng.normal(scale=cfg.init_dispersion, size=(box.n, 3))
    # Remove the collective modes that impacts can never damp: collisions conserve
    # momentum, so the centre of mass keeps its vertical oscillation (frequency
    # Omega_z) and its horizontal epicycle forever.  A random initial layer has its
    # centre of mass off the midplane by ~H/sqrt(N); left in, the whole layer bobs
    # coherently and inflates T (by ~4% at Omega_z/Omega = 3.6, N = 1000, tau = 1).
    # (numpy's sums, not a BLAS dot product: the state must not depend on which BLAS
    # kernel the machine picks, e.g. OPENBLAS_CORETYPE, or the same seed gives another run)
    weight = mass / mass.sum()
    state[:, 2] -= np.sum(weight * state[:, 2])
    state[:, 3:] -= np.sum(weight[:, None] * state[:, 3:], axis=0)
    state[:, 4] += shear_velocity(state[:, 0])
    return state, radius, mass


@njit(cache=True)
def _spread_bits(v):
    """Insert a zero bit above each of the low 32 bits of ``v`` (uint64)."""
    v &= np.uint64(0xFFFFFFFF)
    v = (v | (v << np.uint64(16))) & np.uint64(0x0000FFFF0000FFFF)
    v = (v | (v << np.uint64(8))) & np.uint64(0x00FF00FF00FF00FF)
    v = (v | (v << np.uint64(4))) & np.uint64(0x0F0F0F0F0F0F0F0F)
    v = (v | (v << np.uint64(2))) & np.uint64(0x3333333333333333)
    v = (v | (v << np.uint64(1))) & np.uint64(0x5555555555555555)
    return v


@njit(cache=True)
def _morton_order(state, lx, ly, cell):
    """Permutation sorting particles along a Z-order curve over cells of side ``cell``."""
    nx = max(1, int(lx / cell))
    ny = max(1, int(ly / cell))
    key = np.empty(state.shape[0], dtype=np.uint64)
    for i in range(state.shape[0]):
        ix = min(max(int((state[i, 0] / lx + 0.5) * nx), 0), nx - 1)
        iy = min(max(int((state[i, 1] / ly + 0.5) * ny), 0), ny - 1)
        # the bits of ix and iy interleaved
        key[i] = (_spread_bits(np.uint64(ix)) << np.uint64(1)) | _spread_bits(np.uint64(iy))
    return np.argsort(key, kind="mergesort")


def _check_threads(threads: int) -> int:
    if isinstance(threads, bool) or int(threads) != threads or threads < 1:
        raise ValueError(f"threads must be a whole number >= 1, got {threads!r}")
    return int(threads)


def _law(cfg: RunConfig, lx: float) -> tuple[int, np.ndarray]:
    """The kernels' (law_id, params) of a run's restitution law."""
    b = cfg.box
    return law_parameters(
        b.law, b.vc_ratio, b.epsilon, b.amplitude, lx, b.v_elastic, b.contact_time
    )


class Simulation:
    """A running shearing-box simulation (see module docstring).

    Parameters
    ----------
    cfg : RunConfig
    state, radius, mass : ndarrays, optional
        Initial state; default :func:`initial_state`.
    acceleration : callable, optional
        ``acceleration(t, state) -> (N, 3)`` external acceleration [r Omega^2],
        applied as kicks at frame boundaries.
    threads : int
        Threads of the frame restart's first predictions (numba's ``prange``, at most
        ``numba.get_num_threads()`` run at once).  The trajectories are the same bit for
        bit for any number; only the root-finder step count of the diagnostics differs.
    """

    #: initial neighbour-list capacity per particle (grown automatically)
    INITIAL_CAPACITY = 24

    def __init__(
        self,
        cfg: RunConfig,
        state: np.ndarray | None = None,
        radius: np.ndarray | None = None,
        mass: np.ndarray | None = None,
        acceleration: Acceleration | None = None,
        threads: int = 1,
    ) -> None:
        self.threads = _check_threads(threads)
        self.cfg = cfg
        if state is None:
            state, radius, mass = initial_state(cfg)
        self.state = np.ascontiguousarray(state, dtype=np.float64)
        self.radius = np.ascontiguousarray(radius, dtype=np.float64)
        self.mass = np.ascontiguousarray(mass, dtype=np.float64)
        self.lx, self.ly = cfg.box.box_size
        self.tau = float(np.sum(math.pi * self.radius**2) / (self.lx * self.ly))
        self.law_id, self.law_params = _law(cfg, self.lx)
        self.acceleration = acceleration
        self.frame = 0  # frames done
        self.offset = 0.0  # shear offset at the current time, in [0, Ly)
        self.diag = np.zeros(N_DIAG)
        self.loc: list[np.ndarray] = []  # per finished interval, (n_zones, N_LOC)
        self.coll: list[np.ndarray] = []  # per finished interval, (n_zones, N_COLL)
        self.samples: list[int] = []  # frame-end samples per finished interval
        self.interval_wall: list[float] = []  # wall seconds spent on each interval
        # the energy budget (ringsim.energy): random energy at each interval end, and the
        # work of the external kicks on the random motions, in all and at each interval end
        self.energy: list[float] = []
        self.kick_work = 0.0
        self.kick_work_at: list[float] = []
        self._loc = np.zeros((cfg.n_zones, N_LOC))
        self._coll = np.zeros((cfg.n_zones, N_COLL))
        self._samples = 0
        self._capacity = self.INITIAL_CAPACITY
        self._alloc_lists()
        self.wall_time = 0.0
        self.ids = np.arange(self.state.shape[0])  # particle identities, permuted with them
        # time of each particle's last impact relative to now (contact-time model)
        self.last_impact = np.full(self.state.shape[0], -np.inf)
        wrap_state(self.state, self.lx, self.ly, self.offset)
        self._sort_spatially()

    def _alloc_lists(self) -> None:
        n = self.state.shape[0]
        # compact types keep the lists in cache at large N (ids < 2^31, images -1..1)
        self._nb = np.empty((n, self._capacity), dtype=np.int32)
        self._nbimg = np.empty((n, self._capacity), dtype=np.int8)
        self._nbcount = np.zeros(n, dtype=np.int64)
        # per-frame work arrays, reused by every frame (no allocation per frame)
        self._work = frame_work(n, self._capacity, self.threads)
        self._backup = frame_backup(n, self.cfg.n_zones)

    #: cell side [r] of the spatial ordering of particles in memory
    SORT_CELL = 2.0

    def _sort_spatially(self) -> None:
        """Reorder particles along a Morton (Z-order) curve over radial-azimuthal cells.

        Pure bookkeeping (``ids`` keeps the identities): particles close in space sit
        close in memory at every scale, so an event, which touches a particle and its
        neighbours, touches few cache lines; that is what keeps the cost per particle
        flat in N.  Called at every interval end.
        """
        order = _morton_order(self.state, self.lx, self.ly, self.SORT_CELL)
        self.state = np.ascontiguousarray(self.state[order])
        self.radius = np.ascontiguousarray(self.radius[order])
        self.mass = np.ascontiguousarray(self.mass[order])
        self.last_impact = np.ascontiguousarray(self.last_impact[order])
        self.ids = self.ids[order]

    def state_by_id(self) -> np.ndarray:
        """State (N, 6) in the original particle order."""
        out = np.empty_like(self.state)
        out[self.ids] = self.state
        return out

    @property
    def time(self) -> float:
        """Simulated time [1/Omega]."""
        return self.frame * self.cfg.frame_length

    @property
    def orbits(self) -> float:
        return self.time / TWO_PI

    @property
    def n_intervals(self) -> int:
        return len(self.loc)

    def _kick(self, dt: float) -> None:
        if self.acceleration is not None:
            acc = self.acceleration(self.time, self.state)
            dv = dt * np.asarray(acc, dtype=np.float64)
            per_particle = np.ascontiguousarray(np.broadcast_to(dv, (self.state.shape[0], 3)))
            self.kick_work += kick_energy_change(self.state, per_particle, self.mass)
            self.state[:, 3:] += dv

    def _drift(self, h: float, depth: int = 0) -> None:
        """Event-driven drift over ``h``, split into halves where particles are too fast.

        On return the state is wrapped into the box and the shear offset advanced.
        """
        while True:
            saved = (
                self.state.copy(),
                self._coll.copy(),
                self.diag.copy(),
                self.last_impact.copy(),
            )
            status = advance_frame(
                self.state,
                self.radius,
                self.mass,
                Box(self.lx, self.ly, self.offset, self.cfg.box.omegaz),
                h,
                self.law_id,
                self.law_params,
                self.last_impact,
                Lists(self._nb, self._nbimg, self._nbcount),
                self._coll,
                self.diag,
                self._work,
            )
            if status == STATUS_OK:
                self.offset = advance_offset(self.offset, self.lx, self.ly, h)
                wrap_state(self.state, self.lx, self.ly, self.offset)
                return
            self.state, self._coll, self.diag, self.last_impact = saved
            if status == STATUS_FRAME_TOO_LONG:
                if depth >= 20:
                    raise FloatingPointError(
                        f"particles too fast for the box at t = {self.orbits:.4f} orbits"
                    )
                self.diag[DIAG_SPLITS] += 1.0
                self._drift(0.5 * h, depth + 1)
                self._drift(0.5 * h, depth + 1)
                return
            # neighbour lists too short: redo with twice the capacity
            self._capacity *= 2
            self._alloc_lists()

    def step_frame(self) -> None:
        """Advance by one frame (kick - event-driven drift - kick), then sample."""
        h = self.cfg.frame_length
        self._kick(0.5 * h)
        self._drift(h)
        self.frame += 1
        self._kick(0.5 * h)
        if not np.all(np.isfinite(self.state)):
            self._raise_non_finite()
        sample_local(self.state, self.radius, self.mass, self.lx, self._loc)
        self._samples += 1
        self._close_interval_if_due()

    def _raise_non_finite(self) -> None:
        raise FloatingPointError(
            f"non-finite particle state at t = {self.orbits:.4f} orbits; run stopped"
        )

    def _close_interval_if_due(self) -> None:
        if self.frame % self.cfg.frames_per_interval == 0:
            self.loc.append(self._loc)
            self.coll.append(self._coll)
            self.samples.append(self._samples)
            self.energy.append(random_energy(self.state, self.mass, self.cfg.box.omegaz))
            self.kick_work_at.append(self.kick_work)
            self._loc = np.zeros_like(self._loc)
            self._coll = np.zeros_like(self._coll)
            self._samples = 0
            self._sort_spatially()

    def _free_frames(self, n_frames: int) -> None:
        """``n_frames`` frames without external forces (not past an interval end).

        The same frames as ``n_frames`` calls of :meth:`step_frame` (bit for bit), in one
        kernel call (:func:`ringsim.kernels.frame.run_frames`); a frame that needs
        splitting or longer lists is redone here through :meth:`_drift`.
        """
        h = self.cfg.frame_length
        while n_frames > 0:
            status, done, self.offset = run_frames(
                n_frames, self.state, self.radius, self.mass,
                Box(self.lx, self.ly, self.offset, self.cfg.box.omegaz), h, self.law_id,
                self.law_params, self.last_impact, Lists(self._nb, self._nbimg, self._nbcount),
                Sums(self._coll, self._loc, self.diag), self._work, self._backup,
            )  # fmt: skip
            self.frame += done
            self._samples += done
            n_frames -= done
            if status == STATUS_NON_FINITE:
                self._raise_non_finite()
            if status != STATUS_OK:
                # the careful path for this one frame: halves, or longer lists
                self._drift(h)
                self.frame += 1
                if not np.all(np.isfinite(self.state)):
                    self._raise_non_finite()
                sample_local(self.state, self.radius, self.mass, self.lx, self._loc)
                self._samples += 1
                n_frames -= 1
        self._close_interval_if_due()

    def run_intervals(
        self,
        n_intervals: int,
        progress: Callable[[Simulation], None] | None = None,
        checkpoint: Callable[[Simulation], None] | None = None,
    ) -> None:
        """Advance by ``n_intervals`` collection intervals.

        ``progress`` and ``checkpoint`` are called after every interval; they decide
        themselves how often to act.
        """
        fpi = self.cfg.frames_per_interval
        for _ in range(n_intervals):
            t0 = time.perf_counter()
            if self.acceleration is None:
                remaining = fpi
                while remaining > 0:
                    chunk = min(remaining, fpi - self.frame % fpi)
                    self._free_frames(chunk)
                    remaining -= chunk
            else:
                for _ in range(fpi):
                    self.step_frame()
            spent = time.perf_counter() - t0
            self.wall_time += spent
            self.interval_wall.append(spent)
            if progress is not None:
                progress(self)
            if checkpoint is not None:
                checkpoint(self)

    def perturb_velocities(self, func: Callable[[np.ndarray], np.ndarray]) -> None:
        """Replace velocities by ``func(state) -> (N, 3)`` at the current frame boundary."""
        self.state[:, 3:] = func(self.state.copy())

    # ---- diagnostics -------------------------------------------------------------
    @property
    def n_impacts(self) -> int:
        return int(self.diag[DIAG_IMPACTS])

    @property
    def max_overlap_depth(self) -> float:
        return float(max(self.diag[DIAG_MAX_OVERLAP], self.diag[DIAG_MAX_IMPACT_DEPTH]))

    def diagnostics(self) -> dict[str, float]:
        return {k: float(v) for k, v in zip(DIAG_NAMES, self.diag, strict=True)}

    # ---- checkpointing -----------------------------------------------------------
    def snapshot(self) -> dict[str, np.ndarray]:
        """Everything needed to resume exactly (arrays only)."""
        n_z = self.cfg.n_zones
        return {
            "state": self.state,
            "radius": self.radius,
            "mass": self.mass,
            "frame": np.array(self.frame),
            "offset": np.array(self.offset),
            "diag": self.diag,
            "loc": np.array(self.loc).reshape(-1, n_z, N_LOC),
            "coll": np.array(self.coll).reshape(-1, n_z, N_COLL),
            "samples": np.array(self.samples, dtype=np.int64),
            "cur_loc": self._loc,
            "cur_coll": self._coll,
            "cur_samples": np.array(self._samples),
            "capacity": np.array(self._capacity),
            "wall_time": np.array(self.wall_time),
            "interval_wall": np.array(self.interval_wall),
            "ids": self.ids,
            "last_impact": self.last_impact,
            "energy": np.array(self.energy, dtype=np.float64),
            "kick_work": np.array(self.kick_work),
            "kick_work_at": np.array(self.kick_work_at, dtype=np.float64),
        }

    @classmethod
    def from_snapshot(
        cls,
        cfg: RunConfig,
        snap: dict[str, np.ndarray],
        acceleration: Acceleration | None = None,
        threads: int = 1,
    ) -> Simulation:
        """The simulation of :meth:`snapshot`, continuing exactly (``threads`` as in
        :class:`Simulation`; it does not change the trajectory)."""
        sim = cls.__new__(cls)
        sim.threads = _check_threads(threads)
        sim.cfg = cfg
        sim.state = np.array(snap["state"], dtype=np.float64)
        sim.radius = np.array(snap["radius"], dtype=np.float64)
        sim.mass = np.array(snap["mass"], dtype=np.float64)
        sim.lx, sim.ly = cfg.box.box_size
        sim.tau = float(np.sum(math.pi * sim.radius**2) / (sim.lx * sim.ly))
        sim.law_id, sim.law_params = _law(cfg, sim.lx)
        sim.acceleration = acceleration
        sim.frame = int(snap["frame"])
        sim.offset = float(snap["offset"])
        sim.diag = np.zeros(N_DIAG)
        old_diag = np.asarray(snap["diag"], dtype=np.float64)  # older snapshots have fewer
        sim.diag[: old_diag.size] = old_diag
        sim.loc = [np.array(a) for a in snap["loc"]]
        sim.coll = [np.array(a) for a in snap["coll"]]
        sim.samples = [int(k) for k in snap["samples"]]
        sim._loc = np.array(snap["cur_loc"])
        sim._coll = np.array(snap["cur_coll"])
        sim._samples = int(snap["cur_samples"])
        sim._capacity = int(snap["capacity"])
        sim._alloc_lists()
        sim.wall_time = float(snap["wall_time"])
        sim.interval_wall = [float(w) for w in snap["interval_wall"]]
        sim.ids = np.array(snap["ids"], dtype=np.int64)
        n = sim.state.shape[0]
        # snapshots written before the contact-time model: no impact is recent
        last = snap["last_impact"] if "last_impact" in snap else np.full(n, -np.inf)
        sim.last_impact = np.array(last, dtype=np.float64)
        # snapshots written before the energy budget: its earlier entries are unknown, and
        # the kick work counts from here (budgets over later intervals are still exact)
        missing = np.full(len(sim.loc), np.nan)
        sim.energy = [float(e) for e in snap.get("energy", missing)]
        sim.kick_work = float(snap.get("kick_work", 0.0))
        sim.kick_work_at = [float(k) for k in snap.get("kick_work_at", missing)]
        return sim


def print_progress_every(seconds: float = 10.0, stream=sys.stderr) -> Callable[[Simulation], None]:
    """A progress callback printing orbit, impacts and speed at most every ``seconds``."""
    last = [time.perf_counter()]

    def report(sim: Simulation) -> None:
        now = time.perf_counter()
        if now - last[0] >= seconds:
            last[0] = now
            rate = sim.n_impacts / max(sim.wall_time, 1e-9)
            print(
                f"[ringsim] t = {sim.orbits:8.2f} orbits  impacts = {sim.n_impacts:,}  "
                f"({rate:,.0f}/s)  overlaps = {int(sim.diag[DIAG_OVERLAP_PAIRS])}",
                file=stream,
                flush=True,
            )

    return report
