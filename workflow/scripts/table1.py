"""Table I of Salo, Schmidt & Spahn (2001), and the comparison with the published values.

Writes the reproduced table (CSV, Markdown, LaTeX) and a side-by-side comparison with the
published values (CSV, Markdown): reproduced +- standard error, published, deviation in
units of the reproduced standard error (the published table gives no errors), in per
cent of the published value and, for the log-derivatives, as the absolute difference;
each value is flagged with whether it meets its acceptance criterion (``CRITERIA``), and
a summary counts the points that do per quantity.

The steady-state datasets (positional inputs) give T, p, pl_over_p, nu, w_c and, when
their tau grid has >= 3 points, Dp_Dtau and beta.  The combined transport datasets (one
per Omega_z, ``--bulk``, ``--heat``, ``--tderiv``) add zeta, kappa and Dp_DT, Dnu_DT,
E_T; ``--zeta-variant`` picks the fit with the compression low-passed to the
fundamental mode (``smoothed``, the estimate and the default) or the plain zeta fit
(names: :func:`ringsim.transport.zeta_variables`).  Columns without
an input stay empty; missing points show as '—'.

    python workflow/scripts/table1.py --config config/ci.yaml --label ci \
        --published src/ringsim/data/table1_published.csv --omegaz 3.6 1.0 --tau 0.25 1.0 \
        --bulk results/transport/vc1.0/bulk_omegaz3.6.nc ... --heat ... --tderiv ... \
        --out-csv figures/table1.csv ... results/steady/steady_omegaz3.6.nc ...
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, load_steady  # noqa: E402

from ringsim.theory import table  # noqa: E402
from ringsim.transport import DEFAULT_ZETA_VARIANT, ZETA_VARIANTS, zeta_variables  # noqa: E402

#: (column, Markdown header, LaTeX header, units)
COLUMNS = [
    ("wc_over_omega", "w_c/Ω", r"$w_c/\Omega$", "1"),
    ("T", "T [(rΩ)²]", r"$T$", "(r Omega)^2"),
    ("p", "p [(rΩ)²]", r"$p$", "(r Omega)^2"),
    ("pl_over_p", "p^l/p", r"$p^l/p$", "1"),
    ("nu", "ν [r²Ω]", r"$\nu$", "r^2 Omega"),
    ("zeta", "ζ [r²Ω]", r"$\zeta$", "r^2 Omega"),
    ("kappa", "κ [r²Ω]", r"$\kappa$", "r^2 Omega"),
    ("Dp_Dtau", "∂ln p/∂ln τ", r"$\frac{\partial\ln p}{\partial\ln\tau}$", "1"),
    ("beta", "β", r"$\beta$", "1"),
    ("Dp_DT", "∂ln p/∂ln T", r"$\frac{\partial\ln p}{\partial\ln T}$", "1"),
    ("Dnu_DT", "∂ln ν/∂ln T", r"$\frac{\partial\ln\nu}{\partial\ln T}$", "1"),
    ("E_T", "E_T", r"$E_T$", "1"),
]
QUANTITIES = [c[0] for c in COLUMNS]
UNITS_NOTE = (
    "units: T, p in (r Omega)^2; nu, zeta, kappa in r^2 Omega; w_c in Omega; "
    "pl_over_p = p_local/p; errors are standard errors (seeds combined)"
)
#: what a missing point (NaN) shows as in the Markdown and LaTeX tables
MISSING = "—"
TEX_MISSING = "---"

#: columns each transport experiment adds (datasets given with --bulk/--heat/--tderiv)
TRANSPORT_COLUMNS = {"bulk": ("zeta",), "heat": ("kappa",), "tderiv": ("Dp_DT", "Dnu_DT", "E_T")}
#: log-derivatives: compared by their absolute difference
LOG_DERIVATIVES = ("Dp_Dtau", "beta", "Dp_DT", "Dnu_DT")
#: acceptance criteria: quantity -> ("relative", max abs per cent) or ("absolute", max abs)
CRITERIA = {
    "wc_over_omega": ("relative", 3.0),
    "T": ("relative", 3.0),
    "p": ("relative", 3.0),
    "nu": ("relative", 3.0),
    "zeta": ("relative", 15.0),
    "kappa": ("relative", 15.0),
    "Dp_Dtau": ("absolute", 0.15),
    "beta": ("absolute", 0.15),
    "Dp_DT": ("absolute", 0.15),
    "Dnu_DT": ("absolute", 0.15),
    "E_T": ("relative", 25.0),
}


def add_zeta_variant_option(parser) -> None:
    parser.add_argument(
        "--zeta-variant",
        choices=sorted(ZETA_VARIANTS),
        default=DEFAULT_ZETA_VARIANT,
        help="which bulk-viscosity fit the zeta column shows: 'smoothed' (the estimate, "
        "compression low-passed to the fundamental mode) or 'plain' (zone by zone; "
        "default: %(default)s)",
    )


def zeta_variable(ds, variant: str, where: str = "the bulk datasets") -> str:
    """Name of the zeta variable of ``variant`` in ``ds``; ValueError if it is missing."""
    name = zeta_variables(ds, variant)["total"]
    if name not in ds:
        raise ValueError(
            f"{where} have no variable {name!r} (--zeta-variant {variant}); "
            f"variables: {', '.join(sorted(str(v) for v in ds.data_vars))}"
        )
    return name


def zeta_variant_note(variant: str) -> str:
    return f"zeta: {variant} variant, {ZETA_VARIANTS[variant]}"


def criterion_text(q: str) -> str:
    """Criterion of ``q`` as text ('' if it has none)."""
    if q not in CRITERIA:
        return ""
    kind, tol = CRITERIA[q]
    # no '|' (it would split a Markdown table cell)
    return f"±{tol:g} (abs.)" if kind == "absolute" else f"±{tol:g} %"


def meets_criterion(q: str, deviation: float, deviation_percent: float) -> bool | None:
    """Whether a deviation meets the criterion of ``q``; None if not applicable."""
    if q not in CRITERIA:
        return None
    kind, tol = CRITERIA[q]
    value = deviation if kind == "absolute" else deviation_percent
    if not _finite(value):
        return None
    return bool(abs(value) <= tol + 1e-9 * tol)


def deviation(v, e, p) -> tuple[float, float, float]:
    """(v - p, (v - p) / e, 100 (v - p) / p), NaN where not defined."""
    dev = v - p if _finite(v) and _finite(p) else math.nan
    sig = dev / e if _finite(dev) and _finite(e) and e > 0 else math.nan
    pct = 100.0 * dev / p if _finite(dev) and p != 0 else math.nan
    return dev, sig, pct


class TableInfo:
    """Title, units note and extra notes (e.g. the zeta variant) of the written products."""

    def __init__(
        self,
        title: str = "Salo, Schmidt & Spahn (2001) Table I, steady-state columns, reproduced",
        notes: list[str] | None = None,
        units: str = UNITS_NOTE,
    ):
        self.title = title
        self.notes = list(notes or [])
        self.units = units


# --------------------------------------------------------------------------- numbers
def _finite(x) -> bool:
    return x is not None and isinstance(x, (int, float, np.floating)) and math.isfinite(x)


def decimals_for(err: float, sig: int = 2) -> int:
    """Decimal places that show ``err`` with ``sig`` significant digits (>= 0)."""
    if not _finite(err) or err <= 0:
        return 3
    return max(0, sig - 1 - int(math.floor(math.log10(err))))


def fmt_value(v) -> str:
    if not _finite(v):
        return ""
    return f"{v:.3g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}"


def fmt_pm(v, e, pm: str = " ± ") -> str:
    """``value ± error`` rounded to the error's 2 significant digits."""
    if not _finite(v):
        return "–"
    if not _finite(e) or e <= 0:
        return fmt_value(v)
    d = decimals_for(e)
    return f"{v:.{d}f}{pm}{e:.{d}f}"


