"""The coefficient table in the layout of Salo, Schmidt & Spahn (2001) Table I.

One reader and one writer for every file of that layout: the packaged published Table I
(``ringsim/data/table1_published.csv``) and the project's own table
(``results/stability/coefficients.csv``, with an ``_err`` column per quantity). ``#``
lines are comments; an empty cell is NaN. The rows of one Ω_z/Ω block become
:class:`Coefficients` (the input of :mod:`ringsim.theory.linear`), with their standard
errors where the file has them.

Units: T, p in (rΩ)²; ν, ζ, κ in r²Ω; w_c in Ω; derivatives dimensionless.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path

import numpy as np

#: relative/absolute tolerance used to match an Ω_z/Ω value against the table column
OMEGAZ_TOL: float = 1e-3

#: columns of the coefficient CSV (Table I layout); ``omegaz_over_omega`` selects the block
TABLE_COLUMNS: tuple[str, ...] = (
    "omegaz_over_omega",
    "tau",
    "wc_over_omega",
    "T",
    "p",
    "pl_over_p",
    "nu",
    "zeta",
    "kappa",
    "Dp_Dtau",
    "beta",
    "Dp_DT",
    "Dnu_DT",
    "E_T",
)


def default_coefficients_path() -> Path:
    """Path of the packaged published Table I (``ringsim/data/table1_published.csv``)."""
    return Path(str(resources.files("ringsim") / "data" / "table1_published.csv"))


# --------------------------------------------------------------------------------------
# coefficients
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Coefficients:
    """Ground-state transport coefficients of one (Ω_z/Ω, τ) state, simulation units.

    Parameters
    ----------
    tau : float
        Dynamical optical depth τ₀ (dimensionless).
    p : float
        Pressure p₀ = (1/3) tr P, local + nonlocal, in (rΩ)² (the value of the table,
        i.e. already multiplied by τ; the momentum equation uses p₀/τ₀).
    T : float
        Kinetic temperature T₀ = (1/3) tr⟨c c⟩, in (rΩ)².
    nu : float
        Kinematic shear viscosity ν₀, in r²Ω.
    zeta : float
        Kinematic bulk viscosity ζ₀, in r²Ω.
    kappa : float
        Kinematic heat conductivity κ₀, in r²Ω.
    Dp_Dtau : float
        ∂ln p/∂ln τ (dimensionless).
    beta : float
        β = ∂ln ν/∂ln τ (dimensionless).
    Dp_DT : float
        ∂ln p/∂ln T (dimensionless).
    Dnu_DT : float
        ∂ln ν/∂ln T (dimensionless).
    E_T : float
        Net-cooling derivative per unit mass,
        (2/(3Ω)) ∂_T(Γ_sim − (9/4)Ω²τν)/τ (dimensionless; docs §5.4).
    """

    tau: float
    p: float
    T: float
    nu: float
    zeta: float
    kappa: float
    Dp_Dtau: float
    beta: float
    Dp_DT: float
    Dnu_DT: float
    E_T: float


_COEFF_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(Coefficients))


#: the grid columns that key a row
KEY_COLUMNS: tuple[str, str] = ("omegaz_over_omega", "tau")


def _is_comment(line: str) -> bool:
    return not line.strip() or line.lstrip().startswith("#")


def read_table(path: str | os.PathLike) -> list[dict]:
    """Every data row of a Table-I-layout CSV, in file order.

    Each row maps a column to its float value (NaN where the cell is empty or not a
    number); ``row["_text"]`` keeps the cells as printed (for the comparison tables).
    ``#`` lines and blank lines are skipped.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    ValueError
        If the file has no ``omegaz_over_omega`` or ``tau`` column, or a row lacks them.
    """
    path = Path(path)
    with path.open(newline="") as fh:
        text = "".join(line for line in fh if not _is_comment(line))
    reader = csv.DictReader(io.StringIO(text))
    header = [h.strip() for h in (reader.fieldnames or [])]
    missing = [c for c in KEY_COLUMNS if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}; found {header}")
    rows: list[dict] = []
    for number, raw in enumerate(reader, start=1):
        cells = {k.strip(): (v or "").strip() for k, v in raw.items() if k is not None}
        row: dict = {"_text": cells}
        for key, cell in cells.items():
            try:
                row[key] = float(cell) if cell else math.nan
            except ValueError:
                row[key] = math.nan
        if not all(math.isfinite(row[c]) for c in KEY_COLUMNS):
            raise ValueError(f"{path}: data row {number} has no numeric omegaz_over_omega/tau")
        rows.append(row)
    return rows


def omegaz_key(value: float) -> float:
    """The dictionary key of a grid value (Ω_z/Ω or τ): rounded to 6 decimals."""
    return round(float(value), 6)


def same_omegaz(a: float, b: float) -> bool:
    """Whether two Ω_z/Ω values name the same block (within :data:`OMEGAZ_TOL`)."""
    return math.isclose(float(a), float(b), rel_tol=OMEGAZ_TOL, abs_tol=OMEGAZ_TOL)


def by_omegaz(rows: list[dict]) -> dict[float, dict[str, np.ndarray]]:
    """Rows grouped per Ω_z/Ω: column -> values sorted by τ (the figures' view)."""
    groups: dict[float, list[dict]] = {}
    for row in rows:
        groups.setdefault(omegaz_key(row["omegaz_over_omega"]), []).append(row)
    out: dict[float, dict[str, np.ndarray]] = {}
    for oz, items in groups.items():
        items.sort(key=lambda r: r["tau"])
        names = [k for k in items[0] if k != "_text"]
        out[oz] = {k: np.array([r.get(k, math.nan) for r in items], float) for k in names}
    return out


def by_point(rows: list[dict]) -> dict[tuple[float, float], dict]:
    """Rows keyed by (Ω_z/Ω, τ), each rounded by :func:`omegaz_key` (the tables' view)."""
    return {(omegaz_key(r["omegaz_over_omega"]), omegaz_key(r["tau"])): r for r in rows}


def block(
    columns: dict[float, dict[str, np.ndarray]] | None, omegaz: float
) -> dict[str, np.ndarray] | None:
    """The columns of one Ω_z/Ω of :func:`by_omegaz` (None when the table has none)."""
    for oz, cols in (columns or {}).items():
        if same_omegaz(oz, omegaz):
            return cols
    return None


def available_omegaz(path: str | Path) -> list[float]:
    """Distinct Ω_z/Ω values present in a coefficient CSV, sorted ascending."""
    values: list[float] = []
    for row in read_table(path):
        w = row["omegaz_over_omega"]
        if not any(same_omegaz(w, v) for v in values):
            values.append(w)
    return sorted(values)


def _block_rows(path: str | Path, omegaz: float) -> list[dict]:
    rows = read_table(path)
    sel = [r for r in rows if same_omegaz(r["omegaz_over_omega"], omegaz)]
    if not sel:
        avail = available_omegaz(path)
        raise ValueError(
            f"omegaz = {omegaz:g} not found in {path}; available Omega_z/Omega values: "
            + (", ".join(f"{v:g}" for v in avail) or "none")
        )
    sel.sort(key=lambda r: r["tau"])
    taus = [r["tau"] for r in sel]
    if len(set(taus)) != len(taus):
        raise ValueError(f"duplicate tau values for omegaz = {omegaz:g} in {path}: {taus}")
    return sel


def load_coefficients(path: str | Path, omegaz: float) -> list[Coefficients]:
    """Load the rows of one Ω_z/Ω block of a Table-I-style CSV.

    Parameters
    ----------
    path : str or Path
        CSV with the Table I columns (``omegaz_over_omega, tau, wc_over_omega, T, p,
        pl_over_p, nu, zeta, kappa, Dp_Dtau, beta, Dp_DT, Dnu_DT, E_T``); lines starting
        with ``#`` are comments.
    omegaz : float
        Ω_z/Ω of the block to load, matched with a relative/absolute tolerance
        :data:`OMEGAZ_TOL`.

    Returns
    -------
    list of Coefficients
        The rows of that block, sorted by increasing τ.

    Raises
    ------
    ValueError
        If no row has this Ω_z/Ω (the message lists the available values), a column is
        missing or not a number, or a τ value is duplicated.
    FileNotFoundError
        If ``path`` does not exist.
    """
    sel = _block_rows(path, omegaz)
    missing = [c for c in _COEFF_FIELDS if c not in sel[0]]
    if missing:
        found = [k for k in sel[0] if k != "_text"]
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}; found {found}")
    for number, row in enumerate(sel, start=1):
        bad = [c for c in _COEFF_FIELDS if not math.isfinite(row[c])]
        if bad:
            raise ValueError(
                f"{path}: bad numeric value in row {number} of omegaz = {omegaz:g} "
                f"(tau = {row['tau']:g}): {', '.join(bad)}"
            )
    return [Coefficients(**{c: row[c] for c in _COEFF_FIELDS}) for row in sel]


