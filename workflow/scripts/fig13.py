"""Fig. 13 of Salo, Schmidt & Spahn (2001): transport coefficients against optical depth.

For one Omega_z/Omega (3.6 as in the paper, else the largest one the data have, or the
one given with ``--omegaz``): (a) the local (dotted, open symbols) and nonlocal (dashed,
filled symbols) parts of the shear viscosity nu (steady state), the bulk viscosity zeta
(``ringsim bulk``) and the heat conductivity kappa (``ringsim heat``); (b) their totals,
with the published SSS01 Table I values (open grey symbols). Kinematic coefficients in
r^2 Omega. ``--zeta-variant`` picks the plain or the smoothed bulk-viscosity fit (the
figure says which).

    python workflow/scripts/fig13.py --config CONFIG --label LABEL --not-paper-quality \
        --out fig13.pdf --out fig13.png --bulk bulk_omegaz*.nc --heat heat_omegaz*.nc \
        steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _coefficients as co  # noqa: E402
import _common as cm  # noqa: E402

#: colour, marker and symbol of each coefficient
QUANTITY_STYLE = {
    "nu": {"color": "#222222", "marker": "o", "tex": r"\nu"},
    "zeta": {"color": "#d95f02", "marker": "s", "tex": r"\zeta"},
    "kappa": {"color": "#7570b3", "marker": "D", "tex": r"\kappa"},
}
QUANTITY_NAME = {
    "nu": r"shear viscosity $\nu$",
    "zeta": r"bulk viscosity $\zeta$",
    "kappa": r"heat conductivity $\kappa$",
}


def choose_omegaz(ds, requested: float | None) -> float:
    """Omega_z/Omega to show: the requested one, else 3.6 if present, else the largest."""
    values = [float(v) for v in ds.omegaz.values]
    if requested is not None:
        for v in values:
            if abs(v - requested) < 1e-6:
                return v
        raise SystemExit(f"fig13: Omega_z/Omega = {requested} not in the data ({values})")
    for v in values:
        if abs(v - 3.6) < 1e-6:
            return v
    return max(values)


def main(argv: list[str] | None = None) -> int:
    parser = cm.base_parser("Fig. 13: transport coefficients vs tau (one Omega_z)")
    co.add_dataset_options(parser, bulk=True, heat=True, published="optional")
    parser.add_argument(
        "--omegaz", type=float, default=None, help="Omega_z/Omega shown (default 3.6/largest)"
    )
    args, ds, prov, published = co.load_bulk_heat(
        parser, argv, ["nu", "nu_local", "nu_nonlocal"], parts=True
    )
    oz = choose_omegaz(ds, args.omegaz)
    pub = co.published_for(published, oz)
    fig = figure(ds, oz, pub, args.zeta_variant)
    cm.finish(fig, prov, args.out, rect=(0, 0.06, 1, 0.915))
    print(f"fig13: Omega_z/Omega = {oz}, zeta {args.zeta_variant}: {', '.join(args.out)}")
    return 0


def figure(ds, oz: float, pub: dict | None, zeta_variant: str):
    """Fig. 13 of the gathered coefficients ``ds`` at ``oz`` and the published columns
    ``pub`` there (``published_for``; None if the table has none)."""
    tau = np.asarray(ds.tau.values, float)
    plt = cm.setup_matplotlib()

    data = {
        q: {
            comp: cm.series(ds, q if comp == "total" else f"{q}_{comp}", oz)
            for comp in ("total", "local", "nonlocal")
        }
        for q in QUANTITY_STYLE
    }
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.3), sharex=True, sharey=True)
    ax_parts, ax_tot = axes
    parts_vals = co.concat(data[q][c][0] for q in data for c in ("local", "nonlocal"))
    tot_vals = co.concat([data[q]["total"][0] for q in data])
    if pub is not None:
        tot_vals = co.concat([tot_vals, *(pub[q] for q in QUANTITY_STYLE)])
    all_vals = co.concat([parts_vals, tot_vals])
    # shared y: log when the (positive) values span a wide range
    log_y = co.would_be_log(all_vals)
    x_all = co.concat([tau] + ([pub["tau"]] if pub is not None else []))
    log_x = co.would_be_log(x_all)
    cm.log_axis_if_wide(ax_parts, "y", all_vals)
    cm.log_axis_if_wide(ax_parts, "x", x_all)

    hidden = 0
    for q, st in QUANTITY_STYLE.items():
        for comp in ("local", "nonlocal"):
            v, e = data[q][comp]
            shown = co.draw(
                ax_parts,
                tau,
                v,
                e,
                log_y=log_y,
                log_x=log_x,
                color=st["color"],
                marker=st["marker"],
                mfc="white" if comp == "local" else st["color"],
                linestyle=cm.COMPONENT_STYLE[comp]["linestyle"],
                label=f"${st['tex']}$ {cm.COMPONENT_STYLE[comp]['label']}",
            )
            hidden += int(np.isfinite(v).sum()) - shown.size
        v, e = data[q]["total"]
        co.draw(
            ax_tot,
            tau,
            v,
            e,
            log_y=log_y,
            log_x=log_x,
            color=st["color"],
            marker=st["marker"],
            linestyle="-",
            label=QUANTITY_NAME[q],
        )
        if pub is not None:
            co.draw_published(ax_tot, pub["tau"], pub[q], st["marker"], log_y=log_y, log_x=log_x)

    if not np.isfinite(parts_vals).any():
        co.note(ax_parts, "no local/nonlocal data")
    if hidden:
        co.note(ax_parts, f"{hidden} non-positive value(s) not shown (log axis)", loc="lower right")
    for ax in axes:
        ax.set_xlabel(co.TAU_LABEL)
    ax_parts.set_ylabel(r"kinematic transport coefficients $\nu$, $\zeta$, $\kappa$  $[r^2\Omega]$")
    ax_parts.set_title("(a) local and nonlocal contributions", loc="left", fontsize=8.5)
    ax_tot.set_title("(b) total values", loc="left", fontsize=8.5)

    # legends list exactly the drawn artists: (a) local parts in the first column,
    # nonlocal parts in the second; (b) the totals and, if drawn, the published values
    handles, labels = ax_parts.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: "nonlocal" in labels[i])
    if handles:
        ax_parts.legend(
            [handles[i] for i in order],
            [labels[i] for i in order],
            frameon=False,
            loc="upper left",
            ncol=2,
            handlelength=3.2,
        )
    tot_handles, _ = ax_tot.get_legend_handles_labels()
    if pub is not None:
        tot_handles.append(co.published_handle("o", f"{co.PUBLISHED_LABEL} (same symbol shapes)"))
    else:
        co.note(ax_tot, f"no published values for {cm.omegaz_label(oz)}", loc="lower right")
    if tot_handles:
        ax_tot.legend(handles=tot_handles, frameon=False, loc="lower right")
    fig.suptitle(
        rf"Fig. 13: transport coefficients vs optical depth, {cm.omegaz_label(oz)}", fontsize=9.5
    )
    fig.text(0.5, 0.915, co.ZETA_VARIANT_TEXT[zeta_variant], fontsize=7, ha="center", color="0.3")
    return fig


if __name__ == "__main__":
    raise SystemExit(main())
