"""The beta_cr comparison (docs §7): hydrodynamic onset of overstability against the runs.

Per Omega_z/Omega of the onset surveys:

* theory, from the linear stability analysis of :mod:`ringsim.theory.linear` with (i) the
  isothermal system and zeta = nu, (ii) the isothermal system with the measured zeta and
  (iii) the non-isothermal system with every measured coefficient: the critical tau_cr
  (where the largest growth rate over the box's wavelengths L_x/kmax..L_x first crosses
  zero), beta at tau_cr, the wavelength, frequency and growth rate of the most unstable
  mode there; each for the project's own coefficient table (``--coefficients``) and for
  the published Table I (``--published``) where they cover the tau range;
* (v) with ``--selfgravity``: the self-gravitating runs of identical particles (Fig. 5),
  the onset bracket in tau per internal density and impact law (the paper: tau ~ 1.2 at
  rho = 225 kg m^-3 with Bridges' v_c = v_B; no Omega_z there: the layer's own gravity
  provides the vertical frequency that Omega_z/Omega = 3.6 mimics in the other runs);
* (iv) the large-box runs: the onset bracket (largest non-growing and smallest growing
  tau; criterion of ``ringsim onset``), beta there (from the steady tau grid), and per
  surveyed tau the fastest-growing box mode (growth rate of |A_k| 5-50 orbits after the
  seed, or over the second half for runs longer than 150 orbits)
  next to the fastest box mode predicted by (iii).

Outputs: a table (CSV with a ``table`` column: ``critical`` rows and ``survey`` rows;
Markdown and LaTeX with both parts) and a figure: growth rate vs wavelength at the
surveyed tau (theory lines, measured points) and the largest growth rate vs tau
(theories (i)-(iii), runs) with the onset bracket.

    python workflow/scripts/betacr.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --coefficients coefficients.csv \\
        --published table1_published.csv --out-csv betacr.csv --out-md betacr.md \\
        --out-tex betacr.tex --out betacr.pdf --out betacr.png ANALYSIS.nc ... \\
        --steady steady_omegaz*.nc [--selfgravity SG_ANALYSIS.nc ...]
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import (  # noqa: E402
    Provenance,
    base_parser,
    finish,
    fmt_grid,
    load_steady,
    omegaz_label,
    setup_matplotlib,
)
from _overstability import (  # noqa: E402
    VARIANT_TEX,
    VARIANTS,
    box_modes,
    by_omegaz,
    clamp_tau,
    fastest_box_mode,
    fastest_mode,
    fmt_err,
    fmt_num,
    latex_table,
    load_analyses,
    load_table,
    markdown_table,
    onset_bracket,
    plain_log_axis,
    run_window,
    smooth_interpolate,
    write_text,
)

from ringsim.theory import linear, uncertainty  # noqa: E402

SOURCES = [("own", "ringsim coefficients"), ("published", "SSS01 Table I")]


def beta_at(steady, omegaz: float, tau: float) -> float:
    """beta(tau) interpolated linearly along the steady tau grid (NaN if unavailable)."""
    if steady is None or "beta" not in steady or not np.isfinite(tau):
        return math.nan
    row = steady["beta"].sel(omegaz=omegaz, method="nearest")
    if abs(float(row.omegaz) - omegaz) > 1e-6:
        return math.nan
    taus, values = row.tau.values, row.values
    ok = np.isfinite(values)
    if ok.sum() < 2:
        return math.nan
    lo, hi = taus[ok].min(), taus[ok].max()
    if lo * 0.99 <= tau <= hi * 1.01:  # realised box tau a hair outside: the end value
        tau = min(max(tau, lo), hi)
    else:
        return math.nan
    return float(np.interp(tau, taus[ok], values[ok]))


def analyse_group(omegaz, runs, tables, steady):
    """Critical rows and survey rows of one Omega_z/Omega."""
    lx = float(runs[0]["lx"])
    kmax = int(runs[0].sizes["k"])
    lam_min, lam_max = lx / kmax, lx
    critical = []
    for source, table in tables.items():
        if table is None:
            continue
        for key, label, iso, zen in VARIANTS:
            res = linear.critical_tau(table, iso, zen, **critical_options(lam_min, lam_max))
            # long-wave (k -> 0) beta_cr with the other coefficients at tau_cr (or at the
            # low end of the table when there is no crossing)
            at = res["tau"] if np.isfinite(res["tau"]) else min(r.tau for r in table)
            c = linear.smooth_interpolate(table, at)
            if iso:
                beta_lw = linear.beta_cr_long_wave_iso(c.nu if zen else c.zeta, c.nu)
            else:
                beta_lw = linear.beta_cr_long_wave(c)
            critical.append(
                {
                    "table": "critical",
                    "omegaz": omegaz,
                    "method": key,
                    "label": label,
                    "source": source,
                    "tau": res["tau"],
                    "tau_low": math.nan,
                    "tau_high": math.nan,
                    "beta": res["beta"],
                    "beta_longwave": beta_lw,
                    "wavelength": res["wavelength"],
                    "growth_rate": res["growth_rate"],
                    "frequency": res["frequency"],
                    "status": res["status"],
                    "tau_range": f"{min(r.tau for r in table):g}-{max(r.tau for r in table):g}",
                }
            )
    bracket = onset_bracket(runs)
    critical.append(
        {
            "table": "critical",
            "omegaz": omegaz,
            "method": "iv",
            "label": "(iv) large-box runs",
            "source": f"runs, L_x = {lx:g} r",
            "tau": bracket["tau"],
            "tau_low": bracket["tau_low"],
            "tau_high": bracket["tau_high"],
            "beta": beta_at(steady, omegaz, bracket["tau"]),
            "beta_low": beta_at(steady, omegaz, bracket["tau_low"]),
            "beta_high": beta_at(steady, omegaz, bracket["tau_high"]),
            "wavelength": math.nan,
            "growth_rate": math.nan,
            "frequency": math.nan,
            "status": bracket["status"],
            "tau_range": f"{min(float(d['tau']) for d in runs):g}-"
            f"{max(float(d['tau']) for d in runs):g}",
        }
    )
    survey = []
    for d in runs:
        tau = float(d["tau"])
        fm = fastest_mode(d, run_window(d))
        row = {
            "table": "survey",
            "omegaz": omegaz,
            "tau": tau,
            "beta": beta_at(steady, omegaz, tau),
            "run_growing": int(d["growing"]),
            "run_rms_rate": float(d["rms_rate"]),
            "run_rms_rate_err": float(d["rms_rate_err"]),
            "run_k": fm["k"],
            "run_wavelength": fm["wavelength"],
            "run_rate": fm["rate"],
            "run_rate_err": fm["rate_err"],
            "t_end": float(d["t_end"]),
        }
        for source, table in tables.items():
            for key, _, iso, zen in VARIANTS[:2]:
                other = fastest_box_mode(
                    box_modes(table, tau, lx, kmax, iso, zen, smooth=True) if table else None
                )
                row[f"{source}_{key}_growth"] = other["growth"]
            pred = fastest_box_mode(box_modes(table, tau, lx, kmax, smooth=True) if table else None)
            row[f"{source}_growth"] = pred["growth"]
            row[f"{source}_wavelength"] = pred["wavelength"]
            row[f"{source}_frequency"] = pred["frequency"]
            if np.isfinite(pred["growth"]):
                row[f"{source}_agrees"] = int((pred["growth"] > 0) == bool(row["run_growing"]))
            else:
                row[f"{source}_agrees"] = math.nan
        survey.append(row)
    return critical, survey, {"lx": lx, "kmax": kmax, "bracket": bracket}


# --------------------------------------------------------------------------- output
CSV_COLUMNS = [
    "table",
    "omegaz",
    "method",
    "source",
    "status",
    "tau",
    "tau_low",
    "tau_high",
    "beta",
    "beta_low",
    "beta_high",
    "beta_longwave",
    "tau_band_low",
    "tau_band_high",
    "beta_band_low",
    "beta_band_high",
    "crossing_fraction",
    "wavelength",
    "growth_rate",
    "frequency",
    "tau_range",
    "run_growing",
    "run_rms_rate",
    "run_rms_rate_err",
    "run_k",
    "run_wavelength",
    "run_rate",
    "run_rate_err",
    "t_end",
    "own_i_growth",
    "own_ii_growth",
    "own_growth",
    "own_growth_low",
    "own_growth_high",
    "own_wavelength",
    "own_frequency",
    "own_agrees",
    "published_i_growth",
    "published_ii_growth",
    "published_growth",
    "published_wavelength",
    "published_frequency",
    "published_agrees",
]


def csv_text(rows, prov) -> str:
    buf = io.StringIO()
    for line in prov.lines():
        buf.write(f"# {line}\n")
    buf.write(
        "# table=critical: onset predictions (methods i-iii; source own/published "
        "coefficients) and the runs (iv); table=survey: per run. Units r, Omega.\n"
    )
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()


def _tau_text(row) -> str:
    if row["method"] == "iv":
        lo, hi = row["tau_low"], row["tau_high"]
        if row["status"] in ("bracketed", "non-monotonic"):
            return f"{lo:.3g} < tau_cr <= {hi:.3g}"
        if row["status"] == "all growing":
            return f"< {hi:.3g} (all growing)"
        return f"> {lo:.3g} (none growing)"
    lo, hi = row["tau_range"].split("-")
    if row["status"] == "unstable":
        return f"< {lo} (unstable over the table range)"
    if row["status"] == "stable":
        return f"> {hi} (stable over the table range)"
    if row["status"] == "restabilises":
        return f"restabilises in {lo}-{hi}"
    return fmt_num(row["tau"], 3) + band_text(row, "tau")


def _beta_text(row) -> str:
    if row["method"] == "iv" and np.isfinite(row.get("beta_low", math.nan)):
        return f"{fmt_num(row['beta_low'], 2)}-{fmt_num(row['beta_high'], 2)}"
    return fmt_num(row["beta"], 3) + band_text(row, "beta")


def tables(critical, survey):
    head1 = [
        "Omega_z/Omega",
        "method",
        "coefficients",
        "tau_cr [68 % band]",
        "beta_cr [68 % band]",
        "long-wave beta_cr",
        "lambda of the onset mode [r]",
        "its frequency [Omega]",
    ]
    rows1 = [
        [
            fmt_grid(r["omegaz"]),
            r["label"],
            r["source"],
            _tau_text(r),
            _beta_text(r),
            fmt_num(r.get("beta_longwave", math.nan), 3),
            fmt_num(r["wavelength"], 3),
            fmt_num(r["frequency"], 4),
        ]
        for r in critical
    ]
    head2 = [
        "Omega_z/Omega",
        "tau",
        "beta",
        "run: growing",
        "run: rms rate [Omega]",
        "run: fastest k (lambda)",
        "run: its rate [Omega]",
        "(iii) own: fastest (lambda)",
        "(iii) own: rate [68 % band]",
        "agree",
        "(iii) SSS01: rate (lambda)",
        "agree",
    ]
    rows2 = []
    for r in survey:
        own_lam = fmt_num(r.get("own_wavelength", math.nan), 3)
        pub = r.get("published_growth", math.nan)
        rows2.append(
            [
                fmt_grid(r["omegaz"]),
                f"{r['tau']:.3g}",
                fmt_num(r["beta"], 3),
                "yes" if r["run_growing"] else "no",
                fmt_err(r["run_rms_rate"], r["run_rms_rate_err"]),
                f"{r['run_k']} ({r['run_wavelength']:.0f} r)",
                fmt_err(r["run_rate"], r["run_rate_err"]),
                own_lam,
                fmt_num(r.get("own_growth", math.nan), 2, signed=True) + growth_band_text(r),
                _agree(r.get("own_agrees", math.nan)),
                f"{fmt_num(pub, 2, signed=True)} ({fmt_num(r.get('published_wavelength'), 3)})",
                _agree(r.get("published_agrees", math.nan)),
            ]
        )
    return (head1, rows1), (head2, rows2)


def _agree(flag) -> str:
    if flag is None or (isinstance(flag, float) and not np.isfinite(flag)):
        return "—"
    return "yes" if int(flag) else "NO"


#: growth-rate axes of the tau panels: symmetric log, linear within +-LINTHRESH [Omega]
LINTHRESH = 1e-4
#: tau points of the theory curves against tau
N_TAU_CURVE = 241
THEORY_COLOUR = {"i": "#1f77b4", "ii": "#ff7f0e", "iii": "#2ca02c"}
SOURCE_STYLE = {"own": ("-", "ringsim"), "published": ("--", "SSS01")}
CAPTION = (
    "Lines: linear hydrodynamic theory ((iii) with every measured coefficient), growth "
    "rate of the fastest box mode "
    r"$\lambda = L_x/k$ ($k = 1, \ldots, k_{\max}$), with the coefficients interpolated "
    r"smoothly in $\tau$ (monotone cubic in $\ln\tau$, as for the tabulated $\tau_{\rm cr}$; "
    "kinks only where the fastest $k$ changes); ringsim = this project's coefficients, "
    "SSS01 = the published Table I of Salo et al. (2001). Shaded: the central 68 % of the "
    "ringsim curves with every coefficient (and its $\\tau$-derivatives) sampled within its "
    "standard error (the published table has no errors).",
    r"Points: measured in the large-box runs, growth rate of the fastest $|A_k|$ (squares; "
    r"filled: growing by the onset criterion) and of rms $v_x$ (circles; the onset "
    "criterion). They are fitted over a finite window of a noisy run and are NOT the same "
    "quantity as the theory's linear growth rate of the fastest mode: compare where the "
    "rates change sign (onset; grey band: the runs' bracket, where they have one), not "
    "their magnitudes.",
)
#: characters per caption line (the caption is wrapped to the figure width)
CAPTION_WIDTH = 205


def theory_vs_tau(table, lx: float, kmax: int, iso: bool, zen: bool, n: int = N_TAU_CURVE):
    """(tau, growth rate of the fastest box mode) on a fine tau grid over the table."""
    lo, hi = min(r.tau for r in table), max(r.tau for r in table)
    grid = np.geomspace(lo, hi, n)
    growth = np.array(
        [
            fastest_box_mode(box_modes(table, t, lx, kmax, iso, zen, smooth=True))["growth"]
            for t in grid
        ]
    )
    return grid, growth


# --------------------------------------------------------------------------- uncertainty bands
#: tau points of the band curves (each point costs one prediction per sampled table)
N_TAU_BAND = 61
BAND_ALPHA = 0.18


def critical_options(lam_min: float, lam_max: float) -> dict:
    """Options of every tau_cr of the comparison: the box's wavelengths, smooth in tau."""
    return {
        "lambda_min": lam_min,
        "lambda_max": lam_max,
        "n_tau": 41,
        "n_grid": 120,
        "smooth": True,
    }


