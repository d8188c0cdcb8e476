"""Fig. 1: self-gravitating patches at the end of their runs, one column per density.

Top view (x, y) and side view (x, z, within +-0.25 lambda_cr) of every particle, and the
zone-mean radial velocity profile of the last collection interval, for each internal
density rho (particle radius r = r_rho / rho, same tau and sigma). Each column gives
N, the time after the seed and Q_T = c_r Omega / (pi G sigma) of the last orbit, and
its box where the runs' boxes differ (a config's selfgravity.wide_box).

    python workflow/scripts/fig01.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig01.pdf --out fig01.png RUN.nc ...
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import figure_main, load_datasets, setup_matplotlib  # noqa: E402


def load_runs(paths) -> list[xr.Dataset]:
    return sorted(load_datasets(paths), key=lambda d: float(d["rho"]))


def figure(runs: list[xr.Dataset]):
    plt = setup_matplotlib()
    ncol = len(runs)
    boxes = {(round(float(d["lx_m"]), 1), round(float(d["ly_m"]), 1)) for d in runs}
    fig, axes = plt.subplots(
        3, ncol, figsize=(2.6 * ncol + 0.6, 6.4), squeeze=False, height_ratios=(2.2, 1.0, 1.2)
    )
    for j, d in enumerate(runs):
        r = float(d["radius_m"])
        lam = float(d["lambda_cr_m"])
        v_unit = r * float(d["omega_s"]) * 1e3  # r Omega in mm/s
        x, y, z = (d[f"{c}_final"].values * r for c in "xyz")
        top, side, prof = axes[0, j], axes[1, j], axes[2, j]
        size = max(0.02, 4000.0 / x.size)
        top.scatter(x, y, s=size, c="k", lw=0, rasterized=True)
        top.set_aspect("equal")
        top.set_xlim(-0.5 * float(d["lx_m"]), 0.5 * float(d["lx_m"]))
        top.set_ylim(-0.5 * float(d["ly_m"]), 0.5 * float(d["ly_m"]))
        last = d["t"].values > float(d["t"].values[-1]) - 1.0
        q_t = float(np.nanmean(d["Q_T"].values[last]))
        top.set_title(
            rf"$\rho$ = {float(d['rho']):g} kg m$^{{-3}}$, r = {r:g} m" + "\n"
            rf"N = {int(d['n']):,}, $Q_T$ = {q_t:.2f}, t = {float(d['t'].values[-1]):.0f} orbits"
            + (
                f"\nbox {float(d['lx_m']):.0f} m × {float(d['ly_m']):.0f} m"
                f" = {float(d['lx_m']) / lam:.0f} × {float(d['ly_m']) / lam:.0f} $\\lambda_{{cr}}$"
                if len(boxes) > 1
                else ""
            ),
            fontsize=7,
        )
        band = np.abs(y) < 0.5 * float(d["ly_m"])
        side.scatter(x[band], z[band], s=size, c="k", lw=0, rasterized=True)
        side.set_xlim(top.get_xlim())
        side.set_ylim(-0.25 * lam, 0.25 * lam)
        xz = d["x_zone"].values * r
        prof.plot(xz, d["vx_zone"].values[-1] * v_unit, color="C0", lw=1.0)
        prof.axhline(0.0, color="0.6", lw=0.5)
        prof.set_xlim(top.get_xlim())
        prof.set_xlabel("x [m]")
        if j == 0:
            top.set_ylabel("y [m]")
            side.set_ylabel(r"z [m] ($\pm\lambda_{cr}/4$)")
            prof.set_ylabel(r"$\langle v_x\rangle$ [mm s$^{-1}$]")
    fig.suptitle(
        rf"Self-gravitating patches: $\tau$ = {float(runs[0]['tau']):.2f}, "
        rf"$\sigma$ = {float(runs[0]['sigma']):.0f} kg m$^{{-2}}$, "
        rf"$\lambda_{{cr}}$ = {float(runs[0]['lambda_cr_m']):.1f} m"
        + (
            rf", box {float(runs[0]['lx_m']):.0f} m $\times$ {float(runs[0]['ly_m']):.0f} m"
            if len(boxes) == 1
            else ""
        ),
        fontsize=8,
    )
    return fig


def main(argv: list[str] | None = None) -> int:
    return figure_main(__doc__, load_runs, figure, argv, rect=(0, 0.06, 1, 0.95))


if __name__ == "__main__":
    raise SystemExit(main())
