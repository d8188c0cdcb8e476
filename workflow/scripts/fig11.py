"""Fig. 11 of Salo, Schmidt & Spahn (2001): steady-state T, p/tau, nu and w_c.

Upper row against the optical depth tau: temperature T, simulation pressure divided by
tau (total, local, nonlocal), shear viscosity nu (total, local, nonlocal). Lower row:
impact frequency w_c against tau, and p/tau and nu against w_c. Colours/markers
distinguish Omega_z/Omega; line styles the local (dotted) and nonlocal (dashed) parts.
Open grey symbols: the totals of the published Table I ("Salo et al. (2001)"; T, p/tau,
nu and w_c at their tau, p/tau and nu at their w_c).

    python workflow/scripts/fig11.py --config CONFIG --label LABEL --out fig11.pdf \
        --out fig11.png [--published table1_published.csv] results/steady/steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _coefficients import (  # noqa: E402
    PUBLISHED_AUTHORS,
    draw_published,
    omegaz_legend_handles,
    published_for,
    steady_figure_main,
    top_legend,
)
from _common import (  # noqa: E402
    COMPONENT_STYLE,
    component_handles,
    log_axis_if_wide,
    omegaz_label,
    omegaz_style,
    series,
    setup_matplotlib,
)

P_LABEL = r"$p/\tau$  $[(r\Omega)^2]$"
NU_LABEL = r"$\nu$  $[r^2\Omega]$"
TAU_LABEL = r"optical depth $\tau$"
WC_LABEL = r"impact frequency $w_c/\Omega$"


def components(ds, oz, base: str, divide_by_tau: bool):
    tau = np.asarray(ds.tau.values, float)
    names = {"total": base, "local": f"{base}_local", "nonlocal": f"{base}_nonlocal"}
    out = {}
    for comp, name in names.items():
        v, e = series(ds, name, oz)
        if divide_by_tau:
            v, e = v / tau, e / tau
        out[comp] = (v, e)
    return out


def plot_components(ax, x, comps, style, xerr=None):
    vals = []
    for comp in ("total", "local", "nonlocal"):
        v, e = comps[comp]
        ok = np.isfinite(v) & np.isfinite(x)
        if not ok.any():
            continue
        vals.append(v[ok])
        if comp == "total":
            ax.errorbar(
                x[ok],
                v[ok],
                yerr=e[ok],
                xerr=None if xerr is None else xerr[ok],
                color=style["color"],
                marker=style["marker"],
                ms=4,
                lw=1.3,
                linestyle="-",
            )
        else:
            ax.plot(
                x[ok],
                v[ok],
                color=style["color"],
                lw=1.0,
                linestyle=COMPONENT_STYLE[comp]["linestyle"],
            )
    return np.concatenate(vals) if vals else np.array([])


def published_columns(pub: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The published Table I columns that Fig. 11 shows: tau, T, p/tau, nu, w_c."""
    return {
        "tau": pub["tau"],
        "T": pub["T"],
        "p": pub["p"] / pub["tau"],
        "nu": pub["nu"],
        "wc": pub["wc_over_omega"],
    }


def figure(ds, published: dict | None):
    """Fig. 11 of the steady datasets ``ds`` and the published Table I (``read_published``).

    Returns (figure, the free top of the figure under the legend, for ``finish``).
    """
    plt = setup_matplotlib()

    omegaz = [float(v) for v in ds.omegaz.values]
    tau = np.asarray(ds.tau.values, float)
    fig, axes = plt.subplots(2, 3, figsize=(10.0, 6.8))
    collected = {k: [] for k in ("T", "p", "nu", "wc")}
    taus = [tau]
    pubs = {}
    for j, oz in enumerate(omegaz):
        st = omegaz_style(oz, j)
        T, Te = series(ds, "T", oz)
        wc, wce = series(ds, "wc_over_omega", oz)
        ok = np.isfinite(T)
        axes[0, 0].errorbar(
            tau[ok], T[ok], yerr=Te[ok], color=st["color"], marker=st["marker"], ms=4, lw=1.3
        )
        collected["T"].append(T[ok])
        p = components(ds, oz, "p", divide_by_tau=True)
        nu = components(ds, oz, "nu", divide_by_tau=False)
        collected["p"].append(plot_components(axes[0, 1], tau, p, st))
        collected["nu"].append(plot_components(axes[0, 2], tau, nu, st))
        ok = np.isfinite(wc)
        axes[1, 0].errorbar(
            tau[ok], wc[ok], yerr=wce[ok], color=st["color"], marker=st["marker"], ms=4, lw=1.3
        )
        collected["wc"].append(wc[ok])
        plot_components(axes[1, 1], wc, p, st, xerr=wce)
        plot_components(axes[1, 2], wc, nu, st, xerr=wce)
        pub = published_for(published, oz)
        if pub is None:
            continue
        pubs[oz] = pub
        cols = published_columns(pub)
        label = f"{PUBLISHED_AUTHORS}, {omegaz_label(oz)}"
        for ax, x, q in (
            (axes[0, 0], "tau", "T"),
            (axes[0, 1], "tau", "p"),
            (axes[0, 2], "tau", "nu"),
            (axes[1, 0], "tau", "wc"),
            (axes[1, 1], "wc", "p"),
            (axes[1, 2], "wc", "nu"),
        ):
            collected[q].append(draw_published(ax, cols[x], cols[q], st["marker"], label=label))
        taus.append(cols["tau"])

    def cat(key):
        return np.concatenate(collected[key]) if collected[key] else np.array([])

    tau_all = np.concatenate(taus)
    for ax in axes[0]:
        ax.set_xlabel(TAU_LABEL)
        log_axis_if_wide(ax, "x", tau_all)
    axes[1, 0].set_xlabel(TAU_LABEL)
    log_axis_if_wide(axes[1, 0], "x", tau_all)
    for ax in axes[1, 1:]:
        ax.set_xlabel(WC_LABEL)
        log_axis_if_wide(ax, "x", cat("wc"))
    axes[0, 0].set_ylabel(r"temperature $T$  $[(r\Omega)^2]$")
    axes[0, 1].set_ylabel(P_LABEL)
    axes[0, 2].set_ylabel(NU_LABEL)
    axes[1, 0].set_ylabel(WC_LABEL)
    axes[1, 1].set_ylabel(P_LABEL)
    axes[1, 2].set_ylabel(NU_LABEL)
    for ax in (axes[0, 1], axes[1, 1]):
        log_axis_if_wide(ax, "y", cat("p"))
    for ax in (axes[0, 2], axes[1, 2]):
        log_axis_if_wide(ax, "y", cat("nu"))
    log_axis_if_wide(axes[1, 0], "y", cat("wc"))

    oz_handles, ncol = omegaz_legend_handles(omegaz, pubs, published_label=PUBLISHED_AUTHORS)
    comp_handles = component_handles(("total", "local", "nonlocal"))
    axes[0, 2].legend(handles=comp_handles, frameon=False, loc="best")
    for ax, letter in zip(axes.flat, "abcdef", strict=True):
        ax.set_title(f"({letter})", loc="left", fontsize=8.5)
    fig.suptitle(
        r"Fig. 11: steady state vs optical depth $\tau$ and impact frequency $w_c$", fontsize=9.5
    )
    top = top_legend(fig, oz_handles, y=0.955, ncol=ncol)
    return fig, top


def main(argv: list[str] | None = None) -> int:
    return steady_figure_main("Fig. 11: steady-state T, p/tau, nu, w_c", "fig11", figure, argv)


if __name__ == "__main__":
    raise SystemExit(main())
