"""The beta_cr comparison (SPEC 7): hydrodynamic onset of overstability against the runs.

Per Omega_z/Omega of the onset surveys:

* theory, from the linear stability analysis of :mod:`ringsim.stability` with (i) the
  isothermal system and zeta = nu, (ii) the isothermal system with the measured zeta and
  (iii) the non-isothermal system with every measured coefficient: the critical tau_cr
  (where the largest growth rate over the box's wavelengths L_x/kmax..L_x first crosses
  zero), beta at tau_cr, the wavelength, frequency and growth rate of the most unstable
  mode there; each for the project's own coefficient table (``--coefficients``) and for
  the published Table I (``--published``) where they cover the tau range;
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
        --steady steady_omegaz*.nc
"""

from __future__ import annotations

import csv
import io
import math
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
    run_window,
    write_text,
)

from ringsim import stability  # noqa: E402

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
            res = stability.critical_tau(
                table, iso, zen, lambda_min=lam_min, lambda_max=lam_max, n_tau=41, n_grid=120
            )
            # long-wave (k -> 0) beta_cr with the other coefficients at tau_cr (or at the
            # low end of the table when there is no crossing)
            at = res["tau"] if np.isfinite(res["tau"]) else min(r.tau for r in table)
            c = stability.interpolate(table, at)
            if iso:
                beta_lw = stability.beta_cr_long_wave_iso(c.nu if zen else c.zeta, c.nu)
            else:
                beta_lw = stability.beta_cr_long_wave(c)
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
                    box_modes(table, tau, lx, kmax, iso, zen) if table else None
                )
                row[f"{source}_{key}_growth"] = other["growth"]
            pred = fastest_box_mode(box_modes(table, tau, lx, kmax) if table else None)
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
    return fmt_num(row["tau"], 3)


def _beta_text(row) -> str:
    if row["method"] == "iv" and np.isfinite(row.get("beta_low", math.nan)):
        return f"{fmt_num(row['beta_low'], 2)}-{fmt_num(row['beta_high'], 2)}"
    return fmt_num(row["beta"], 3)


