"""Table I of Salo, Schmidt & Spahn (2001), steady-state columns, and the comparison.

Writes the reproduced table (CSV, Markdown, LaTeX) and a side-by-side comparison with the
published values (CSV, Markdown): reproduced +- standard error, published, deviation in
units of the reproduced standard error (the published table gives no errors) and in per
cent of the published value.

Columns that the steady-state datasets do not (yet) contain -- zeta, kappa, Dp_Dtau, beta,
Dp_DT, Dnu_DT, E_T come from other experiments -- stay empty; they are filled
automatically once a variable of that name (with ``<name>_err``) is in the inputs.

    python workflow/scripts/table1.py --config config/ci.yaml --label ci \
        --published src/ringsim/data/table1_published.csv --omegaz 3.6 1.0 --tau 0.25 1.0 \
        --out-csv figures/table1.csv ... results/steady/steady_omegaz3.6.nc ...
"""

from __future__ import annotations

import csv
import io
import math
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, load_steady  # noqa: E402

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
    """Published Table I rows keyed by (omegaz, tau); '#' lines are comments.

    Each row maps a column to its float value (NaN if empty); ``row["_text"]`` keeps the
    numbers as printed (for the comparison tables).
    """
    with open(path) as fh:
        text = "".join(line for line in fh if not line.lstrip().startswith("#"))
    out: dict[tuple[float, float], dict[str, float]] = {}
    for row in csv.DictReader(io.StringIO(text)):
        oz = float(row["omegaz_over_omega"])
        tau = float(row["tau"])
        vals: dict = {"_text": {}}
        for q in QUANTITIES:
            raw = (row.get(q) or "").strip()
            vals[q] = float(raw) if raw else math.nan
            vals["_text"][q] = raw
        out[(round(oz, 6), round(tau, 6))] = vals
    return out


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


def reproduced_rows(ds, omegaz: list[float], tau: list[float]) -> list[dict]:
    rows = []
    for oz in omegaz:
        for t in tau:
            row = {"omegaz_over_omega": oz, "tau": t, "n_seeds": _pick(ds, "n_seeds", oz, t)}
            for q in QUANTITIES:
                row[q] = _pick(ds, q, oz, t)
                row[f"{q}_err"] = _pick(ds, f"{q}_err", oz, t)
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
            dev = v - p if _finite(v) and _finite(p) else math.nan
            sig = dev / e if _finite(dev) and _finite(e) and e > 0 else math.nan
            pct = 100.0 * dev / p if _finite(dev) and p != 0 else math.nan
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
                }
            )
    return out


# --------------------------------------------------------------------------- writers
def _atomic_write(path: str | os.PathLike, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _header(prov: Provenance, title: str) -> list[str]:
    return [title, *prov.lines(), UNITS_NOTE]


def write_csv(path, rows: list[dict], prov: Provenance) -> None:
    buf = io.StringIO()
    title = "Salo, Schmidt & Spahn (2001) Table I, steady-state columns, reproduced"
    for line in _header(prov, title):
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


def _md_provenance(prov: Provenance, title: str) -> list[str]:
    lines = [f"<!-- {line} -->" for line in _header(prov, title)]
    lines.append("")
    if not prov.paper_quality:
        lines.append("**NOT paper quality** — reduced configuration; numbers are indicative.")
        lines.append("")
    return lines


def write_md(path, rows: list[dict], prov: Provenance) -> None:
    title = "Salo, Schmidt & Spahn (2001) Table I, steady-state columns, reproduced"
    lines = _md_provenance(prov, title)
    lines.append(f"### Table I (reproduced) — config `{prov.config}`")
    lines.append("")
    head = ["Ω_z/Ω", "τ"] + [c[1] for c in COLUMNS]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join(["---:"] * len(head)) + "|")
    for row in rows:
        cells = [fmt_grid(row["omegaz_over_omega"]), fmt_grid(row["tau"])]
        cells += [fmt_pm(row[q], row[f"{q}_err"]) for q in QUANTITIES]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(
        f"Errors: standard errors (seeds combined). {UNITS_NOTE.split(';')[0]}. "
        "Empty (–): not measured by the steady-state experiment."
    )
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


