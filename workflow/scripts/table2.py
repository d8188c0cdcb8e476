"""Table II of Salo, Schmidt & Spahn (2001): transport coefficients at one tau, reproduced.

Rows: every (v_c/v_B, Omega_z/Omega) present in the inputs, at the table's tau (the single
tau common to the bulk and heat datasets, tau = 1 in the paper; ``--tau`` overrides).
Columns (docs §5.5): sqrt(T), nu, zeta, kappa, kappa/nu, zeta/nu, beta, each with its
standard error, and -- where the published table has the row (here only v_c/v_B = 1) --
the published value and the deviation in units of the reproduced error and in per cent.
Written as CSV, Markdown and LaTeX with the provenance header of the other products.

The inputs are combined datasets with dims (omegaz, tau) and a ``vc_ratio`` variable,
recognised by their content: steady state (has ``p``: T, nu and, when its tau grid has
>= 3 points, beta), bulk (has ``zeta``) and heat (has ``kappa``); every (v_c/v_B,
Omega_z) needs all three.  ``--zeta-variant`` as in table1.py.

    python workflow/scripts/table2.py --config config/ci.yaml --label ci \\
        --not-paper-quality --published src/ringsim/data/table2_published.csv \\
        --out-csv figures/table2.csv --out-md figures/table2.md --out-tex figures/table2.tex \\
        results/steady/steady_omegaz3.6.nc results/transport/vc1.0/bulk_omegaz3.6.nc ...
"""

from __future__ import annotations

import csv
import io
import math
import os
import sys
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, ratio_err  # noqa: E402
from table1 import COLUMNS as TABLE1_COLUMNS  # noqa: E402
from table1 import (
    MISSING,
    TEX_MISSING,
    TableInfo,
    _atomic_write,
    _finite,
    _header,
    _pick,
    _tex_escape,
    add_zeta_variant_option,
    deviation,
    fmt_csv,
    fmt_grid,
    fmt_value,
    md_pm,
    md_provenance,
    tex_pm,
    tex_quality,
    zeta_variable,
    zeta_variant_note,
)

#: Table I's columns by name (the labels and units of the shared quantities, defined once)
_TABLE1 = {c[0]: c for c in TABLE1_COLUMNS}
#: (column, Markdown header, LaTeX header, units), in the order of the paper's table
COLUMNS = [
    ("sqrt_T", "√T [rΩ]", r"$\sqrt{T}$", "r Omega"),
    _TABLE1["nu"],
    _TABLE1["zeta"],
    _TABLE1["kappa"],
    ("kappa_over_nu", "κ/ν", r"$\kappa/\nu$", "1"),
    ("zeta_over_nu", "ζ/ν", r"$\zeta/\nu$", "1"),
    _TABLE1["beta"],
]
QUANTITIES = [c[0] for c in COLUMNS]
#: kind of input dataset -> the variable that identifies it
KINDS = {"steady": "p", "bulk": "zeta", "heat": "kappa"}
#: tau of the published Table II
PUBLISHED_TAU = 1.0
UNITS_NOTE = (
    "units: sqrt_T in r Omega; nu, zeta, kappa in r^2 Omega; kappa_over_nu, zeta_over_nu, "
    "beta dimensionless; errors are standard errors (seeds combined), those of the ratios "
    "combined in quadrature (correlation ignored)"
)
BETA_NOTE = (
    "beta = dln nu/dln tau from the steady-state tau grid at that v_c/v_B (needs >= 3 tau values)"
)


class InputError(ValueError):
    """The input datasets do not make a complete Table II."""


def _key(x: float) -> float:
    return round(float(x), 6)


# --------------------------------------------------------------------------- data
def read_published(path: str | os.PathLike) -> dict[tuple[float, float], dict]:
    """Published Table II rows keyed by (vc_over_vB, omegaz); '#' lines are comments.

    Each row maps a column to its float value (NaN if empty); ``row["_text"]`` keeps the
    numbers as printed.
    """
    with open(path) as fh:
        text = "".join(line for line in fh if not line.lstrip().startswith("#"))
    out = {}
    for row in csv.DictReader(io.StringIO(text)):
        vals: dict = {"_text": {}}
        for q in QUANTITIES:
            raw = (row.get(q) or "").strip()
            vals[q] = float(raw) if raw else math.nan
            vals["_text"][q] = raw
        out[(_key(row["vc_over_vB"]), _key(row["omegaz_over_omega"]))] = vals
    return out


