"""``ringsim selfgravity``: a self-gravitating large-box run
(:func:`ringsim.experiments.selfgravity.run_selfgravity`)."""

from __future__ import annotations

import argparse

import numpy as np

from ringsim.cli.formatting import HelpFormatter
from ringsim.cli.simulation import (
    add_common_options,
    nonneg_float,
    positive_float,
    publish_and_report,
    runner_options,
    thread_count,
)
from ringsim.experiments.overstability import DEFAULT_KMAX, DEFAULT_SEED_AMPLITUDE_M_S
from ringsim.experiments.selfgravity import (
    PAPER_LX_LAMBDA,
    PAPER_LY_LAMBDA,
    PAPER_R_RHO,
    PAPER_TAU,
    patch_parameters,
    run_selfgravity,
)
from ringsim.gravity.solver import VARIANTS, parse_grid


def register(sub) -> None:
    p = sub.add_parser(
        "selfgravity",
        help="self-gravitating large-box run of the paper's Section 2 (docs §6.2)",
        description=(
            "Set up the paper's self-gravitating patch from rho, tau, r rho and the box in "
            "lambda_cr (N follows), relax with self-gravity, add the seed dv_x = sum_k A "
            "cos(2 pi k x/Lx - theta_k), and record the zone profiles, A_k(t), rms v_x, "
            "c_r and Q_T per 0.05 orbit and the final particle state."
        ),
        formatter_class=HelpFormatter,
    )
    add_common_options(p, omegaz=False, n=False)
    p.set_defaults(tau=PAPER_TAU, relax=5.0, orbits=50.0, func=_main)
    g = p.add_argument_group("self-gravity")
    g.add_argument("--rho", type=positive_float, default=225.0, help="internal density [kg m^-3]")
    g.add_argument(
        "--r-rho", type=positive_float, default=PAPER_R_RHO, help="r rho [kg m^-2] (sets r)"
    )
    g.add_argument(
        "--lx-lambda", type=positive_float, default=PAPER_LX_LAMBDA, help="L_x [lambda_cr]"
    )
    g.add_argument(
        "--ly-lambda", type=positive_float, default=PAPER_LY_LAMBDA, help="L_y [lambda_cr]"
    )
    g.add_argument("--gravity", choices=VARIANTS, default="full", help="self-gravity variant")
    g.add_argument(
        "--grid", default=None, help="mesh NXxNYxNZ (default: meets the force-accuracy contract)"
    )
    g.add_argument(
        "--rcut",
        type=positive_float,
        default=None,
        help="pair cutoff [m] (default: lambda_cr/4; with --gravity cut: lambda_cr)",
    )
    g.add_argument(
        "--rcut-lambda",
        type=positive_float,
        default=None,
        help="pair cutoff in lambda_cr (instead of --rcut)",
    )
    g.add_argument(
        "--threads",
        type=thread_count,
        default=1,
        help="threads of the FFTs, the gravity pair sum and the first predictions of the "
        "engine's frame restarts (at most NUMBA_NUM_THREADS run at once); the latter give "
        "the same trajectory for any number, the pair sum's order changes the forces at "
        "round-off",
    )
    g.add_argument(
        "--seed-velocity-m-s",
        type=nonneg_float,
        default=DEFAULT_SEED_AMPLITUDE_M_S,
        help="amplitude of each seed mode in m/s (this command's box and particles are "
        "given in physical units; r Omega differs between runs)",
    )
    g.add_argument(
        "--kmax",
        type=int,
        default=None,
        help=f"highest seeded/recorded k (default: {DEFAULT_KMAX}, or half the zones)",
    )
    g = p.add_argument_group(
        "size distribution (default: identical particles of radius r_rho / rho)"
    )
    g.add_argument(
        "--r-min", type=positive_float, default=None, help="smallest radius [m] (paper: 0.5)"
    )
    g.add_argument(
        "--r-max", type=positive_float, default=None, help="largest radius [m] (paper: 5)"
    )
    g.add_argument("--size-exponent", type=float, default=3.0, help="q of n(r) ∝ r^-q (paper: 3)")
    g.add_argument("--size-bins", type=int, default=6, help="logarithmic size bins for the rms v_x")
    p.add_argument(
        "--snapshots",
        type=positive_float,
        default=None,
        metavar="EVERY_ORBITS",
        help="identical particles only: store x, y, v_x of every particle every EVERY_ORBITS "
        "orbits after the seed (float32, engine units r and r Omega; e.g. for the wakes' "
        "history; default: none, the run's end state is always stored)",
    )
    p.add_argument(
        "--elastic-below",
        type=nonneg_float,
        default=1.0,
        help="with --law constant: impacts slower than this many v_B (0.077 mm/s) are "
        "elastic, as in Bridges' law, which keeps the engine out of inelastic collapse in "
        "dense clumps (0: never; 0.01 and 0.1 stall at eps_n = 0.1, rho = 225)",
    )
    p.add_argument(
        "--contact-time",
        type=nonneg_float,
        default=0.0,
        help="contact time t_c in seconds of the TC model (Luding & McNamara 1998), with any "
        "law: an impact is elastic when either partner had another impact less than t_c "
        "before, which bounds the dissipation rate of dense clumps (0: off)",
    )