def band_samples(path, omegaz: float, table, n_samples: int, seed: int):
    """Sampled own tables (coefficients within their errors), None without a table."""
    if not table or n_samples < 1:
        return None
    errors = linear.load_errors(path, omegaz)
    return uncertainty.sample_tables(table, errors, n_samples, seed)


def add_bands(critical, survey, samples, lam_min: float, lam_max: float, lx: float, kmax: int):
    """68 % bands of the own predictions: tau_cr and beta_cr of (i)-(iii), and the
    fastest-box-mode growth rate of (iii) at every surveyed tau (in place)."""
    if not samples:
        return
    for row in critical:
        if row["source"] != "own" or row["method"] == "iv":
            continue
        _, _, iso, zen = next(v for v in VARIANTS if v[0] == row["method"])
        res = uncertainty.critical_tau_band(
            samples, isothermal=iso, zeta_equals_nu=zen, **critical_options(lam_min, lam_max)
        )
        row.update(
            tau_band_low=res["tau_low"],
            tau_band_high=res["tau_high"],
            beta_band_low=res["beta_low"],
            beta_band_high=res["beta_high"],
            crossing_fraction=res["crossing_fraction"],
        )
    for row in survey:
        res = box_growth_band(samples, [row["tau"]], lx, kmax, False, False)
        row["own_growth_low"], row["own_growth_high"] = float(res["low"][0]), float(res["high"][0])


