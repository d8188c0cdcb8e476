"""Shared helpers of the paper-product scripts: arguments, provenance, data, plotting.

The scripts are called by the workflow as ``python workflow/scripts/<product>.py
--config CONFIG --label LABEL (--paper-quality|--not-paper-quality) --out FILE ...
STEADY.nc ...`` and can be run by hand the same way.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ringsim import __version__ as RINGSIM_VERSION
from ringsim.provenance import git_commit

#: colours and markers per Omega_z/Omega (fixed, so every figure uses the same)
OMEGAZ_STYLE = {
    1.0: {"color": "#1f77b4", "marker": "o"},
    2.0: {"color": "#2ca02c", "marker": "s"},
    3.6: {"color": "#d62728", "marker": "^"},
}
_EXTRA_COLOURS = ["#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"]
_EXTRA_MARKERS = ["D", "v", "P", "X", "<", ">"]

#: line styles of the pressure/viscosity components, as in the paper's figures
COMPONENT_STYLE = {
    "total": {"linestyle": "-", "label": "total"},
    "local": {"linestyle": ":", "label": "local"},
    "nonlocal": {"linestyle": "--", "label": "nonlocal"},
}


def component_handles(components: Sequence[str], suffix: str = "", markers: bool = False) -> list:
    """Legend handles for the total/local/nonlocal line styles (grey, optionally with the
    open/filled circle markers of the coefficient figures; label + ``suffix``)."""
    from matplotlib.lines import Line2D

    extra = {}
    handles = []
    for c in components:
        if markers:
            extra = {"marker": "o", "ms": 4, "mfc": "white" if c == "local" else "0.2"}
        style = COMPONENT_STYLE[c]
        handles.append(
            Line2D(
                [],
                [],
                color="0.2",
                linestyle=style["linestyle"],
                label=style["label"] + suffix,
                **extra,
            )
        )
    return handles


def omegaz_style(omegaz: float, index: int = 0) -> dict:
    for key, style in OMEGAZ_STYLE.items():
        if abs(float(omegaz) - key) < 1e-6:
            return dict(style)
    return {
        "color": _EXTRA_COLOURS[index % len(_EXTRA_COLOURS)],
        "marker": _EXTRA_MARKERS[index % len(_EXTRA_MARKERS)],
    }


def fmt_grid(value: float) -> str:
    """Grid value with at least one decimal: 1 -> '1.0', 0.25 -> '0.25'."""
    s = f"{float(value):g}"
    return s if ("." in s or "e" in s) else s + ".0"


def omegaz_label(omegaz: float) -> str:
    return rf"$\Omega_z/\Omega = {fmt_grid(omegaz)}$"


# --------------------------------------------------------------------------- arguments
def base_parser(description: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("inputs", nargs="+", help="combined steady-state netCDF datasets")
    parser.add_argument(
        "--config", default="(unknown)", help="config file(s) that made the data (provenance)"
    )
    parser.add_argument("--label", default="", help="run label of the config (provenance)")
    quality = parser.add_mutually_exclusive_group()
    quality.add_argument("--paper-quality", dest="paper_quality", action="store_true")
    quality.add_argument("--not-paper-quality", dest="paper_quality", action="store_false")
    parser.set_defaults(paper_quality=False)
    return parser


def _short(commit: str) -> str:
    """Abbreviated commit, keeping a ``+dirty``/``-dirty`` mark."""
    mark = next((m for m in ("+dirty", "-dirty") if commit.endswith(m)), "")
    return commit[: len(commit) - len(mark)][:12] + mark


def simulation_commits(ds) -> list[str]:
    """Git commit(s) of the simulations behind a dataset: a combined dataset lists them in
    ``input_git_commits``, an analysis of one run names its run in ``source_git_commit``,
    and a single run carries its own ``git_commit``."""
    for key in ("input_git_commits", "source_git_commit", "git_commit"):
        commits = [c for c in str(ds.attrs.get(key, "")).split(",") if c]
        if commits:
            return commits
    return []


class Provenance:
    """Who/what made a product: config, label, quality flag, commits, inputs."""

    def __init__(self, args: argparse.Namespace, datasets: Sequence[xr.Dataset] = ()):
        self.config = args.config
        self.label = args.label
        self.paper_quality = bool(args.paper_quality)
        self.git_commit = git_commit()
        self.version = RINGSIM_VERSION
        self.created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
        self.inputs = [str(p) for p in args.inputs]
        commits = set()
        for ds in datasets:
            commits.update(simulation_commits(ds))
        self.data_commits = sorted(commits)

    @property
    def quality_text(self) -> str:
        if self.paper_quality:
            return "paper-quality configuration"
        return "NOT paper quality (reduced configuration)"

    def lines(self) -> list[str]:
        """Provenance as text lines (for comment headers)."""
        return [
            f"config: {self.config} (label: {self.label or '-'}); {self.quality_text}",
            f"made by ringsim {self.version}, git commit {self.git_commit}, {self.created}",
            f"simulation git commit(s): {', '.join(self.data_commits) or 'unknown'}",
            f"inputs: {', '.join(self.inputs)}",
        ]

    def footer(self) -> str:
        """Two-line provenance footer for figures."""
        data = ",".join(_short(c) for c in self.data_commits) or "unknown"
        return (
            f"config: {self.config}  [{self.label or '-'}]\n"
            f"ringsim {self.version}, git {_short(self.git_commit)} (simulations: {data})"
            f"  |  {self.created}"
        )

    def metadata(self) -> dict:
        return {"config": self.config, "label": self.label, "git_commit": self.git_commit}


# --------------------------------------------------------------------------- data
def load_steady(paths: Sequence[str | os.PathLike]) -> xr.Dataset:
    """Merge combined steady-state datasets (one per Omega_z/Omega) into one."""
    parts = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            parts.append(ds.load())
    if not parts:
        raise ValueError("no input datasets")
    keep_attrs = dict(parts[0].attrs)
    commits = set()
    for ds in parts:
        commits.update(c for c in str(ds.attrs.get("input_git_commits", "")).split(",") if c)
    merged = xr.merge(parts, join="outer", compat="no_conflicts", combine_attrs="drop")
    # variable attributes (units, long_name) from the first file that has the variable
    for name in merged.variables:
        for ds in parts:
            if name in ds.variables and ds[name].attrs:
                merged[name].attrs = dict(ds[name].attrs)
                break
    merged.attrs = keep_attrs
    merged.attrs["input_git_commits"] = ",".join(sorted(commits))
    return merged.sortby(["omegaz", "tau"])


def series(ds: xr.Dataset, name: str, omegaz: float) -> tuple[np.ndarray, np.ndarray]:
    """(value, error) of ``name`` along tau at one omegaz; NaN where missing."""
    if name not in ds:
        n = ds.sizes["tau"]
        return np.full(n, np.nan), np.full(n, np.nan)
    row = ds[name].sel(omegaz=omegaz)
    err_name = f"{name}_err"
    err = ds[err_name].sel(omegaz=omegaz).values if err_name in ds else np.zeros(row.size)
    return np.asarray(row.values, float), np.asarray(err, float)


def ratio_err(a, ea, b, eb):
    """a/b and its error, errors of a and b combined in quadrature (correlation ignored)."""
    a, ea, b, eb = (np.asarray(x, float) for x in (a, ea, b, eb))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = a / b
        er = np.abs(r) * np.sqrt((ea / a) ** 2 + (eb / b) ** 2)
    return r, er


# --------------------------------------------------------------------------- plotting
def setup_matplotlib():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {
            "font.size": 9,
            "axes.labelsize": 9,
            "legend.fontsize": 7.5,
            "xtick.direction": "in",
            "ytick.direction": "in",
            "xtick.top": True,
            "ytick.right": True,
            "axes.grid": False,
            "savefig.dpi": 200,
            "pdf.fonttype": 42,
        }
    )
    return plt


def stamp(fig, prov: Provenance) -> None:
    """Provenance footer (bottom left), headed by a red warning when not paper quality."""
    size = 5.5
    fig.text(
        0.005,
        0.004,
        prov.footer(),
        fontsize=size,
        color="0.35",
        ha="left",
        va="bottom",
        linespacing=1.3,
    )
    if not prov.paper_quality:
        line = size * 1.3 / 72.0 / fig.get_figheight()  # one footer line, figure fraction
        fig.text(
            0.005,
            0.004 + 2.1 * line,
            "NOT PAPER QUALITY (reduced configuration)",
            fontsize=size + 1,
            color="#b00000",
            ha="left",
            va="bottom",
            fontweight="bold",
        )


def save(fig, outputs: Sequence[str], prov: Provenance) -> None:
    for out in outputs:
        out = Path(out)
        out.parent.mkdir(parents=True, exist_ok=True)
        ext = out.suffix.lower()
        if ext == ".pdf":
            meta = {
                "Title": out.stem,
                "Subject": " | ".join(prov.lines()[:3]),
                "Keywords": json.dumps(prov.metadata()),
            }
        elif ext == ".png":
            meta = {"Description": " | ".join(prov.lines()[:3])}
        else:
            meta = None
        tmp = out.with_name(f".{out.stem}.tmp{out.suffix}")
        fig.savefig(tmp, metadata=meta)
        os.replace(tmp, out)


def finish(fig, prov: Provenance, outputs: Sequence[str], rect=(0, 0.05, 1, 1)) -> None:
    """Lay out the figure inside ``rect`` (room for the footer), stamp provenance, save,
    and release it from pyplot (scripts run in one process in the tests)."""
    import matplotlib.pyplot as plt

    fig.tight_layout(rect=rect)
    stamp(fig, prov)
    save(fig, outputs, prov)
    plt.close(fig)


def figure_main(
    doc: str, load, build, argv: list[str] | None = None, rect=(0, 0.05, 1, 1), n_inputs=None
) -> int:
    """The whole ``main`` of a figure script: parse the standard options, ``load(paths)``
    the datasets, ``build(datasets)`` the figure, stamp provenance and save it.

    ``n_inputs`` (optional) is the exact number of input files the figure takes.
    """
    parser = base_parser(doc.splitlines()[0])
    parser.add_argument("--out", action="append", required=True, help="figure file(s)")
    args = parser.parse_args(argv)
    if n_inputs is not None and len(args.inputs) != n_inputs:
        parser.error(f"give exactly {n_inputs} input file(s), got {len(args.inputs)}")
    data = load(args.inputs)
    prov = Provenance(args, data)
    finish(build(data), prov, args.out, rect=rect)
    print(f"wrote {', '.join(args.out)}")
    return 0


def write_csv_table(
    path: str | os.PathLike, title: str, prov: Provenance, columns: Sequence[str], rows
) -> None:
    """A CSV product: ``# title``, the provenance as ``#`` lines, the header, the rows
    (sequences of cell texts); written atomically (a temporary file, then renamed)."""
    import csv
    import io

    buf = io.StringIO()
    buf.write(f"# {title}\n")
    for line in prov.lines():
        buf.write(f"# {line}\n")
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows(rows)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    tmp.write_text(buf.getvalue(), encoding="utf-8")
    os.replace(tmp, out)


def load_datasets(paths: Sequence[str | os.PathLike]) -> list[xr.Dataset]:
    """Each file fully loaded (and closed), in the given order."""
    out = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            out.append(ds.load())
    return out


def log_axis_if_wide(ax, axis: str, values) -> None:
    """Logarithmic axis when the positive values span more than a factor 8.

    Tick labels are plain numbers (0.1, 1, 10); with less than two decades the 2 and 5
    minor ticks are labelled as well.
    """
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    v = np.asarray(values, float)
    v = v[np.isfinite(v) & (v > 0)]
    if not (v.size and v.max() / v.min() > 8):
        return
    target = ax.xaxis if axis == "x" else ax.yaxis
    (ax.set_xscale if axis == "x" else ax.set_yscale)("log")
    plain = FuncFormatter(lambda x, _pos: f"{x:g}")
    target.set_major_formatter(plain)
    if v.max() / v.min() < 100:
        target.set_minor_locator(LogLocator(base=10, subs=(2.0, 5.0)))
        target.set_minor_formatter(plain)
    else:
        target.set_minor_formatter(NullFormatter())
