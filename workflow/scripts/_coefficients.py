"""Private helpers of the transport-coefficient figures (Figs. 13-17 of SSS01).

- command line: the extra dataset options (``--bulk``, ``--heat``, ``--tderiv``,
  ``--published``, ``--zeta-variant``) and :func:`parse_args`, which hands the steady
  datasets that a greedy ``--bulk/--heat/--tderiv FILE ...`` list swallowed back to the
  positional inputs (the workflow writes ``--heat H1.nc H2.nc STEADY1.nc STEADY2.nc``);
- data: :func:`load_bulk_heat` parses a figure's command line and loads its steady,
  bulk and heat datasets with their provenance (Figs. 13, 14, 17), :func:`gather` puts
  the steady, bulk, heat and tderiv variables on one (omegaz, tau) grid,
  :func:`read_published` reads the published Table I, :func:`log_derivative` the
  logarithmic tau derivative of one component;
- plotting: error bars that skip missing points, the published-point style, notes

(the dense-gas kinetic theories of Fig. 17 are :mod:`ringsim.theory.kinetic`).
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
import xarray as xr

from ringsim.theory import table
from ringsim.transport import DEFAULT_ZETA_VARIANT, ZETA_VARIANTS

TAU_LABEL = r"optical depth $\tau$"
WC_LABEL = r"impact frequency $w_c/\Omega$"
PUBLISHED_LABEL = "SSS01 Table I"
#: legend name of the published values in the steady-state figures (Figs. 6, 11, 12)
PUBLISHED_AUTHORS = "Salo et al. (2001)"
PUBLISHED_COLOR = "0.3"

#: variable that identifies each kind of combined dataset
KEY_VARIABLE = {"bulk": "zeta", "heat": "kappa", "tderiv": "Dp_DT"}
#: variables every combined steady-state dataset has
STEADY_SIGNATURE = ("nu", "wc_over_omega")

ZETA_VARIANT_TEXT = {
    "smoothed": r"$\zeta$: smoothed fit (compression low-passed to the box's fundamental mode)",
    "plain": r"$\zeta$: plain fit (zone-by-zone compression)",
}


# --------------------------------------------------------------------------- arguments
def add_dataset_options(
    parser: argparse.ArgumentParser,
    *,
    bulk: bool = False,
    heat: bool = False,
    tderiv: bool = False,
    published: str | None = None,
) -> argparse.ArgumentParser:
    """Add ``--out`` and the requested dataset options to a ``base_parser``.

    ``published="required"`` makes ``--published TABLE1.csv`` required; ``"optional"``
    defaults it to the package's copy of the published Table I.
    """
    parser.add_argument("--out", action="append", required=True, help="output file(s)")
    if bulk:
        parser.add_argument(
            "--bulk", nargs="+", required=True, help="combined bulk-viscosity datasets"
        )
        parser.add_argument(
            "--zeta-variant",
            choices=sorted(ZETA_VARIANTS),
            default=DEFAULT_ZETA_VARIANT,
            help="bulk-viscosity fit plotted: 'smoothed' (the estimate: compression "
            "low-passed to the box's fundamental mode; zone noise dilutes the plain fit in "
            "small boxes) or 'plain' (default: %(default)s)",
        )
    if heat:
        parser.add_argument(
            "--heat", nargs="+", required=True, help="combined heat-conductivity datasets"
        )
    if tderiv:
        parser.add_argument(
            "--tderiv", nargs="+", required=True, help="combined temperature-derivative datasets"
        )
    if published == "required":
        parser.add_argument("--published", required=True, help="published Table I (CSV)")
    elif published == "optional":
        parser.add_argument(
            "--published",
            default=None,
            help="published Table I (CSV); default: the copy in the ringsim package",
        )
    return parser


def published_path(path: str | None) -> str:
    """The given published-table path, or the ringsim package's copy."""
    if path:
        return path
    from importlib.resources import files

    return str(files("ringsim") / "data" / "table1_published.csv")


def _variables(path: str) -> set[str] | None:
    """Names of the variables of a netCDF file, None when it cannot be read."""
    if not os.path.isfile(path):
        return None
    try:
        with xr.open_dataset(path) as ds:
            return set(ds.variables)
    except Exception:  # not a dataset: leave the argument where it is
        return None