def box_growth_band(samples, taus, lx: float, kmax: int, iso: bool, zen: bool):
    """Band of the fastest box mode's growth rate along tau (realised taus clamped)."""
    k = 2.0 * np.pi * np.arange(1, kmax + 1) / lx
    table = samples[0]
    taus = [clamp_tau(table, float(t)) for t in taus]

    def fastest(c):
        return float(np.max(linear.growth_rate(c, k, iso, zen)[0]))

    return uncertainty.prediction_band(samples, taus, fastest)


def tau_curve_band(samples, lx: float, kmax: int, iso: bool, zen: bool, n: int = N_TAU_BAND):
    """(tau, low, high) of the fastest box mode's growth rate over the table's tau range."""
    lo, hi = min(r.tau for r in samples[0]), max(r.tau for r in samples[0])
    res = box_growth_band(samples, np.geomspace(lo, hi, n), lx, kmax, iso, zen)
    return res["tau"], res["low"], res["high"]


def band_text(row, key: str) -> str:
    """' [low, high]' of a tau_cr or beta_cr band ('' without one)."""
    lo, hi = row.get(f"{key}_band_low", math.nan), row.get(f"{key}_band_high", math.nan)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return ""
    share = row.get("crossing_fraction", 1.0)
    note = f"; onset in {100 * share:.0f} % of samples" if share < 0.995 else ""
    return f" [{fmt_num(lo, 3)}, {fmt_num(hi, 3)}{note}]"


