"""Fig. 10 of Salo, Schmidt & Spahn (2001): example of the temperature derivatives.

One ``ringsim tderiv`` run (docs §5.4): the shear-corrected velocities are multiplied by
a factor f (11 values 0.5 ... 2.0, each applied several times) and the relaxation back
to the steady temperature T_st is followed in 0.05-orbit intervals. The input is the
run's fit file (``ringsim tderiv-fit RUN``; a run file written by this version of
``ringsim tderiv`` holds the same): the figure only plots what it stores.

(a) T / T_st against the time since the perturbation, one curve per factor f (mean
    over its perturbations); dashed lines at (1 -+ lower) and (1 -+ upper), the window
    lower < |T - T_st| / T_st < upper used in the fits.
(b)-(d) pressure p, shear viscosity nu and net cooling Gamma_sim - (9/4) Omega^2 tau nu
    of every interval against Delta T = T - T_st (grey: not fitted, i.e. outside the
    window or, by default, after the relaxation's first passage into the steady band;
    coloured by f: used in the fits, ``fitted_relax``), with the fitted straight lines:
    the stored least-squares lines (slopes ``dp_dT``, ``dnu_dT``, ``dcooling_dT``,
    intercepts ``p_intercept``, ``nu_intercept``, ``cooling_intercept``); the
    steady-segment values p_st, nu_st (used for the logarithmic derivatives) are marked
    at Delta T = 0.

Simulation quantities (sigma replaced by tau), units r and Omega: T and p in (r Omega)^2,
nu in r^2 Omega, the cooling in r^2 Omega^3 (per unit area, tau-weighted).

    python workflow/scripts/fig10.py --config CONFIG --label LABEL \
        (--paper-quality|--not-paper-quality) --out fig10.pdf --out fig10.png TDERIV_FIT.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (  # noqa: E402
    Provenance,
    base_parser,
    log_axis_if_wide,
    save,
    setup_matplotlib,
    stamp,
)
from _examples import load_run, panel_label, pm, run_text, scalar  # noqa: E402

#: (variable, stored slope, stored intercept, steady value or None, y label, derived
#: result, its symbol)
FITS = (
    (
        "p_relax",
        "dp_dT",
        "p_intercept",
        "p_st",
        r"pressure $p$  $[(r\Omega)^2]$",
        "Dp_DT",
        r"\partial\ln p/\partial\ln T",
    ),
    (
        "nu_relax",
        "dnu_dT",
        "nu_intercept",
        "nu_st",
        r"viscosity $\nu$  $[r^2\Omega]$",
        "Dnu_DT",
        r"\partial\ln\nu/\partial\ln T",
    ),
    (
        "cooling_relax",
        "dcooling_dT",
        "cooling_intercept",
        None,
        r"$\Gamma_{\rm sim}-\frac{9}{4}\Omega^2\tau\nu$  $[r^2\Omega^3]$",
        "E_T",
        "E_T",
    ),
)


def result_text(ds, name: str, symbol: str) -> str:
    return rf"${symbol} = {pm(scalar(ds, name), scalar(ds, name + '_err'))}$"


def main(argv: list[str] | None = None) -> int:
    parser = base_parser("Fig. 10: temperature derivatives (example run)")
    parser.add_argument("--out", action="append", required=True, help="output file(s)")
    args = parser.parse_args(argv)
    ds = load_run(args.inputs, "tderiv")
    missing = [v for v in ("fitted_relax", *(f[2] for f in FITS)) if v not in ds]
    if missing:
        raise SystemExit(
            f"{args.inputs[0]} has no {', '.join(missing)}: give the run's fit file "
            "(ringsim tderiv-fit RUN --out FIT.nc)"
        )
    prov = Provenance(args, [ds])
    plt = setup_matplotlib()
    from matplotlib import cm
    from matplotlib.colors import Normalize

    T_st = scalar(ds, "T_st")
    lower, upper = scalar(ds, "window_lower"), scalar(ds, "window_upper")
    factors = np.asarray(ds.factor.values, float)
    t = np.asarray(ds.t_since.values, float)
    T = np.asarray(ds.T_relax.values, float)  # (factor, perturbation, step)
    dT = T - T_st
    # the intervals in the fit: inside the window and (ringsim tderiv --samples
    # relaxation) before the relaxation's first passage into the steady band
    inside = np.asarray(ds.fitted_relax.values, bool)
    norm = Normalize(factors.min(), factors.max())
    cmap = cm.get_cmap("coolwarm") if hasattr(cm, "get_cmap") else plt.get_cmap("coolwarm")
    fcol = np.broadcast_to(factors[:, None, None], T.shape)

    fig, axes = plt.subplots(2, 2, figsize=(7.4, 6.6))
    ax = axes[0, 0]
    for i, f in enumerate(factors):
        ax.plot(t, np.nanmean(T[i], axis=0) / T_st, color=cmap(norm(f)), lw=1.1)
    for level, ls in ((lower, "--"), (upper, "--")):
        for sign in (-1, 1):
            ax.axhline(1 + sign * level, color="0.3", lw=0.8, linestyle=ls)
    ax.axhline(1.0, color="0.6", lw=0.6, linestyle=":")
    log_axis_if_wide(ax, "x", t)
    ax.set_xlabel("time since the perturbation  [orbital periods]")
    ax.set_ylabel(r"$T/T_{\rm st}$ (mean over the perturbations)")
    ax.set_title(
        rf"$T_{{\rm st}} = {pm(T_st, scalar(ds, 'T_st_err'))}\ (r\Omega)^2$;  dashed: window "
        rf"${lower:g} < |T-T_{{\rm st}}|/T_{{\rm st}} < {upper:g}$",
        fontsize=7.5,
    )
    ylo, yhi = ax.get_ylim()
    ax.set_ylim(min(ylo, 1 - 1.2 * upper), max(yhi, 1 + 1.2 * upper))
    sm = cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax, pad=0.02, fraction=0.06)
    cb.set_label("velocity factor $f$", fontsize=8)
    cb.ax.tick_params(labelsize=7)
    panel_label(ax, "(a)", "lower right")

    xr_lo = np.nanmin(np.where(inside, dT, np.nan))
    xr_hi = np.nanmax(np.where(inside, dT, np.nan))
    for k, (name, slope_name, intercept_name, st_name, ylabel, result, symbol) in enumerate(FITS):
        ax = axes.flat[k + 1]
        y = np.asarray(ds[name].values, float)
        out = ~inside & np.isfinite(y) & np.isfinite(dT)
        ax.scatter(
            dT[out],
            y[out],
            s=3,
            color="0.75",
            lw=0,
            rasterized=True,
            label="not fitted: outside the window\nor after the return to $T_{\\rm st}$",
        )
        ax.scatter(
            dT[inside],
            y[inside],
            s=4,
            c=fcol[inside],
            cmap=cmap,
            norm=norm,
            lw=0,
            rasterized=True,
            label="in window (fitted)",
        )
        slope, a = scalar(ds, slope_name), scalar(ds, intercept_name)
        xx = np.linspace(xr_lo, xr_hi, 50)
        lab = "fit: " + result_text(ds, result, symbol)
        ax.plot(xx, a + slope * xx, color="k", lw=1.5, label=lab)
        if st_name is not None:
            ax.plot(
                [0.0],
                [scalar(ds, st_name)],
                marker="*",
                ms=8,
                color="k",
                mfc="gold",
                linestyle="none",
                label="steady state",
                zorder=5,
            )
        for sign in (-1, 1):
            for level in (lower, upper):
                ax.axvline(sign * level * T_st, color="0.3", lw=0.6, linestyle="--")
        # focus on the window (plus margin); the far points are off scale
        pad = 0.6 * upper * T_st
        ax.set_xlim(-upper * T_st - pad, upper * T_st + pad)
        near = np.isfinite(y) & (np.abs(dT) < upper * T_st + pad)
        if near.any():
            lo, hi = np.nanpercentile(y[near], [0.5, 99.5])
            span = hi - lo
            ax.set_ylim(lo - 0.08 * span, hi + 0.35 * span)
        ax.set_xlabel(r"$\Delta T = T - T_{\rm st}$  $[(r\Omega)^2]$")
        ax.set_ylabel(ylabel)
        leg = ax.legend(loc="upper left", frameon=False, fontsize=6.8)
        for handle in leg.legend_handles[:2]:
            handle.set_sizes([16])
        panel_label(ax, f"({'bcd'[k]})", "lower right")

    fig.suptitle(
        rf"Fig. 10: temperature derivatives, {run_text(ds)}"
        "\n"
        + ",  ".join(result_text(ds, f[5], f[6]) for f in FITS)
        + f"  ({int(scalar(ds, 'n_points', 0))} intervals in the window)",
        fontsize=9,
        y=0.99,
    )
    fig.subplots_adjust(left=0.1, right=0.98, top=0.9, bottom=0.12, hspace=0.3, wspace=0.42)
    stamp(fig, prov)
    save(fig, args.out, prov)
    print(f"fig10: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