def classify(ds: xr.Dataset, path: str) -> str:
    """Kind of a combined dataset (steady, bulk, heat) from the variables it holds."""
    kinds = [kind for kind, var in KINDS.items() if var in ds]
    if len(kinds) != 1:
        what = "none" if not kinds else " and ".join(KINDS[k] for k in kinds)
        raise InputError(
            f"{path}: cannot tell what dataset this is (variables {what} of "
            f"{', '.join(f'{v!r} ({k})' for k, v in KINDS.items())}; need exactly one)"
        )
    for dim in ("omegaz", "tau"):
        if dim not in ds.dims:
            raise InputError(f"{path}: not a combined dataset (no dimension {dim!r})")
    if "vc_ratio" not in ds:
        raise InputError(f"{path}: no variable 'vc_ratio'")
    return kinds[0]


def index_inputs(paths) -> dict[tuple[str, float, float], tuple[str, xr.Dataset]]:
    """{(kind, vc_ratio, omegaz): (path, dataset)} of the input files."""
    index: dict = {}
    for path in paths:
        path = str(path)
        with xr.open_dataset(path) as ds:
            ds = ds.load()
        kind = classify(ds, path)
        vc = ds["vc_ratio"].transpose("omegaz", ...)
        for i, oz in enumerate(ds.omegaz.values):
            values = np.asarray(vc.isel(omegaz=i).values, float).ravel()
            values = sorted({_key(v) for v in values[np.isfinite(values)]})
            if not values:
                continue
            if len(values) > 1:
                raise InputError(
                    f"{path}: several v_c/v_B values {values} at Omega_z/Omega = {oz:g}"
                )
            key = (kind, values[0], _key(oz))
            if key in index:
                raise InputError(
                    f"two {kind} datasets for v_c/v_B = {values[0]:g}, Omega_z/Omega = "
                    f"{oz:g}: {index[key][0]} and {path}"
                )
            index[key] = (path, ds)
    return index


def _finite_taus(ds: xr.Dataset, name: str, oz: float) -> set[float]:
    """The taus at which ``name`` has a value at ``oz``."""
    values = np.asarray(ds[name].sel(omegaz=oz).transpose("tau").values, float)
    return {_key(t) for t, v in zip(ds.tau.values, values, strict=True) if np.isfinite(v)}


def table_tau(index: dict, requested: float | None = None) -> float:
    """The tau of the table: the single tau with data in every bulk and heat dataset."""
    if requested is not None:
        return float(requested)
    common = None
    for (kind, _vc, oz), (_path, ds) in index.items():
        if kind == "steady":
            continue
        taus = _finite_taus(ds, KINDS[kind], oz)
        common = taus if common is None else common & taus
    if common is None:
        raise InputError("no bulk or heat datasets among the inputs (cannot choose tau)")
    if not common:
        raise InputError("the bulk and heat datasets have no tau in common")
    if len(common) > 1:
        raise InputError(
            f"tau of the table is ambiguous: the bulk and heat datasets share tau = "
            f"{', '.join(f'{t:g}' for t in sorted(common))}; pass --tau"
        )
    return next(iter(common))


def check_complete(index: dict) -> list[tuple[float, float]]:
    """The (vc_ratio, omegaz) pairs of the table; InputError if one lacks a dataset."""
    pairs = sorted({(vc, oz) for _kind, vc, oz in index})
    problems = []
    for vc, oz in pairs:
        have = [k for k in KINDS if (k, vc, oz) in index]
        for kind in KINDS:
            if kind not in have:
                problems.append(
                    f"no {kind} dataset (variable {KINDS[kind]!r}) for v_c/v_B = {vc:g}, "
                    f"Omega_z/Omega = {oz:g} (have: {', '.join(have)})"
                )
    if problems:
        raise InputError("incomplete inputs for Table II:\n  " + "\n  ".join(problems))
    return pairs


def _value(index, kind, vc, oz, name, tau) -> tuple[float, float]:
    ds = index[(kind, vc, oz)][1]
    return _pick(ds, name, oz, tau), _pick(ds, f"{name}_err", oz, tau)


