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
from _coefficients import (  # noqa: E402
    PUBLISHED_LABEL,
    TAU_LABEL,
    ZETA_VARIANT_TEXT,
    add_dataset_options,
    add_inputs_to_provenance,
    concat,
    draw,
    draw_published,
    gather,
    note,
    parse_args,
    published_for,
    published_handle,
    published_path,
    read_published,
    would_be_log,
    zeta_names,
)
from _common import (  # noqa: E402
    COMPONENT_STYLE,
    Provenance,
    base_parser,
    finish,
    load_steady,
    log_axis_if_wide,
    omegaz_label,
    series,
    setup_matplotlib,
)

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
    parser = base_parser("Fig. 13: transport coefficients vs tau (one Omega_z)")
    add_dataset_options(parser, bulk=True, heat=True, published="optional")
    parser.add_argument(
        "--omegaz", type=float, default=None, help="Omega_z/Omega shown (default 3.6/largest)"
    )
    args = parse_args(parser, argv, ("bulk", "heat"))
    steady, bulk, heat = load_steady(args.inputs), load_steady(args.bulk), load_steady(args.heat)
    prov = Provenance(args, [steady, bulk, heat])
    add_inputs_to_provenance(prov, args.bulk, args.heat, args.published)
    zn = zeta_names(args.zeta_variant, bulk)
    ds = gather(
        [
            (steady, ["nu", "nu_local", "nu_nonlocal"]),
            (
                bulk,
                {"zeta": zn["total"], "zeta_local": zn["local"], "zeta_nonlocal": zn["nonlocal"]},
            ),
            (heat, ["kappa", "kappa_local", "kappa_nonlocal"]),
        ]
    )
    oz = choose_omegaz(ds, args.omegaz)
    pub = published_for(read_published(published_path(args.published)), oz)
    fig = figure(ds, oz, pub, args.zeta_variant)
    finish(fig, prov, args.out, rect=(0, 0.06, 1, 0.915))
    print(f"fig13: Omega_z/Omega = {oz}, zeta {args.zeta_variant}: {', '.join(args.out)}")
    return 0


def figure(ds, oz: float, pub: dict | None, zeta_variant: str):
    """Fig. 13 of the gathered coefficients ``ds`` at ``oz`` and the published columns
    ``pub`` there (``published_for``; None if the table has none)."""
    tau = np.asarray(ds.tau.values, float)
    plt = setup_matplotlib()

    data = {
        q: {
            comp: series(ds, q if comp == "total" else f"{q}_{comp}", oz)
            for comp in ("total", "local", "nonlocal")
        }
        for q in QUANTITY_STYLE
    }
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.3), sharex=True, sharey=True)
    ax_parts, ax_tot = axes
    parts_vals = concat(data[q][c][0] for q in data for c in ("local", "nonlocal"))
    tot_vals = concat([data[q]["total"][0] for q in data])
    if pub is not None:
        tot_vals = concat([tot_vals, *(pub[q] for q in QUANTITY_STYLE)])
    all_vals = concat([parts_vals, tot_vals])
    # shared y: log when the (positive) values span a wide range
    log_y = would_be_log(all_vals)
    x_all = concat([tau] + ([pub["tau"]] if pub is not None else []))
    log_x = would_be_log(x_all)
    log_axis_if_wide(ax_parts, "y", all_vals)
    log_axis_if_wide(ax_parts, "x", x_all)

    hidden = 0
    for q, st in QUANTITY_STYLE.items():
        for comp in ("local", "nonlocal"):
            v, e = data[q][comp]
            shown = draw(
                ax_parts,
                tau,
                v,
                e,
                log_y=log_y,
                log_x=log_x,
                color=st["color"],
                marker=st["marker"],
                mfc="white" if comp == "local" else st["color"],
                linestyle=COMPONENT_STYLE[comp]["linestyle"],
                label=f"${st['tex']}$ {COMPONENT_STYLE[comp]['label']}",
            )
            hidden += int(np.isfinite(v).sum()) - shown.size
        v, e = data[q]["total"]
        draw(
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
            draw_published(ax_tot, pub["tau"], pub[q], st["marker"], log_y=log_y, log_x=log_x)

    if not np.isfinite(parts_vals).any():
        note(ax_parts, "no local/nonlocal data")
    if hidden:
        note(ax_parts, f"{hidden} non-positive value(s) not shown (log axis)", loc="lower right")
    for ax in axes:
        ax.set_xlabel(TAU_LABEL)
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
        tot_handles.append(published_handle("o", f"{PUBLISHED_LABEL} (same symbol shapes)"))
    else:
        note(ax_tot, f"no published values for {omegaz_label(oz)}", loc="lower right")
    if tot_handles:
        ax_tot.legend(handles=tot_handles, frameon=False, loc="lower right")
    fig.suptitle(
        rf"Fig. 13: transport coefficients vs optical depth, {omegaz_label(oz)}", fontsize=9.5
    )
    fig.text(0.5, 0.915, ZETA_VARIANT_TEXT[zeta_variant], fontsize=7, ha="center", color="0.3")
    return fig


if __name__ == "__main__":
    raise SystemExit(main())
