"""Fig. 3 (left): oscillation frequency against wavelength with self-gravity.

The Lomb peak frequency of each radial mode k of a self-gravitating run (first 20
orbits after the seed; ``ringsim onset``) against its wavelength L_x / k, beside the
frequency of the least stable epicyclic mode of the linear theory (docs §7) with the
self-gravity term 2 pi G sigma |k| (``ringsim stability --lambda-cr``) and without it.
The theory uses the published Table I coefficients at Omega_z/Omega = 3.6 (the paper's
stand-in for vertical self-gravity) at the run's tau, in units of the run's particle
radius. Full gravity lowers the long-wave frequency below Omega.

    python workflow/scripts/fig03sg.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --out fig03sg.pdf --out fig03sg.png ANALYSIS.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import figure_main, load_datasets, setup_matplotlib  # noqa: E402
from _overstability import plain_log_axis  # noqa: E402

from ringsim.theory import linear as stability  # noqa: E402

#: the coefficients of the theory curves: Omega_z/Omega standing in for vertical gravity
THEORY_OMEGAZ = 3.6


def theory_frequency(d: xr.Dataset, wavelength_m: np.ndarray, gravity: bool) -> np.ndarray:
    """|Im omega| [Omega] of the least stable oscillating mode at each wavelength [m]."""
    table = stability.load_coefficients(stability.default_coefficients_path(), THEORY_OMEGAZ)
    taus = [c.tau for c in table]
    tau = min(max(float(d["tau"]), min(taus)), max(taus))
    c = stability.interpolate(table, tau)
    r = float(d["radius_m"])
    g = stability.self_gravity_term(float(d["lambda_cr_m"]) / r) if gravity else 0.0
    w = stability.eigenvalues(c, 2 * np.pi * r / wavelength_m, self_gravity=g)
    osc = np.where(np.abs(w.imag) > 0.05, w.real, -np.inf)
    j = np.argmax(osc, axis=-1)
    return np.abs(w.imag[np.arange(wavelength_m.size), j])


def figure(d: xr.Dataset):
    plt = setup_matplotlib()
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    lam = float(d["lx_m"]) / d["k"].values
    freq = d["frequency"].values
    significant = d["frequency_fap"].values < 0.01
    ax.plot(lam[significant], freq[significant], "ko", ms=4, label="run: Lomb peak (FAP < 1%)")
    ax.plot(
        lam[~significant], freq[~significant], "o", mfc="white", mec="k", ms=4,
        label="run: Lomb peak (not significant)",
    )  # fmt: skip
    # the theory from the shortest resolved mode on (shorter waves are overdamped and
    # change branch)
    grid = np.geomspace(lam.min(), lam.max() * 1.5, 300)
    ax.plot(grid, theory_frequency(d, grid, True), "-", color="#2ca02c", lw=1.2,
            label=r"theory (iii) with $2\pi G\sigma|k|$")  # fmt: skip
    ax.plot(grid, theory_frequency(d, grid, False), "--", color="#2ca02c", lw=1.0,
            label="theory (iii) without self-gravity")  # fmt: skip
    ax.axhline(1.0, color="0.6", lw=0.6, ls=":")
    plain_log_axis(ax, grid)
    ax.set_xlabel(r"wavelength $\lambda = L_x/k$ [m]")
    ax.set_ylabel(r"oscillation frequency [$\Omega$]")
    ax.set_title(
        rf"self-gravity ({d.attrs.get('gravity', 'full')}), $\rho$ = {float(d['rho']):g} "
        rf"kg m$^{{-3}}$, $\tau$ = {float(d['tau']):.2f}, $L_x$ = {float(d['lx_m']):.0f} m "
        f"(first {min(20.0, float(d['t_end'])):.3g} orbits)",
        fontsize=8,
    )
    ax.text(
        0.02, 0.02,
        rf"theory: published Table I coefficients, $\Omega_z/\Omega$ = {THEORY_OMEGAZ:g}, "
        rf"$\lambda_{{cr}}$ = {float(d['lambda_cr_m']):.1f} m",
        transform=ax.transAxes, fontsize=6, color="0.4",
    )  # fmt: skip
    top = np.nanmax(np.concatenate([freq, [1.2]]))
    ax.set_ylim(0.6, min(3.0, 1.1 * top))
    ax.legend(fontsize=6.5, loc="upper right")
    return fig


def main(argv: list[str] | None = None) -> int:
    return figure_main(__doc__, load_datasets, lambda ds: figure(ds[0]), argv, n_inputs=1)


if __name__ == "__main__":
    raise SystemExit(main())