def reproduced_rows(
    index: dict, tau: float, zeta_variant: str = "smoothed", published: dict | None = None
) -> list[dict]:
    published = published or {}
    rows = []
    for vc, oz in check_complete(index):
        zeta_name = zeta_variable(
            index[("bulk", vc, oz)][1], zeta_variant, index[("bulk", vc, oz)][0]
        )
        T, T_err = _value(index, "steady", vc, oz, "T", tau)
        row: dict = {"vc_over_vB": vc, "omegaz_over_omega": oz, "tau": tau}
        row["sqrt_T"] = math.sqrt(T) if _finite(T) and T >= 0 else math.nan
        row["sqrt_T_err"] = T_err / (2 * row["sqrt_T"]) if row["sqrt_T"] > 0 else math.nan
        row["nu"], row["nu_err"] = _value(index, "steady", vc, oz, "nu", tau)
        row["zeta"], row["zeta_err"] = _value(index, "bulk", vc, oz, zeta_name, tau)
        row["kappa"], row["kappa_err"] = _value(index, "heat", vc, oz, "kappa", tau)
        row["beta"], row["beta_err"] = _value(index, "steady", vc, oz, "beta", tau)
        for q in ("kappa", "zeta"):
            r, er = ratio_err(row[q], row[f"{q}_err"], row["nu"], row["nu_err"])
            row[f"{q}_over_nu"], row[f"{q}_over_nu_err"] = float(r), float(er)
        for kind in KINDS:
            row[f"n_seeds_{kind}"] = _pick(index[(kind, vc, oz)][1], "n_seeds", oz, tau)
        pub = published.get((vc, oz), {}) if abs(tau - PUBLISHED_TAU) < 1e-6 else {}
        for q in QUANTITIES:
            p = pub.get(q, math.nan)
            dev, sig, pct = deviation(row[q], row[f"{q}_err"], p)
            row[f"{q}_published"] = p
            row[f"{q}_published_text"] = pub.get("_text", {}).get(q, "")
            row[f"{q}_deviation_sigma"] = sig
            row[f"{q}_deviation_percent"] = pct
        row["has_published"] = bool(pub)
        rows.append(row)
    return rows


# --------------------------------------------------------------------------- writers
def table_info(tau: float, zeta_variant: str) -> TableInfo:
    return TableInfo(
        title=f"Salo, Schmidt & Spahn (2001) Table II, reproduced (tau = {fmt_grid(tau)})",
        notes=[
            zeta_variant_note(zeta_variant),
            BETA_NOTE,
            f"published values at tau = {fmt_grid(PUBLISHED_TAU)}, v_c/v_B = 1 only; "
            "deviation_sigma = (reproduced - published) / reproduced_err, "
            "deviation_percent = 100 (reproduced - published) / published",
        ],
        units=UNITS_NOTE,
    )


def write_csv(path, rows: list[dict], prov: Provenance, info: TableInfo) -> None:
    buf = io.StringIO()
    for line in _header(prov, info.title, info):
        buf.write(f"# {line}\n")
    fields = ["vc_over_vB", "omegaz_over_omega", "tau"]
    for q in QUANTITIES:
        fields += [
            q,
            f"{q}_err",
            f"{q}_published",
            f"{q}_deviation_sigma",
            f"{q}_deviation_percent",
        ]
    fields += [f"n_seeds_{k}" for k in KINDS]
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(fields)
    for row in rows:
        cells = []
        for f in fields:
            if f in ("vc_over_vB", "omegaz_over_omega", "tau"):
                cells.append(fmt_grid(row[f]))
            elif f.endswith("_published"):
                cells.append(row[f"{f}_text"] or fmt_csv(row[f]))
            else:
                cells.append(fmt_csv(row[f]))
        w.writerow(cells)
    _atomic_write(path, buf.getvalue())


def _dev_text(sig: float, pct: float, tex: bool = False) -> str:
    if not (_finite(sig) or _finite(pct)):
        return TEX_MISSING if tex else MISSING
    s = f"{sig:+.1f}σ" if _finite(sig) else MISSING
    p = f"{pct:+.1f} %" if _finite(pct) else MISSING
    if tex:
        s = f"${sig:+.1f}\\sigma$" if _finite(sig) else TEX_MISSING
        p = f"${pct:+.1f}\\%$" if _finite(pct) else TEX_MISSING
    return f"{s} ({p})"


def write_md(path, rows: list[dict], prov: Provenance, info: TableInfo) -> None:
    lines = md_provenance(prov, info.title, info)
    tau = fmt_grid(rows[0]["tau"]) if rows else "?"
    lines.append(f"### Table II (reproduced, τ = {tau}) — config `{prov.config}`")
    lines.append("")
    head = ["v_c/v_B", "Ω_z/Ω", ""] + [c[1] for c in COLUMNS]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|---:|---:|:---|" + "|".join(["---:"] * len(COLUMNS)) + "|")
    for row in rows:
        cells = [fmt_grid(row["vc_over_vB"]), fmt_grid(row["omegaz_over_omega"]), "reproduced"]
        cells += [md_pm(row[q], row[f"{q}_err"]) for q in QUANTITIES]
        lines.append("| " + " | ".join(cells) + " |")
        if not row["has_published"]:
            continue
        cells = ["", "", "published"]
        cells += [
            row[f"{q}_published_text"] or fmt_value(row[f"{q}_published"]) or MISSING
            for q in QUANTITIES
        ]
        lines.append("| " + " | ".join(cells) + " |")
        cells = ["", "", "Δ/σ (Δ%)"]
        cells += [
            _dev_text(row[f"{q}_deviation_sigma"], row[f"{q}_deviation_percent"])
            for q in QUANTITIES
        ]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(
        "Errors: standard errors (seeds combined); ratios: errors combined in quadrature. "
        "Units: √T in rΩ; ν, ζ, κ in r²Ω. Δ = reproduced − published; Δ/σ in units of the "
        "reproduced error (the published table gives none); Δ% relative to the published "
        f"value. {MISSING}: not available."
    )
    for note in info.notes:
        lines += ["", note[:1].upper() + note[1:] + "."]
    _atomic_write(path, "\n".join(lines) + "\n")


