"""The project's own coefficient table, in the layout of the published Table I.

Collects, at every (Omega_z/Omega, tau) of the transport grid, the steady-state columns
(w_c, T, p, p_local/p, nu, and the density derivatives Dp_Dtau, beta from the steady tau
grid) and the transport columns (zeta, kappa, Dp_DT, Dnu_DT, E_T) into one CSV with the
columns of ``src/ringsim/data/table1_published.csv`` (plus an ``_err`` column for each
quantity). This is the input of the hydrodynamic stability analysis
(``ringsim stability --coefficients FILE``, the beta_cr comparison and Fig. 3); a row is
written only where every column is finite (the stability matrix needs all of them).

    python workflow/scripts/coefficients.py --config CFG --label LABEL \\
        (--paper-quality|--not-paper-quality) --zeta-variant smoothed --out coefficients.csv \\
        --bulk bulk_omegaz*.nc --heat heat_omegaz*.nc --tderiv tderiv_omegaz*.nc \\
        steady_omegaz*.nc
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import Provenance, base_parser, load_steady  # noqa: E402

from ringsim.theory import table  # noqa: E402
from ringsim.transport import DEFAULT_ZETA_VARIANT, ZETA_VARIANTS, zeta_variables  # noqa: E402

#: the combined datasets that hold the transport columns (every other column: steady)
TRANSPORT_GROUP = {
    "zeta": "bulk",
    "kappa": "heat",
    "Dp_DT": "tderiv",
    "Dnu_DT": "tderiv",
    "E_T": "tderiv",
}
#: (CSV column, dataset group, variable) in the order of the published Table I
COLUMNS = [(c, TRANSPORT_GROUP.get(c, "steady"), c) for c in table.TABLE_COLUMNS[2:]]


def _value(ds, name: str, omegaz: float, tau: float) -> tuple[float, float]:
    """(value, error) of ``name`` at the grid point, NaN when absent."""
    if ds is None or name not in ds:
        return math.nan, math.nan
    try:
        v = float(ds[name].sel(omegaz=omegaz, tau=tau, method="nearest"))
        point = ds[name].sel(omegaz=omegaz, tau=tau, method="nearest")
        if abs(float(point.omegaz) - omegaz) > 1e-6 or abs(float(point.tau) - tau) > 1e-6:
            return math.nan, math.nan
    except KeyError:
        return math.nan, math.nan
    err_name = f"{name}_err"
    e = float(ds[err_name].sel(omegaz=omegaz, tau=tau, method="nearest")) if err_name in ds else 0.0
    return v, e


def coefficient_rows(groups: dict, zeta_variant: str) -> list[dict[str, float]]:
    """Rows (dicts with the CSV columns) at every transport grid point with all values."""
    grid = groups["bulk"]
    rows = []
    for omegaz in grid.omegaz.values:
        for tau in grid.tau.values:
            row: dict[str, float] = {"omegaz_over_omega": float(omegaz), "tau": float(tau)}
            for column, group, name in COLUMNS:
                if column == "zeta":
                    name = zeta_variables(groups["bulk"], zeta_variant)["total"]
                v, e = _value(groups[group], name, float(omegaz), float(tau))
                row[column], row[f"{column}_err"] = v, e
            # Dp_Dtau at constant T (the model's partial derivative; the published column
            # is of this kind): the steady-state (total) derivative minus Dp_DT dlnT/dlnt
            row["Dp_Dtau_total"], row["Dp_Dtau_total_err"] = row["Dp_Dtau"], row["Dp_Dtau_err"]
            if "DT_Dtau" in groups["steady"]:  # (absent: the steady data are already partial)
                d_t, d_t_err = _value(groups["steady"], "DT_Dtau", float(omegaz), float(tau))
                row["Dp_Dtau"] = row["Dp_Dtau_total"] - row["Dp_DT"] * d_t
                row["Dp_Dtau_err"] = math.sqrt(
                    row["Dp_Dtau_total_err"] ** 2
                    + (d_t * row["Dp_DT_err"]) ** 2
                    + (row["Dp_DT"] * d_t_err) ** 2
                )
            if all(math.isfinite(row[c]) for c, _, _ in COLUMNS):
                rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = base_parser(__doc__.splitlines()[0])
    parser.add_argument("--bulk", nargs="+", required=True, help="combined bulk datasets")
    parser.add_argument("--heat", nargs="+", required=True, help="combined heat datasets")
    parser.add_argument("--tderiv", nargs="+", required=True, help="combined tderiv datasets")
    parser.add_argument(
        "--zeta-variant",
        choices=sorted(ZETA_VARIANTS),
        default=DEFAULT_ZETA_VARIANT,
        help="bulk-viscosity fit of the zeta column (default: %(default)s)",
    )
    parser.add_argument("--out", required=True, help="output CSV")
    args = parser.parse_args(argv)
    groups = {
        "steady": load_steady(args.inputs),
        "bulk": load_steady(args.bulk),
        "heat": load_steady(args.heat),
        "tderiv": load_steady(args.tderiv),
    }
    prov = Provenance(args, list(groups.values()))
    rows = coefficient_rows(groups, args.zeta_variant)
    comments = [
        "ringsim coefficient table in the layout of Salo, Schmidt & Spahn (2001) Table I",
        "(input of ringsim stability --coefficients FILE); units: T, p in (r Omega)^2;",
        "nu, zeta, kappa in r^2 Omega; w_c in Omega; derivatives dimensionless; E_T per",
        "unit mass. Every quantity has an _err column (standard error).",
        "Dp_Dtau is at constant T (steady-state derivative - Dp_DT dlnT/dlntau, the kind",
        "of the published column; Dp_Dtau_total is the uncorrected one); beta is the",
        "derivative along the steady states, as in the paper.",
        f"zeta: the {args.zeta_variant} fit of ringsim bulk",
        *prov.lines(),
    ]
    columns = ["omegaz_over_omega", "tau"]
    for column, _, _ in COLUMNS:
        columns += [column, f"{column}_err"]
    columns += ["Dp_Dtau_total", "Dp_Dtau_total_err"]
    out = Path(args.out)
    table.write_table(out, rows, columns, comments)
    points = sorted({(r["omegaz_over_omega"], r["tau"]) for r in rows})
    print(f"wrote {out}: {len(rows)} rows {points}")
    if not rows:
        print("warning: no grid point has every coefficient (need >= 3 tau for beta)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