def fmt_csv(v) -> str:
    return "" if not _finite(v) else f"{v:.6g}"


def fmt_grid(v) -> str:
    """Grid value with at least one decimal: 1 -> '1.0', 0.25 -> '0.25'."""
    s = f"{float(v):g}"
    return s if ("." in s or "e" in s) else s + ".0"


# --------------------------------------------------------------------------- data
def read_published(path: str | os.PathLike) -> dict[tuple[float, float], dict]:
    """Published Table I rows keyed by (omegaz, tau) (:func:`ringsim.theory.table.by_point`).

    Each row maps a column to its float value (NaN if empty); ``row["_text"]`` keeps the
    numbers as printed (for the comparison tables).
    """
    return table.by_point(table.read_table(path))


def _pick(ds, name: str, oz: float, tau: float) -> float:
    if name not in ds:
        return math.nan
    ozs = np.asarray(ds.omegaz.values, float)
    taus = np.asarray(ds.tau.values, float)
    i = np.flatnonzero(np.isclose(ozs, oz, rtol=0, atol=1e-6))
    j = np.flatnonzero(np.isclose(taus, tau, rtol=0, atol=1e-6))
    if not i.size or not j.size:
        return math.nan
    value = ds[name].isel(omegaz=int(i[0]), tau=int(j[0]))
    extra = [d for d in value.dims]
    if extra:  # not a (omegaz, tau) scalar quantity
        return math.nan
    return float(value.values)


