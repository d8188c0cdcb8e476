"""The wakes' history: pitch and wavelength at every snapshot of a self-gravity run.

For each run (``ringsim selfgravity --snapshots EVERY``; the config's
``selfgravity.wake_history``) both wake analyses of :mod:`ringsim.wakes` at every snapshot:
the strongest inclined Fourier mode (wavelength, pitch, which the box's wavevector lattice
restricts) and the lattice-free pitch of the density autocorrelation's central ridge. The
wakes are transient (they shear out and re-form within an orbit or two), so a single
snapshot scatters; the product gives the history and its time means after the first fifth
of the run (start-up), with standard errors that count the snapshots as independent (true
for snapshots an orbit or more apart). The paper (Salo et al. 2001, Sect. 2) describes the
rho = 450 kg m^-3 wakes as inclined by about 20 deg to the azimuth, at close to lambda_cr.

CSV rows: ``kind`` = snapshot (one per snapshot, ``t_orbit`` its time after the seed),
mean and stderr (the time means and their standard errors over ``t_orbit`` >= the value
given in that row).

    python workflow/scripts/wake_history.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --csv wake_history.csv \\
        --out wake_history.pdf --out wake_history.png RUN.nc ...
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (  # noqa: E402
    Provenance,
    base_parser,
    finish,
    setup_matplotlib,
    write_csv_table,
)

from ringsim.wakes import HISTORY_KEYS, time_mean, wake_history  # noqa: E402

#: the first fifth of a run is left out of the time means (start-up)
START_FRACTION = 0.2
#: the paper's description of the rho = 450 wakes
PAPER_PITCH_DEG = 20.0

#: the CSV's value columns: wake_history's, with the wavelength also in lambda_cr
VALUES = [HISTORY_KEYS[0], "mode_lambda_over_lambda_cr", *HISTORY_KEYS[1:]]
COLUMNS = ["rho", "kind", "t_orbit", *VALUES]
#: the degree sign in the figure's labels (mathtext)
DEG = r"$^\circ$"


def _mean_label(stats, digits: int, unit: str) -> str:
    """'mean M +- E<unit> (sd S)' of (mean, stderr, sd), with ``digits`` decimals."""
    mean, err, sd = stats
    return rf"mean {mean:.{digits}f} $\pm$ {err:.{digits}f}{unit} (sd {sd:.{digits}f})"


def histories(runs: list[xr.Dataset]) -> list[dict]:
    """Per run: rho, lambda_cr, the history and the time means (value, stderr, sd)."""
    out = []
    for run in sorted(runs, key=lambda r: float(r["rho"])):
        hist = wake_history(run)
        lam = float(run["lambda_cr_m"])
        hist["mode_lambda_over_lambda_cr"] = hist["mode_lambda_m"] / lam
        t = hist["t_orbit"]
        start = START_FRACTION * float(t.max()) if t.size else 0.0
        means = {key: time_mean(hist[key], t, start) for key in VALUES}
        out.append(
            {
                "rho": float(run["rho"]),
                "lambda_cr": lam,
                "box": (float(run["lx_m"]), float(run["ly_m"])),
                "n": int(run["n"]),
                "hist": hist,
                "start": start,
                "means": means,
            }
        )
    return out


def _fmt(value: float) -> str:
    return "" if not np.isfinite(value) else f"{value:.6g}"


def table_rows(items: list[dict]) -> list[list[str]]:
    """The CSV rows: every snapshot of each run, then its time means and their errors."""
    rows = []
    for it in items:
        h = it["hist"]
        for s in range(h["t_orbit"].size):
            rows.append(
                [f"{it['rho']:g}", "snapshot", _fmt(h["t_orbit"][s])]
                + [_fmt(h[key][s]) for key in VALUES]
            )
        for kind, j in (("mean", 0), ("stderr", 1)):
            rows.append(
                [f"{it['rho']:g}", kind, _fmt(it["start"])]
                + [_fmt(it["means"][key][j]) for key in VALUES]
            )
    return rows


def figure(items: list[dict]):
    plt = setup_matplotlib()
    fig, axes = plt.subplots(2, 1, figsize=(5.6, 5.6), sharex=True)
    ax_p, ax_l = axes
    for i, it in enumerate(items):
        h, m = it["hist"], it["means"]
        t = h["t_orbit"]
        tag = rf"$\rho$ = {it['rho']:g}" if len(items) > 1 else ""
        ax_p.plot(
            t, h["acf_pitch_deg"], "-", color=f"C{2 * i}", lw=1.2,
            label=f"{tag} autocorrelation ridge: " + _mean_label(m["acf_pitch_deg"], 1, DEG),
        )  # fmt: skip
        ax_p.plot(
            t, h["mode_pitch_deg"], "o", ms=3, color=f"C{2 * i + 1}",
            label=f"{tag} strongest mode: " + _mean_label(m["mode_pitch_deg"], 1, DEG),
        )  # fmt: skip
        ax_l.plot(
            t, h["mode_lambda_over_lambda_cr"], "o", ms=3, color=f"C{2 * i + 1}",
            label=f"{tag} strongest mode: " + _mean_label(m["mode_lambda_over_lambda_cr"], 2, ""),
        )  # fmt: skip
        for ax in axes:
            ax.axvspan(float(t.min()) if t.size else 0.0, it["start"], color="0.92", lw=0)
    ax_p.axhline(PAPER_PITCH_DEG, color="k", ls="--", lw=0.8, label=r"paper: about 20$^\circ$")
    ax_l.axhline(1.0, color="k", ls="--", lw=0.8, label=r"paper: close to $\lambda_{cr}$")
    ax_p.set_ylabel("pitch from the azimuth [deg]")
    ax_p.set_ylim(0, max(45.0, float(np.nanmax(items[0]["hist"]["mode_pitch_deg"])) + 5))
    ax_l.set_ylabel(r"wavelength / $\lambda_{cr}$")
    ax_l.set_ylim(0, 2.0)
    ax_l.set_xlabel("time after the seed [orbits] (shaded: left out of the means)")
    it0 = items[0]
    densities = ", ".join(f"{it['rho']:g}" for it in items)
    ax_p.set_title(
        rf"wakes, $\rho$ = {densities} kg m$^{{-3}}$, "
        rf"$L_x \times L_y$ = {it0['box'][0]:.0f} m $\times$ {it0['box'][1]:.0f} m, "
        rf"N = {it0['n']:,}, $\lambda_{{cr}}$ = {it0['lambda_cr']:.1f} m",
        fontsize=8,
    )
    for ax in axes:
        ax.legend(fontsize=6.5, loc="upper right", frameon=False)
    return fig


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--csv", required=True, help="the history and time means (CSV)")
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    runs = []
    for path in args.inputs:
        with xr.open_dataset(path) as ds:
            runs.append(ds.load())
    prov = Provenance(args, runs)
    items = histories(runs)
    title = "Wakes' history: pitch and wavelength at every snapshot, and time means"
    write_csv_table(args.csv, title, prov, COLUMNS, table_rows(items))
    finish(figure(items), prov, args.out, rect=(0, 0.05, 1, 1))
    print(f"wrote {args.csv}, {', '.join(args.out)}")
    for it in items:
        m = it["means"]
        print(
            f"rho = {it['rho']:g}: t >= {it['start']:.1f} orbits, {it['hist']['t_orbit'].size} "
            f"snapshots: ACF pitch {m['acf_pitch_deg'][0]:.1f} +- {m['acf_pitch_deg'][1]:.1f} "
            f"deg, mode pitch {m['mode_pitch_deg'][0]:.1f} +- {m['mode_pitch_deg'][1]:.1f} deg, "
            f"mode wavelength {m['mode_lambda_over_lambda_cr'][0]:.2f} +- "
            f"{m['mode_lambda_over_lambda_cr'][1]:.2f} lambda_cr"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
