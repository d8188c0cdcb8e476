"""Fig. 16 of Salo, Schmidt & Spahn (2001): temperature derivatives.

dln p/dln T, dln nu/dln T and the net-cooling derivative E_T (``ringsim tderiv``, docs
§5.4: E_T = (2/(3 Omega)) d(Gamma_sim - (9/4) Omega^2 tau nu)/dT / tau, per unit mass as
in the published table), upper frames against the optical depth tau for every
Omega_z/Omega, lower frames against the impact frequency w_c/Omega (w_c from the steady
state at the same (Omega_z, tau); points without a steady w_c are left out). Open grey
symbols: the published SSS01 Table I values, at their tau (upper) and their w_c (lower).
E_T > 0 means thermal stability (a temperature excess decays).

    python workflow/scripts/fig16.py --config CONFIG --label LABEL --not-paper-quality \
        --out fig16.pdf --out fig16.png --published table1_published.csv \
        --tderiv tderiv_omegaz*.nc steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _coefficients as co  # noqa: E402
import _common as cm  # noqa: E402

QUANTITIES = {
    "Dp_DT": r"$\partial\ln p/\partial\ln T$",
    "Dnu_DT": r"$\partial\ln\nu/\partial\ln T$",
    "E_T": r"$E_T = \frac{2}{3\Omega}\,\partial_T(\Gamma_{\rm sim}"
    r"-\frac{9}{4}\Omega^2\tau\nu)/\tau$",
}


def main(argv: list[str] | None = None) -> int:
    parser = cm.base_parser("Fig. 16: temperature derivatives of p, nu and the net cooling")
    co.add_dataset_options(parser, tderiv=True, published="required")
    args = co.parse_args(parser, argv, ("tderiv",))
    steady, tderiv = cm.load_steady(args.inputs), cm.load_steady(args.tderiv)
    prov = cm.Provenance(args, [steady, tderiv])
    co.add_inputs_to_provenance(prov, args.tderiv, args.published)
    ds = co.gather([(steady, ["wc_over_omega"]), (tderiv, list(QUANTITIES))])
    published = co.read_published(args.published)
    plt = cm.setup_matplotlib()

    omegaz = [float(v) for v in ds.omegaz.values]
    tau = np.asarray(ds.tau.values, float)
    pubs = {oz: co.published_for(published, oz) for oz in omegaz}
    pubs = {oz: p for oz, p in pubs.items() if p is not None}
    wcs = {oz: cm.series(ds, "wc_over_omega", oz) for oz in omegaz}
    x_tau = co.concat([tau, *(p["tau"] for p in pubs.values())])
    x_wc = co.concat([w for w, _ in wcs.values()] + [p["wc_over_omega"] for p in pubs.values()])

    fig, axes = plt.subplots(2, 3, figsize=(10.4, 6.6))
    for j, q in enumerate(QUANTITIES):
        for row, (xname, xall) in enumerate((("tau", x_tau), ("wc", x_wc))):
            ax = axes[row, j]
            cm.log_axis_if_wide(ax, "x", xall)
            log_x = co.would_be_log(xall)
            have = False
            for k, oz in enumerate(omegaz):
                st = cm.omegaz_style(oz, k)
                v, e = cm.series(ds, q, oz)
                x, xe = (tau, None) if xname == "tau" else wcs[oz]
                shown = co.draw(
                    ax,
                    x,
                    v,
                    e,
                    xe,
                    log_x=log_x,
                    color=st["color"],
                    marker=st["marker"],
                    linestyle="-",
                )
                have |= shown.size > 0
                if oz in pubs:
                    p = pubs[oz]
                    px = p["tau"] if xname == "tau" else p["wc_over_omega"]
                    co.draw_published(ax, px, p[q], st["marker"], log_x=log_x)
            if not have:
                co.note(ax, "no simulation values", loc="lower right")
            if q != "Dp_DT":
                ax.axhline(0.0, color="0.6", lw=0.7, zorder=0)
            ax.set_xlabel(co.TAU_LABEL if xname == "tau" else co.WC_LABEL)
            ax.set_ylabel(QUANTITIES[q])

    handles, ncol = co.omegaz_legend_handles(omegaz, pubs)
    for ax, letter in zip(axes.flat, "abcdef", strict=True):
        ax.set_title(f"({letter})", loc="left", fontsize=8.5)
    axes[0, 1].set_title("vs optical depth", fontsize=8.5)
    axes[1, 1].set_title("vs impact frequency", fontsize=8.5)
    fig.suptitle(
        "Fig. 16: temperature derivatives of pressure, shear viscosity and net energy loss",
        fontsize=9.5,
    )
    co.finish_below_legend(fig, prov, args.out, handles, ncol, y=0.955)
    print(f"fig16: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