def tables(critical, survey):
    head1 = [
        "Omega_z/Omega",
        "method",
        "coefficients",
        "tau_cr",
        "beta_cr",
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
        "(iii) own: rate",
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
                fmt_num(r.get("own_growth", math.nan), 2, signed=True),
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


def figure(groups, results, tables_by_oz, prov, outputs):
    plt = setup_matplotlib()
    n = len(groups)
    fig, axes = plt.subplots(n, 2, figsize=(10.0, 3.6 * n + 0.5), squeeze=False)
    cmap = plt.get_cmap("viridis")
    for row, (omegaz, runs) in enumerate(groups.items()):
        info = results[omegaz]
        lx, kmax = info["lx"], info["kmax"]
        tables_oz = tables_by_oz[omegaz]
        source = "own" if tables_oz.get("own") else "published"
        table = tables_oz.get(source)
        ax = axes[row, 0]
        for j, d in enumerate(runs):
            tau = float(d["tau"])
            colour = cmap(j / max(1, len(runs) - 1))
            modes = box_modes(table, tau, lx, kmax) if table else None
            if modes is not None:
                lam = np.geomspace(lx / kmax, lx, 200)
                c = stability.interpolate(table, clamp_tau(table, tau))
                g, _ = stability.growth_rate(c, 2 * np.pi / lam)
                ax.plot(lam, g, color=colour, lw=1.2)
            rate = d[f"rate_{run_window(d)}"].values
            err = d[f"rate_err_{run_window(d)}"].values
            ax.errorbar(
                d["wavelength"].values,
                rate,
                yerr=err,
                fmt="o",
                ms=3,
                color=colour,
                lw=0.6,
                label=f"tau = {tau:.3g}" + (" (growing)" if int(d["growing"]) else ""),
            )
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xscale("log")
        ax.set_xlabel(r"wavelength $\lambda = L_x/k$ [r]")
        ax.set_ylabel(r"growth rate [$\Omega$]")
        name = "ringsim" if source == "own" else "SSS01 Table I"
        ax.set_title(
            f"({'abcdefgh'[2 * row]}) {omegaz_label(omegaz)}: runs (points) "
            f"vs (iii) with {name} coefficients (lines)",
            fontsize=7.5,
        )
        ax.legend(fontsize=6, ncol=2, loc="lower left")
        ymax = np.nanmax([np.nanmax(d[f"rate_{run_window(d)}"].values) for d in runs])
        ax.set_ylim(-max(0.01, 2 * abs(ymax)), max(0.004, 1.6 * ymax))

        ax = axes[row, 1]
        taus_run = np.array([float(d["tau"]) for d in runs])
        for key, label, iso, zen in VARIANTS:
            for src, style in (("own", "-"), ("published", "--")):
                t = tables_oz.get(src)
                if not t:
                    continue
                lo, hi = min(r.tau for r in t), max(r.tau for r in t)
                grid = np.linspace(lo, hi, 60)
                g = [fastest_box_mode(box_modes(t, x, lx, kmax, iso, zen))["growth"] for x in grid]
                colour = {"i": "#1f77b4", "ii": "#ff7f0e", "iii": "#2ca02c"}[key]
                ax.plot(
                    grid,
                    g,
                    style,
                    color=colour,
                    lw=1.2,
                    label=f"{label} [{'ringsim' if src == 'own' else 'SSS01'}]",
                )
        fm = [fastest_mode(d, run_window(d)) for d in runs]
        grow = np.array([bool(int(d["growing"])) for d in runs])
        rate = np.array([f["rate"] for f in fm])
        err = np.array([f["rate_err"] for f in fm])
        ax.errorbar(
            taus_run[grow], rate[grow], yerr=err[grow], fmt="ks", ms=4, label="runs: growing"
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
            label="runs: not growing",
        )
        b = info["bracket"]
        if np.isfinite(b["tau_low"]) and np.isfinite(b["tau_high"]):
            ax.axvspan(b["tau_low"], b["tau_high"], color="0.85", zorder=0, label="runs: onset")
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel(r"$\tau$")
        ax.set_ylabel(r"fastest box mode growth rate [$\Omega$]")
        ax.set_title(
            f"({'abcdefgh'[2 * row + 1]}) {omegaz_label(omegaz)}, $L_x$ = {lx:g} r: "
            "predicted and measured",
            fontsize=7.5,
        )
        finite = np.concatenate([rate[np.isfinite(rate)], [0.005]])
        top = 1.8 * np.max(finite)
        ax.set_ylim(-1.2 * np.max(np.abs(finite)), top)
        ax.text(
            0.02,
            0.97,
            "curves leaving the top continue upwards",
            transform=ax.transAxes,
            fontsize=6,
            va="top",
            color="0.4",
        )
        ax.legend(fontsize=5.5, loc="lower right", ncol=1)
    finish(fig, prov, outputs, rect=(0, 0.05, 1, 1))


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--coefficients", required=True, help="own coefficient CSV")
    parser.add_argument("--published", required=True, help="published Table I CSV")
    parser.add_argument("--steady", nargs="+", required=True, help="combined steady datasets")
    parser.add_argument("--out-csv", required=True)
    parser.add_argument("--out-md", required=True)
    parser.add_argument("--out-tex", required=True)
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    analyses = load_analyses(args.inputs)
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
        critical += c
        survey += s
        results[omegaz] = info
    write_text(args.out_csv, csv_text(critical + survey, prov))
    (h1, r1), (h2, r2) = tables(critical, survey)
    notes = (
        "tau_cr: where the largest growth rate over the box wavelengths L_x/kmax..L_x "
        "first becomes positive (ringsim.stability.critical_tau); runs: onset criterion of "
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
        ]
    )
    write_text(args.out_md, md)
    tex = "\n".join(
        [
            *(f"% {line}" for line in prov.lines()),
            latex_table(h1, r1, "Onset of overstability: theory (i)-(iii) and runs (iv)"),
            "",
            latex_table(h2, r2, "Runs and (iii) predictions per surveyed tau. " + notes),
        ]
    )
    write_text(args.out_tex, tex)
    figure(groups, results, tables_by_oz, prov, args.out)
    print(f"wrote {args.out_csv}, {args.out_md}, {args.out_tex}, {', '.join(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
