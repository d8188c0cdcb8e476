"""Fig. 6 of Salo, Schmidt & Spahn (2001): check of the shear viscosity (energy balance).

Viscous gain G_sim = (9/4) Omega^2 tau nu (total solid, local dotted, nonlocal dashed) and
the directly measured collisional dissipation Gamma_sim (symbols) against tau, one panel
per Omega_z/Omega. As in the paper, the energies are the change of energy per particle
per orbital period in units of (r Omega)^2: the tau-weighted rates (per unit mass
of the simulation "surface density" tau) are divided by tau and multiplied by the orbital
period 2 pi / Omega,

    E_G = 2 pi (9/4) nu / (r^2 Omega),    E_Gamma = 2 pi Gamma_sim / (tau r^2 Omega^3).

The published values (grey crosses, "Salo et al. (2001)") are the viscous gain of the
published Table I viscosity, E_G = 2 pi (9/4) nu (in the steady state Gamma_sim = G_sim).
The lower panels show Gamma_sim / G_sim - 1 (per cent; the runs' own ``energy_balance``
when the datasets have it); steady state requires 0 within ~1% (shaded band).

    python workflow/scripts/fig06.py --config CONFIG --label LABEL --out fig06.pdf \
        --out fig06.png [--published table1_published.csv] results/steady/steady_omegaz*.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _coefficients import (  # noqa: E402
    PUBLISHED_AUTHORS,
    draw_published,
    published_for,
    steady_figure_main,
)
from _common import (  # noqa: E402
    COMPONENT_STYLE,
    log_axis_if_wide,
    omegaz_label,
    omegaz_style,
    ratio_err,
    series,
    setup_matplotlib,
)

TWO_PI = 2.0 * np.pi
PUBLISHED_MARKER = "x"
PUBLISHED_TEXT = rf"{PUBLISHED_AUTHORS}, from Table I $\nu$"


def energy_terms(ds, oz: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Energy per particle per orbit [(r Omega)^2]: viscous gain parts and Gamma_sim."""
    tau = np.asarray(ds.tau.values, float)
    out = {}
    for comp, name in (("total", "nu"), ("local", "nu_local"), ("nonlocal", "nu_nonlocal")):
        v, e = series(ds, name, oz)
        out[comp] = (TWO_PI * 2.25 * v, TWO_PI * 2.25 * e)
    g, ge = series(ds, "gamma_sim", oz)
    out["gamma"] = (TWO_PI * g / tau, TWO_PI * ge / tau)
    return out


def published_gain(pub: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(tau, 2 pi (9/4) nu) of the published Table I columns of one Omega_z/Omega."""
    return pub["tau"], TWO_PI * 2.25 * pub["nu"]


def figure(ds, published: dict | None):
    """Fig. 6 of the steady datasets ``ds`` and the published Table I (``read_published``)."""
    plt = setup_matplotlib()

    omegaz = [float(v) for v in ds.omegaz.values]
    tau = np.asarray(ds.tau.values, float)
    ncol = len(omegaz)
    fig, axes = plt.subplots(
        2,
        ncol,
        figsize=(3.3 * ncol + 0.4, 4.9),
        sharex=True,
        sharey="row",
        gridspec_kw={"height_ratios": [3, 1.2], "hspace": 0.06, "wspace": 0.06},
        squeeze=False,
    )
    all_e, all_tau = [], [tau]
    for j, oz in enumerate(omegaz):
        style = omegaz_style(oz, j)
        ax, axr = axes[0, j], axes[1, j]
        terms = energy_terms(ds, oz)
        for comp in ("total", "local", "nonlocal"):
            v, _ = terms[comp]
            ok = np.isfinite(v)
            ax.plot(
                tau[ok],
                v[ok],
                color=style["color"] if comp == "total" else "0.25",
                lw=1.4 if comp == "total" else 1.0,
                linestyle=COMPONENT_STYLE[comp]["linestyle"],
                label=rf"$G_{{\rm sim}}$ {COMPONENT_STYLE[comp]['label']}",
            )
            all_e.append(v[ok])
        g, ge = terms["gamma"]
        ok = np.isfinite(g)
        ax.errorbar(
            tau[ok],
            g[ok],
            yerr=ge[ok],
            fmt=style["marker"],
            ms=5,
            mfc="none",
            mec=style["color"],
            ecolor=style["color"],
            label=r"$\Gamma_{\rm sim}$ (measured)",
        )
        pub = published_for(published, oz)
        if pub is not None:
            all_tau.append(pub["tau"])
            all_e.append(
                draw_published(ax, *published_gain(pub), PUBLISHED_MARKER, label=PUBLISHED_TEXT)
            )
        ax.set_title(omegaz_label(oz), fontsize=9)
        # balance
        if "energy_balance" in ds:  # measured per run with its own (correlated) error
            r, re = series(ds, "energy_balance", oz)
        else:
            r, re = ratio_err(*terms["gamma"], *terms["total"])
        ok = np.isfinite(r)
        axr.axhline(0.0, color="0.5", lw=0.8)
        axr.axhspan(-1.0, 1.0, color="0.9", zorder=0)
        axr.errorbar(
            tau[ok],
            100 * (r[ok] - 1),
            yerr=100 * re[ok],
            fmt=style["marker"],
            ms=4,
            color=style["color"],
            mfc="none",
        )
        axr.set_xlabel(r"optical depth $\tau$")
        if j == 0:
            ax.set_ylabel(
                "energy change per particle per orbit  $[(r\\Omega)^2]$\n"
                r"$2\pi G_{\rm sim}/(\tau\Omega)$,  $2\pi\Gamma_{\rm sim}/(\tau\Omega)$"
            )
            axr.set_ylabel(r"$\Gamma_{\rm sim}/G_{\rm sim}-1$  [%]")
    # one legend: the entries of every panel (the published values may be in any of them)
    found: dict[str, object] = {}
    for ax in axes[0]:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            found.setdefault(lab, h)
    axes[0, 0].legend(list(found.values()), list(found), loc="upper left", frameon=False)
    log_axis_if_wide(axes[0, 0], "x", np.concatenate(all_tau))
    log_axis_if_wide(axes[0, 0], "y", np.concatenate(all_e) if all_e else [])
    fig.suptitle(
        r"Fig. 6: energy balance, viscous gain $G_{\rm sim}=\frac{9}{4}\Omega^2\tau\nu$ "
        r"vs dissipation $\Gamma_{\rm sim}$",
        fontsize=9.5,
        y=0.985,
    )
    fig.subplots_adjust(left=0.12 if ncol > 1 else 0.2, right=0.98, top=0.88, bottom=0.19)
    return fig


def main(argv: list[str] | None = None) -> int:
    return steady_figure_main(
        "Fig. 6: viscous gain vs collisional dissipation", "fig06", figure, argv
    )


if __name__ == "__main__":
    raise SystemExit(main())
