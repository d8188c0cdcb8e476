"""Long-range (mesh) part of the Gaussian split on the sheared, z-isolated grid.

Deposit (:mod:`ringsim.gravity.assign`), one real 2-D FFT per z plane (pyfftw plans
built once per solver), the per-mode Green's matrices (:mod:`ringsim.gravity.green`),
three inverse FFTs and the interpolation back with the same weights.  The grid is
exactly periodic in (xi, eta) = (x, y + s x) with s = D*/L_x and D* the shear offset
reduced to [-L_y/2, L_y/2); no integer-cell shift is involved.

The z planes are placed on each call from the particles' vertical extent: their
spacing is the smallest value of the ladder dz_k = DZ_UNIT * 2^(k/8) that covers the
layer (so tables of P and D are reused between calls), and they are centred on the
layer.  With ``dz_max`` set, a thick layer gets more planes instead of a coarser
spacing.
"""

from __future__ import annotations

import math

import numpy as np
import pyfftw

from ringsim.gravity.assign import deposit, interpolate, z_margin
from ringsim.gravity.ewald import reduce_offset
from ringsim.gravity.green import N_TABLE, apply_green, build_table

#: plane-spacing ladder: dz = DZ_UNIT * 2**(k / DZ_STEPS) [m]
DZ_UNIT = 1.0
DZ_STEPS = 8