def growth_band_text(row) -> str:
    lo, hi = row.get("own_growth_low", math.nan), row.get("own_growth_high", math.nan)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return ""
    return f" [{fmt_num(lo, 2, signed=True)}, {fmt_num(hi, 2, signed=True)}]"


def draw_band(ax, samples, lx: float, kmax: int, iso: bool, zen: bool, colour) -> None:
    """Shade the 68 % band of a theory curve (own coefficients) in a tau panel."""
    grid, lo, hi = tau_curve_band(samples, lx, kmax, iso, zen)
    ok = np.isfinite(lo) & np.isfinite(hi)
    ax.fill_between(grid[ok], lo[ok], hi[ok], color=colour, alpha=BAND_ALPHA, lw=0, zorder=1)


# --------------------------------------------------------------------------- figure
def _wavelength_panel(ax, runs, table, name, lx, kmax, letter, omegaz):
    """Growth rate against wavelength at the surveyed tau: theory (iii) lines, run points."""
    import matplotlib.pyplot as plt

    cmap = plt.get_cmap("viridis")
    lam = np.geomspace(lx / kmax, lx, 300)
    curves, points = [], []
    for j, d in enumerate(runs):
        tau = float(d["tau"])
        colour = cmap(j / max(1, len(runs) - 1))
        if table and box_modes(table, tau, lx, kmax) is not None:
            c = smooth_interpolate(table, clamp_tau(table, tau))
            g, _ = linear.growth_rate(c, 2 * np.pi / lam)
            (line,) = ax.plot(lam, g, color=colour, lw=1.2)
            curves.append((line, colour))
        rate = d[f"rate_{run_window(d)}"].values
        err = d[f"rate_err_{run_window(d)}"].values
        points.append((rate, err))
        ax.errorbar(
            d["wavelength"].values,
            rate,
            yerr=err,
            fmt="o",
            ms=3,
            color=colour,
            lw=0.6,
            label=rf"$\tau = {tau:.3g}$" + (" (growing)" if int(d["growing"]) else ""),
        )
    ax.axhline(0.0, color="0.5", lw=0.6)
    plain_log_axis(ax, lam)
    ax.set_xlabel(r"wavelength $\lambda = L_x/k$  [$r$]")
    ax.set_ylabel(r"growth rate  [$\Omega$]")
    ax.set_title(
        f"({letter}) {omegaz_label(omegaz)}: runs (points) vs (iii) with {name} "
        "coefficients (lines)",
        fontsize=8,
    )
    # limits: every run point and the theory maxima; the strongly damped short waves
    # (growth ~ -nu k^2) are clipped at the bottom, deliberately and marked
    hi_pts = max(float(np.nanmax(r + np.nan_to_num(e))) for r, e in points)
    lo_pts = min(float(np.nanmin(r - np.nan_to_num(e))) for r, e in points)
    theory_max = max([float(np.nanmax(ln.get_ydata())) for ln, _ in curves], default=0.0)
    top = 1.15 * max(hi_pts, theory_max, 1e-4)
    bottom = -max(top, 1.25 * abs(min(lo_pts, 0.0)))
    ax.set_ylim(bottom, top)
    clipped = []
    for line, colour in curves:
        x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
        below = np.flatnonzero(y < bottom)
        if below.size:
            clipped.append(float(np.nanmin(y)))
            i = int(below.max())  # the longest wavelength still below the axis
            ax.plot(
                x[i],
                bottom,
                marker="v",
                ms=6,
                color=colour,
                clip_on=False,
                zorder=6,
                linestyle="none",
            )
    if clipped:
        ax.text(
            0.98,
            0.03,
            rf"$\blacktriangledown$: theory leaves the axis (viscous damping at short $\lambda$, "
            rf"down to {min(clipped):.2g} $\Omega$)",
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=6.5,
            color="0.3",
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.8},
        )
    ax.legend(fontsize=6.5, ncol=2, loc="upper left", frameon=False)