def _sizes(args: argparse.Namespace) -> tuple[float, float, float] | None:
    """(r_min, r_max, q) [m] from --r-min/--r-max/--size-exponent, or None."""
    given = [args.r_min is not None, args.r_max is not None]
    if not any(given):
        return None
    if not all(given):
        raise SystemExit("ringsim selfgravity: error: --r-min and --r-max go together")
    if not args.r_min < args.r_max:
        raise SystemExit(
            f"ringsim selfgravity: error: --r-min {args.r_min:g} must be below "
            f"--r-max {args.r_max:g}"
        )
    return (args.r_min, args.r_max, args.size_exponent)


def _rcut_m(args: argparse.Namespace) -> float | None:
    """--rcut [m], or --rcut-lambda times lambda_cr of the patch, or None (default)."""
    if args.rcut_lambda is None:
        return args.rcut
    if args.rcut is not None:
        raise SystemExit("ringsim selfgravity: error: give --rcut or --rcut-lambda, not both")
    sizes = _sizes(args)
    par = patch_parameters(
        args.rho, args.tau, args.r_rho, args.lx_lambda, args.ly_lambda, sizes=sizes
    )
    return args.rcut_lambda * par["lambda_cr_m"]


def _main(args: argparse.Namespace) -> int:
    ds, runner = run_selfgravity(
        rho=args.rho,
        tau=args.tau,
        r_rho=args.r_rho,
        lx_lambda=args.lx_lambda,
        ly_lambda=args.ly_lambda,
        variant=args.gravity,
        grid=parse_grid(args.grid) if args.grid else None,
        rcut=_rcut_m(args),
        threads=args.threads,
        orbits=args.orbits,
        relax=args.relax,
        seed=args.seed,
        seed_amplitude_m_s=args.seed_velocity_m_s,
        kmax=args.kmax,
        law=args.law,
        vc_ratio=args.vc_ratio,
        epsilon=args.epsilon,
        frames_per_orbit=args.frames_per_orbit,
        sizes=_sizes(args),
        size_bins=args.size_bins,
        snapshot_every=args.snapshots,
        elastic_below=args.elastic_below,
        contact_time_s=args.contact_time,
        **runner_options(args),
    )
    after = ds["t"].values > 0
    rms = ds["rms_vx"].values[after] * float(ds["radius_m"]) * float(ds["omega_s"])
    summary = (
        f"N = {int(ds['n'])}, r = {float(ds['radius_m']):.3g} m, lambda_cr = "
        f"{float(ds['lambda_cr_m']):.1f} m, Q_T = {float(ds['Q_T'][-1]):.2f}, "
        f"rms v_x {rms[0] * 1e3:.3g} -> {rms[-1] * 1e3:.3g} mm/s, dominant k = "
        f"{int(np.argmax(ds['amp_k'].values[-1])) + 1}"
    )
    dissipated = float(ds["energy_dissipated"])
    if np.isfinite(dissipated) and dissipated > 0:
        shear = float(ds["energy_shear_local"]) + float(ds["energy_shear_nonlocal"])
        summary += (
            f", energy after the seed: gravity {float(ds['energy_gravity']) / dissipated:.2f}"
            f" and shear {shear / dissipated:.2f} of the dissipation, residual "
            f"{float(ds['energy_budget_residual']):.1e}"
        )
    return publish_and_report(runner, ds, args.out, summary)