def reproduced_rows(
    ds, omegaz: list[float], tau: list[float], sources: dict | None = None
) -> list[dict]:
    """Rows (omegaz, tau) of the table; ``sources`` maps a column to (dataset, variable)
    where it does not come from the variable of the same name in ``ds``."""
    sources = sources or {}
    rows = []
    for oz in omegaz:
        for t in tau:
            row = {"omegaz_over_omega": oz, "tau": t, "n_seeds": _pick(ds, "n_seeds", oz, t)}
            for q in QUANTITIES:
                src, name = sources.get(q, (ds, q))
                row[q] = _pick(src, name, oz, t)
                row[f"{q}_err"] = _pick(src, f"{name}_err", oz, t)
            rows.append(row)
    return rows


def comparison_rows(rows: list[dict], published: dict) -> list[dict]:
    out = []
    for row in rows:
        oz, t = row["omegaz_over_omega"], row["tau"]
        pub = published.get((round(oz, 6), round(t, 6)), {})
        for q, _md, _tex, units in COLUMNS:
            v, e = row[q], row[f"{q}_err"]
            p = pub.get(q, math.nan)
            if not (_finite(v) or _finite(p)):
                continue
            dev, sig, pct = deviation(v, e, p)
            out.append(
                {
                    "omegaz_over_omega": oz,
                    "tau": t,
                    "quantity": q,
                    "units": units,
                    "reproduced": v,
                    "reproduced_err": e,
                    "published": p,
                    "published_text": pub.get("_text", {}).get(q, ""),
                    "deviation": dev,
                    "deviation_sigma": sig,
                    "deviation_percent": pct,
                    "criterion": criterion_text(q),
                    "meets_criterion": meets_criterion(q, dev, pct),
                }
            )
    return out


def criteria_summary(rows: list[dict]) -> list[dict]:
    """Per quantity: points compared, meeting / failing the criterion, deviations."""
    out = []
    for q in QUANTITIES:
        sel = [r for r in rows if r["quantity"] == q and _finite(r["deviation"])]
        if not sel:
            continue
        sig = [abs(r["deviation_sigma"]) for r in sel if _finite(r["deviation_sigma"])]
        pct = [abs(r["deviation_percent"]) for r in sel if _finite(r["deviation_percent"])]
        flags = [r.get("meets_criterion") for r in sel]
        out.append(
            {
                "quantity": q,
                "criterion": criterion_text(q),
                "compared": len(sel),
                "met": sum(1 for f in flags if f is True),
                "failed": sum(1 for f in flags if f is False),
                "max_abs_sigma": max(sig) if sig else math.nan,
                "mean_abs_percent": float(np.mean(pct)) if pct else math.nan,
                "max_abs_deviation": max(abs(r["deviation"]) for r in sel),
            }
        )
    return out


