"""The self-gravity solver: mesh + pairs (Gaussian split), variants and defaults.

``SelfGravity(lx, ly, ...)`` returns accelerations in SI units (m, kg, s).  Variants:

- ``"full"``: mesh (long range) + pairs within r_cut (short range): Newtonian gravity
  of the sheared-periodic, vertically isolated layer.
- ``"vertical"``: the same field with the planar components dropped (only F_z acts).
- ``"cut"``: plain Newton from the pairs closer than r_cut only, no mesh (the paper's
  "gravity limited to one lambda_cr"; r_cut defaults to lambda_cr there).

The engine works in units of the particle radius and 1/Omega:
:func:`engine_acceleration` wraps a solver into the engine's ``acceleration(t,
state)`` callback.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ringsim.gravity.ewald import ewald_accelerations, reduce_offset
from ringsim.gravity.mesh import MeshGravity
from ringsim.gravity.pairs import kernel_polynomial, pair_accelerations
from ringsim.gravity.params import G_SI, OMEGA_SATURN, lambda_cr
from ringsim.kernels.boundary import wrap_state

VARIANTS = ("full", "vertical", "cut")
METHODS = ("mesh", "ewald")

#: production defaults (README.md, "Self-gravity solver"): r_cut in lambda_cr,
#: r_s = r_cut / RCUT_OVER_RS, in-plane cells <= r_s / RS_OVER_CELL, n_z planes
DEFAULT_RCUT_OVER_LAMBDA = 0.25
RCUT_OVER_RS = 4.5
RS_OVER_CELL = 1.25
DEFAULT_NZ = 8
DEFAULT_ORDER = 3
DEFAULT_ZORDER = 4
#: largest plane spacing of the default (adaptive) planes, in r_s
DZ_MAX_OVER_RS = 0.75
#: refuse default grids larger than this (a tiny lambda_cr from tiny masses)
MAX_DEFAULT_CELLS = 1 << 23


def fft_size(n: float) -> int:
    """Smallest integer >= n of the form 2^a c, a >= 1, c in {1, 3, 5} (FFT friendly).

    Sizes with several odd factors (240 = 2^4 3 5, 90 = 2 3^2 5) plan worse under
    FFTW_ESTIMATE: 256 x 96 transforms faster than 240 x 90.
    """
    m = max(4, int(math.ceil(n)))
    while True:
        k = m
        a = 0
        while k % 2 == 0:
            k //= 2
            a += 1
        if a >= 1 and k in (1, 3, 5):
            return m
        m += 1


def parse_grid(text: str) -> tuple[int, int, int]:
    """'256x64x8' -> (256, 64, 8); raises ValueError naming the bad string."""
    parts = text.lower().split("x")
    try:
        vals = tuple(int(p) for p in parts)
    except ValueError:
        vals = ()
    if len(vals) != 3 or min(vals) <= 0:
        raise ValueError(f"--grid must look like NXxNYxNZ with positive integers, got {text!r}")
    return vals  # type: ignore[return-value]


@dataclass(frozen=True)
class Settings:
    """Resolved solver settings (lengths in m)."""

    grid: tuple[int, int, int]
    rs: float
    rcut: float
    order: int
    zorder: int
    dz_max: float | None = None

    def describe(self) -> str:
        nx, ny, nz = self.grid
        planes = "" if self.dz_max is None else f" (more planes if dz > {self.dz_max:.3g} m)"
        return (
            f"grid {nx}x{ny}x{nz}{planes}, r_s = {self.rs:.4g} m, r_cut = {self.rcut:.4g} m, "
            f"{'TSC' if self.order == 3 else 'CIC'} in-plane, "
            f"{'cubic' if self.zorder == 4 else 'linear'} in z"
        )


def resolve_settings(
    lx: float,
    ly: float,
    sigma: float,
    omega: float = OMEGA_SATURN,
    g: float = G_SI,
    grid: tuple[int, int, int] | None = None,
    rcut: float | None = None,
    rs: float | None = None,
    order: int = DEFAULT_ORDER,
    zorder: int = DEFAULT_ZORDER,
    variant: str = "full",
) -> Settings:
    """Fill in the defaults that were not given.

    - Nothing given: r_cut = lambda_cr / 4 (lambda_cr from ``sigma``, ``omega``),
      r_s = r_cut / 4.5, and the smallest FFT-friendly grid with cells <= r_s / 1.25,
      n_z = 8 planes at least, more when the layer is thicker than 5 x 0.75 r_s.
    - ``grid`` only: r_s = 1.25 max(dx, dy), r_cut = 4.5 r_s; exactly n_z planes.
    - ``rcut`` given: r_s = r_cut / 4.5 (unless ``rs`` is given) and, without a grid,
      cells <= r_s / 1.25 with the adaptive planes.
    - variant "cut": r_cut defaults to lambda_cr and no mesh is used.
    """
    lam = lambda_cr(sigma, omega, g) if sigma > 0 else float("nan")
    if variant == "cut":
        if rcut is None:
            rcut = lam
        return Settings(grid or (0, 0, 0), float(rs or rcut), float(rcut), order, zorder)
    adaptive = grid is None
    if grid is not None and rcut is None and rs is None:
        rs = RS_OVER_CELL * max(lx / grid[0], ly / grid[1])
    if rcut is None:
        rcut = RCUT_OVER_RS * rs if rs is not None else DEFAULT_RCUT_OVER_LAMBDA * lam
    if rs is None:
        rs = rcut / RCUT_OVER_RS
    if not (math.isfinite(rcut) and rcut > 0 and math.isfinite(rs) and rs > 0):
        raise ValueError(
            f"rcut and rs must be positive (lambda_cr = {lam:.3g} m from sigma = {sigma:.3g}"
            f" kg/m^2), got rcut={rcut:.3g}, rs={rs:.3g}"
        )
    if grid is None:
        cell = rs / RS_OVER_CELL
        if lx * ly / cell**2 * DEFAULT_NZ > MAX_DEFAULT_CELLS:
            raise ValueError(
                f"grid: the default grid for r_s = {rs:.3g} m (lambda_cr = {lam:.3g} m) "
                f"would have more than {MAX_DEFAULT_CELLS} cells; give the grid or rcut"
            )
        grid = (fft_size(lx / cell), fft_size(ly / cell), DEFAULT_NZ)
    dz_max = DZ_MAX_OVER_RS * rs if adaptive else None
    return Settings(tuple(int(v) for v in grid), float(rs), float(rcut), order, zorder, dz_max)


class SelfGravity:
    """Self-gravity of the sheared-periodic ring patch (accelerations in SI units).

    Parameters
    ----------
    lx, ly : float
        Box sides [m] (box centred on the origin).
    grid : (n_x, n_y, n_z)
        Mesh size (ignored by the "cut" variant).
    rs : float
        Split scale [m].
    rcut : float
        Pair cutoff [m], < min(L_x, L_y) / 2.
    g : float
        Gravitational constant [m^3 kg^-1 s^-2].
    variant : {"full", "vertical", "cut"}
    order, zorder : int
        Mesh assignment orders (:class:`ringsim.gravity.mesh.MeshGravity`).
    deconvolve : bool
        In-plane window deconvolution.
    threads : int
        Threads of the FFTs and of the pair sum (:func:`ringsim.gravity.pairs.
        pair_accelerations`; more than one changes the pair sum's round-off,
        not its value).
    planner : str
        FFTW planner effort (:class:`ringsim.gravity.mesh.MeshGravity`).
    dz_max : float, optional
        Largest z-plane spacing [m] before planes are added (None: exactly n_z).
    """

    def __init__(
        self,
        lx: float,
        ly: float,
        grid: tuple[int, int, int],
        rs: float,
        rcut: float,
        g: float = G_SI,
        variant: str = "full",
        order: int = DEFAULT_ORDER,
        zorder: int = DEFAULT_ZORDER,
        deconvolve: bool = True,
        threads: int = 1,
        planner: str = "FFTW_ESTIMATE",
        dz_max: float | None = None,
    ) -> None:
        if variant not in VARIANTS:
            raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
        if not (lx > 0 and ly > 0):
            raise ValueError(f"box sides must be positive, got lx={lx}, ly={ly}")
        if not (0 < rcut <= 0.5 * min(lx, ly)):
            # up to half the box every pair within rcut has exactly one image there
            # (pairs at exactly rcut are excluded)
            half = 0.5 * min(lx, ly)
            raise ValueError(f"rcut must be in (0, min(lx, ly)/2 = {half:g}], got {rcut:g}")
        self.lx, self.ly = float(lx), float(ly)
        self.rs = float(rs)
        self.rcut = float(rcut)
        self.g = float(g)
        self.variant = variant
        self.mesh = (
            None
            if variant == "cut"
            else MeshGravity(
                lx, ly, grid, rs, g, order, zorder, deconvolve, threads, planner, dz_max
            )
        )
        self._poly = kernel_polynomial(self.rcut, self.rs, variant == "cut")
        self.threads = max(1, int(threads))
        self.last_pairs = 0

    @classmethod
    def from_settings(cls, lx: float, ly: float, settings: Settings, **kw) -> SelfGravity:
        return cls(
            lx,
            ly,
            settings.grid,
            settings.rs,
            settings.rcut,
            order=settings.order,
            zorder=settings.zorder,
            dz_max=settings.dz_max,
            **kw,
        )

    def in_box(self, pos: np.ndarray, offset: float) -> np.ndarray:
        """Copy of ``pos`` (N, 3) wrapped into the box with the boundary module's images.

        x may be up to one box length outside [-L_x/2, L_x/2) (the engine never
        leaves it by more); y may be anywhere.
        """
        state = np.zeros((pos.shape[0], 6))
        state[:, :3] = pos
        if not np.all((state[:, 0] >= -1.5 * self.lx) & (state[:, 0] < 1.5 * self.lx)):
            raise ValueError(
                f"positions: x must lie within one box of [-lx/2, lx/2) = +-{0.5 * self.lx:g}"
            )
        wrap_state(state, self.lx, self.ly, reduce_offset(offset, self.ly) % self.ly)
        return np.ascontiguousarray(state[:, :3])

    def mesh_accelerations(self, pos: np.ndarray, mass: np.ndarray, offset: float) -> np.ndarray:
        """Long-range part (N, 3) [m s^-2]; ``pos`` inside the box."""
        if self.mesh is None:
            return np.zeros((pos.shape[0], 3))
        return self.mesh.accelerations(pos, mass, offset)

    def pair_accelerations(self, pos: np.ndarray, mass: np.ndarray, offset: float) -> np.ndarray:
        """Short-range part (N, 3) [m s^-2]; ``pos`` inside the box."""
        out = np.zeros((pos.shape[0], 3))
        off = reduce_offset(offset, self.ly) % self.ly
        self.last_pairs = pair_accelerations(
            pos, mass, self.lx, self.ly, off, self.rcut, self.g, self._poly, out, self.threads
        )
        return out

    def accelerations(self, pos: np.ndarray, mass: np.ndarray, offset: float) -> np.ndarray:
        """Accelerations (N, 3) [m s^-2] of particles at ``pos`` (N, 3) [m], masses [kg].

        ``offset`` is the shear offset D [m] (images at (x + n L_x, y - n D + m L_y, z)).
        Positions outside the box are first mapped to their image inside it.
        """
        pos = self.in_box(np.asarray(pos, dtype=np.float64), offset)
        mass = np.ascontiguousarray(mass, dtype=np.float64)
        acc = self.pair_accelerations(pos, mass, offset)
        if self.mesh is not None:
            acc += self.mesh.accelerations(pos, mass, offset)
        if self.variant == "vertical":
            acc[:, :2] = 0.0
        return acc


def exact_accelerations(
    pos: np.ndarray,
    mass: np.ndarray,
    lx: float,
    ly: float,
    offset: float,
    g: float = G_SI,
    variant: str = "full",
) -> np.ndarray:
    """Slab-Ewald reference for the "full" and "vertical" variants (N, 3) [m s^-2]."""
    if variant == "cut":
        raise ValueError("the ewald method has no 'cut' variant (use --method mesh)")
    acc = ewald_accelerations(pos, mass, lx, ly, offset, g)
    if variant == "vertical":
        acc[:, :2] = 0.0
    return acc


def engine_acceleration(
    solver: SelfGravity, sim, length_m: float, density: float, omega: float = OMEGA_SATURN
) -> Callable[[float, np.ndarray], np.ndarray]:
    """The engine's ``acceleration(t, state)`` callback for a :class:`SelfGravity`.

    The engine measures lengths in the particle radius unit (``length_m`` metres),
    time in 1/Omega, and masses in units of an r = 1 sphere (its ``mass`` array,
    read from ``sim`` at every call because the engine reorders particles; so is its
    shear offset ``sim.offset`` [r], when present).  The solver must have been built
    for the box in metres, L * length_m.  Attach it with ``sim.acceleration = ...``.

    Returns
    -------
    callable
        ``acc(t, state) -> (N, 3)`` in units of r Omega^2.
    """
    unit_mass = 4.0 / 3.0 * math.pi * density * length_m**3
    lx, ly = solver.lx / length_m, solver.ly / length_m
    acc_unit = length_m * omega * omega

    def acceleration(t: float, state: np.ndarray) -> np.ndarray:
        # the engine's own shear offset when it has one (no round-off drift), else
        # 1.5 Omega L_x t
        offset = getattr(sim, "offset", None)
        if offset is None:
            offset = (1.5 * lx * t) % ly
        acc = solver.accelerations(state[:, :3] * length_m, sim.mass * unit_mass, offset * length_m)
        return acc / acc_unit

    return acceleration
