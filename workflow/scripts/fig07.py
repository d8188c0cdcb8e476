"""Fig. 7 of Salo, Schmidt & Spahn (2001): example of the bulk-viscosity measurement.

One ``ringsim bulk`` run (docs §5.2): after the relaxation a standing compression wave
is kicked, dv_x = A_v cos(2 pi x / L_x), every few orbits; in each 0.05-orbit
collection interval and each radial zone the run records tau, p_local, p_nonlocal and
the mean radial velocity du_x, whose centred differences across the (periodic) zones
give the compression Delta = d_x du_x. p_c is the steady-state pressure at the zone's
instantaneous tau (quadratic interpolation of steady runs). Left column: local
pressure, right column: nonlocal pressure. The input is the run's fit file
(``ringsim bulk-fit RUN``; a run file written by this version of ``ringsim bulk`` holds
the same): the figure only plots what it stores.

(a), (b) one collection interval shortly after a kick (the interval with the largest
    rms compression within the first orbit after a kick): instantaneous zone pressure p
    (solid) and the equilibrium pressure p_c(tau) (dash-dotted).
(c), (d) the same interval: p - p_c (dashed), the prediction of the fit,
    offset - tau zeta Delta (dotted), and, on the right axis, the instantaneous
    compression Delta (thick solid).
(e), (f) all zone-interval points after the relaxation (density of points, logarithmic
    grey scale; binned means as symbols): p - p_c against the fit regressor -tau Delta,
    with the stored least-squares lines p - p_c = offset - tau zeta Delta: the plain fit
    (solid; ``zeta*_plain``, ``offset_local``, ``offset_nonlocal``) and the estimate, the
    fit with du_x low-passed to the kicked harmonic before differencing (dashed;
    ``zeta*``, ``offset_*_smoothed``; its own regressor, ``compression_smoothed``, is
    not drawn), on the same axes for comparison: the estimate is largely free of the
    regression dilution of the plain fit by the noise of the zone means.

Simulation quantities (sigma replaced by tau), units r and Omega: pressures in
(r Omega)^2 (tau-weighted), Delta in Omega, zeta (kinematic) in r^2 Omega.

    python workflow/scripts/fig07.py --config CONFIG --label LABEL \
        (--paper-quality|--not-paper-quality) --out fig07.pdf --out fig07.png BULK_FIT.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, save, setup_matplotlib, stamp  # noqa: E402
from _examples import load_run, panel_label, pm, run_config, run_text, scalar  # noqa: E402

from ringsim.transport import offset_variables, zeta_variables  # noqa: E402

COMPONENTS = ("local", "nonlocal")
COLOURS = {"local": "#1f77b4", "nonlocal": "#d62728"}


def zeta_name(ds, comp: str, smoothed: bool = False) -> str:
    """The file's slope of one fit (:func:`ringsim.transport.zeta_variables`)."""
    return zeta_variables(ds, "smoothed" if smoothed else "plain")[comp]


def offset_name(comp: str, smoothed: bool = False) -> str:
    """The file's intercept of one fit (:func:`ringsim.transport.offset_variables`)."""
    return offset_variables("smoothed" if smoothed else "plain")[comp]


def zeta_text(ds, comp: str, smoothed: bool = False) -> str:
    name = zeta_name(ds, comp, smoothed)
    sub = "" if comp == "total" else rf"_{{\rm {comp}}}"
    return rf"$\zeta{sub} = {pm(scalar(ds, name), scalar(ds, name + '_err'))}\ r^2\Omega$"


def example_interval(ds, used: np.ndarray) -> int:
    """Interval with the largest rms compression within one orbit after a kick."""
    kick = np.asarray(ds.kick_index.values)
    comp = np.asarray(ds.compression.values, float)
    ipo = run_config(ds).get("run", {}).get("intervals_per_orbit", 20)
    idx = np.flatnonzero(used)
    first = {}
    for i in idx:
        first.setdefault(kick[i], i)
    phase = np.array([i - first[kick[i]] for i in idx])
    cand = idx[phase < ipo]
    rms = np.sqrt(np.nanmean(comp[cand] ** 2, axis=1))
    return int(cand[np.nanargmax(rms)])


def binned_means(x, y, nbins: int = 15):
    """Means of y in equally populated bins of x (centres, means, standard errors)."""
    order = np.argsort(x)
    parts = np.array_split(order, nbins)
    xc = np.array([x[p].mean() for p in parts])
    ym = np.array([y[p].mean() for p in parts])
    ye = np.array([y[p].std(ddof=1) / np.sqrt(p.size) for p in parts])
    return xc, ym, ye