def _tau_panel(ax, runs, tables_oz, info, letter, omegaz):
    """Fastest-mode growth rate against tau: theories (i)-(iii), runs, onset bracket."""
    lx, kmax = info["lx"], info["kmax"]
    for key, _label, iso, zen in VARIANTS:
        for src, (style, name) in SOURCE_STYLE.items():
            t = tables_oz.get(src)
            if not t:
                continue
            grid, g = theory_vs_tau(t, lx, kmax, iso, zen)
            if src == "own" and info.get("samples"):
                draw_band(ax, info["samples"], lx, kmax, iso, zen, THEORY_COLOUR[key])
            ax.plot(
                grid,
                g,
                style,
                color=THEORY_COLOUR[key],
                lw=1.2,
                label=f"{VARIANT_TEX[key]} [{name}]",
            )
    taus_run = np.array([float(d["tau"]) for d in runs])
    fm = [fastest_mode(d, run_window(d)) for d in runs]
    grow = np.array([bool(int(d["growing"])) for d in runs])
    rate = np.array([f["rate"] for f in fm])
    err = np.array([f["rate_err"] for f in fm])
    rms = np.array([float(d["rms_rate"]) for d in runs])
    rms_err = np.array([float(d["rms_rate_err"]) for d in runs])
    ax.errorbar(
        taus_run[grow],
        rate[grow],
        yerr=err[grow],
        fmt="ks",
        ms=4,
        label=r"runs: fastest $|A_k|$, growing",
    )
    ax.errorbar(
        taus_run[~grow],
        rate[~grow],
        yerr=err[~grow],
        fmt="s",
        mfc="white",
        mec="k",
        ecolor="k",
        ms=4,
        label=r"runs: fastest $|A_k|$, not growing",
    )
    ax.errorbar(
        taus_run,
        rms,
        yerr=rms_err,
        fmt="o",
        ms=3.5,
        color="0.45",
        mfc="0.45",
        label=r"runs: rms $v_x$",
    )
    b = info["bracket"]
    if np.isfinite(b["tau_low"]) and np.isfinite(b["tau_high"]):
        ax.axvspan(b["tau_low"], b["tau_high"], color="0.88", zorder=0, label="runs: onset bracket")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_yscale("symlog", linthresh=LINTHRESH, linscale=0.6)
    ax.set_xlabel(r"optical depth $\tau$")
    ax.set_ylabel(
        r"growth rate  [$\Omega$]" + "\n"
        rf"(symmetric log, linear for $|s| < 10^{{{int(round(np.log10(LINTHRESH)))}}}$)"
    )
    ax.set_title(
        f"({letter}) {omegaz_label(omegaz)}, $L_x$ = {lx:g} $r$: fastest box mode, theory vs runs",
        fontsize=8,
    )


