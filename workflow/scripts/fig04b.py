"""Fig. 4b: evolution of the total rms radial velocity for Omega_z/Omega = 3.6, 2.0, 1.0.

Large boxes without self-gravity (docs §6.1), the same tau and box for every
Omega_z/Omega: the whole-box rms <v_x^2>^(1/2) (one-orbit means) against time after the
seed; the dominant radial wavenumber at the end of each run is given in the legend.
With ``--selfgravity`` the paper's F_z-only curve is added: a self-gravitating patch in
which only the vertical component of the layer's gravity acts (``ringsim selfgravity
--gravity vertical``), its rms v_x in units of its own r Omega (black). (The paper's
Fig. 4a, the fully self-gravitating runs, is ``fig04a.py``.)

    python workflow/scripts/fig04b.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig04b.pdf --out fig04b.png \\
        [--selfgravity SG_ANALYSIS.nc] ANALYSIS.nc ...
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (  # noqa: E402
    Provenance,
    base_parser,
    finish,
    fmt_grid,
    omegaz_style,
    setup_matplotlib,
)
from _overstability import load_analyses, plain_log_ticks  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    parser.add_argument(
        "--selfgravity", default=None, help="onset analysis of a vertical-only self-gravity run"
    )
    args = parser.parse_args(argv)
    runs = sorted(load_analyses(args.inputs), key=lambda d: -float(d["omegaz"]))
    fz = load_analyses([args.selfgravity])[0] if args.selfgravity else None
    prov = Provenance(args, runs + ([fz] if fz is not None else []))
    fig = figure(runs, fz)
    finish(fig, prov, args.out, rect=(0, 0.07, 1, 1))
    print(f"wrote {', '.join(args.out)}")
    return 0


def figure(runs, fz=None):
    """Fig. 4b of the analyses of the runs (one per Omega_z/Omega, same tau and box).

    ``fz``: the analysis of a vertical-only self-gravity run (optional).
    """
    plt = setup_matplotlib()
    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    for i, d in enumerate(runs):
        oz = float(d["omegaz"])
        style = omegaz_style(oz, i)
        k_end = int(d["dominant_k_orbit"].values[-1])
        ax.plot(
            d["orbit"].values,
            d["rms_vx_orbit"].values,
            color=style["color"],
            lw=1.2,
            label=rf"$\Omega_z/\Omega$ = {fmt_grid(oz)}"
            + (" (growing)" if int(d["growing"]) else "")
            + f", $k$ = {k_end} at the end",
        )
    if fz is not None:
        k_end = int(fz["dominant_k_orbit"].values[-1])
        ax.plot(
            fz["orbit"].values,
            fz["rms_vx_orbit"].values,
            color="k",
            lw=1.2,
            label=rf"self-gravity $F_z$ only, $\rho$ = {float(fz['rho']):g} kg m$^{{-3}}$, "
            rf"$\tau$ = {float(fz['tau']):.2f} ($r$ = {float(fz['radius_m']):g} m)"
            + (" (growing)" if int(fz["growing"]) else "")
            + f", $k$ = {k_end} ({float(fz['lx_m']) / k_end:.0f} m) at the end",
        )
    ax.set_yscale("log")
    plain_log_ticks(ax)
    ax.set_xlabel("time after the seed [orbits]")
    ax.set_ylabel(r"rms $\langle v_x^2\rangle^{1/2}$ [$r\Omega$]")
    d0 = runs[0]
    ax.set_title(
        rf"(b) $\tau$ = {float(d0['tau']):.3g}, "
        f"$L_x \\times L_y$ = {float(d0['lx']):g} $r$ $\\times$ {float(d0['ly']):g} $r$"
        " (no self-gravity unless stated)",
        fontsize=8,
    )
    # below the axes: the curves fill the panel from the lower left to the upper right
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    fig.subplots_adjust(bottom=0.36)
    return fig


if __name__ == "__main__":
    raise SystemExit(main())