def summary_line(summary: list[dict]) -> str:
    """One line: how many compared points of each quantity meet their criterion."""
    parts = [f"{s['quantity']} {s['met']}/{s['compared']}" for s in summary if s["criterion"]]
    met = sum(s["met"] for s in summary if s["criterion"])
    total = sum(s["compared"] for s in summary if s["criterion"])
    return f"criteria met: {met}/{total} ({'; '.join(parts) or 'nothing compared'})"


# --------------------------------------------------------------------------- writers
def _atomic_write(path: str | os.PathLike, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _header(prov: Provenance, title: str, info: TableInfo | None = None) -> list[str]:
    info = info or TableInfo()
    return [title, *prov.lines(), info.units, *info.notes]


def md_pm(v, e) -> str:
    """``value ± error`` for Markdown; a missing point shows as '—'."""
    return fmt_pm(v, e) if _finite(v) else MISSING


def tex_pm(v, e) -> str:
    r"""``$value \pm error$`` for LaTeX; a missing point shows as '---'."""
    return "$" + fmt_pm(v, e, pm=r" \pm ") + "$" if _finite(v) else TEX_MISSING


def write_csv(path, rows: list[dict], prov: Provenance, info: TableInfo | None = None) -> None:
    info = info or TableInfo()
    buf = io.StringIO()
    for line in _header(prov, info.title, info):
        buf.write(f"# {line}\n")
    fields = ["omegaz_over_omega", "tau"]
    for q in QUANTITIES:
        fields += [q, f"{q}_err"]
    fields.append("n_seeds")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(fields)
    for row in rows:
        w.writerow(
            [
                fmt_grid(row[f]) if f in ("omegaz_over_omega", "tau") else fmt_csv(row[f])
                for f in fields
            ]
        )
    _atomic_write(path, buf.getvalue())


def md_provenance(prov: Provenance, title: str, info: TableInfo | None = None) -> list[str]:
    """Markdown comment header (provenance) and, if not paper quality, the warning."""
    lines = [f"<!-- {line} -->" for line in _header(prov, title, info)]
    lines.append("")
    if not prov.paper_quality:
        lines.append("**NOT paper quality** — reduced configuration; numbers are indicative.")
        lines.append("")
    return lines


_md_provenance = md_provenance  # older name


def write_md(path, rows: list[dict], prov: Provenance, info: TableInfo | None = None) -> None:
    info = info or TableInfo()
    lines = md_provenance(prov, info.title, info)
    lines.append(f"### Table I (reproduced) — config `{prov.config}`")
    lines.append("")
    head = ["Ω_z/Ω", "τ"] + [c[1] for c in COLUMNS]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join(["---:"] * len(head)) + "|")
    for row in rows:
        cells = [fmt_grid(row["omegaz_over_omega"]), fmt_grid(row["tau"])]
        cells += [md_pm(row[q], row[f"{q}_err"]) for q in QUANTITIES]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(
        f"Errors: standard errors (seeds combined). {UNITS_NOTE.split(';')[0]}. "
        f"{MISSING}: not measured (no input gives this column) or missing point."
    )
    for note in info.notes:
        lines += ["", note[:1].upper() + note[1:] + "."]
    _atomic_write(path, "\n".join(lines) + "\n")


_TEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "_": r"\_",
    "%": r"\%",
    "&": r"\&",
    "#": r"\#",
    "$": r"\$",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}


def _tex_escape(text: str) -> str:
    return "".join(_TEX_SPECIAL.get(ch, ch) for ch in text)


def tex_quality(prov: Provenance) -> str:
    return "" if prov.paper_quality else r" (\textbf{not paper quality})"


