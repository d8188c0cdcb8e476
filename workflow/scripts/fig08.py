"""Fig. 8 of Salo, Schmidt & Spahn (2001): example of the heat-conductivity measurement.

One ``ringsim heat`` run (docs §5.3): the Bridges velocity scale varies across the box,
v_c(x) = v_c [1 + A_eps cos(2 pi x / L_x)], which maintains a steady, non-uniform
temperature profile; the time-averaged zone profiles give kappa from
q = -kappa tau d_x T (local and nonlocal flux separately). The input is the run's fit
file (``ringsim heat-fit RUN``; a run file written by this version of ``ringsim heat``
holds the same): the figure only plots what it stores.

(a) steady temperature profile T(x) of the radial zones (error bars: standard error
    over the run's time blocks) and, on the right axis, the imposed v_c(x)/v_c.
(b) radial temperature gradient d_x T (solid, left axis) and the local (dashed) and
    nonlocal (dotted) radial heat fluxes (right axis), shaded by their block errors.
(c), (d) q_local and q_nonlocal of every zone against -tau d_x T with the stored
    least-squares lines, fitted to the time-averaged profiles: slopes ``kappa_local``,
    ``kappa_nonlocal`` (errors from the per-block fits), intercepts ``offset_local``,
    ``offset_nonlocal`` (the fits allow a uniform flux offset).

The block errors are those of the stored per-block profiles (``<name>_zone_blocks``, the
run's own blocks). Simulation quantities (sigma replaced by tau), units r and Omega: T in
(r Omega)^2, d_x T in r Omega^2, q in (r Omega)^3 (tau-weighted), kappa in r^2 Omega.

    python workflow/scripts/fig08.py --config CONFIG --label LABEL \
        (--paper-quality|--not-paper-quality) --out fig08.pdf --out fig08.png HEAT_FIT.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, save, setup_matplotlib, stamp  # noqa: E402
from _examples import (  # noqa: E402
    block_error,
    heat_profiles,
    load_run,
    panel_label,
    pm,
    run_text,
    scalar,
)

FLUX_STYLE = {
    "local": {"color": "#1f77b4", "linestyle": "--", "marker": "o"},
    "nonlocal": {"color": "#d62728", "linestyle": ":", "marker": "s"},
}


def kappa_text(ds, comp: str) -> str:
    name = "kappa" if comp == "total" else f"kappa_{comp}"
    sub = "" if comp == "total" else rf"_{{\rm {comp}}}"
    return rf"$\kappa{sub} = {pm(scalar(ds, name), scalar(ds, name + '_err'))}\ r^2\Omega$"


def main(argv: list[str] | None = None) -> int:
    parser = base_parser("Fig. 8: heat conductivity (example run)")
    parser.add_argument("--out", action="append", required=True, help="output file(s)")
    args = parser.parse_args(argv)
    ds = load_run(args.inputs, "heat")
    missing = [v for v in ("offset_local", "offset_nonlocal") if v not in ds]
    if missing:
        raise SystemExit(
            f"{args.inputs[0]} has no {', '.join(missing)}: give the run's fit file "
            "(ringsim heat-fit RUN --out FIT.nc)"
        )
    prov = Provenance(args, [ds])
    plt = setup_matplotlib()
    from matplotlib.ticker import MaxNLocator

    x = np.asarray(ds.x_zone.values, float)
    lx = float(ds.attrs.get("lx", 2 * np.max(np.abs(x)) * len(x) / (len(x) - 1)))
    tau_z = np.asarray(ds.tau_zone.values, float)
    T = np.asarray(ds.T_zone.values, float)
    dTdx = np.asarray(ds.dTdx_zone.values, float)
    q = {c: np.asarray(ds[f"q_{c}_zone"].values, float) for c in ("local", "nonlocal")}
    blocks = heat_profiles(ds)
    if blocks is not None:
        err_T = block_error(blocks["T"])
        err_dT = block_error(blocks["dTdx"])
        err_q = {c: block_error(blocks[f"q_{c}"]) for c in q}
        err_x = block_error(blocks["tau"] * blocks["dTdx"])
        nb = blocks["T"].shape[0]
    elif "T_zone_blocks" in ds:
        err_T = block_error(ds["T_zone_blocks"].values)
        err_dT = err_x = None
        err_q = {c: None for c in q}
        nb = ds.sizes["block"]
    else:
        err_T = err_dT = err_x = None
        err_q = {c: None for c in q}
        nb = 0
    amp = scalar(ds, "amplitude")

    fig, axes = plt.subplots(2, 2, figsize=(7.4, 6.4))
    # (a) temperature profile
    ax = axes[0, 0]
    ax.errorbar(x, T, yerr=err_T, fmt="o-", ms=3.5, color="k", lw=1.0, capsize=1.5, label="$T$")
    ax.set_xlabel(r"radial position $x$  $[r]$")
    ax.set_ylabel(r"temperature $T$  $[(r\Omega)^2]$")
    ax.set_xlim(-0.5 * lx, 0.5 * lx)
    lines = [ax.get_legend_handles_labels()]
    if np.isfinite(amp):
        axv = ax.twinx()
        xx = np.linspace(-0.5 * lx, 0.5 * lx, 200)
        axv.plot(
            xx,
            1 + amp * np.cos(2 * np.pi * xx / lx),
            color="0.55",
            lw=1.0,
            linestyle="-.",
            label=rf"$v_c(x)/v_c$ ($A_\varepsilon = {amp:g}$)",
        )
        axv.set_ylabel(r"$v_c(x)/v_c$", color="0.4")
        axv.tick_params(axis="y", colors="0.4")
        lines.append(axv.get_legend_handles_labels())
    handles = [h for hl in lines for h in hl[0]]
    labels = [lab for hl in lines for lab in hl[1]]
    ax.legend(handles, labels, loc="lower center", frameon=False)
    ylo, yhi = ax.get_ylim()
    ax.set_ylim(ylo - 0.25 * (yhi - ylo), yhi + 0.1 * (yhi - ylo))
    panel_label(ax, "(a)", "upper left")

    # (b) gradient and fluxes
    ax = axes[0, 1]
    ax.plot(x, dTdx, color="k", lw=1.4, label=r"$\partial_x T$ (left)")
    if err_dT is not None:
        ax.fill_between(x, dTdx - err_dT, dTdx + err_dT, color="0.8", lw=0)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel(r"radial position $x$  $[r]$")
    ax.set_ylabel(r"$\partial_x T$  $[r\Omega^2]$")
    ax.set_xlim(-0.5 * lx, 0.5 * lx)
    axq = ax.twinx()
    for comp, st in FLUX_STYLE.items():
        axq.plot(
            x,
            q[comp],
            color=st["color"],
            linestyle=st["linestyle"],
            lw=1.4,
            label=rf"$q_{{\rm {comp}}}$ (right)",
        )
        if err_q[comp] is not None:
            axq.fill_between(
                x, q[comp] - err_q[comp], q[comp] + err_q[comp], color=st["color"], alpha=0.15
            )
    axq.set_ylabel(r"radial heat flux $q$  $[(r\Omega)^3]$")
    # symmetric ranges, so that both zero lines coincide
    for a, vals in ((ax, dTdx), (axq, np.concatenate(list(q.values())))):
        m = 1.9 * np.nanmax(np.abs(vals))
        a.set_ylim(-m, m)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = axq.get_legend_handles_labels()
    ax.legend(
        h1 + h2,
        l1 + l2,
        loc="upper center",
        frameon=False,
        ncol=2,
        fontsize=6.8,
        columnspacing=1.2,
        handlelength=2.2,
    )
    panel_label(ax, "(b)", "lower left")

    # (c), (d) fits
    xfit = -tau_z * dTdx
    for k, comp in enumerate(("local", "nonlocal")):
        ax = axes[1, k]
        st = FLUX_STYLE[comp]
        slope, a = scalar(ds, f"kappa_{comp}"), scalar(ds, f"offset_{comp}")
        ax.errorbar(
            xfit,
            q[comp],
            xerr=err_x,
            yerr=err_q[comp],
            fmt=st["marker"],
            ms=4,
            mfc="none",
            color=st["color"],
            capsize=1.5,
            lw=0.8,
            label=f"zones (time averages, errors from {nb} blocks)" if nb else "zones",
        )
        span = np.nanmax(np.abs(xfit)) * 1.15
        xx = np.linspace(-span, span, 20)
        ax.plot(xx, a + slope * xx, color="k", lw=1.3, label="fit: " + kappa_text(ds, comp))
        ax.axhline(0.0, color="0.7", lw=0.6, zorder=0)
        ax.axvline(0.0, color="0.7", lw=0.6, zorder=0)
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.set_xlabel(r"$-\tau\,\partial_x T$  $[r\Omega^2]$")
        ax.set_ylabel(rf"$q_{{\rm {comp}}}$  $[(r\Omega)^3]$")
        ylo, yhi = ax.get_ylim()
        ax.set_ylim(ylo, yhi + 0.3 * (yhi - ylo))
        ax.legend(loc="upper left", frameon=False, fontsize=7)
        panel_label(ax, f"({'cd'[k]})", "lower right")

    fig.suptitle(
        rf"Fig. 8: heat conductivity, {run_text(ds)}, $A_\varepsilon = {amp:g}$"
        "\n"
        rf"{kappa_text(ds, 'total')}  ({kappa_text(ds, 'local')}, {kappa_text(ds, 'nonlocal')})",
        fontsize=9,
        y=0.99,
    )
    fig.subplots_adjust(left=0.1, right=0.9, top=0.89, bottom=0.13, hspace=0.32, wspace=0.5)
    stamp(fig, prov)
    save(fig, args.out, prov)
    print(f"fig08: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
