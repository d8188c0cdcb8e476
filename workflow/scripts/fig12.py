"""Fig. 12 of Salo, Schmidt & Spahn (2001): shape and orientation of the velocity ellipsoid.

c1 >= c2 (in-plane) and c3 (vertical) are the square roots of the principal values of the
velocity dispersion tensor, delta the tilt of the major axis from the radial direction
(radians). Upper row against tau: c1, c2, c3; the axis ratios c2/c1 and c3/c1; delta.
Lower row: the same against the impact frequency w_c (the paper notes that the tensor
depends mainly on w_c). The published Table I has none of c1, c2, c3, delta; what it
has of the tensor is its trace, 3 T = c1^2 + c2^2 + c3^2, so the dispersion panels also
show the rms dispersion sqrt(T) (dash-dotted) next to the published sqrt(T) (open grey
symbols, "Salo et al. (2001)", at their tau and w_c).

    python workflow/scripts/fig12.py --config CONFIG --label LABEL --out fig12.pdf \
        --out fig12.png [--published table1_published.csv] results/steady/steady_omegaz*.nc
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
    log_axis_if_wide,
    omegaz_label,
    omegaz_style,
    ratio_err,
    series,
    setup_matplotlib,
)

AXIS_STYLE = {"c1": "-", "c2": "--", "c3": ":"}
RMS_STYLE = "-."
RMS_TEX = r"$\sqrt{T} = [(c_1^2 + c_2^2 + c_3^2)/3]^{1/2}$"
RATIO_STYLE = {"c2/c1": "-", "c3/c1": "--"}


def dispersion(ds, oz):
    c = {k: series(ds, k, oz) for k in ("c1", "c2", "c3")}
    ratios = {"c2/c1": ratio_err(*c["c2"], *c["c1"]), "c3/c1": ratio_err(*c["c3"], *c["c1"])}
    return c, ratios, series(ds, "delta", oz)


def rms_dispersion(ds, oz):
    """sqrt(T) and its error along tau (T = trace of the dispersion tensor / 3)."""
    T, Te = series(ds, "T", oz)
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(T)
        return root, Te / (2.0 * root)


def _draw(ax, x, y, e, color, marker, linestyle):
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.any():
        ax.errorbar(
            x[ok],
            y[ok],
            yerr=e[ok],
            color=color,
            marker=marker,
            ms=3.5,
            lw=1.1,
            linestyle=linestyle,
            mfc="none" if linestyle != "-" else color,
        )


def figure(ds, published: dict | None):
    """Fig. 12 of the steady datasets ``ds`` and the published Table I (``read_published``).

    Returns (figure, the free top of the figure under the legend, for ``finish``).
    """
    plt = setup_matplotlib()
    from matplotlib.lines import Line2D

    omegaz = [float(v) for v in ds.omegaz.values]
    tau = np.asarray(ds.tau.values, float)
    fig, axes = plt.subplots(2, 3, figsize=(10.0, 6.8), sharex="row")
    wcs, taus, pubs = [], [tau], {}
    for j, oz in enumerate(omegaz):
        st = omegaz_style(oz, j)
        c, ratios, (delta, delta_e) = dispersion(ds, oz)
        rms = rms_dispersion(ds, oz)
        wc, _ = series(ds, "wc_over_omega", oz)
        wcs.append(wc[np.isfinite(wc)])
        for row, x in ((0, tau), (1, wc)):
            for k, ls in AXIS_STYLE.items():
                _draw(axes[row, 0], x, *c[k], st["color"], st["marker"], ls)
            ok = np.isfinite(x) & np.isfinite(rms[0])
            axes[row, 0].plot(x[ok], rms[0][ok], color=st["color"], lw=1.0, linestyle=RMS_STYLE)
            for k, ls in RATIO_STYLE.items():
                _draw(axes[row, 1], x, *ratios[k], st["color"], st["marker"], ls)
            _draw(axes[row, 2], x, delta, delta_e, st["color"], st["marker"], "-")
        pub = published_for(published, oz)
        if pub is not None:
            pubs[oz] = pub
            label = rf"{PUBLISHED_AUTHORS}, $\sqrt{{T}}$, {omegaz_label(oz)}"
            root = np.sqrt(pub["T"])
            draw_published(axes[0, 0], pub["tau"], root, st["marker"], label=label)
            draw_published(axes[1, 0], pub["wc_over_omega"], root, st["marker"], label=label)
            taus.append(pub["tau"])
            wcs.append(pub["wc_over_omega"])
    wc_all = np.concatenate(wcs) if wcs else np.array([])
    tau_all = np.concatenate(taus)
    for j in range(3):
        axes[0, j].set_xlabel(r"optical depth $\tau$")
        log_axis_if_wide(axes[0, j], "x", tau_all)
        axes[1, j].set_xlabel(r"impact frequency $w_c/\Omega$")
        log_axis_if_wide(axes[1, j], "x", wc_all)
    for row in range(2):
        axes[row, 0].set_ylabel(r"principal dispersions $c_1, c_2, c_3$; $\sqrt{T}$  $[r\Omega]$")
        axes[row, 1].set_ylabel(r"axis ratios $c_2/c_1$, $c_3/c_1$")
        axes[row, 2].set_ylabel(r"tilt of major axis $\delta$  [rad]")

    oz_handles, ncol = omegaz_legend_handles(
        omegaz, pubs, published_label=rf"{PUBLISHED_AUTHORS}, $\sqrt{{T}}$"
    )
    axis_handles = [
        Line2D([], [], color="0.2", linestyle=ls, label=rf"$c_{k[1]}$")
        for k, ls in AXIS_STYLE.items()
    ]
    axis_handles.append(Line2D([], [], color="0.2", lw=1.0, linestyle=RMS_STYLE, label=RMS_TEX))
    ratio_handles = [
        Line2D([], [], color="0.2", linestyle=ls, label=rf"${k.replace('c', 'c_')}$")
        for k, ls in RATIO_STYLE.items()
    ]
    axes[0, 0].legend(handles=axis_handles, frameon=False, loc="best")
    axes[0, 1].legend(handles=ratio_handles, frameon=False, loc="best")
    for ax, letter in zip(axes.flat, "abcdef", strict=True):
        ax.set_title(f"({letter})", loc="left", fontsize=8.5)
    fig.suptitle("Fig. 12: shape and orientation of the velocity dispersion tensor", fontsize=9.5)
    top = top_legend(fig, oz_handles, y=0.955, ncol=ncol)
    return fig, top


def main(argv: list[str] | None = None) -> int:
    return steady_figure_main("Fig. 12: velocity dispersion tensor", "fig12", figure, argv)


if __name__ == "__main__":
    raise SystemExit(main())