def write_tex(path, rows: list[dict], prov: Provenance, info: TableInfo | None = None) -> None:
    info = info or TableInfo()
    notes = "".join(" " + _tex_escape(n[:1].upper() + n[1:]) + "." for n in info.notes)
    out = [f"% {line}" for line in _header(prov, info.title, info)]
    out += [
        r"\begin{table*}",
        r"\centering\footnotesize",
        r"\caption{Quantities of Table~I of Salo, Schmidt \& Spahn (2001), "
        r"reproduced. $T$, $p$ in $(r\Omega)^2$; $\nu$, $\zeta$, $\kappa$ in $r^2\Omega$; "
        r"$w_c$ in $\Omega$. Errors are standard errors (seeds combined); --- : not "
        r"measured or missing point."
        + notes
        + r" Config: \texttt{"
        + _tex_escape(prov.config)
        + "}"
        + tex_quality(prov)
        + ".}",
        r"\label{tab:table1}",
        r"\begin{tabular}{" + "r" * (2 + len(COLUMNS)) + "}",
        r"\hline",
        " & ".join([r"$\Omega_z/\Omega$", r"$\tau$"] + [c[2] for c in COLUMNS]) + r" \\",
        r"\hline",
    ]
    last_oz = None
    for row in rows:
        if last_oz is not None and row["omegaz_over_omega"] != last_oz:
            out.append(r"\hline")
        last_oz = row["omegaz_over_omega"]
        cells = [fmt_grid(row["omegaz_over_omega"]), fmt_grid(row["tau"])]
        cells += [tex_pm(row[q], row[f"{q}_err"]) for q in QUANTITIES]
        out.append(" & ".join(cells) + r" \\")
    out += [r"\hline", r"\end{tabular}", r"\end{table*}"]
    _atomic_write(path, "\n".join(out) + "\n")


def _flag(value: bool | None, md: bool = False) -> str:
    if value is None:
        return ""
    return "yes" if value else ("**no**" if md else "no")


def _criterion_ascii(q: str) -> str:
    if q not in CRITERIA:
        return ""
    kind, tol = CRITERIA[q]
    if kind == "absolute":
        return f"abs(deviation) <= {tol:g}"
    return f"abs(deviation_percent) <= {tol:g}"


def write_comparison_csv(
    path, rows: list[dict], prov: Provenance, info: TableInfo | None = None
) -> None:
    info = info or TableInfo()
    buf = io.StringIO()
    title = "Table I: reproduced vs published (Salo, Schmidt & Spahn 2001)"
    for line in _header(prov, title, info):
        buf.write(f"# {line}\n")
    buf.write(
        "# deviation = reproduced - published; deviation_sigma = deviation / reproduced_err "
        "(published errors unknown); deviation_percent = 100 * deviation / published\n"
    )
    buf.write(
        "# meets_criterion: steady T, p, nu, w_c within 3 %; zeta, kappa within 15 %; "
        "Dp_Dtau, beta, Dp_DT, Dnu_DT within +-0.15 (absolute); E_T within 25 %\n"
    )
    summary = criteria_summary(rows)
    buf.write(f"# {summary_line(summary)}\n")
    fields = [
        "omegaz_over_omega",
        "tau",
        "quantity",
        "units",
        "reproduced",
        "reproduced_err",
        "published",
        "deviation",
        "deviation_sigma",
        "deviation_percent",
        "criterion",
        "meets_criterion",
    ]
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(fields)
    for row in rows:
        cells = []
        for f in fields:
            if f in ("quantity", "units"):
                cells.append(row[f])
            elif f in ("omegaz_over_omega", "tau"):
                cells.append(fmt_grid(row[f]))
            elif f == "published":
                cells.append(row["published_text"] or fmt_csv(row[f]))
            elif f == "criterion":
                cells.append(_criterion_ascii(row["quantity"]))
            elif f == "meets_criterion":
                cells.append(_flag(row.get("meets_criterion")))
            else:
                cells.append(fmt_csv(row[f]))
        w.writerow(cells)
    _atomic_write(path, buf.getvalue())


