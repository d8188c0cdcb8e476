"""Fig. 3: frequency of axisymmetric oscillations against wavelength, no self-gravity.

From a long radial box (L_x = 1166 r in the paper): for every radial wavenumber k of
the box the peak of the Lomb normalized periodogram of Re A_k(t) over the first 20
orbits after the seed (``ringsim onset``), plotted at lambda = L_x / k (filled: peak
false-alarm probability < 1 %, open: not significant), against the frequency of the
least-stable mode of the hydrodynamic linear stability analysis (non-isothermal (iii)
and isothermal (ii), :mod:`ringsim.theory.linear`) at the run's tau, with the project's own
coefficients (solid) and the published Table I (dashed) where they cover that tau.
The epicyclic frequency Omega is the long-wave limit. (The paper's self-gravitating
panel is ``fig03sg.py``.)

    python workflow/scripts/fig03.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --coefficients coefficients.csv \\
        --published table1_published.csv --out fig03.pdf --out fig03.png ANALYSIS.nc
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, finish, fmt_grid, setup_matplotlib  # noqa: E402
from _overstability import (  # noqa: E402
    clamp_tau,
    load_analyses,
    load_table,
    plain_log_axis,
)

from ringsim.theory import linear  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--coefficients", required=True, help="own coefficient CSV")
    parser.add_argument("--published", required=True, help="published Table I CSV")
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    analyses = load_analyses(args.inputs)
    if len(analyses) != 1:
        parser.error("give exactly one analysis file")
    d = analyses[0]
    prov = Provenance(args, analyses)
    sources = [("ringsim", args.coefficients, "-"), ("SSS01", args.published, "--")]
    fig = figure(
        d, [(name, load_table(path, float(d["omegaz"])), style) for name, path, style in sources]
    )
    finish(fig, prov, args.out, rect=(0, 0.07, 1, 1))
    print(f"wrote {', '.join(args.out)}")
    return 0


def figure(d, sources):
    """Fig. 3 of one analysis dataset ``d``; ``sources``: (name, coefficient table or
    None, line style) of the theory curves."""
    omegaz, tau, lx = float(d["omegaz"]), float(d["tau"]), float(d["lx"])
    plt = setup_matplotlib()
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    lam = d["wavelength"].values
    freq = d["frequency"].values
    significant = d["frequency_fap"].values < 0.01
    ax.plot(lam[significant], freq[significant], "ko", ms=4, label="run: Lomb peak (FAP < 1%)")
    ax.plot(
        lam[~significant],
        freq[~significant],
        "o",
        mfc="white",
        mec="k",
        ms=4,
        label="run: Lomb peak (not significant)",
    )
    grid = np.geomspace(lam.min() * 0.8, lx * 1.5, 300)
    notes = []
    for source, table, style in sources:
        if table is None:
            notes.append(rf"{source}: no coefficients for $\Omega_z/\Omega$ = {fmt_grid(omegaz)}")
            continue
        try:
            c = linear.interpolate(table, clamp_tau(table, tau))
        except ValueError:
            notes.append(rf"{source}: $\tau$ = {tau:.3g} outside its table")
            continue
        for iso, colour, name in (
            (False, "#2ca02c", "(iii) non-isothermal"),
            (True, "#ff7f0e", "(ii) isothermal"),
        ):
            w = linear.eigenvalues(c, 2 * np.pi / grid, isothermal=iso)
            # the epicyclic (overstable) branch: the eigenvalue with Im near Omega that has
            # the largest real part
            osc = np.where(np.abs(w.imag) > 0.05, w.real, -np.inf)
            j = np.argmax(osc, axis=-1)
            f = np.abs(w.imag[np.arange(grid.size), j])
            ax.plot(grid, f, style, color=colour, lw=1.2, label=f"{name} [{source}]")
    ax.axhline(1.0, color="0.6", lw=0.6, ls=":")
    plain_log_axis(ax, grid)
    ax.set_xlabel(r"wavelength $\lambda = L_x/k$  [$r$]")
    ax.set_ylabel(r"oscillation frequency [$\Omega$]")
    ax.set_title(
        rf"no self-gravity, $\Omega_z/\Omega$ = {fmt_grid(omegaz)}, $\tau$ = {tau:.3g}, "
        f"$L_x$ = {lx:g} $r$ (first {min(20.0, float(d['t_end'])):g} orbits)",
        fontsize=8,
    )
    top = np.nanmax(np.concatenate([freq, [1.2]]))
    ax.set_ylim(0.8, min(3.0, 1.1 * top))
    if notes:
        ax.text(0.02, 0.02, "; ".join(notes), transform=ax.transAxes, fontsize=6, color="0.4")
    ax.legend(fontsize=6.5, loc="upper right")
    return fig


if __name__ == "__main__":
    raise SystemExit(main())
