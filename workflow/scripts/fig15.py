"""Fig. 15 of Salo, Schmidt & Spahn (2001): density derivatives of viscosity and pressure.

Upper frames against tau for every Omega_z/Omega: (a) beta = dln nu/dln tau and (b)
Dp_Dtau = dln p/dln tau, as stored in the steady-state datasets (local quadratic in
log-log through each tau and its neighbours, ``ringsim.combine.add_density_derivatives``),
with the published SSS01 Table I values (open grey symbols). Lower frames against the
impact frequency w_c/Omega: the logarithmic derivatives of the local (dotted, open
symbols) and nonlocal (dashed, filled symbols) parts separately, (c) dln nu_local/dln tau
and dln nu_nonlocal/dln tau, (d) dln p_local/dln tau and dln p_nonlocal/dln tau. The
datasets do not store these; they are computed here with the same estimator,
``ringsim.transport.density_derivatives`` (quadratic, errors propagated from the
components' standard errors), per Omega_z on the tau points where the component is finite
and positive. They are derivatives of each part on its own, so beta = (nu_l/nu) beta_l +
(nu_nl/nu) beta_nl, not beta_l + beta_nl.

The derivatives need at least three tau values; with fewer the panels show the
published points (upper) and a note.

    python workflow/scripts/fig15.py --config CONFIG --label LABEL --not-paper-quality \
        --out fig15.pdf --out fig15.png --published table1_published.csv steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _coefficients as co  # noqa: E402
import _common as cm  # noqa: E402

MIN_TAU = 3
UPPER = {
    "beta": r"$\beta = \partial\ln\nu/\partial\ln\tau$",
    "Dp_Dtau": r"$\partial\ln p/\partial\ln\tau$",
}
LOWER = {
    "nu": (
        r"$\partial\ln\nu^{\rm l}/\partial\ln\tau$",
        r"$\partial\ln\nu^{\rm nl}/\partial\ln\tau$",
    ),
    "p": (r"$\partial\ln p^{\rm l}/\partial\ln\tau$", r"$\partial\ln p^{\rm nl}/\partial\ln\tau$"),
}


def component_derivatives(ds, oz: float) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """dln X_comp / dln tau for X in (nu, p), comp in (local, nonlocal), along tau."""
    tau = np.asarray(ds.tau.values, float)
    out = {}
    for base in LOWER:
        for comp in ("local", "nonlocal"):
            v, e = cm.series(ds, f"{base}_{comp}", oz)
            out[(base, comp)] = co.log_derivative(tau, v, e, min_points=MIN_TAU)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = cm.base_parser("Fig. 15: density derivatives of nu and p")
    co.add_dataset_options(parser, published="required")
    args = co.parse_args(parser, argv)
    ds = cm.load_steady(args.inputs)
    prov = cm.Provenance(args, [ds])
    co.add_inputs_to_provenance(prov, args.published)
    published = co.read_published(args.published)
    plt = cm.setup_matplotlib()

    omegaz = [float(v) for v in ds.omegaz.values]
    tau = np.asarray(ds.tau.values, float)
    ntau = int(np.isfinite(tau).sum())
    pubs = {oz: co.published_for(published, oz) for oz in omegaz}
    pubs = {oz: p for oz, p in pubs.items() if p is not None}
    fig, axes = plt.subplots(2, 2, figsize=(8.6, 6.6))

    # upper frames: totals vs tau
    x_tau = co.concat([tau, *(p["tau"] for p in pubs.values())])
    for j, q in enumerate(UPPER):
        ax = axes[0, j]
        cm.log_axis_if_wide(ax, "x", x_tau)
        log_x = co.would_be_log(x_tau)
        have = False
        for k, oz in enumerate(omegaz):
            st = cm.omegaz_style(oz, k)
            v, e = cm.series(ds, q, oz)
            shown = co.draw(
                ax, tau, v, e, log_x=log_x, color=st["color"], marker=st["marker"], linestyle="-"
            )
            have |= shown.size > 0
            if oz in pubs:
                co.draw_published(ax, pubs[oz]["tau"], pubs[oz][q], st["marker"], log_x=log_x)
        if not have:
            why = (
                f"simulation: needs $\\geq$ {MIN_TAU} $\\tau$ values (data have {ntau})"
                if ntau < MIN_TAU or q not in ds
                else "simulation: no finite values"
            )
            ax.set_title(why, loc="right", fontsize=7, color="#a04000")
        ax.axhline(1.0, color="0.6", lw=0.7, linestyle=":", zorder=0)
        ax.set_xlabel(co.TAU_LABEL)
        ax.set_ylabel(UPPER[q])

    # lower frames: local and nonlocal parts vs w_c
    wcs = {oz: cm.series(ds, "wc_over_omega", oz) for oz in omegaz}
    x_wc = co.concat([w for w, _ in wcs.values()])
    derivs = {oz: component_derivatives(ds, oz) for oz in omegaz}
    for j, base in enumerate(LOWER):
        ax = axes[1, j]
        cm.log_axis_if_wide(ax, "x", x_wc)
        log_x = co.would_be_log(x_wc)
        have = False
        for k, oz in enumerate(omegaz):
            st = cm.omegaz_style(oz, k)
            wc, wce = wcs[oz]
            for comp in ("local", "nonlocal"):
                v, e = derivs[oz][(base, comp)]
                shown = co.draw(
                    ax,
                    wc,
                    v,
                    e,
                    wce,
                    log_x=log_x,
                    color=st["color"],
                    marker=st["marker"],
                    mfc="white" if comp == "local" else st["color"],
                    linestyle=cm.COMPONENT_STYLE[comp]["linestyle"],
                )
                have |= shown.size > 0
        if not have:
            co.note(ax, f"needs $\\geq$ {MIN_TAU} $\\tau$ values (data have {ntau})")
        ax.axhline(1.0, color="0.6", lw=0.7, linestyle=":", zorder=0)
        ax.axhline(0.0, color="0.6", lw=0.7, zorder=0)
        ax.set_xlabel(co.WC_LABEL)
        ax.set_ylabel(f"{LOWER[base][0]} (local), {LOWER[base][1]} (nonlocal)", fontsize=8)

    oz_handles, ncol = co.omegaz_legend_handles(omegaz, pubs)
    comp_handles = cm.component_handles(("local", "nonlocal"), suffix=" part", markers=True)
    axes[1, 0].legend(handles=comp_handles, frameon=False, loc="best", handlelength=3.2)
    for ax, letter, what in zip(
        axes.flat,
        "abcd",
        ("totals", "totals", "local and nonlocal parts", "local and nonlocal parts"),
        strict=True,
    ):
        ax.set_title(f"({letter}) {what}", loc="left", fontsize=8.5)
    fig.suptitle(r"Fig. 15: density derivatives of shear viscosity and pressure", fontsize=9.5)
    co.finish_below_legend(fig, prov, args.out, oz_handles, ncol, y=0.955)
    print(f"fig15: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