class MeshGravity:
    """Mesh (long-range) accelerations of the Gaussian split with scale ``rs``.

    Parameters
    ----------
    lx, ly : float
        Box sides [m].
    grid : (int, int, int)
        (n_x, n_y, n_z); n_x and n_y even, n_z >= 2 (>= 4 for the cubic z weights).
    rs : float
        Split scale r_s [m].
    g : float
        Gravitational constant [m^3 kg^-1 s^-2].
    order : int
        In-plane assignment: 2 (CIC) or 3 (TSC).
    zorder : int
        z weights: 2 (linear) or 4 (cubic Lagrange).
    deconvolve : bool
        Divide by the squared in-plane assignment window.
    threads : int
        FFTW threads.
    planner : str
        FFTW planner effort.  The default "FFTW_ESTIMATE" is deterministic;
        "FFTW_MEASURE" is ~30 % faster per transform but may pick different
        algorithms in different runs (results then differ at round-off).
    dz_max : float, optional
        Largest plane spacing [m]: a layer thicker than dz_max (n_z - 3) gets more
        planes (an even count, at most ``max_planes``; FFTW plans are built once per
        count).  None keeps n_z planes whatever the thickness.
    max_planes : int
        Cap on the adaptive plane count.
    """

    def __init__(
        self,
        lx: float,
        ly: float,
        grid: tuple[int, int, int],
        rs: float,
        g: float,
        order: int = 3,
        zorder: int = 4,
        deconvolve: bool = True,
        threads: int = 1,
        planner: str = "FFTW_ESTIMATE",
        dz_max: float | None = None,
        max_planes: int = 48,
    ) -> None:
        nx, ny, nz = (int(v) for v in grid)
        if nx < 4 or ny < 4 or nx % 2 or ny % 2:
            raise ValueError(f"grid: n_x and n_y must be even and >= 4, got {nx}x{ny}")
        if order not in (2, 3):
            raise ValueError(f"order must be 2 (CIC) or 3 (TSC), got {order}")
        if zorder not in (2, 4):
            raise ValueError(f"zorder must be 2 (linear) or 4 (cubic), got {zorder}")
        lo, hi = z_margin(zorder)
        if nz < lo + hi + 2:
            raise ValueError(f"grid: n_z must be >= {lo + hi + 2} for zorder {zorder}, got {nz}")
        if rs <= 0.0:
            raise ValueError(f"rs must be positive, got {rs}")
        self.lx, self.ly = float(lx), float(ly)
        self.grid = (nx, ny, nz)
        self.rs = float(rs)
        self.g = float(g)
        self.order = order
        self.zorder = zorder
        self.deconvolve = bool(deconvolve)
        if dz_max is not None and not dz_max > 0:
            raise ValueError(f"dz_max must be positive, got {dz_max}")
        self.dz_max = None if dz_max is None else float(dz_max)
        self.max_planes = int(max_planes)
        self._threads = int(threads)
        self._planner = planner
        self._buffers: dict[int, tuple] = {}
        self._tables: dict[tuple[int, int], tuple[np.ndarray, np.ndarray, float]] = {}
        self._use(nz)

    def _use(self, nz: int) -> None:
        """Make the arrays and FFTW plans for ``nz`` planes current (built once each)."""
        buf = self._buffers.get(nz)
        if buf is None:
            nx, ny = self.grid[0], self.grid[1]
            nyh = ny // 2 + 1
            rho = pyfftw.empty_aligned((nz, nx, ny), dtype="float64")
            rhohat = pyfftw.empty_aligned((nz, nx, nyh), dtype="complex128")
            fhat = pyfftw.empty_aligned((3, nz, nx, nyh), dtype="complex128")
            field = pyfftw.empty_aligned((3, nz, nx, ny), dtype="float64")
            forward = pyfftw.FFTW(
                rho, rhohat, axes=(1, 2), flags=(self._planner,), threads=self._threads
            )
            backward = pyfftw.FFTW(
                fhat,
                field,
                axes=(2, 3),
                direction="FFTW_BACKWARD",
                flags=(self._planner, "FFTW_DESTROY_INPUT"),
                threads=self._threads,
            )
            buf = (rho, rhohat, fhat, field, forward, backward)
            self._buffers[nz] = buf
        self._rho, self._rhohat, self._fhat, self._field, self._forward, self._backward = buf

    def planes(self, z: np.ndarray) -> tuple[float, float, int, int]:
        """Plane origin z0 [m], spacing dz [m], ladder index and plane count for ``z``.

        The count is n_z of the grid or, with ``dz_max`` set, as many more as keep
        the spacing <= dz_max (up to ``max_planes``).
        """
        lo, hi = z_margin(self.zorder)
        zmin, zmax = float(np.min(z)), float(np.max(z))
        span = zmax - zmin
        nz = self.grid[2]
        if self.dz_max is not None and span > self.dz_max * (nz - lo - hi):
            nz = min(self.max_planes, lo + hi + int(math.ceil(span / self.dz_max)))
            nz += nz % 2  # even counts only: fewer plans
        usable = nz - lo - hi  # plane intervals the layer may span
        need = max(span / usable * (1.0 + 1e-9), self.rs / 4.0)
        k = math.ceil(DZ_STEPS * math.log2(need / DZ_UNIT))
        dz = DZ_UNIT * 2.0 ** (k / DZ_STEPS)
        z0 = 0.5 * (zmin + zmax) - 0.5 * (nz - 1) * dz
        return z0, dz, k, nz

    def _table(self, k: int, dz: float, nz: int) -> tuple[np.ndarray, np.ndarray, float]:
        tab = self._tables.get((nz, k))
        if tab is None:
            if len(self._tables) > 16:
                self._tables.clear()
            tab = build_table(nz, dz, self.rs, N_TABLE)
            self._tables[(nz, k)] = tab
        return tab

    def accelerations(self, pos: np.ndarray, mass: np.ndarray, offset: float) -> np.ndarray:
        """Long-range accelerations (N, 3) [m s^-2] at shear offset ``offset`` [m].

        ``pos`` (N, 3) [m] must have x in [-L_x/2, L_x/2); ``mass`` (N,) [kg].
        """
        s = reduce_offset(offset, self.ly) / self.lx
        z0, dz, k, nz = self.planes(pos[:, 2])
        self._use(nz)
        ptab, dtab, h = self._table(k, dz, nz)
        deposit(pos, mass, self.lx, self.ly, s, z0, dz, self.order, self.zorder, self._rho)
        self._forward()
        apply_green(
            self._rhohat,
            self.lx,
            self.ly,
            s,
            self.rs,
            self.g,
            ptab,
            dtab,
            h,
            self.order,
            self.deconvolve,
            self._fhat,
        )
        self._backward()
        out = np.empty((pos.shape[0], 3))
        interpolate(pos, self.lx, self.ly, s, z0, dz, self.order, self.zorder, self._field, out)
        return out