def figure(groups, results, tables_by_oz):
    """The beta_cr figure: per Omega_z/Omega, growth rate vs wavelength and vs tau.

    Returns (figure, rect for :func:`_common.finish`: the room left for the axes between
    the caption and the legend under the title).
    """
    import textwrap

    plt = setup_matplotlib()
    from matplotlib.lines import Line2D

    n = len(groups)

    def wrap(par: str) -> str:  # never break a line inside $...$
        keep = re.sub(r"\$[^$]*\$", lambda m: m.group(0).replace(" ", "\0"), par)
        return textwrap.fill(keep, CAPTION_WIDTH).replace("\0", " ")

    caption = "\n".join(wrap(par) for par in CAPTION)
    n_caption = caption.count("\n") + 1
    height = 3.9 * n + 1.9 + 0.13 * n_caption
    fig, axes = plt.subplots(n, 2, figsize=(11.0, height), squeeze=False)
    for row, (omegaz, runs) in enumerate(groups.items()):
        info = results[omegaz]
        tables_oz = tables_by_oz[omegaz]
        source = "own" if tables_oz.get("own") else "published"
        name = "ringsim" if source == "own" else "SSS01 Table I"
        _wavelength_panel(
            axes[row, 0],
            runs,
            tables_oz.get(source),
            name,
            info["lx"],
            info["kmax"],
            "abcdefgh"[2 * row],
            omegaz,
        )
        _tau_panel(axes[row, 1], runs, tables_oz, info, "abcdefgh"[2 * row + 1], omegaz)
    fig.suptitle(
        r"$\beta_{\rm cr}$ comparison: onset of viscous overstability, linear hydrodynamic "
        "theory (i)-(iii) vs large-box runs (iv)",
        fontsize=10,
        y=1 - 0.12 / height,
        va="top",
    )
    # one legend for the tau panels (the same entries in every row), under the title:
    # a column per theory variant (ringsim above SSS01), then the runs
    found: dict[str, object] = {}
    for ax in axes[:, 1]:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            found.setdefault(lab, h)
    blank = Line2D([], [], linestyle="none", label=" ")
    order = [
        [f"{VARIANT_TEX[key]} [{name}]" for _, name in SOURCE_STYLE.values()]
        for key, *_ in VARIANTS
    ]

    def rank(lab: str) -> int:
        return 1 if "not growing" in lab else 0 if "growing" in lab else 2 if "rms" in lab else 3

    runs_labels = sorted((lab for lab in found if lab.startswith("runs")), key=rank)
    order += [runs_labels[i : i + 2] for i in range(0, len(runs_labels), 2)]
    handles = []
    for column in order:
        column = [found.get(lab, blank) for lab in column]
        handles += column + [blank] * (2 - len(column))
    ncol = len(order)
    fig.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, 1 - 0.4 / height),
        ncol=ncol,
        frameon=False,
        fontsize=7,
        columnspacing=1.5,
        title=r"right-hand panels ($\tau$ axis):",
        title_fontsize=7,
    )
    rows = 3  # title and two rows of entries
    top = 1 - (0.35 + 0.14 * rows) / height
    bottom_caption = 0.42 / height  # above the provenance footer
    fig.text(0.5, bottom_caption, caption, ha="center", va="bottom", fontsize=6.8, color="0.2")
    bottom = bottom_caption + (0.12 * n_caption + 0.1) / height
    return fig, (0, bottom, 1, top)