def split_greedy(argv: Sequence[str], kinds: Sequence[str]) -> list[str]:
    """Move steady datasets that follow ``--bulk/--heat/--tderiv FILE ...`` to the end.

    argparse lets an option with ``nargs="+"`` take every following non-option word, so
    the positional steady datasets written after the last such list would be taken as
    bulk/heat/tderiv files. A file in such a list that lacks the list's key variable
    (``zeta``, ``kappa``, ``Dp_DT``) but has the steady variables (``nu``,
    ``wc_over_omega``) is moved behind ``--``, i.e. back to the positional inputs.
    """
    options = {f"--{k}": KEY_VARIABLE[k] for k in kinds}
    kept: list[str] = []
    moved: list[str] = []
    current = None
    for i, word in enumerate(argv):
        if word == "--":
            kept.extend(argv[i:])
            break
        if word.startswith("-"):
            current = options.get(word)
            kept.append(word)
            continue
        if current is not None:
            names = _variables(word)
            if (
                names is not None
                and current not in names
                and all(v in names for v in STEADY_SIGNATURE)
            ):
                moved.append(word)
                continue
        kept.append(word)
    if moved:
        if "--" in kept:
            kept.extend(moved)
        else:
            kept += ["--", *moved]
    return kept


def parse_args(
    parser: argparse.ArgumentParser, argv: Sequence[str] | None, kinds: Sequence[str] = ()
) -> argparse.Namespace:
    """Parse the command line, returning swallowed steady datasets to the inputs."""
    import sys

    argv = list(sys.argv[1:] if argv is None else argv)
    return parser.parse_args(split_greedy(argv, kinds))


def add_inputs_to_provenance(prov, *path_lists) -> None:
    """List the bulk/heat/tderiv/published files among the provenance's inputs too."""
    for paths in path_lists:
        if not paths:
            continue
        for p in [paths] if isinstance(paths, str) else paths:
            if str(p) not in prov.inputs:
                prov.inputs.append(str(p))


def steady_figure_main(description: str, name: str, build, argv=None) -> int:
    """``main`` of a figure of the combined steady datasets beside the published Table I.

    ``build(ds, published)`` returns the figure, or ``(figure, top)`` when it needs the
    layout below a top legend at figure height ``top``.
    """
    from _common import Provenance, base_parser, finish, load_steady, save, stamp

    parser = base_parser(description)
    add_dataset_options(parser, published="optional")
    args = parser.parse_args(argv)
    ds = load_steady(args.inputs)
    prov = Provenance(args, [ds])
    published = published_path(args.published)
    add_inputs_to_provenance(prov, published)
    made = build(ds, read_published(published))
    if isinstance(made, tuple):
        fig, top = made
        finish(fig, prov, args.out, rect=(0, 0.055, 1, top))
    else:
        stamp(made, prov)
        save(made, args.out, prov)
    print(f"{name}: {', '.join(args.out)}")
    return 0


# --------------------------------------------------------------------------- data
class CoefficientInputs(NamedTuple):
    """What :func:`load_bulk_heat` returns."""

    #: the parsed command line
    args: argparse.Namespace
    #: the steady, bulk and heat variables on one (omegaz, tau) grid (:func:`gather`)
    ds: xr.Dataset
    #: the provenance of the figure (every input file listed)
    prov: Any
    #: the published Table I per Omega_z/Omega (:func:`read_published`)
    published: dict


def load_bulk_heat(
    parser: argparse.ArgumentParser,
    argv: Sequence[str] | None,
    steady: Sequence[str],
    parts: bool = False,
) -> CoefficientInputs:
    """Parse the command line of a figure of the steady, bulk and heat datasets (its
    parser has :func:`add_dataset_options` with ``bulk`` and ``heat``) and load them.

    ``steady`` names the variables taken from the steady datasets; the bulk datasets give
    ``zeta`` (the ``--zeta-variant`` fit, :func:`zeta_names`), the heat datasets
    ``kappa``, and with ``parts`` also ``zeta_local``, ``zeta_nonlocal``,
    ``kappa_local``, ``kappa_nonlocal``.
    """
    from _common import Provenance, load_steady

    args = parse_args(parser, argv, ("bulk", "heat"))
    steady_ds, bulk, heat = (
        load_steady(args.inputs),
        load_steady(args.bulk),
        load_steady(args.heat),
    )
    prov = Provenance(args, [steady_ds, bulk, heat])
    add_inputs_to_provenance(prov, args.bulk, args.heat, args.published)
    zn = zeta_names(args.zeta_variant, bulk)
    components = ("total", "local", "nonlocal") if parts else ("total",)
    suffix = {"total": "", "local": "_local", "nonlocal": "_nonlocal"}
    ds = gather(
        [
            (steady_ds, list(steady)),
            (bulk, {f"zeta{suffix[c]}": zn[c] for c in components}),
            (heat, [f"kappa{suffix[c]}" for c in components]),
        ]
    )
    return CoefficientInputs(args, ds, prov, read_published(published_path(args.published)))


