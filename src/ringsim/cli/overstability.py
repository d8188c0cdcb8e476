"""``ringsim overstability``: a seeded large-box run
(:func:`ringsim.experiments.overstability.run_overstability_full`)."""

from __future__ import annotations

import argparse

import numpy as np

from ringsim.cli.simulation import (
    add_simulation_parser,
    nonneg_float,
    publish_and_report,
    runner_options,
)
from ringsim.experiments.overstability import (
    DEFAULT_KMAX,
    DEFAULT_LX,
    DEFAULT_LY,
    DEFAULT_SEED_AMPLITUDE_M_S,
    R_OMEGA_M_PER_S,
    run_overstability_full,
)


def register(sub) -> None:
    p = add_simulation_parser(
        sub,
        "overstability",
        help="large-box seeded run: radial profiles and A_k(t) for overstability (docs §6.1)",
        description=(
            "Relax a long radial box for --relax orbits, add the seed dv_x = sum_k A "
            "cos(2 pi k x/Lx - theta_k) (k = 1..kmax, random theta_k), then record per "
            "0.05 orbit the zone profiles of tau, H, v_x, v_y + 1.5x, the box rms v_x and "
            "the Fourier amplitudes A_k of the v_x profile. N follows from --tau, --lx and "
            "--ly (N = round(tau Lx Ly / pi)); an explicit --n must give --tau within 1 percent."
        ),
    )
    p.set_defaults(n=None, relax=5.0, orbits=20.0, func=_main)
    g = p.add_argument_group("overstability")
    g.add_argument("--lx", type=float, default=DEFAULT_LX, help="radial box size [r]")
    g.add_argument("--ly", type=float, default=DEFAULT_LY, help="azimuthal box size [r]")
    g.add_argument(
        "--seed-amplitude",
        type=nonneg_float,
        default=DEFAULT_SEED_AMPLITUDE_M_S / R_OMEGA_M_PER_S,
        help="amplitude A_k of every seed mode [r Omega] (default: the paper's 2e-4 m/s, "
        "i.e. 1.0283 r Omega for r = 1 m and Omega = 1.945e-4 /s)",
    )
    g.add_argument("--kmax", type=int, default=DEFAULT_KMAX, help="highest seeded/recorded k")
    g.add_argument(
        "--zones",
        type=int,
        default=None,
        help="radial zones (default round(Lx/4)); must be >= 2 kmax",
    )
    g.add_argument(
        "--raw",
        choices=["auto", "yes", "no"],
        default="auto",
        help="keep the raw interval/zone sums (auto: if under 64 MiB)",
    )
    g.add_argument(
        "--snapshots",
        type=float,
        default=None,
        metavar="EVERY_ORBITS",
        help="store x, y, v_x of every particle every EVERY_ORBITS orbits after the seed "
        "(float32; e.g. for an animation; default: none)",
    )


def _main(args: argparse.Namespace) -> int:
    keep = {"auto": None, "yes": True, "no": False}[args.raw]
    ds, runner = run_overstability_full(
        omegaz=args.omegaz,
        tau=args.tau,
        lx=args.lx,
        ly=args.ly,
        orbits=args.orbits,
        relax=args.relax,
        seed=args.seed,
        seed_amplitude=args.seed_amplitude,
        kmax=args.kmax,
        zones=args.zones,
        n=args.n,
        law=args.law,
        vc_ratio=args.vc_ratio,
        epsilon=args.epsilon,
        frames_per_orbit=args.frames_per_orbit,
        keep_raw=keep,
        snapshot_every=args.snapshots,
        **runner_options(args),
    )
    after = ds["t"].values > 0
    rms = ds["rms_vx"].values[after]
    amp = ds["amp_k"].values[after]
    summary = (
        f"N = {int(ds['n'])}, tau = {float(ds['tau']):.4g}, "
        f"rms v_x {rms[0]:.3g} -> {rms[-1]:.3g} r Omega, dominant k at the end = "
        f"{int(np.argmax(amp[-1])) + 1}"
    )
    return publish_and_report(runner, ds, args.out, summary)