def write_tex(path, rows: list[dict], prov: Provenance) -> None:
    title = "Salo, Schmidt & Spahn (2001) Table I, steady-state columns, reproduced"
    out = [f"% {line}" for line in _header(prov, title)]
    out += [
        r"\begin{table*}",
        r"\centering\footnotesize",
        r"\caption{Steady-state quantities (Table~I of Salo, Schmidt \& Spahn 2001), "
        r"reproduced. $T$, $p$ in $(r\Omega)^2$; $\nu$, $\zeta$, $\kappa$ in $r^2\Omega$; "
        r"$w_c$ in $\Omega$. Errors are standard errors (seeds combined); -- : not "
        r"measured by the steady-state runs. Config: \texttt{"
        + _tex_escape(prov.config)
        + "}"
        + ("" if prov.paper_quality else r" (\textbf{not paper quality})")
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
        for q in QUANTITIES:
            s = fmt_pm(row[q], row[f"{q}_err"], pm=r" \pm ")
            cells.append("--" if s == "–" else f"${s}$")
        out.append(" & ".join(cells) + r" \\")
    out += [r"\hline", r"\end{tabular}", r"\end{table*}"]
    _atomic_write(path, "\n".join(out) + "\n")


def write_comparison_csv(path, rows: list[dict], prov: Provenance) -> None:
    buf = io.StringIO()
    title = "Table I: reproduced vs published (Salo, Schmidt & Spahn 2001)"
    for line in _header(prov, title):
        buf.write(f"# {line}\n")
    buf.write(
        "# deviation = reproduced - published; deviation_sigma = deviation / reproduced_err "
        "(published errors unknown); deviation_percent = 100 * deviation / published\n"
    )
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
            else:
                cells.append(fmt_csv(row[f]))
        w.writerow(cells)
    _atomic_write(path, buf.getvalue())


def write_comparison_md(path, rows: list[dict], prov: Provenance) -> None:
    title = "Table I: reproduced vs published (Salo, Schmidt & Spahn 2001)"
    lines = _md_provenance(prov, title)
    lines.append(f"### Table I: reproduced vs published — config `{prov.config}`")
    lines.append("")
    lines.append(
        "Δ = reproduced − published; Δ/σ in units of the reproduced standard error "
        "(the published table gives no errors); Δ% relative to the published value."
    )
    lines.append("")
    head = ["Ω_z/Ω", "τ", "quantity", "reproduced ± err", "published", "Δ/σ", "Δ (%)"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|---:|---:|:---|---:|---:|---:|---:|")
    md_names = {c[0]: c[1] for c in COLUMNS}
    for row in rows:
        cells = [
            fmt_grid(row["omegaz_over_omega"]),
            fmt_grid(row["tau"]),
            md_names[row["quantity"]],
            fmt_pm(row["reproduced"], row["reproduced_err"]),
            row["published_text"] or fmt_value(row["published"]) or "–",
            f"{row['deviation_sigma']:+.1f}" if _finite(row["deviation_sigma"]) else "–",
            f"{row['deviation_percent']:+.1f}" if _finite(row["deviation_percent"]) else "–",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    # summary per quantity
    lines += ["", "#### Summary per quantity", ""]
    lines.append("| quantity | points compared | max abs(Δ/σ) | mean abs(Δ%) |")
    lines.append("|:---|---:|---:|---:|")
    for q in QUANTITIES:
        sel = [r for r in rows if r["quantity"] == q and _finite(r["deviation"])]
        if not sel:
            continue
        sig = [abs(r["deviation_sigma"]) for r in sel if _finite(r["deviation_sigma"])]
        pct = [abs(r["deviation_percent"]) for r in sel if _finite(r["deviation_percent"])]
        lines.append(
            f"| {md_names[q]} | {len(sel)} | "
            f"{(f'{max(sig):.1f}' if sig else '–')} | {(f'{np.mean(pct):.1f}' if pct else '–')} |"
        )
    _atomic_write(path, "\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--published", required=True, help="published Table I (CSV)")
    parser.add_argument("--omegaz", type=float, nargs="+", required=True)
    parser.add_argument("--tau", type=float, nargs="+", required=True)
    parser.add_argument("--out-csv", required=True)
    parser.add_argument("--out-md", required=True)
    parser.add_argument("--out-tex", required=True)
    parser.add_argument("--out-comparison-csv", required=True)
    parser.add_argument("--out-comparison-md", required=True)
    args = parser.parse_args(argv)

    ds = load_steady(args.inputs)
    prov = Provenance(args, [ds])
    rows = reproduced_rows(ds, args.omegaz, args.tau)
    published = read_published(args.published)
    cmp_rows = comparison_rows(rows, published)

    write_csv(args.out_csv, rows, prov)
    write_md(args.out_md, rows, prov)
    write_tex(args.out_tex, rows, prov)
    write_comparison_csv(args.out_comparison_csv, cmp_rows, prov)
    write_comparison_md(args.out_comparison_md, cmp_rows, prov)
    print(f"table1: {len(rows)} rows, {len(cmp_rows)} comparison entries")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