def zeta_names(variant: str, bulk: xr.Dataset) -> dict[str, str]:
    """Dataset variable of the total/local/nonlocal bulk viscosity for the variant
    (:func:`ringsim.transport.zeta_variables`)."""
    from ringsim.transport import zeta_variables

    return zeta_variables(bulk, variant)


def _pick(ds: xr.Dataset | None, names: Sequence[str]) -> xr.Dataset:
    """The (omegaz, tau) variables ``names`` (and their errors) that ``ds`` has."""
    if ds is None:
        return xr.Dataset()
    keep = []
    for name in names:
        for n in (name, f"{name}_err"):
            if n in ds and ds[n].dims == ("omegaz", "tau"):
                keep.append(n)
    out = ds[keep]
    # exact grid values (the coordinates of the different experiments come from the
    # same config, but guard against float noise in the combination)
    return out.assign_coords(
        omegaz=np.round(out.omegaz.values.astype(float), 9),
        tau=np.round(out.tau.values.astype(float), 9),
    )


def gather(parts: Sequence[tuple[xr.Dataset | None, Sequence[str]]]) -> xr.Dataset:
    """Variables from several datasets on one (omegaz, tau) grid (outer join, NaN-filled).

    ``parts`` is a list of (dataset, variable names); only the named variables and their
    ``_err`` are taken, so bookkeeping variables of the experiments (``n``, ``orbits``,
    ...) cannot clash. Renamed variables are taken as ``(dataset, {new: old})``.
    """
    picked = []
    for ds, names in parts:
        if ds is None:
            continue
        if isinstance(names, dict):
            sub = _pick(ds, list(names.values()))
            rename = {}
            for new, old in names.items():
                for a, b in ((old, new), (f"{old}_err", f"{new}_err")):
                    if a in sub:
                        rename[a] = b
            sub = sub.rename(rename)
        else:
            sub = _pick(ds, names)
        picked.append(sub)
    merged = xr.merge(picked, join="outer", compat="no_conflicts", combine_attrs="drop")
    return merged.sortby(["omegaz", "tau"])


def read_published(path: str | os.PathLike) -> dict[float, dict[str, np.ndarray]]:
    """Published Table I per Omega_z/Omega: column -> values sorted by tau (NaN if empty).

    The one reader of the Table I layout, :mod:`ringsim.theory.table`.
    """
    return table.by_omegaz(table.read_table(path))


def published_for(published: dict | None, omegaz: float) -> dict[str, np.ndarray] | None:
    """Published columns at one Omega_z/Omega (None when the table has none)."""
    return table.block(published, omegaz)


def log_derivative(
    tau: np.ndarray, y: np.ndarray, err: np.ndarray, min_points: int = 3
) -> tuple[np.ndarray, np.ndarray]:
    """d ln y / d ln tau along the tau grid, with its propagated error.

    :func:`ringsim.fitting.log_derivative` (the same local quadratic in (ln tau, ln y)
    through each point and its neighbours as the datasets' ``beta`` and ``Dp_Dtau``) on
    the points where y is finite and positive; the others, and every point when fewer
    than ``min_points`` remain, are NaN.
    """
    from ringsim.fitting import log_derivative as _log_derivative

    tau, y, err = (np.asarray(a, float) for a in (tau, y, err))
    err = np.where(np.isfinite(err), err, 0.0)
    out, out_err = np.full(tau.size, np.nan), np.full(tau.size, np.nan)
    ok = np.isfinite(tau) & (tau > 0) & np.isfinite(y) & (y > 0)
    if ok.sum() < max(min_points, 2):
        return out, out_err
    out[ok], out_err[ok] = _log_derivative(tau[ok], y[ok], err[ok])
    return out, out_err


