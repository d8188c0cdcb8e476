"""Run configurations: frozen dataclasses validated on construction.

Every bad value raises ``ValueError`` with a message that names the parameter, the
value and the allowed range, before any simulation work starts.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields

import numpy as np

from ringsim.kernels.restitution import LAWS
from ringsim.sizes import power_law_radii

TWO_PI = 2.0 * math.pi

#: the smallest box side: the minimal-image convention and the 3x3 cell search need
#: a few contact distances per side
MIN_BOX_SIDE = 12.0


def _require(cond: bool, message: str) -> None:
    if not cond:
        raise ValueError(message)


@dataclass(frozen=True)
class BoxConfig:
    """The simulated system: particles, box, vertical frequency and impact law.

    Attributes
    ----------
    omegaz : float
        Vertical frequency Omega_z / Omega (>= 1; 3.6 mimics vertical self-gravity).
    tau : float
        Dynamical optical depth N pi r^2 / (Lx Ly) (> 0).
    n : int
        Number of particles.
    lx, ly : float or None
        Box size [r]; None means a square box with the requested tau (if only one
        is given the other follows from tau).
    law : str
        Restitution law name: ``bridges``, ``constant`` or ``bridges_x``.
    vc_ratio : float
        v_c / v_B of the Bridges law.
    epsilon : float
        eps_n of the constant law.
    amplitude : float
        A_eps of ``bridges_x`` (v_c(x) = v_c [1 + A_eps cos(2 pi x / Lx)]).
    v_elastic : float
        Normal impact speed [r Omega] below which the ``constant`` law is elastic
        (0: never; prevents inelastic collapse, see :mod:`ringsim.kernels.restitution`).
    contact_time : float
        t_c [1/Omega] of the contact-time (TC) model, for any law: an impact is
        elastic when either partner had another impact less than t_c before (0: off;
        see :mod:`ringsim.kernels.restitution`).
    r_min, r_max, size_exponent : float
        Particle radii [length unit]: identical particles (r_min = r_max = 1, the
        default, which makes r the length unit) or a power law n(r) ∝ r^-q on
        [r_min, r_max] (:mod:`ringsim.sizes`; then tau = sum(pi r_i^2) / (Lx Ly)).
    """

    omegaz: float = 3.6
    tau: float = 1.0
    n: int = 1000
    lx: float | None = None
    ly: float | None = None
    law: str = "bridges"
    vc_ratio: float = 1.0
    epsilon: float = 0.5
    amplitude: float = 0.0
    v_elastic: float = 0.0
    contact_time: float = 0.0
    r_min: float = 1.0
    r_max: float = 1.0
    size_exponent: float = 3.0

    def __post_init__(self) -> None:
        _require(
            isinstance(self.omegaz, (int, float)) and self.omegaz >= 1.0,
            f"omegaz (Omega_z/Omega) must be >= 1, got {self.omegaz}",
        )
        _require(
            isinstance(self.tau, (int, float)) and not math.isnan(self.tau) and self.tau > 0,
            f"tau must be > 0, got {self.tau}",
        )
        _require(math.isfinite(self.tau), f"tau must be a finite number, got {self.tau}")
        _require(
            isinstance(self.n, int) and self.n >= 2, f"n must be an integer >= 2, got {self.n}"
        )
        _require(self.law in LAWS, f"unknown law {self.law!r}; choose one of {sorted(LAWS)}")
        _require(self.vc_ratio > 0, f"vc_ratio must be > 0, got {self.vc_ratio}")
        _require(0.0 <= self.epsilon <= 1.0, f"epsilon must be in [0, 1], got {self.epsilon}")
        _require(0.0 <= self.amplitude < 1.0, f"amplitude must be in [0, 1), got {self.amplitude}")
        _require(self.v_elastic >= 0.0, f"v_elastic must be >= 0, got {self.v_elastic}")
        _require(
            math.isfinite(self.contact_time) and self.contact_time >= 0.0,
            f"contact_time must be finite and >= 0, got {self.contact_time}",
        )
        _require(
            0.0 < self.r_min <= self.r_max < math.inf,
            f"radii must satisfy 0 < r_min <= r_max < inf, got r_min={self.r_min}, "
            f"r_max={self.r_max}",
        )
        _require(
            math.isfinite(self.size_exponent),
            f"size_exponent must be finite, got {self.size_exponent}",
        )
        for name in ("lx", "ly"):
            value = getattr(self, name)
            _require(value is None or value > 0, f"{name} must be > 0, got {value}")
        lx, ly = self.box_size
        if self.identical:
            _require(
                min(lx, ly) >= MIN_BOX_SIDE * self.r_max,
                f"n = {self.n} is too small for tau = {self.tau}: the box would be "
                f"{lx:.3g} x {ly:.3g} r, and each side must be >= {MIN_BOX_SIDE:g} r "
                f"(needs n >= {math.ceil(self.tau * MIN_BOX_SIDE**2 / math.pi)} for a "
                "square box)",
            )
        else:
            _require(
                min(lx, ly) >= MIN_BOX_SIDE * self.r_max,
                f"the box {lx:.3g} x {ly:.3g} is too small for particles up to r_max = "
                f"{self.r_max:g}: each side must be >= {MIN_BOX_SIDE:g} r_max",
            )

    @property
    def identical(self) -> bool:
        """True for identical particles (r_min == r_max)."""
        return self.r_min == self.r_max

    def radii(self) -> np.ndarray:
        """Radii of the n particles, shape (n,) [length unit] (:mod:`ringsim.sizes`)."""
        return power_law_radii(self.n, self.r_min, self.r_max, self.size_exponent)

    @property
    def sum_square_radii(self) -> float:
        """sum_i r_i^2 (n for the default identical r = 1 particles)."""
        if self.identical:
            return self.n * self.r_min**2
        return float(np.sum(self.radii() ** 2))

    @property
    def box_size(self) -> tuple[float, float]:
        """(Lx, Ly) [r] for the requested n and tau."""
        area = math.pi * self.sum_square_radii / self.tau
        if self.lx is None and self.ly is None:
            side = math.sqrt(area)
            return side, side
        if self.lx is not None and self.ly is not None:
            return float(self.lx), float(self.ly)
        if self.lx is not None:
            return float(self.lx), area / self.lx
        return area / self.ly, float(self.ly)


@dataclass(frozen=True)
class RunConfig:
    """How a run is integrated and recorded.

    Attributes
    ----------
    box : BoxConfig
    seed : int
        Seed of ``numpy.random.default_rng`` for the initial state.
    frames_per_orbit : int
        Event-loop frames per orbital period (neighbour lists are rebuilt per frame).
        Must be a multiple of ``intervals_per_orbit``. Bookkeeping only (the results do
        not depend on it); the default 100 is the one default of the library functions
        and the commands' ``--frames-per-orbit``, and what every run so far used.
    intervals_per_orbit : int
        Collection intervals per orbit (the paper uses 20, i.e. 0.05 orbit).
    n_zones : int
        Radial zones of the zone-resolved sums (the paper uses 20).
    init_dispersion : float
        Gaussian velocity dispersion per component of the initial state [r Omega].
    init_filling : float
        Volume filling factor of the initial, vertically spread layer.
    """

    box: BoxConfig
    seed: int = 1
    frames_per_orbit: int = 100
    intervals_per_orbit: int = 20
    n_zones: int = 20
    init_dispersion: float = 2.0
    init_filling: float = 0.1

    def __post_init__(self) -> None:
        _require(
            isinstance(self.seed, int) and self.seed >= 0, f"seed must be >= 0, got {self.seed}"
        )
        _require(
            isinstance(self.intervals_per_orbit, int) and self.intervals_per_orbit >= 1,
            f"intervals_per_orbit must be an integer >= 1, got {self.intervals_per_orbit}",
        )
        _require(
            isinstance(self.frames_per_orbit, int)
            and self.frames_per_orbit >= 20
            and self.frames_per_orbit % self.intervals_per_orbit == 0,
            f"frames_per_orbit must be an integer >= 20 and a multiple of "
            f"intervals_per_orbit = {self.intervals_per_orbit}, got {self.frames_per_orbit}",
        )
        _require(
            isinstance(self.n_zones, int) and self.n_zones >= 1,
            f"n_zones must be an integer >= 1, got {self.n_zones}",
        )
        _require(
            self.init_dispersion > 0, f"init_dispersion must be > 0, got {self.init_dispersion}"
        )
        _require(
            0 < self.init_filling <= 0.3,
            f"init_filling must be in (0, 0.3], got {self.init_filling}",
        )

    @property
    def frame_length(self) -> float:
        """Frame length [1/Omega]."""
        return TWO_PI / self.frames_per_orbit

    @property
    def frames_per_interval(self) -> int:
        return self.frames_per_orbit // self.intervals_per_orbit

    def to_dict(self) -> dict:
        return asdict(self)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_dict(cls, data: dict) -> RunConfig:
        data = dict(data)
        box = BoxConfig(**data.pop("box"))
        known = {f.name for f in fields(cls)}
        unknown = set(data) - known
        _require(not unknown, f"unknown run configuration keys: {sorted(unknown)}")
        return cls(box=box, **data)
