"""Fig. 9 of Salo, Schmidt & Spahn (2001): per-zone energy balance of the heat run.

The same ``ringsim heat`` run as Fig. 8 (steady, non-uniform T from a varying v_c(x)).
Per radial zone (time averages after the relaxation):

(a) viscous gain G_sim = tau nu [-(3/2) Omega + d_x du_y]^2 (evaluated as the work of the
    measured shear stress, P_xy (3/2 Omega - d_x du_y)) and the measured collisional
    dissipation Gamma_sim;
(b) G_sim - Gamma_sim together with the negative of the heat-conduction term H_sim,
    computed directly from the measured radial heat flux (-H = d_x q) and from the
    temperature gradient with the fitted kappa (-H = -d_x(tau kappa d_x T)); the steady
    state requires G_sim - Gamma_sim + H_sim = 0, i.e. the curves should coincide.

As in the paper (and Fig. 6), the terms are the change of energy per particle per
orbital period in units of (r Omega)^2: the stored per-area rates X [tau-weighted,
r^2 Omega^3] are divided by the zone optical depth tau_z and multiplied by the orbital
period 2 pi / Omega, E = 2 pi X / (tau_z r^2 Omega^3) (the same factor for every term of
a zone, so the balance is unchanged). Error bars: standard error over the run's time
blocks, recomputed from the raw zone sums.

    python workflow/scripts/fig09.py --config CONFIG --label LABEL \
        (--paper-quality|--not-paper-quality) --out fig09.pdf --out fig09.png HEAT_RUN.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, save, setup_matplotlib, stamp  # noqa: E402
from _examples import (  # noqa: E402
    TWO_PI,
    block_error,
    heat_profiles,
    load_run,
    panel_label,
    pm,
    run_text,
    scalar,
)

E_UNIT = r"$[(r\Omega)^2]$"


def block_terms(ds, blocks) -> dict[str, np.ndarray] | None:
    """Per-block balance terms (energy per particle per orbit), or None."""
    if blocks is None:
        return None
    from ringsim.transport import energy_balance

    bal = energy_balance(
        blocks["tau"],
        blocks["T"],
        blocks["du_y"],
        blocks["pxy"],
        blocks["gamma"],
        scalar(ds, "kappa"),
        blocks["dx"],
        q=blocks["q"],
    )
    f = TWO_PI / blocks["tau"]
    return {
        "gain": f * bal["gain"],
        "gamma": f * bal["gamma"],
        "net": f * (bal["gain"] - bal["gamma"]),
        "minus_heat": -f * bal["heat"],
        "minus_heat_direct": -f * bal["heat_direct"],
    }


def main(argv: list[str] | None = None) -> int:
    parser = base_parser("Fig. 9: per-zone energy balance of the heat run")
    parser.add_argument("--out", action="append", required=True, help="output file(s)")
    args = parser.parse_args(argv)
    ds = load_run(args.inputs, "heat")
    prov = Provenance(args, [ds])
    plt = setup_matplotlib()

    x = np.asarray(ds.x_zone.values, float)
    lx = float(ds.attrs.get("lx", np.nan))
    if not np.isfinite(lx):
        lx = (x[1] - x[0]) * x.size
    f = TWO_PI / np.asarray(ds.tau_zone.values, float)
    gain = f * ds.balance_gain.values
    gamma = f * ds.gamma_zone.values
    net = gain - gamma
    minus_heat = -f * ds.balance_heat.values
    minus_heat_direct = -f * ds.balance_heat_direct.values
    res_fit = f * ds.balance_residual.values
    res_direct = f * ds.balance_residual_direct.values
    blocks = heat_profiles(ds)
    bt = block_terms(ds, blocks)
    err = {k: (None if bt is None else block_error(v)) for k, v in (bt or {}).items()}
    nb = 0 if blocks is None else blocks["T"].shape[0]

    fig, (ax, axb) = plt.subplots(
        2, 1, figsize=(5.6, 6.2), sharex=True, gridspec_kw={"hspace": 0.08}
    )
    ax.errorbar(
        x,
        gain,
        yerr=err.get("gain"),
        fmt="o-",
        ms=4,
        color="#1f77b4",
        lw=1.3,
        capsize=1.5,
        label=r"viscous gain $G_{\rm sim}=\tau\nu[-\frac{3}{2}\Omega+\partial_x\delta u_y]^2$",
    )
    ax.errorbar(
        x,
        gamma,
        yerr=err.get("gamma"),
        fmt="s--",
        ms=4,
        mfc="none",
        color="#d62728",
        lw=1.0,
        capsize=1.5,
        label=r"dissipation $\Gamma_{\rm sim}$ (measured)",
    )
    ax.set_ylabel(r"$G_{\rm sim}$, $\Gamma_{\rm sim}$  " + E_UNIT)
    lo = np.nanmin(np.concatenate([gain, gamma]))
    hi = np.nanmax(np.concatenate([gain, gamma]))
    span = max(hi - lo, 1e-3 * abs(hi))
    ax.set_ylim(lo - 0.3 * span, hi + 0.55 * span)
    ax.legend(loc="upper left", frameon=False)
    panel_label(ax, "(a)", "lower right")

    axb.axhline(0.0, color="0.6", lw=0.6)
    axb.errorbar(
        x,
        net,
        yerr=err.get("net"),
        fmt="s--",
        ms=5.5,
        color="k",
        lw=1.2,
        capsize=1.5,
        label=r"$G_{\rm sim}-\Gamma_{\rm sim}$",
        zorder=3,
    )
    axb.errorbar(
        x,
        minus_heat_direct,
        yerr=err.get("minus_heat_direct"),
        fmt="s-",
        ms=4.5,
        mfc="white",
        color="#2ca02c",
        lw=0.9,
        capsize=1.5,
        label=r"$-H_{\rm sim}=\partial_x q$ (measured flux)",
        zorder=4,
    )
    axb.plot(
        x,
        minus_heat,
        "-",
        color="#9467bd",
        lw=1.6,
        label=r"$-H^{\rm fit}_{\rm sim}=-\partial_x(\tau\kappa\,\partial_x T)$ (fitted $\kappa$)",
        zorder=5,
    )
    has_pot = "balance_potential" in ds
    if has_pot:
        # kinetic-energy balance including the exchange with vertical potential energy
        net_pot = net - f * ds.balance_potential.values
        axb.plot(
            x,
            net_pot,
            "D:",
            ms=3.5,
            color="#ff7f0e",
            lw=1.2,
            label=r"$G_{\rm sim}-\Gamma_{\rm sim}-W$ (with potential energy)",
            zorder=3,
        )
    rms = np.sqrt(np.nanmean(minus_heat_direct**2))
    axb.text(
        0.98,
        0.04,
        rf"rms $G-\Gamma+H$: {np.sqrt(np.nanmean(res_direct**2)):.2g} (measured $q$), "
        rf"{np.sqrt(np.nanmean(res_fit**2)):.2g} (fitted $\kappa$)"
        "\n"
        rf"rms $H$ (measured $q$): {rms:.2g};  mean $\Gamma_{{\rm sim}}$: {np.nanmean(gamma):.3g}"
        + (
            "\n"
            + rf"k=1 closure $\partial_x q/(G-\Gamma)$: {scalar(ds, 'balance_closure'):.2f}; "
            + rf"with W: {scalar(ds, 'balance_closure_potential'):.2f}"
            if has_pot
            else ""
        ),
        transform=axb.transAxes,
        ha="right",
        va="bottom",
        fontsize=6.8,
    )
    vals = np.concatenate([net, minus_heat, minus_heat_direct] + ([net_pot] if has_pot else []))
    m = np.nanmax(np.abs(vals))
    if err.get("net") is not None:
        m = max(m, np.nanmax(np.abs(net) + err["net"]))
    axb.set_ylim(-1.55 * m, 1.6 * m)
    axb.set_ylabel(r"$G_{\rm sim}-\Gamma_{\rm sim}$, $-H_{\rm sim}$  " + E_UNIT)
    axb.set_xlabel(r"radial position $x$  $[r]$")
    axb.set_xlim(-0.5 * lx, 0.5 * lx)
    handles, labels = axb.get_legend_handles_labels()
    order = [labels.index(lab) for lab in sorted(labels, key=lambda s: "Gamma" not in s)]
    axb.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        loc="upper left",
        frameon=False,
        ncol=2,
        fontsize=6.8,
        columnspacing=1.0,
    )
    panel_label(axb, "(b)", "lower left")
    fig.align_ylabels([ax, axb])
    fig.supylabel(
        r"energy change per particle per orbital period, normalised by $(r\Omega)^2$",
        fontsize=8.5,
        x=0.01,
    )

    note = f"; error bars from {nb} time blocks" if nb else ""
    fig.suptitle(
        rf"Fig. 9: energy balance per zone, {run_text(ds)}, "
        rf"$A_\varepsilon = {scalar(ds, 'amplitude'):g}$"
        "\n"
        rf"$\kappa = {pm(scalar(ds, 'kappa'), scalar(ds, 'kappa_err'))}\ r^2\Omega${note}",
        fontsize=9,
        y=0.99,
    )
    fig.subplots_adjust(left=0.17, right=0.97, top=0.9, bottom=0.13)
    stamp(fig, prov)
    save(fig, args.out, prov)
    print(f"fig09: {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
