"""``ringsim forces``: accelerations of a particle set in the sheared box (SI units).

Reads a CSV with columns x, y, z, m (metres, kg; box centred on 0), writes a CSV with
columns ax, ay, az (m s^-2, G = 6.674e-11) in the same row order.  Images of a particle
at (x, y, z) sit at (x + n L_x, y - n D + m L_y, z), D the shear offset.
``--method mesh`` is the production solver (defaults of
:func:`ringsim.gravity.solver.resolve_settings`, lambda_cr from the given masses);
``--method ewald`` is the exact slab-Ewald sum (slow; for checks).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from ringsim.gravity.params import G_SI, OMEGA_SATURN, lambda_cr
from ringsim.gravity.solver import (
    METHODS,
    VARIANTS,
    SelfGravity,
    exact_accelerations,
    parse_grid,
    resolve_settings,
)

COLUMNS = ("x", "y", "z", "m")


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``forces`` subcommand to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "forces",
        help="self-gravity accelerations of a particle set in the sheared box (SI units)",
        description=__doc__.split("\n\n")[0] + " " + " ".join(__doc__.split("\n\n")[1:]),
    )
    p.add_argument("positions", metavar="POSITIONS.csv", help="CSV with columns x,y,z,m [m, kg]")
    p.add_argument("--lx", type=float, required=True, help="radial box side L_x [m]")
    p.add_argument("--ly", type=float, required=True, help="azimuthal box side L_y [m]")
    p.add_argument(
        "--shear-offset",
        type=float,
        required=True,
        metavar="D",
        help="shear offset D [m] (any value; only D mod L_y matters)",
    )
    p.add_argument(
        "--grid", default=None, metavar="NXxNYxNZ", help="mesh size (default: from lambda_cr)"
    )
    p.add_argument("--rcut", type=float, default=None, help="pair cutoff [m] (default lambda_cr/4)")
    p.add_argument("--rs", type=float, default=None, help="split scale r_s [m] (default r_cut/4.5)")
    p.add_argument("--method", choices=METHODS, default="mesh", help="mesh (default) or ewald")
    p.add_argument("--variant", choices=VARIANTS, default="full", help="gravity variant")
    p.add_argument(
        "--omega",
        type=float,
        default=OMEGA_SATURN,
        help=f"orbital frequency [1/s] for lambda_cr (default {OMEGA_SATURN})",
    )
    p.add_argument(
        "--threads", type=int, default=1, help="threads of the FFTs and the pair sum (default 1)"
    )
    p.add_argument("--out", required=True, metavar="FORCES.csv", help="output CSV (atomic)")
    p.set_defaults(func=main)
    return p


#: the name the brief of issue 13 uses
add_parser = register


def read_positions(path: str) -> tuple[np.ndarray, np.ndarray]:
    """(pos (N, 3) [m], mass (N,) [kg]) from a CSV with a header naming x, y, z, m."""
    try:
        with open(path, newline="") as fh:
            rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    except OSError as exc:
        raise ValueError(f"POSITIONS.csv: cannot read {path}: {exc.strerror}") from None
    if not rows:
        raise ValueError(f"POSITIONS.csv: {path} is empty")
    header = [h.strip().lower() for h in rows[0]]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise ValueError(f"POSITIONS.csv: missing column(s) {', '.join(missing)} in {path}")
    idx = [header.index(c) for c in COLUMNS]
    try:
        data = np.array([[float(r[k]) for k in idx] for r in rows[1:]], dtype=np.float64)
    except (ValueError, IndexError):
        raise ValueError(f"POSITIONS.csv: non-numeric or short row in {path}") from None
    if data.shape[0] < 1:
        raise ValueError(f"POSITIONS.csv: no particles in {path}")
    if not np.all(np.isfinite(data)):
        raise ValueError(f"POSITIONS.csv: non-finite value in {path}")
    return data[:, :3].copy(), data[:, 3].copy()


def write_forces(path: str, acc: np.ndarray) -> None:
    """Write ax, ay, az atomically (temporary file + os.replace, mode 0644)."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write("ax,ay,az\n")
            for a in acc:
                fh.write(f"{a[0]:.17g},{a[1]:.17g},{a[2]:.17g}\n")
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _validate(args: argparse.Namespace) -> None:
    for name in ("lx", "ly"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"--{name} must be a positive length, got {v:g}")
    if not math.isfinite(args.shear_offset):
        raise ValueError(f"--shear-offset must be finite, got {args.shear_offset}")
    if not (math.isfinite(args.omega) and args.omega > 0):
        raise ValueError(f"--omega must be positive, got {args.omega:g}")
    if args.threads < 1:
        raise ValueError(f"--threads must be >= 1, got {args.threads}")
    half = 0.5 * min(args.lx, args.ly)
    if args.rcut is not None and not (0 < args.rcut < half):
        raise ValueError(f"--rcut must be in (0, min(lx, ly)/2 = {half:g}), got {args.rcut:g}")
    if args.rs is not None and not (math.isfinite(args.rs) and args.rs > 0):
        raise ValueError(f"--rs must be positive, got {args.rs:g}")
    if args.grid is not None:
        nx, ny, nz = parse_grid(args.grid)
        if nx % 2 or ny % 2 or nx < 4 or ny < 4 or nz < 5:
            raise ValueError(f"--grid: NX and NY must be even and >= 4, NZ >= 5, got {args.grid!r}")
    if args.method == "ewald" and args.variant == "cut":
        raise ValueError("--variant cut has no ewald reference (use --method mesh)")


def main(args: argparse.Namespace) -> int:
    """Run ``ringsim forces``; returns the exit code (ValueError for bad input)."""
    _validate(args)
    if not os.path.isfile(args.positions):
        raise ValueError(f"POSITIONS.csv: no such file {args.positions}")
    pos, mass = read_positions(args.positions)
    if np.any(mass <= 0):
        raise ValueError("POSITIONS.csv: column m must be positive")
    if np.any(np.abs(pos[:, 0]) > 0.5 * args.lx * (1 + 1e-12)):
        raise ValueError(f"POSITIONS.csv: x outside the box [-lx/2, lx/2] = +-{0.5 * args.lx:g}")
    sigma = float(mass.sum() / (args.lx * args.ly))
    if args.method == "ewald":
        acc = exact_accelerations(
            pos, mass, args.lx, args.ly, args.shear_offset, G_SI, args.variant
        )
        what = "slab-Ewald sum"
    else:
        grid = parse_grid(args.grid) if args.grid else None
        st = resolve_settings(
            args.lx,
            args.ly,
            sigma,
            omega=args.omega,
            grid=grid,
            rcut=args.rcut,
            rs=args.rs,
            variant=args.variant,
        )
        half = 0.5 * min(args.lx, args.ly)
        if not st.rcut < half:
            raise ValueError(
                f"--rcut: the default r_cut {st.rcut:g} m is >= min(lx, ly)/2 = {half:g}; "
                "give --rcut"
            )
        solver = SelfGravity.from_settings(
            args.lx, args.ly, st, variant=args.variant, threads=args.threads
        )
        acc = solver.accelerations(pos, mass, args.shear_offset)
        what = st.describe() if args.variant != "cut" else f"Newton within {st.rcut:.4g} m"
    write_forces(args.out, acc)
    lam = lambda_cr(sigma, args.omega)
    print(
        f"ringsim forces: {pos.shape[0]} particles, sigma = {sigma:.4g} kg/m^2, "
        f"lambda_cr = {lam:.4g} m, {args.method} ({args.variant}: {what}) -> {args.out}",
        file=sys.stderr,
    )
    return 0
