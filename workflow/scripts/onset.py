"""Onset surveys of overstability (docs §6.1): rms radial velocity growth against tau.

One row per Omega_z/Omega of the surveys: (left) the whole-box rms <v_x^2>^(1/2), one
orbit means, against time after the seed for every surveyed tau (solid: judged
growing, dashed: not growing, by the criterion of ``ringsim onset``); (right) the growth
rate of the rms over the second half of each run with its standard error, and the
fastest |A_k| growth rate (5-50 orbits after the seed, or the second half for runs longer
than 150 orbits), against tau.

    python workflow/scripts/onset.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out onset.pdf --out onset.png ANALYSIS.nc ...
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (  # noqa: E402
    Provenance,
    base_parser,
    finish,
    omegaz_label,
    setup_matplotlib,
)
from _overstability import (  # noqa: E402
    by_omegaz,
    fastest_mode,
    load_analyses,
    onset_bracket,
    plain_log_ticks,
    run_window,
)


def figure(groups):
    """The onset figure of the runs grouped by Omega_z/Omega (``by_omegaz``)."""
    plt = setup_matplotlib()
    fig, axes = plt.subplots(len(groups), 2, figsize=(9.0, 3.3 * len(groups) + 0.5), squeeze=False)
    cmap = plt.get_cmap("plasma")
    for row, (omegaz, runs) in enumerate(groups.items()):
        ax = axes[row, 0]
        colours = [cmap(0.85 * j / max(1, len(runs) - 1)) for j in range(len(runs))]
        for d, colour in zip(runs, colours, strict=True):
            grow = bool(int(d["growing"]))
            ax.plot(
                d["orbit"].values,
                d["rms_vx_orbit"].values,
                "-" if grow else "--",
                color=colour,
                lw=1.1,
                label=rf"$\tau = {float(d['tau']):.3g}$" + (" growing" if grow else ""),
            )
        ax.set_yscale("log")
        plain_log_ticks(ax)
        ax.set_xlabel("time after the seed [orbits]")
        ax.set_ylabel(r"rms $\langle v_x^2\rangle^{1/2}$ [$r\Omega$]")
        lx = float(runs[0]["lx"])
        ax.set_title(
            f"({'abcdefgh'[2 * row]}) {omegaz_label(omegaz)}, "
            f"$L_x \\times L_y$ = {lx:g} $r$ $\\times$ {float(runs[0]['ly']):g} $r$",
            fontsize=8,
        )
        ax.legend(fontsize=7, ncol=2)
        ax = axes[row, 1]
        tau = np.array([float(d["tau"]) for d in runs])
        rate = np.array([float(d["rms_rate"]) for d in runs])
        err = np.array([float(d["rms_rate_err"]) for d in runs])
        fm = [fastest_mode(d, run_window(d)) for d in runs]
        ax.errorbar(tau, rate, yerr=err, fmt="ko-", ms=4, lw=0.8, label=r"rms $v_x$, second half")
        ax.errorbar(
            tau,
            [f["rate"] for f in fm],
            yerr=[f["rate_err"] for f in fm],
            fmt="s:",
            color="#d62728",
            ms=4,
            lw=0.8,
            label=r"fastest $|A_k|$ (5-50 orbits; 2nd half if > 150 orbits)",
        )
        b = onset_bracket(runs)
        if np.isfinite(b["tau_low"]) and np.isfinite(b["tau_high"]):
            ax.axvspan(b["tau_low"], b["tau_high"], color="0.85", zorder=0, label="onset bracket")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel(r"optical depth $\tau$")
        ax.set_ylabel(r"growth rate [$\Omega$]")
        ax.set_title(f"({'abcdefgh'[2 * row + 1]}) growth rates; onset: {b['status']}", fontsize=8)
        ax.legend(fontsize=7)
    fig.suptitle("Onset of viscous overstability in the large-box runs", fontsize=9.5)
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    analyses = load_analyses(args.inputs)
    prov = Provenance(args, analyses)
    fig = figure(by_omegaz(analyses))
    finish(fig, prov, args.out, rect=(0, 0.05, 1, 1))
    print(f"wrote {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