#: the paper's self-gravitating onset (Section 2, Fig. 5): rho = 225, Bridges v_c = v_B
PAPER_SELFGRAVITY_ONSET = {225.0: 1.2}


def selfgravity_onset(analyses) -> list[dict]:
    """(v) Onset brackets of the self-gravitating runs of identical particles.

    Grouped by internal density and impact law; the bracket is the largest non-growing
    tau below the smallest growing one (``ringsim onset`` decisions).
    """
    groups: dict[tuple, list] = {}
    for d in analyses:
        if d.attrs.get("size_distribution", "identical") != "identical":
            continue
        if d.attrs.get("gravity", "full") != "full":
            continue
        box = json.loads(d.attrs["source_config"])["run"]["box"]
        if box["law"] == "constant":
            law = f"eps_n = {box['epsilon']:g}"
        else:
            vc = float(d["vc_ratio_physical"]) if "vc_ratio_physical" in d else math.nan
            law = f"v_c/v_B = {vc:.3g}"
        groups.setdefault((float(d["rho"]), law), []).append(d)
    rows = []
    for (rho, law), runs in sorted(groups.items()):
        taus = sorted((float(d["tau"]), bool(int(d["growing"]))) for d in runs)
        growing = [t for t, g in taus if g]
        stable = [t for t, g in taus if not g]
        hi = min(growing) if growing else math.nan
        lo = max([t for t in stable if not growing or t < hi], default=math.nan)
        status = (
            "bracketed" if growing and np.isfinite(lo)
            else "all growing" if growing
            else "none growing"
        )  # fmt: skip
        rows.append(
            {
                "table": "selfgravity",
                "omegaz": 1.0,
                "method": "v",
                "source": f"rho = {rho:g} kg m^-3, {law}",
                "status": status,
                "tau_low": lo,
                "tau_high": hi,
                "tau": PAPER_SELFGRAVITY_ONSET.get(rho, math.nan) if "v_B = 1" in law else math.nan,
                "tau_range": "-".join(f"{t:.3g}" for t, _ in taus),
            }
        )
    return rows


