"""Fig. 17 of Salo, Schmidt & Spahn (2001): transport ratios vs dense-gas kinetic theory.

Columns: kappa/nu (left) and zeta/nu (right), total coefficients.

- (a, b) simulations against the impact frequency w_c/Omega (every Omega_z/Omega), with
  the ratios of the published SSS01 Table I (open grey symbols); the paper finds the
  large-tau values for w_c/Omega > 10 (dotted line).
- (c, d) the same simulations against their mean volume filling factor
  phi = (4/3) tau r / H_eff (steady-state ``filling_factor``, H_eff = sqrt(12 <z^2>)),
  with the Enskog curve of (e, f) for reference.
- (e, f) Enskog theory of dense elastic hard spheres (Chapman & Cowling 1970, docs §5.6):
  converged dilute eta0, lambda0 (lambda0/eta0 = 3.784), y = 4 phi g0 with the
  Carnahan-Starling g0. Coefficients DERIVED in the notes (section 1).
- (g, h) dissipative dense-gas theory for a few normal restitution coefficients e
  (``--restitution``; default 0.25, 0.5, 0.75), by default Garzo & Dufty (1999; solid),
  the best-supported dissipative theory of the notes (VERIFIED line by line against the
  MFIX implementation, and the complete first-Sonine inelastic Enskog theory, cooling rate
  and c* corrections included), and the reconstructed Jenkins & Richman (1985) form the
  paper used (dashed; RECONSTRUCTED: the notes could not read JR85; it is GD99 with
  c* = 0). Lun et al. (1984; VERIFIED, no cooling-rate terms) can be added with
  ``--dissipative lun84``. These three are in the first-Sonine normalisation (dilute
  elastic kappa/nu = 15/4; grey dotted: their common e = 1 limit, first-Sonine Enskog).

Shaded in (c-h): the range of the simulations' filling factor (darker: points with
w_c/Omega > 10). All theory curves use the Carnahan-Starling g0 and T = <c^2>/3, which is
the simulation's convention: ``ringsim.transport`` fits q = -kappa tau d_x T with
T = (1/3) tr <cc> and q_l = (tau/2) <c^2 c_x>, i.e. kappa = lambda/rho, nu = eta/rho for
q = -lambda grad T, so kappa/nu = lambda/eta needs no conversion factor. The theory
formulas are in ``ringsim.theory.kinetic`` (from docs §5.6 (``docs/measurements.md``)).
``--zeta-variant`` picks the plain or smoothed bulk-viscosity fit (the figure says which).

    python workflow/scripts/fig17.py --config CONFIG --label LABEL --not-paper-quality \
        --out fig17.pdf --out fig17.png --bulk bulk_omegaz*.nc --heat heat_omegaz*.nc \
        steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _coefficients as co  # noqa: E402
import _common as cm  # noqa: E402

from ringsim.theory.kinetic import (  # noqa: E402
    DISSIPATIVE_THEORIES,
    enskog_ratios,
    garzo_dufty1999_ratios,
)

RATIOS = {"kappa": r"$\kappa/\nu$", "zeta": r"$\zeta/\nu$"}
KEYS = {"kappa": "kappa_over_nu", "zeta": "zeta_over_nu"}
PHI_LABEL = r"volume filling factor $\phi$"
PHI_SIM_LABEL = r"mean volume filling factor $\phi = \frac{4}{3}\tau r/H_{\rm eff}$"
E_COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]
THEORY_STYLE = {"gd99": "-", "jr85": "--", "lun84": "-."}
ENSKOG_NAME = "Enskog (Chapman & Cowling 1970)"
WC_ASYMPTOTIC = 10.0


def sim_ratios(ds, oz: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    nu, nue = cm.series(ds, "nu", oz)
    return {q: cm.ratio_err(*cm.series(ds, q, oz), nu, nue) for q in RATIOS}


def theory_label(key: str, e: float) -> str:
    _, name, status = DISSIPATIVE_THEORIES[key]
    mark = " RECONSTRUCTED" if status == "RECONSTRUCTED" else ""
    return f"{name}{mark}, $e = {e:g}$"


def main(argv: list[str] | None = None) -> int:
    parser = cm.base_parser("Fig. 17: kappa/nu and zeta/nu vs dense-gas kinetic theory")
    co.add_dataset_options(parser, bulk=True, heat=True, published="optional")
    parser.add_argument(
        "--restitution",
        type=float,
        nargs="+",
        default=[0.25, 0.5, 0.75],
        help="coefficients of restitution e of the dissipative-theory curves",
    )
    parser.add_argument(
        "--dissipative",
        action="append",
        choices=sorted(DISSIPATIVE_THEORIES),
        default=None,
        help="dissipative theory of the lowest row (repeatable; default gd99 and jr85)",
    )
    args, ds, prov, published = co.load_bulk_heat(
        parser, argv, ["nu", "wc_over_omega", "filling_factor"]
    )
    theories = args.dissipative or ["gd99", "jr85"]
    plt = cm.setup_matplotlib()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    omegaz = [float(v) for v in ds.omegaz.values]
    data = {oz: sim_ratios(ds, oz) for oz in omegaz}
    wcs = {oz: cm.series(ds, "wc_over_omega", oz) for oz in omegaz}
    phis = {oz: cm.series(ds, "filling_factor", oz) for oz in omegaz}
    pubs = {oz: co.published_for(published, oz) for oz in omegaz}
    pubs = {oz: p for oz, p in pubs.items() if p is not None}

    # filling-factor range of the simulations (points with at least one finite ratio)
    phi_all, phi_fast = [], []
    for oz in omegaz:
        finite = np.isfinite(data[oz]["kappa"][0]) | np.isfinite(data[oz]["zeta"][0])
        phi = phis[oz][0]
        phi_all.append(phi[finite & np.isfinite(phi)])
        phi_fast.append(phi[finite & np.isfinite(phi) & (wcs[oz][0] > WC_ASYMPTOTIC)])
    phi_all, phi_fast = co.concat(phi_all), co.concat(phi_fast)
    phi_max = max(0.55, float(np.max(phi_all)) * 1.08 if phi_all.size else 0.0)
    phi_max = min(phi_max, 0.62)
    phi = np.linspace(1e-4, phi_max, 400)
    enskog = enskog_ratios(phi)

    fig = plt.figure(figsize=(7.8, 11.4))
    gs = fig.add_gridspec(4, 2, hspace=0.62, wspace=0.27)
    axes = np.empty((4, 2), dtype=object)
    for i in range(4):
        for j in range(2):
            sharex = axes[1, j] if i > 1 else None
            axes[i, j] = fig.add_subplot(gs[i, j], sharex=sharex)

    x_wc = co.concat([w for w, _ in wcs.values()] + [p["wc_over_omega"] for p in pubs.values()])
    for j, q in enumerate(RATIOS):
        # (a, b): vs w_c
        ax = axes[0, j]
        pub_r = {oz: p[q] / p["nu"] for oz, p in pubs.items()}
        yv = co.concat([data[oz][q][0] for oz in omegaz] + list(pub_r.values()))
        cm.log_axis_if_wide(ax, "x", x_wc)
        cm.log_axis_if_wide(ax, "y", yv)
        log_x, log_y = co.would_be_log(x_wc), co.would_be_log(yv)
        for k, oz in enumerate(omegaz):
            st = cm.omegaz_style(oz, k)
            co.draw(
                ax,
                wcs[oz][0],
                *data[oz][q],
                wcs[oz][1],
                log_x=log_x,
                log_y=log_y,
                color=st["color"],
                marker=st["marker"],
                lw=0.9,
            )
            if oz in pubs:
                co.draw_published(
                    ax, pubs[oz]["wc_over_omega"], pub_r[oz], st["marker"], log_x=log_x, log_y=log_y
                )
        ax.axvline(WC_ASYMPTOTIC, color="0.5", lw=0.8, linestyle=":", zorder=0)
        ax.set_xlabel(co.WC_LABEL)
        ax.set_ylabel(f"{RATIOS[q]}  (simulation)")
        if not np.isfinite(co.concat([data[oz][q][0] for oz in omegaz])).any():
            co.note(ax, "no simulation ratios")

        # (c, d): vs filling factor, with Enskog for reference
        ax = axes[1, j]
        yv = co.concat([data[oz][q][0] for oz in omegaz])  # the scale follows the simulations
        cm.log_axis_if_wide(ax, "y", yv)
        log_y = co.would_be_log(yv)
        for k, oz in enumerate(omegaz):
            st = cm.omegaz_style(oz, k)
            co.draw(
                ax,
                phis[oz][0],
                *data[oz][q],
                phis[oz][1],
                log_y=log_y,
                color=st["color"],
                marker=st["marker"],
                lw=0.9,
            )
        if log_y:  # keep the simulations' range; the theory may leave it at small phi
            lim = ax.get_ylim()
            ax.plot(phi, enskog[KEYS[q]], color="0.35", lw=1.0, zorder=1)
            ax.set_ylim(lim)
        else:
            ax.plot(phi, enskog[KEYS[q]], color="0.35", lw=1.0, zorder=1)
        ax.set_xlabel(PHI_SIM_LABEL)
        ax.set_ylabel(f"{RATIOS[q]}  (simulation)")
        if not phi_all.size:
            co.note(ax, "no filling factor in the steady data")

        # (e, f): Enskog; (g, h): dissipative theories
        ax_e, ax_d = axes[2, j], axes[3, j]
        ax_e.plot(phi, enskog[KEYS[q]], color="k", lw=1.5, label=ENSKOG_NAME)
        ax_d.plot(
            phi,
            garzo_dufty1999_ratios(phi, 1.0)[KEYS[q]],
            color="0.45",
            lw=1.0,
            linestyle=":",
            label=r"$e = 1$ (first-Sonine Enskog; the limit of every theory here)",
        )
        for key in theories:  # theory-major order: one legend column per theory
            for n, e in enumerate(args.restitution):
                func = DISSIPATIVE_THEORIES[key][0]
                ax_d.plot(
                    phi,
                    func(phi, e)[KEYS[q]],
                    color=E_COLOURS[n % len(E_COLOURS)],
                    lw=1.4 if key == "gd99" else 1.1,
                    linestyle=THEORY_STYLE[key],
                    label=theory_label(key, e),
                )
        for ax in (ax_e, ax_d):
            ax.set_ylabel(f"{RATIOS[q]}  (theory)")
            ax.set_xlabel(PHI_LABEL)
        for ax in axes[1:, j]:
            if phi_all.size:
                ax.axvspan(phi_all.min(), phi_all.max(), color="0.88", zorder=0, lw=0)
            if phi_fast.size:  # at least visible when it is a single point
                lo, hi = phi_fast.min(), phi_fast.max()
                pad = max(0.0, 0.006 - (hi - lo)) / 2
                ax.axvspan(lo - pad, hi + pad, color="0.76", zorder=0, lw=0)
            ax.set_xlim(0.0, phi_max)
        ax_e.set_ylim(bottom=0.0 if q == "zeta" else None)
        ax_d.set_ylim(bottom=0.0 if q == "zeta" else None)

    # legends
    oz_handles, ncol = co.omegaz_legend_handles(omegaz, pubs)
    top = co.top_legend(fig, oz_handles, y=0.958, ncol=ncol)
    axes[0, 1].annotate(
        rf"$w_c/\Omega = {WC_ASYMPTOTIC:g}$",
        xy=(WC_ASYMPTOTIC, 0.96),
        xycoords=("data", "axes fraction"),
        xytext=(3, 0),
        textcoords="offset points",
        ha="left",
        va="top",
        fontsize=6.5,
        color="0.4",
    )
    band_handles = [
        Patch(color="0.88", label="range of the simulations' $\\phi$"),
        Patch(color="0.76", label=rf"simulations with $w_c/\Omega > {WC_ASYMPTOTIC:g}$"),
    ]
    axes[1, 0].legend(
        handles=[Line2D([], [], color="0.35", lw=1.0, label=f"{ENSKOG_NAME}, as (e)")]
        + band_handles,
        frameon=False,
        loc="best",
        fontsize=6.5,
    )
    axes[2, 0].legend(frameon=False, loc="lower right", fontsize=6.5)
    co.note(
        axes[2, 1],
        "converged dilute $\\eta_0$, $\\lambda_0$ ($\\lambda_0/\\eta_0 = 3.784$)\n"
        "$y = 4\\phi g_0$, $g_0$: Carnahan–Starling\n"
        r"$T = \langle c^2\rangle/3$ (as the simulation's $\kappa$)",
        loc="lower right",
        fontsize=6.3,
    )
    handles, labels = axes[3, 0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="lower center",
        ncol=2,
        frameon=False,
        fontsize=6.5,
        bbox_to_anchor=(0.5, 0.045),
    )
    titles = [
        "simulations vs impact frequency",
        "simulations vs filling factor",
        "Enskog theory, elastic hard spheres",
        "dissipative hard spheres (inelastic Enskog)",
    ]
    for i in range(4):
        for j in range(2):
            axes[i, j].set_title(f"({'abcdefgh'[2 * i + j]})", loc="left", fontsize=8.5)
    fig.suptitle(
        r"Fig. 17: $\kappa/\nu$ and $\zeta/\nu$, simulations vs dense-gas kinetic theory",
        fontsize=9.5,
        y=0.99,
    )
    fig.text(
        0.5, 0.966, co.ZETA_VARIANT_TEXT[args.zeta_variant], fontsize=7, ha="center", color="0.3"
    )
    nleg = (len(labels) + 1) // 2
    fig.subplots_adjust(left=0.1, right=0.98, top=top - 0.048, bottom=0.1 + 0.012 * nleg)
    for i, title in enumerate(titles):  # row titles, centred over each row
        left, right = axes[i, 0].get_position(), axes[i, 1].get_position()
        fig.text(
            0.5 * (left.x0 + right.x1),
            left.y1 + 0.021,
            title,
            ha="center",
            va="bottom",
            fontsize=8.5,
            fontweight="bold",
            color="0.25",
        )
    cm.stamp(fig, prov)
    cm.save(fig, args.out, prov)
    print(
        f"fig17: zeta {args.zeta_variant}, theories {', '.join(theories)}, "
        f"e = {args.restitution}: {', '.join(args.out)}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