def load_errors(path: str | Path, omegaz: float) -> list[Coefficients]:
    """Standard errors of :func:`load_coefficients`'s rows, as :class:`Coefficients`.

    Each field is the file's ``<name>_err`` column; 0 where the file has no such column
    or the cell is empty (the published Table I gives no errors). ``tau`` is the row's τ
    itself (the grid value, not an error).
    """
    out = []
    for row in _block_rows(path, omegaz):
        errs = {c: row.get(f"{c}_err", math.nan) for c in _COEFF_FIELDS if c != "tau"}
        errs = {c: (e if math.isfinite(e) else 0.0) for c, e in errs.items()}
        out.append(Coefficients(tau=row["tau"], **errs))
    return out


def format_cell(value: float) -> str:
    """A number as the coefficient table writes it: 6 significant digits."""
    return f"{value:.6g}"


def write_table(
    path: str | os.PathLike, rows: list[dict], columns: list[str], comments: list[str]
) -> None:
    """Write rows in the Table I layout atomically: ``# comments``, header, data rows.

    Each row maps every name in ``columns`` to a float (written by :func:`format_cell`).
    """
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    with open(tmp, "w") as fh:
        fh.write("".join(f"# {line}\n" if line else "#\n" for line in comments))
        fh.write(",".join(columns) + "\n")
        for row in rows:
            fh.write(",".join(format_cell(row[c]) for c in columns) + "\n")
    os.replace(tmp, out)