def selfgravity_table(rows):
    head = ["runs", "taus run", "onset bracket", "the paper"]
    body = []
    for r in rows:
        if r["status"] == "bracketed":
            text = f"{r['tau_low']:.3g} < tau_cr <= {r['tau_high']:.3g}"
        elif r["status"] == "all growing":
            text = f"<= {r['tau_high']:.3g} (all growing)"
        else:
            text = "none growing"
        paper = f"~ {r['tau']:.2g}" if np.isfinite(r["tau"]) else "—"
        body.append([r["source"], r["tau_range"].replace("-", ", "), text, paper])
    return head, body


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--coefficients", required=True, help="own coefficient CSV")
    parser.add_argument("--published", required=True, help="published Table I CSV")
    parser.add_argument("--steady", nargs="+", required=True, help="combined steady datasets")
    parser.add_argument("--out-csv", required=True)
    parser.add_argument("--out-md", required=True)
    parser.add_argument("--out-tex", required=True)
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    parser.add_argument(
        "--selfgravity", nargs="*", default=[], help="onset analyses of self-gravitating runs"
    )
    parser.add_argument(
        "--band-samples",
        type=int,
        default=uncertainty.N_SAMPLES,
        help="sampled coefficient tables of the 68 %% bands (0: no bands; default: %(default)s)",
    )
    parser.add_argument(
        "--band-seed", type=int, default=1, help="seed of the sampling (default: %(default)s)"
    )
    args = parser.parse_args(argv)
    analyses = load_analyses(args.inputs)
    sg_rows = selfgravity_onset(load_analyses(args.selfgravity)) if args.selfgravity else []
    steady = load_steady(args.steady)
    prov = Provenance(args, [steady, *analyses])
    groups = by_omegaz(analyses)
    critical, survey, results, tables_by_oz = [], [], {}, {}
    for omegaz, runs in groups.items():
        lxs = {float(d["lx"]) for d in runs}
        if len(lxs) != 1:
            raise ValueError(f"survey at Omega_z/Omega = {omegaz} mixes box sizes {sorted(lxs)}")
        tabs = {
            "own": load_table(args.coefficients, omegaz),
            "published": load_table(args.published, omegaz),
        }
        tables_by_oz[omegaz] = tabs
        c, s, info = analyse_group(omegaz, runs, tabs, steady)
        info["samples"] = band_samples(
            args.coefficients, omegaz, tabs["own"], args.band_samples, args.band_seed
        )
        add_bands(
            c, s, info["samples"], info["lx"] / info["kmax"], info["lx"], info["lx"], info["kmax"]
        )
        critical += c
        survey += s
        results[omegaz] = info
    write_text(args.out_csv, csv_text(critical + survey + sg_rows, prov))
    (h1, r1), (h2, r2) = tables(critical, survey)
    notes = (
        "tau_cr: where the largest growth rate over the box wavelengths L_x/kmax..L_x "
        "first becomes positive (ringsim.theory.linear.critical_tau, coefficients "
        "interpolated smoothly in tau); [68 % band]: the central 68 % over tables with every "
        "own coefficient sampled within its standard error (ringsim.theory.uncertainty; "
        f"{args.band_samples} samples, seed {args.band_seed}); runs: onset criterion of "
        "ringsim onset (rms v_x growing by > 3 standard errors and by > 5 % over the "
        "second half); "
        "run rates: fastest |A_k| in the early window (5-50 orbits after the seed) for runs "
        "of up to 150 orbits, over the second half for longer runs; "
        "predicted rates: fastest box mode of (iii). 'own' = this project's coefficients "
        "(results/stability/coefficients.csv), SSS01 = the published Table I."
    )
    md = "\n".join(
        [
            "# beta_cr comparison: hydrodynamic theory vs large-box runs",
            "",
            *(f"<!-- {line} -->" for line in prov.lines()),
            "",
            f"> {prov.quality_text}; config `{prov.config}` ({prov.label})",
            "",
            "## Onset",
            "",
            markdown_table(h1, r1),
            "",
            "## Runs and predictions per surveyed tau",
            "",
            markdown_table(h2, r2),
            "",
            notes,
            *(
                [
                    "",
                    "## Self-gravitating onset (v)",
                    "",
                    markdown_table(*selfgravity_table(sg_rows)),
                    "",
                    "Identical particles with full self-gravity and Omega_z = Omega (the "
                    "layer's gravity confines it); same onset criterion as (iv).",
                ]
                if sg_rows
                else []
            ),
        ]
    )
    write_text(args.out_md, md)
    tex = "\n".join(
        [
            *(f"% {line}" for line in prov.lines()),
            latex_table(h1, r1, "Onset of overstability: theory (i)-(iii) and runs (iv)"),
            "",
            latex_table(h2, r2, "Runs and (iii) predictions per surveyed tau. " + notes),
            *(
                ["", latex_table(*selfgravity_table(sg_rows), "Self-gravitating onset (v)")]
                if sg_rows
                else []
            ),
        ]
    )
    write_text(args.out_tex, tex)
    fig, rect = figure(groups, results, tables_by_oz)
    finish(fig, prov, args.out, rect=rect)
    print(f"wrote {args.out_csv}, {args.out_md}, {args.out_tex}, {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
