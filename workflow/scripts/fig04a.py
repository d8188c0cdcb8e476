"""Fig. 4a: rms radial velocity against time in self-gravitating patches, per density.

The whole-box rms <v_x^2>^(1/2) (one-orbit means, mm/s) after the seed for each internal
density rho of the self-gravity runs (solid: full gravity; dashed: gravity only from
within r_cut = lambda_cr, the paper's gravity cut for rho = 450); the legend gives the
onset decision of ``ringsim onset`` and the dominant radial wavenumber at the end, with
its wavelength in m and how far it rose above its seeded level (its largest orbit mean
over that of the first 5 orbits: a wave that grew and saturated early reads "not
growing" in the onset test, which looks at the second half only).

    python workflow/scripts/fig04a.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig04a.pdf --out fig04a.png ANALYSIS.nc ...
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import figure_main, setup_matplotlib  # noqa: E402
from _overstability import load_analyses, plain_log_ticks  # noqa: E402

from ringsim.overstability_analysis import mode_amplification  # noqa: E402


def _rise(d, k: int) -> str:
    """', x3.2': how far mode k rose above its seeded level (blank for short runs)."""
    j = int(np.nonzero(d["k"].values == k)[0][0])
    factor = mode_amplification(d["amp_orbit"].values, j)["factor"]
    return rf", $\times${factor:.1f}" if np.isfinite(factor) else ""


def figure(runs):
    plt = setup_matplotlib()
    fig, ax = plt.subplots(figsize=(5.2, 4.8))
    densities = sorted({float(d["rho"]) for d in runs})
    # the title names the box of the full-gravity runs; a run in another box says its own
    d0 = min(runs, key=lambda d: (d.attrs.get("gravity") == "cut", float(d["rho"])))
    box0 = (round(float(d0["lx_m"])), round(float(d0["ly_m"])))
    for d in sorted(runs, key=lambda d: (d.attrs.get("gravity") == "cut", float(d["rho"]))):
        i = densities.index(float(d["rho"]))
        cut = d.attrs.get("gravity") == "cut"
        r = float(d["radius_m"])
        v_unit = r * float(d["omega_s"]) * 1e3  # r Omega in mm/s
        k_end = int(d["dominant_k_orbit"].values[-1])
        lam_k = float(d["lx_m"]) / k_end
        ax.plot(
            d["orbit"].values,
            d["rms_vx_orbit"].values * v_unit,
            color=f"C{i}",
            lw=1.2,
            ls="--" if cut else "-",
            label=rf"$\rho$ = {float(d['rho']):g} kg m$^{{-3}}$"
            + (rf", gravity within {float(d['rcut_m']):.0f} m" if cut else "")
            + (
                ""
                if (round(float(d["lx_m"])), round(float(d["ly_m"]))) == box0
                else f" (box {float(d['lx_m']):.0f} m $\\times$ {float(d['ly_m']):.0f} m)"
            )
            + (" growing" if int(d["growing"]) else "")
            + f"; k = {k_end} ({lam_k:.0f} m{_rise(d, k_end)}) at the end",
        )
    ax.set_yscale("log")
    plain_log_ticks(ax)
    ax.set_xlabel("time after the seed [orbits]")
    ax.set_ylabel(r"rms $\langle v_x^2\rangle^{1/2}$ [mm s$^{-1}$]")
    ax.set_title(
        rf"(a) self-gravity, $\tau$ = {float(d0['tau']):.2f}, "
        rf"$L_x \times L_y$ = {float(d0['lx_m']):.0f} m $\times$ {float(d0['ly_m']):.0f} m",
        fontsize=8,
    )
    # below the axes: the curves fill the whole panel
    ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.15), frameon=False)
    return fig


def main(argv: list[str] | None = None) -> int:
    return figure_main(__doc__, load_analyses, figure, argv, rect=(0, 0.07, 1, 1))


if __name__ == "__main__":
    raise SystemExit(main())