# --------------------------------------------------------------------------- plotting
def _plottable(x, y, log_x: bool, log_y: bool):
    """(x, y, mask) with the mask of the finite points (positive ones on log axes)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if log_y:
        ok &= y > 0
    if log_x:
        ok &= x > 0
    return x, y, ok


def draw(ax, x, y, yerr=None, xerr=None, *, log_y=False, log_x=False, **kw) -> np.ndarray:
    """Error-bar plot of the finite points (positive ones on log axes); returns y shown."""
    x, y, ok = _plottable(x, y, log_x, log_y)
    if not ok.any():
        return np.array([])

    def sub(e):
        if e is None:
            return None
        e = np.asarray(e, float)[ok]
        return np.where(np.isfinite(e), e, 0.0)

    kw.setdefault("ms", 4)
    kw.setdefault("lw", 1.2)
    kw.setdefault("capsize", 1.5)
    kw.setdefault("elinewidth", 0.8)
    ax.errorbar(x[ok], y[ok], yerr=sub(yerr), xerr=sub(xerr), **kw)
    return y[ok]


def draw_published(ax, x, y, marker: str, *, log_y=False, log_x=False, label=None) -> np.ndarray:
    """Published values: open grey symbols, no line."""
    x, y, ok = _plottable(x, y, log_x, log_y)
    if not ok.any():
        return np.array([])
    ax.plot(
        x[ok],
        y[ok],
        linestyle="none",
        marker=marker,
        ms=6.5,
        mfc="none",
        mec=PUBLISHED_COLOR,
        mew=1.0,
        zorder=5,
        label=label,
    )
    return y[ok]


def published_handle(marker: str = "o", label: str = PUBLISHED_LABEL):
    from matplotlib.lines import Line2D

    return Line2D(
        [],
        [],
        linestyle="none",
        marker=marker,
        ms=6.5,
        mfc="none",
        mec=PUBLISHED_COLOR,
        label=label,
    )


def note(ax, text: str, loc: str = "center", **kw) -> None:
    """A boxed grey note in axes coordinates (e.g. why a panel has no simulation data)."""
    pos = {
        "center": (0.5, 0.5, "center", "center"),
        "upper": (0.5, 0.94, "center", "top"),
        "lower": (0.5, 0.06, "center", "bottom"),
        "lower right": (0.97, 0.05, "right", "bottom"),
        "upper right": (0.97, 0.95, "right", "top"),
        "upper left": (0.03, 0.95, "left", "top"),
    }[loc]
    kw.setdefault("fontsize", 7.5)
    ax.text(
        pos[0],
        pos[1],
        text,
        transform=ax.transAxes,
        ha=pos[2],
        va=pos[3],
        color="0.25",
        bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "0.6", "lw": 0.6},
        zorder=10,
        **kw,
    )


def omegaz_legend_handles(
    omegaz, published_omegaz, extra=(), published_label: str = PUBLISHED_LABEL
) -> tuple[list, int]:
    """Legend handles, one column per Omega_z: simulation above, published below.

    ``extra`` handles get a column each; the published entries read
    ``"{published_label}, Omega_z/Omega = ..."``. Returns (handles in column-major
    order, ncol).
    """
    from _common import omegaz_label, omegaz_style
    from matplotlib.lines import Line2D

    blank = Line2D([], [], linestyle="none", label=" ")
    any_pub = any(oz in published_omegaz for oz in omegaz)
    handles = []
    for k, oz in enumerate(omegaz):
        st = omegaz_style(oz, k)
        handles.append(
            Line2D(
                [],
                [],
                color=st["color"],
                marker=st["marker"],
                ms=4,
                label=f"simulation, {omegaz_label(oz)}",
            )
        )
        if any_pub:
            handles.append(
                published_handle(st["marker"], f"{published_label}, {omegaz_label(oz)}")
                if oz in published_omegaz
                else blank
            )
    for h in extra:
        handles += [h, blank] if any_pub else [h]
    return handles, len(omegaz) + len(extra)


def top_legend(fig, handles, y: float = 0.955, ncol: int = 3) -> float:
    """Figure legend centred under the suptitle; returns the free top for tight_layout."""
    if not handles:
        return y
    ncol = max(1, min(ncol, len(handles)))
    fig.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, y),
        ncol=ncol,
        frameon=False,
        fontsize=7.5,
        columnspacing=1.8,
    )
    rows = -(-len(handles) // ncol)
    return y - (rows * 0.15 + 0.02) / fig.get_figheight()


def finish_below_legend(fig, prov, outputs, handles, ncol: int, y: float = 0.955) -> None:
    """Top legend under the title, the layout below it, provenance footer, save."""
    from _common import finish

    finish(fig, prov, outputs, rect=(0, 0.055, 1, top_legend(fig, handles, y=y, ncol=ncol)))


def concat(chunks) -> np.ndarray:
    chunks = [np.asarray(c, float).ravel() for c in chunks if np.size(c)]
    return np.concatenate(chunks) if chunks else np.array([])


def would_be_log(values) -> bool:
    """Whether ``_common.log_axis_if_wide`` would make an axis with these values log."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v) & (v > 0)]
    return bool(v.size and v.max() / v.min() > 8)