def _signed(x, fmt: str = "+.1f") -> str:
    return format(x, fmt) if _finite(x) else MISSING


def _unsigned(x, fmt: str = ".1f") -> str:
    return format(x, fmt) if _finite(x) else MISSING


def write_comparison_md(
    path, rows: list[dict], prov: Provenance, info: TableInfo | None = None
) -> None:
    info = info or TableInfo()
    title = "Table I: reproduced vs published (Salo, Schmidt & Spahn 2001)"
    lines = md_provenance(prov, title, info)
    lines.append(f"### Table I: reproduced vs published — config `{prov.config}`")
    lines.append("")
    lines.append(
        "Δ = reproduced − published (absolute difference; the criterion of the "
        "log-derivatives); Δ/σ in units of the reproduced standard error (the published "
        "table gives no errors); Δ% relative to the published value. Criteria: T, p, ν, "
        "w_c within 3 %; ζ, κ within 15 %; ∂ln p/∂ln τ, β, ∂ln p/∂ln T, ∂ln ν/∂ln T within "
        f"±0.15; E_T within 25 %. {MISSING}: not available."
    )
    for note in info.notes:
        lines += ["", note[:1].upper() + note[1:] + "."]
    lines.append("")
    head = [
        "Ω_z/Ω",
        "τ",
        "quantity",
        "reproduced ± err",
        "published",
        "Δ",
        "Δ/σ",
        "Δ (%)",
        "criterion",
        "met",
    ]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|---:|---:|:---|---:|---:|---:|---:|---:|:---|:---|")
    md_names = {c[0]: c[1] for c in COLUMNS}
    for row in rows:
        q = row["quantity"]
        dev_fmt = "+.2f" if q in LOG_DERIVATIVES else "+.3g"
        cells = [
            fmt_grid(row["omegaz_over_omega"]),
            fmt_grid(row["tau"]),
            md_names[q],
            md_pm(row["reproduced"], row["reproduced_err"]),
            row["published_text"] or fmt_value(row["published"]) or MISSING,
            _signed(row["deviation"], dev_fmt),
            _signed(row["deviation_sigma"]),
            _signed(row["deviation_percent"]),
            criterion_text(q),
            _flag(row.get("meets_criterion"), md=True),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    # summary per quantity
    summary = criteria_summary(rows)
    lines += ["", "#### Summary per quantity", ""]
    lines.append(
        "| quantity | criterion | points compared | met | failed | max abs(Δ/σ) "
        "| mean abs(Δ%) | max abs(Δ) |"
    )
    lines.append("|:---|:---|---:|---:|---:|---:|---:|---:|")
    for s in summary:
        lines.append(
            f"| {md_names[s['quantity']]} | {s['criterion'] or 'none'} | {s['compared']} | "
            f"{s['met'] if s['criterion'] else MISSING} | "
            f"{s['failed'] if s['criterion'] else MISSING} | "
            f"{_unsigned(s['max_abs_sigma'])} | {_unsigned(s['mean_abs_percent'])} | "
            f"{_unsigned(s['max_abs_deviation'], '.3g')} |"
        )
    line = summary_line(summary)
    lines += ["", f"**{line[:1].upper() + line[1:]}**"]
    _atomic_write(path, "\n".join(lines) + "\n")


# --------------------------------------------------------------------------- main
def transport_sources(args) -> tuple[dict, list, list[str]]:
    """Columns from the --bulk/--heat/--tderiv datasets: (sources, datasets, notes)."""
    sources, datasets, notes = {}, [], []
    for kind, columns in TRANSPORT_COLUMNS.items():
        files = getattr(args, kind) or []
        if not files:
            continue
        tds = load_steady(files)
        datasets.append(tds)
        for q in columns:
            if q == "zeta":
                name = zeta_variable(tds, args.zeta_variant, f"--{kind} datasets")
                notes.append(zeta_variant_note(args.zeta_variant))
            else:
                name = q
                if name not in tds:
                    raise ValueError(f"--{kind} datasets have no variable {name!r}")
            sources[q] = (tds, name)
    return sources, datasets, notes


def constant_temperature_dp_dtau(rows: list[dict], ds) -> bool:
    """Turn Dp_Dtau into the constant-T derivative where Dp_DT is known (in place).

    The steady states give the total derivative along the steady-state sequence,
    dln p/dln tau = (dln p/dln tau)_T + Dp_DT dln T/dln tau. The hydrodynamic model
    needs the partial one, and the published column is of that kind (it matches the
    total derivative of the published p only after this correction). ``DT_Dtau`` comes
    from the combined steady dataset. Returns whether any row was converted.
    """
    done = False
    for row in rows:
        d_t = _pick(ds, "DT_Dtau", row["omegaz_over_omega"], row["tau"])
        d_t_err = _pick(ds, "DT_Dtau_err", row["omegaz_over_omega"], row["tau"])
        dp_dt, dp_dt_err = row.get("Dp_DT", math.nan), row.get("Dp_DT_err", math.nan)
        total, total_err = row.get("Dp_Dtau", math.nan), row.get("Dp_Dtau_err", math.nan)
        if not all(_finite(x) for x in (d_t, dp_dt, total)):
            continue
        row["Dp_Dtau"] = total - dp_dt * d_t
        terms = [total_err, d_t * dp_dt_err, dp_dt * d_t_err]
        row["Dp_Dtau_err"] = math.sqrt(sum(x * x for x in terms if _finite(x)))
        done = True
    return done


def build_parser() -> argparse.ArgumentParser:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--published", required=True, help="published Table I (CSV)")
    parser.add_argument("--omegaz", type=float, nargs="+", required=True)
    parser.add_argument("--tau", type=float, nargs="+", required=True)
    for kind, columns in TRANSPORT_COLUMNS.items():
        parser.add_argument(
            f"--{kind}",
            nargs="+",
            default=[],
            metavar="FILE",
            help=f"combined {kind} datasets, one per Omega_z (give {', '.join(columns)})",
        )
    add_zeta_variant_option(parser)
    parser.add_argument("--out-csv", required=True)
    parser.add_argument("--out-md", required=True)
    parser.add_argument("--out-tex", required=True)
    parser.add_argument("--out-comparison-csv", required=True)
    parser.add_argument("--out-comparison-md", required=True)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    ds = load_steady(args.inputs)
    sources, extra, notes = transport_sources(args)
    all_inputs = [*args.inputs, *args.bulk, *args.heat, *args.tderiv]
    prov = Provenance(argparse.Namespace(**{**vars(args), "inputs": all_inputs}), [ds, *extra])
    info = TableInfo(notes=notes)
    if extra:
        kinds = [k for k in TRANSPORT_COLUMNS if getattr(args, k)]
        info.title = (
            "Salo, Schmidt & Spahn (2001) Table I, reproduced (steady state; "
            f"transport experiments: {', '.join(kinds)})"
        )
    rows = reproduced_rows(ds, args.omegaz, args.tau, sources)
    if "Dp_DT" in sources and constant_temperature_dp_dtau(rows, ds):
        info.notes.append(
            "Dp_Dtau is the constant-T derivative: dln p/dln tau along the steady states "
            "minus Dp_DT dln T/dln tau (the published column is of this kind); beta is the "
            "derivative along the steady states, as in the paper"
        )
    published = read_published(args.published)
    cmp_rows = comparison_rows(rows, published)

    write_csv(args.out_csv, rows, prov, info)
    write_md(args.out_md, rows, prov, info)
    write_tex(args.out_tex, rows, prov, info)
    write_comparison_csv(args.out_comparison_csv, cmp_rows, prov, info)
    write_comparison_md(args.out_comparison_md, cmp_rows, prov, info)
    print(f"table1: {len(rows)} rows, {len(cmp_rows)} comparison entries")
    print(f"table1: {summary_line(criteria_summary(cmp_rows))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