def write_tex(path, rows: list[dict], prov: Provenance, info: TableInfo) -> None:
    tau = fmt_grid(rows[0]["tau"]) if rows else "?"
    notes = "".join(" " + _tex_escape(n[:1].upper() + n[1:]) + "." for n in info.notes)
    out = [f"% {line}" for line in _header(prov, info.title, info)]
    out += [
        r"\begin{table*}",
        r"\centering\footnotesize",
        r"\caption{Transport coefficients at $\tau = " + tau + r"$ (Table~II of Salo, "
        r"Schmidt \& Spahn 2001), reproduced, with the published values and the deviations "
        r"(in units of the reproduced standard error, and in per cent). $\sqrt{T}$ in "
        r"$r\Omega$; $\nu$, $\zeta$, $\kappa$ in $r^2\Omega$. --- : not available."
        + notes
        + r" Config: \texttt{"
        + _tex_escape(prov.config)
        + "}"
        + tex_quality(prov)
        + ".}",
        r"\label{tab:table2}",
        r"\begin{tabular}{rrl" + "r" * len(COLUMNS) + "}",
        r"\hline",
        " & ".join([r"$v_c/v_B$", r"$\Omega_z/\Omega$", ""] + [c[2] for c in COLUMNS]) + r" \\",
        r"\hline",
    ]
    for k, row in enumerate(rows):
        if k:
            out.append(r"\hline")
        cells = [fmt_grid(row["vc_over_vB"]), fmt_grid(row["omegaz_over_omega"]), "reproduced"]
        cells += [tex_pm(row[q], row[f"{q}_err"]) for q in QUANTITIES]
        out.append(" & ".join(cells) + r" \\")
        if not row["has_published"]:
            continue
        cells = ["", "", "published"]
        for q in QUANTITIES:
            text = row[f"{q}_published_text"] or fmt_value(row[f"{q}_published"])
            cells.append(f"${text}$" if text else TEX_MISSING)
        out.append(" & ".join(cells) + r" \\")
        cells = ["", "", "deviation"]
        cells += [
            _dev_text(row[f"{q}_deviation_sigma"], row[f"{q}_deviation_percent"], tex=True)
            for q in QUANTITIES
        ]
        out.append(" & ".join(cells) + r" \\")
    out += [r"\hline", r"\end{tabular}", r"\end{table*}"]
    _atomic_write(path, "\n".join(out) + "\n")


# --------------------------------------------------------------------------- main
def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--published", required=True, help="published Table II (CSV)")
    parser.add_argument(
        "--tau",
        type=float,
        default=None,
        help="tau of the table (default: the single tau common to the bulk/heat datasets)",
    )
    add_zeta_variant_option(parser)
    parser.add_argument("--out-csv", required=True)
    parser.add_argument("--out-md", required=True)
    parser.add_argument("--out-tex", required=True)
    args = parser.parse_args(argv)

    index = index_inputs(args.inputs)
    check_complete(index)
    tau = table_tau(index, args.tau)
    datasets = list({id(ds): ds for _path, ds in index.values()}.values())
    prov = Provenance(args, datasets)
    info = table_info(tau, args.zeta_variant)
    rows = reproduced_rows(index, tau, args.zeta_variant, read_published(args.published))

    write_csv(args.out_csv, rows, prov, info)
    write_md(args.out_md, rows, prov, info)
    write_tex(args.out_tex, rows, prov, info)
    compared = sum(1 for r in rows for q in QUANTITIES if _finite(r[f"{q}_deviation_percent"]))
    print(f"table2: tau = {tau:g}, {len(rows)} rows, {compared} values compared with the paper")
    return 0


if __name__ == "__main__":
    try:
        raise SystemExit(main())
    except InputError as exc:
        print(f"table2: error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