def main(argv: list[str] | None = None) -> int:
    parser = base_parser("Fig. 7: bulk viscosity (example run)")
    parser.add_argument("--out", action="append", required=True, help="output file(s)")
    args = parser.parse_args(argv)
    ds = load_run(args.inputs, "bulk")
    missing = [offset_name(c, smoothed=True) for c in COMPONENTS]
    missing = [v for v in missing if v not in ds]
    if missing:
        raise SystemExit(
            f"{args.inputs[0]} has no {', '.join(missing)}: give the run's fit file "
            "(ringsim bulk-fit RUN --out FIT.nc)"
        )
    prov = Provenance(args, [ds])
    plt = setup_matplotlib()
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Patch

    x_zone = np.asarray(ds.x_zone.values, float)
    lx = float(ds.attrs.get("lx", (x_zone[1] - x_zone[0]) * x_zone.size))
    tau_z = np.asarray(ds.tau_zone.values, float)
    delta = np.asarray(ds.compression.values, float)
    used = (np.asarray(ds.kick_index.values) >= 0) & np.all(np.isfinite(delta), axis=1)
    xfit = -tau_z * delta
    i0 = example_interval(ds, used)
    t0 = float(ds.t_end.values[i0])
    ipo = run_config(ds).get("run", {}).get("intervals_per_orbit", 20)
    kick_first = np.flatnonzero(np.asarray(ds.kick_index.values) == ds.kick_index.values[i0])[0]
    since = (i0 - kick_first + 1) / ipo

    fig = plt.figure(figsize=(7.4, 8.6))
    outer = fig.add_gridspec(2, 1, height_ratios=[2.0, 1.55], hspace=0.3)
    top = outer[0].subgridspec(2, 2, hspace=0.1, wspace=0.55)
    bottom = outer[1].subgridspec(1, 2, wspace=0.3)
    axes = np.empty((3, 2), dtype=object)
    for j in range(2):
        axes[0, j] = fig.add_subplot(top[0, j])
        axes[1, j] = fig.add_subplot(top[1, j], sharex=axes[0, j])
        axes[2, j] = fig.add_subplot(bottom[0, j])
    dp_all = {}
    for j, comp in enumerate(COMPONENTS):
        col = COLOURS[comp]
        p = np.asarray(ds[f"p_{comp}_zone"].values, float)
        pc = np.asarray(ds[f"p_c_{comp}_zone"].values, float)
        dp = p - pc
        dp_all[comp] = dp
        # the stored lines: the plain fit (solid) and the estimate (dashed)
        zeta, off = scalar(ds, zeta_name(ds, comp)), scalar(ds, offset_name(comp))
        zs = scalar(ds, zeta_name(ds, comp, smoothed=True))
        a_s = scalar(ds, offset_name(comp, smoothed=True))

        # (a), (b): p and p_c in the example interval
        ax = axes[0, j]
        ax.plot(x_zone, p[i0], "-", color=col, lw=1.4, marker="o", ms=3, label="$p$")
        ax.plot(x_zone, pc[i0], "-.", color="k", lw=1.2, label=r"$p_c(\tau)$")
        ax.set_ylabel(rf"$p_{{\rm {comp}}}$  $[(r\Omega)^2]$")
        ax.set_xlim(-0.5 * lx, 0.5 * lx)
        ax.tick_params(labelbottom=False)
        lo, hi = np.nanmin([p[i0], pc[i0]]), np.nanmax([p[i0], pc[i0]])
        ax.set_ylim(lo - 0.1 * (hi - lo), hi + 0.45 * (hi - lo))
        ax.legend(loc="upper right", frameon=False, ncol=2)
        ax.set_title(f"{comp} pressure", fontsize=9)
        panel_label(ax, f"({'ab'[j]})", "upper left")

        # (c), (d): p - p_c, fit prediction, compression
        ax = axes[1, j]
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.plot(x_zone, dp[i0], "--", color=col, lw=1.3, marker="o", ms=3, label=r"$p-p_c$")
        ax.plot(
            x_zone,
            off + zeta * xfit[i0],
            ":",
            color="k",
            lw=1.3,
            label=r"fit: offset $-\,\tau\zeta\Delta$",
        )
        axc = ax.twinx()
        axc.plot(x_zone, delta[i0], "-", color="0.35", lw=2.6, alpha=0.8, label=r"$\Delta$ (right)")
        axc.set_ylabel(r"compression $\Delta=\partial_x\delta u_x$  $[\Omega]$", fontsize=8)
        m = 1.6 * np.nanmax(np.abs(dp[i0]))
        ax.set_ylim(-m, m)
        mc = 1.6 * np.nanmax(np.abs(delta[i0]))
        axc.set_ylim(-mc, mc)
        ax.set_ylabel(rf"$p_{{\rm {comp}}}-p_{{c,\rm {comp}}}$  $[(r\Omega)^2]$")
        ax.set_xlabel(r"radial position $x$  $[r]$")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = axc.get_legend_handles_labels()
        ax.legend(
            h1 + h2,
            l1 + l2,
            loc="upper center",
            frameon=False,
            ncol=3,
            fontsize=6.5,
            columnspacing=0.8,
            handlelength=1.8,
        )
        panel_label(ax, f"({'cd'[j]})", "lower left")

        # (e), (f): all points
        ax = axes[2, j]
        xx, yy = xfit[used].ravel(), dp[used].ravel()
        ok = np.isfinite(xx) & np.isfinite(yy)
        xx, yy = xx[ok], yy[ok]
        xlo, xhi = np.percentile(xx, [0.2, 99.8])
        ylo, yhi = np.percentile(yy, [0.2, 99.8])
        xpad, ypad = 0.1 * (xhi - xlo), 0.1 * (yhi - ylo)
        extent = (xlo - xpad, xhi + xpad, ylo - ypad, yhi + 0.6 * (yhi - ylo))
        hb = ax.hexbin(
            xx, yy, gridsize=45, extent=extent, cmap="Greys", norm=LogNorm(), mincnt=1, lw=0.1
        )
        hb.set_rasterized(True)
        xc, ym, ye = binned_means(xx, yy)
        ax.errorbar(
            xc,
            ym,
            yerr=ye,
            fmt="o",
            ms=3.5,
            color=col,
            mfc="white",
            lw=0.9,
            label="binned means",
            zorder=4,
        )
        line = np.linspace(extent[0], extent[1], 20)
        ax.plot(
            line,
            off + zeta * line,
            "-",
            color="k",
            lw=1.5,
            label="fit: " + zeta_text(ds, comp),
            zorder=5,
        )
        ax.plot(
            line,
            a_s + zs * line,
            "--",
            color=col,
            lw=1.3,
            label="low-passed $\\Delta$: " + zeta_text(ds, comp, smoothed=True),
            zorder=5,
        )
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.set_xlabel(r"$-\tau\,\Delta$  $[\Omega]$")
        ax.set_ylabel(rf"$p_{{\rm {comp}}}-p_{{c,\rm {comp}}}$  $[(r\Omega)^2]$")
        handles, labels = ax.get_legend_handles_labels()
        handles.append(Patch(facecolor="0.45", edgecolor="none"))
        labels.append(f"all points (log density, max {int(hb.get_array().max())} per cell)")
        ax.legend(handles, labels, loc="upper left", frameon=False, fontsize=6.8)
        panel_label(ax, f"({'ef'[j]})", "lower right")

    fig.subplots_adjust(left=0.11, right=0.9, top=0.91, bottom=0.1)
    n_pts = int(np.count_nonzero(np.isfinite(xfit[used])))
    fig.text(
        0.5,
        axes[2, 0].get_position().y1 + 0.012,
        rf"(a)-(d): one {1 / ipo:g}-orbit interval, t = {t0:.2f} orbits, "
        rf"{since:.2f} orbits after a kick"
        "\n"
        rf"(e), (f): all {n_pts} zone-interval points "
        f"after the relaxation ({ds.sizes['zone']} zones x {int(used.sum())} intervals, "
        rf"{int(scalar(ds, 'n_kicks', 0))} kicks of $A_v = {scalar(ds, 'amplitude'):g}\,r\Omega$)",
        ha="center",
        va="bottom",
        fontsize=7,
        color="0.2",
    )
    fig.suptitle(
        rf"Fig. 7: bulk viscosity, {run_text(ds)}"
        "\n"
        rf"{zeta_text(ds, 'total')}  ({zeta_text(ds, 'local')}, {zeta_text(ds, 'nonlocal')});"
        rf"  low-passed $\Delta$: {zeta_text(ds, 'total', smoothed=True)}",
        fontsize=9,
        y=0.99,
    )
    stamp(fig, prov)
    save(fig, args.out, prov)
    print(f"fig07: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
