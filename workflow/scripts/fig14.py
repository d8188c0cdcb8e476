"""Fig. 14 of Salo, Schmidt & Spahn (2001): ratios of the transport coefficients.

kappa/nu (upper row) and zeta/nu (lower row) of the total coefficients, against the
optical depth tau for every Omega_z/Omega (left) and all of them together against the
impact frequency w_c/Omega (right; w_c from the steady state at the same (Omega_z, tau)).
nu and w_c come from the steady-state datasets, zeta from ``ringsim bulk`` (plain or
smoothed fit, ``--zeta-variant``; the figure says which), kappa from ``ringsim heat``.
Errors of numerator and denominator are combined in quadrature. Open grey symbols: the
same ratios from the published SSS01 Table I (at its tau and w_c); thin dashed lines:
the large-tau values kappa/nu ~ 4 and zeta/nu ~ 2 quoted in the paper's text.

    python workflow/scripts/fig14.py --config CONFIG --label LABEL --not-paper-quality \
        --out fig14.pdf --out fig14.png --bulk bulk_omegaz*.nc --heat heat_omegaz*.nc \
        steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _coefficients as co  # noqa: E402
import _common as cm  # noqa: E402

RATIOS = {
    "kappa": {"label": r"$\kappa/\nu$", "asymptote": 4.0},
    "zeta": {"label": r"$\zeta/\nu$", "asymptote": 2.0},
}


def ratios(ds, oz: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """kappa/nu and zeta/nu (totals) with errors along tau at one Omega_z."""
    nu, nue = cm.series(ds, "nu", oz)
    return {q: cm.ratio_err(*cm.series(ds, q, oz), nu, nue) for q in RATIOS}


def main(argv: list[str] | None = None) -> int:
    parser = cm.base_parser("Fig. 14: kappa/nu and zeta/nu vs tau and w_c")
    co.add_dataset_options(parser, bulk=True, heat=True, published="optional")
    args, ds, prov, published = co.load_bulk_heat(parser, argv, ["nu", "wc_over_omega"])
    plt = cm.setup_matplotlib()
    from matplotlib.lines import Line2D

    omegaz = [float(v) for v in ds.omegaz.values]
    tau = np.asarray(ds.tau.values, float)
    data = {oz: ratios(ds, oz) for oz in omegaz}
    wc = {oz: cm.series(ds, "wc_over_omega", oz) for oz in omegaz}
    pubs = {oz: co.published_for(published, oz) for oz in omegaz}
    pubs = {oz: p for oz, p in pubs.items() if p is not None}

    def pub_ratio(p, q):
        with np.errstate(divide="ignore", invalid="ignore"):
            return p[q] / p["nu"]

    x_tau = co.concat([tau, *(p["tau"] for p in pubs.values())])
    x_wc = co.concat([w for w, _ in wc.values()] + [p["wc_over_omega"] for p in pubs.values()])
    fig, axes = plt.subplots(2, 2, figsize=(8.6, 6.6))
    for i, q in enumerate(RATIOS):
        yvals = co.concat(
            [data[oz][q][0] for oz in omegaz] + [pub_ratio(p, q) for p in pubs.values()]
        )
        log_y = co.would_be_log(yvals)
        for j, (xname, xall) in enumerate((("tau", x_tau), ("wc", x_wc))):
            ax = axes[i, j]
            log_x = co.would_be_log(xall)
            cm.log_axis_if_wide(ax, "x", xall)
            cm.log_axis_if_wide(ax, "y", yvals)
            for k, oz in enumerate(omegaz):
                st = cm.omegaz_style(oz, k)
                r, re = data[oz][q]
                x, xe = (tau, None) if xname == "tau" else wc[oz]
                co.draw(
                    ax,
                    x,
                    r,
                    re,
                    xe,
                    log_y=log_y,
                    log_x=log_x,
                    color=st["color"],
                    marker=st["marker"],
                    linestyle="-" if xname == "tau" else "none",
                )
                if oz in pubs:
                    p = pubs[oz]
                    px = p["tau"] if xname == "tau" else p["wc_over_omega"]
                    co.draw_published(
                        ax, px, pub_ratio(p, q), st["marker"], log_y=log_y, log_x=log_x
                    )
            ax.axhline(RATIOS[q]["asymptote"], color="0.55", lw=0.8, linestyle="--", zorder=0)
            ax.set_xlabel(co.TAU_LABEL if xname == "tau" else co.WC_LABEL)
            ax.set_ylabel(f"{RATIOS[q]['label']}  (total coefficients)")
            if not np.isfinite(co.concat([data[oz][q][0] for oz in omegaz])).any():
                co.note(ax, "no simulation ratios (missing coefficients)")
    asymptote = Line2D(
        [],
        [],
        color="0.55",
        lw=0.8,
        linestyle="--",
        label=r"SSS01 text: large-$\tau$ values $\kappa/\nu\approx 4$, $\zeta/\nu\approx 2$",
    )
    handles, ncol = co.omegaz_legend_handles(omegaz, pubs, [asymptote])
    for ax, letter in zip(axes.flat, "abcd", strict=True):
        ax.set_title(f"({letter})", loc="left", fontsize=8.5)
    axes[0, 0].set_title("vs optical depth", fontsize=8.5)
    axes[0, 1].set_title("all vs impact frequency", fontsize=8.5)
    fig.suptitle(
        r"Fig. 14: ratios of the transport coefficients $\kappa/\nu$ and $\zeta/\nu$", fontsize=9.5
    )
    fig.text(
        0.5, 0.94, co.ZETA_VARIANT_TEXT[args.zeta_variant], fontsize=7, ha="center", color="0.3"
    )
    co.finish_below_legend(fig, prov, args.out, handles, ncol, y=0.925)
    print(f"fig14: zeta {args.zeta_variant}: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
