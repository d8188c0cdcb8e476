"""Combine, Table I and figure scripts on synthetic datasets with known values."""

from __future__ import annotations

import argparse
import csv
import importlib.util
import io
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from ringsim import combine, provenance
from ringsim.cli import combine as cli_combine
from ringsim.theory import linear

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = REPO / "workflow" / "scripts"
PUBLISHED = REPO / "src" / "ringsim" / "data" / "table1_published.csv"

UNITS = {
    "T": "(r Omega)^2",
    "p": "(r Omega)^2",
    "p_local": "(r Omega)^2",
    "p_nonlocal": "(r Omega)^2",
    "pl_over_p": "1",
    "nu": "r^2 Omega",
    "nu_local": "r^2 Omega",
    "nu_nonlocal": "r^2 Omega",
    "wc_over_omega": "Omega",
    "gamma_sim": "r^2 Omega^3",
    "energy_balance": "1",
    "c1": "r Omega",
    "c2": "r Omega",
    "c3": "r Omega",
    "delta": "rad",
}


def default_values(oz: float, tau: float) -> dict[str, float]:
    T = 3.0 / (1 + tau)
    nu_l, nu_nl = 0.6 * tau / (1 + tau**2), 0.8 * tau**2 * oz / 3
    nu = nu_l + nu_nl
    pl, pnl = tau * T, 1.5 * tau**2 * oz
    return {
        "T": T,
        "p": pl + pnl,
        "p_local": pl,
        "p_nonlocal": pnl,
        "pl_over_p": pl / (pl + pnl),
        "nu": nu,
        "nu_local": nu_l,
        "nu_nonlocal": nu_nl,
        "wc_over_omega": 3 * tau * oz**0.8,
        "gamma_sim": 2.25 * tau * nu,
        "energy_balance": 1.0,
        "c1": math.sqrt(1.6 * T),
        "c2": math.sqrt(0.8 * T),
        "c3": math.sqrt(0.6 * T),
        "delta": 0.3 - 0.02 * tau,
    }


def make_measured(
    oz: float,
    tau: float,
    seed: int,
    values: dict | None = None,
    errors: dict | None = None,
    n: int = 300,
    orbits: int = 8,
    overlap_count: int = 0,
    max_overlap_depth: float = 0.0,
) -> xr.Dataset:
    """A dataset shaped like the output of ``ringsim measure``."""
    vals = default_values(oz, tau)
    vals.update(values or {})
    ds = xr.Dataset()
    for name, v in vals.items():
        ds[name] = ((), float(v), {"units": UNITS[name], "long_name": f"synthetic {name}"})
        e = (errors or {}).get(name, 0.01 * abs(v))
        ds[f"{name}_err"] = (
            (),
            float(e),
            {"units": UNITS[name], "long_name": f"standard error of {name}"},
        )
    scalars = {
        "tau": (tau, "1"),
        "omegaz": (oz, "1"),
        "vc_ratio": (1.0, "1"),
        "n": (n, "1"),
        "seed": (seed, "1"),
        "overlap_count": (overlap_count, "1"),
        "max_overlap_depth": (max_overlap_depth, "r"),
        "wall_time_s": (1.5, "s"),
        "n_impacts": (1000.0 * seed, "1"),
    }
    for name, (v, u) in scalars.items():
        ds[name] = ((), v, {"units": u, "long_name": name})
    rng = np.random.default_rng(seed)
    ds["T_series"] = (
        ("orbit",),
        vals["T"] * (1 + 0.01 * rng.standard_normal(orbits)),
        {"units": "(r Omega)^2", "long_name": "kinetic temperature per orbit"},
    )
    ds = ds.assign_coords(orbit=np.arange(1, orbits + 1))
    ds["orbit"].attrs = {"units": "orbit", "long_name": "end of the orbit averaged"}
    ds.attrs = {
        "ringsim_version": "0.1.0",
        "git_commit": "feedc0de" * 5,
        "config": json.dumps({"omegaz": oz, "tau": tau, "seed": seed}),
        "seed": seed,
        "created": "2001-01-01T00:00:00+00:00",
        "law": "bridges",
    }
    return ds


def write(ds: xr.Dataset, path: Path) -> str:
    ds.to_netcdf(path)
    return str(path)


def load_script(name: str):
    spec = importlib.util.spec_from_file_location(f"_ringsim_script_{name}", SCRIPTS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# --------------------------------------------------------------------------- combine
def test_seed_scatter_dominates(tmp_path):
    paths = [
        write(
            make_measured(3.6, 1.0, s, values={"T": v}, errors={"T": 0.01}), tmp_path / f"s{s}.nc"
        )
        for s, v in zip((1, 2, 3), (1.0, 1.1, 1.2), strict=True)
    ]
    ds = combine.combine_runs(paths)
    T = float(ds["T"].sel(omegaz=3.6, tau=1.0))
    err = float(ds["T_err"].sel(omegaz=3.6, tau=1.0))
    assert T == pytest.approx(1.1)
    # scatter std(ddof=1)/sqrt(3) = 0.1/sqrt(3) > propagated sqrt(3e-4)/3
    assert err == pytest.approx(0.1 / math.sqrt(3))
    assert int(ds["n_seeds"].sel(omegaz=3.6, tau=1.0)) == 3


def test_propagated_error_dominates(tmp_path):
    paths = [
        write(
            make_measured(1.0, 0.5, s, values={"nu": 2.0}, errors={"nu": e}), tmp_path / f"s{s}.nc"
        )
        for s, e in zip((1, 2), (0.3, 0.4), strict=True)
    ]
    ds = combine.combine_runs(paths)
    assert float(ds["nu"].squeeze()) == pytest.approx(2.0)
    assert float(ds["nu_err"].squeeze()) == pytest.approx(math.sqrt(0.3**2 + 0.4**2) / 2)


def test_single_seed_keeps_its_error(tmp_path):
    p = write(make_measured(1.0, 0.25, 7, errors={"p": 0.123}), tmp_path / "a.nc")
    ds = combine.combine_runs([p])
    assert float(ds["p_err"].squeeze()) == pytest.approx(0.123)
    assert int(ds["n_seeds"].squeeze()) == 1


def test_grid_dims_missing_points_and_attrs(tmp_path):
    paths = [
        write(make_measured(1.0, 0.25, 1), tmp_path / "a.nc"),
        write(make_measured(3.6, 1.0, 1), tmp_path / "b.nc"),
        write(make_measured(3.6, 1.0, 2), tmp_path / "c.nc"),
    ]
    ds = combine.combine_runs(paths, label="synthetic test")
    assert ds["T"].dims == ("omegaz", "tau")
    assert list(ds.omegaz.values) == [1.0, 3.6]
    assert list(ds.tau.values) == [0.25, 1.0]
    assert math.isnan(float(ds["T"].sel(omegaz=1.0, tau=1.0)))
    assert int(ds["n_seeds"].sel(omegaz=1.0, tau=1.0)) == 0
    for name, var in ds.variables.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    assert ds["T"].attrs["units"] == "(r Omega)^2"
    assert ds["T_series"].dims == ("omegaz", "tau", "seed", "orbit")
    assert json.loads(ds.attrs["inputs"]) == sorted(paths)
    assert ds.attrs["label"] == "synthetic test"
    assert ds.attrs["ringsim_version"]
    assert ds.attrs["git_commit"]
    assert "feedc0de" in ds.attrs["input_git_commits"]
    assert ds.attrs["law"] == "bridges"


def test_raw_variant_and_diagnostics(tmp_path):
    paths = [
        write(
            make_measured(3.6, 1.0, s, overlap_count=s, max_overlap_depth=1e-6 * s),
            tmp_path / f"{s}.nc",
        )
        for s in (1, 2, 3)
    ]
    raw = combine.combine_runs(paths, raw=True)
    assert raw["T"].dims == ("omegaz", "tau", "seed")
    assert list(raw.seed.values) == [1, 2, 3]
    ds = combine.combine_runs(paths)
    assert float(ds["overlap_count"].squeeze()) == 6
    assert float(ds["max_overlap_depth"].squeeze()) == pytest.approx(3e-6)
    assert float(ds["n_impacts"].squeeze()) == 6000.0
    assert float(ds["n"].squeeze()) == 300


def test_duplicate_and_inconsistent_runs_rejected(tmp_path):
    a = write(make_measured(1.0, 1.0, 1), tmp_path / "a.nc")
    b = write(make_measured(1.0, 1.0, 1), tmp_path / "b.nc")
    with pytest.raises(ValueError, match="duplicate run"):
        combine.combine_runs([a, b])
    c = write(make_measured(1.0, 1.0, 2, n=500), tmp_path / "c.nc")
    with pytest.raises(ValueError, match="'n'"):
        combine.combine_runs([a, c])
    with pytest.raises(FileNotFoundError):
        combine.combine_runs([tmp_path / "missing.nc"])


def test_cli_writes_atomically(tmp_path):
    paths = [write(make_measured(3.6, tau, 1), tmp_path / f"{tau}.nc") for tau in (0.25, 1.0)]
    parser = argparse.ArgumentParser()
    cli_combine.register(parser.add_subparsers())
    out, raw = tmp_path / "out" / "steady.nc", tmp_path / "out" / "raw.nc"
    args = parser.parse_args(
        ["combine", "--out", str(out), "--raw-out", str(raw), "--label", "x", *paths]
    )
    assert args.func(args) == 0
    with xr.open_dataset(out) as ds:
        assert ds["T"].shape == (1, 2)
        assert ds.attrs["label"] == "x"
    with xr.open_dataset(raw) as ds:
        assert "seed" in ds["T"].dims
    assert sorted(p.name for p in out.parent.iterdir()) == ["raw.nc", "steady.nc"]


def test_git_commit_string(monkeypatch):
    """The tests run in a checkout: the commit is a real one, never "unknown"."""
    monkeypatch.delenv("RINGSIM_GIT_COMMIT", raising=False)
    commit = provenance.require_known(provenance.git_commit(), "the test checkout")
    assert re.fullmatch(r"[0-9a-f]{40}(\+dirty)?", commit), commit


def test_git_commit_is_the_one_the_process_started_with(monkeypatch):
    """A long run records the commit of the code it loaded: once read, a later change of
    the checkout (here: git failing altogether) does not change it."""
    monkeypatch.delenv("RINGSIM_GIT_COMMIT", raising=False)
    first = provenance.git_commit()

    def no_git(*args, **kwargs):
        raise OSError("git is gone")

    monkeypatch.setattr(provenance.subprocess, "run", no_git)
    assert provenance.git_commit() == first
    monkeypatch.setenv("RINGSIM_GIT_COMMIT", "feedc0de" * 5)  # the override still works
    assert provenance.git_commit() == "feedc0de" * 5


@pytest.mark.parametrize("commit", ["unknown", "", "unknown+dirty"])
def test_an_unknown_commit_is_refused(commit):
    with pytest.raises(ValueError, match="unknown git commit"):
        provenance.require_known(commit)


def assert_known_commit_in(head: list[str], name: str = "") -> None:
    """The provenance lines name the checkout's commit, and it is a known one."""
    commits = re.findall(r"git commit (\S+?),", "\n".join(head))
    assert commits, f"{name}: no 'git commit' in the provenance lines"
    for commit in commits:
        assert commit != provenance.UNKNOWN and "unknown" not in commit, name
        assert commit == provenance.git_commit(), name


def test_the_provenance_check_fails_on_an_unknown_commit():
    with pytest.raises(AssertionError):
        assert_known_commit_in(["# made by ringsim 0.1.0, git commit unknown, 2026-12-15"])
    with pytest.raises(AssertionError):
        assert_known_commit_in(["# no commit here"])


# --------------------------------------------------------------------------- table 1
@pytest.fixture
def steady_files(tmp_path):
    """Combined datasets for Omega_z/Omega = 3.6, 2.0, 1.0 at tau = 0.25, 1.0.

    T at (3.6, 1.0) is published + 0.05 with error 0.025 (2 sigma, +2.89 %);
    nu at (1.0, 0.25) is published - 0.033 with error 0.011 (-3 sigma, -5 %).
    """
    special = {
        (3.6, 1.0): ({"T": 1.73 + 0.05}, {"T": 0.025}),
        (1.0, 0.25): ({"nu": 0.66 - 0.033}, {"nu": 0.011}),
    }
    out = {}
    for oz in (3.6, 2.0, 1.0):
        paths = []
        for tau in (0.25, 1.0):
            vals, errs = special.get((oz, tau), ({}, {}))
            paths.append(write(make_measured(oz, tau, 1, vals, errs), tmp_path / f"m{oz}_{tau}.nc"))
        path = tmp_path / f"steady_omegaz{oz}.nc"
        combine.atomic_to_netcdf(combine.combine_runs(paths), path)
        out[oz] = str(path)
    return out


def _read_csv(path):
    lines = Path(path).read_text().splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    rows = list(csv.DictReader(io.StringIO("\n".join(ln for ln in lines if ln[:1] != "#"))))
    return comments, rows


TABLE1_OUTPUTS = {
    "--out-csv": "table1.csv",
    "--out-md": "table1.md",
    "--out-tex": "table1.tex",
    "--out-comparison-csv": "cmp.csv",
    "--out-comparison-md": "cmp.md",
}


def run_table1_script(
    out,
    steady,
    *options,
    omegaz=("3.6", "2.0", "1.0"),
    tau=("0.25", "1.0"),
    quality="--not-paper-quality",
):
    """Run workflow/scripts/table1.py into ``out``; returns {file name: path}."""
    f = {name: out / name for name in TABLE1_OUTPUTS.values()}
    argv = ["--config", "config/ci.yaml", "--label", "synthetic", quality]
    argv += ["--published", str(PUBLISHED), "--omegaz", *omegaz, "--tau", *tau, *options]
    for option, name in TABLE1_OUTPUTS.items():
        argv += [option, str(f[name])]
    assert load_script("table1").main([*argv, *steady]) == 0
    return f


def test_table1_products(steady_files, tmp_path):
    f = run_table1_script(tmp_path / "figures", list(steady_files.values()))
    # provenance in every format
    commit = provenance.require_known(provenance.git_commit())
    for name, mark in (
        ("table1.csv", "#"),
        ("cmp.csv", "#"),
        ("table1.md", "<!--"),
        ("cmp.md", "<!--"),
        ("table1.tex", "%"),
    ):
        text = f[name].read_text()
        head = [ln for ln in text.splitlines() if ln.startswith(mark)]
        assert any("config/ci.yaml" in ln for ln in head), name
        assert any(commit in ln for ln in head), name
        assert_known_commit_in(head, name)
        assert any("NOT paper quality" in ln for ln in head), name

    comments, rows = _read_csv(f["table1.csv"])
    assert [(r["omegaz_over_omega"], r["tau"]) for r in rows] == [
        ("3.6", "0.25"),
        ("3.6", "1.0"),
        ("2.0", "0.25"),
        ("2.0", "1.0"),
        ("1.0", "0.25"),
        ("1.0", "1.0"),
    ]
    r = rows[1]
    assert float(r["T"]) == pytest.approx(1.78)
    assert float(r["T_err"]) == pytest.approx(0.025)
    for col in ("zeta", "kappa", "Dp_Dtau", "beta", "Dp_DT", "Dnu_DT", "E_T"):
        assert r[col] == "" and r[f"{col}_err"] == ""

    _, cmp_rows = _read_csv(f["cmp.csv"])
    by_key = {(r["omegaz_over_omega"], r["tau"], r["quantity"]): r for r in cmp_rows}
    t = by_key[("3.6", "1.0", "T")]
    assert t["published"] == "1.73"
    assert float(t["deviation_sigma"]) == pytest.approx(2.0, rel=1e-5)
    assert float(t["deviation_percent"]) == pytest.approx(100 * 0.05 / 1.73, rel=1e-5)
    nu = by_key[("1.0", "0.25", "nu")]
    assert float(nu["deviation_sigma"]) == pytest.approx(-3.0, rel=1e-5)
    assert float(nu["deviation_percent"]) == pytest.approx(-5.0, rel=1e-5)
    z = by_key[("3.6", "1.0", "zeta")]
    assert z["published"] == "8.27" and z["reproduced"] == "" and z["deviation_sigma"] == ""
    # Omega_z/Omega = 2.0 is not published: reproduced only
    two = by_key[("2.0", "1.0", "T")]
    assert two["published"] == "" and two["deviation_sigma"] == "" and two["reproduced"]
    assert ("2.0", "1.0", "zeta") not in by_key

    md = f["cmp.md"].read_text()
    for published in ("1.73", "14.8", "10.8", "3.87", "0.160", "8.27"):
        assert f"| {published} |" in md, published
    assert "| +2.0 |" in md and "| -3.0 |" in md
    assert "1.780 ± 0.025" in md
    tex = f["table1.tex"].read_text()
    assert r"$1.780 \pm 0.025$" in tex
    assert r"\begin{tabular}" in tex and r"\end{table*}" in tex
    table_md = f["table1.md"].read_text()
    assert "1.780 ± 0.025" in table_md and "| 3.6 | 1.0 |" in table_md


def test_value_error_formatting():
    table1 = load_script("table1")
    assert table1.fmt_pm(1.7468, 0.0153) == "1.747 ± 0.015"
    assert table1.fmt_pm(55.81, 1.23) == "55.8 ± 1.2"
    assert table1.fmt_pm(123.4, 17.0) == "123 ± 17"
    assert table1.fmt_pm(float("nan"), 0.1) == "–"
    assert table1.fmt_grid(1) == "1.0" and table1.fmt_grid(0.25) == "0.25"


# --------------------------------------------------------------------------- figures
def test_fig06_normalisation(steady_files):
    fig06 = load_script("fig06")
    common = load_script("_common")
    ds = common.load_steady(list(steady_files.values()))
    terms = fig06.energy_terms(ds, 3.6)
    nu = ds["nu"].sel(omegaz=3.6).values
    gamma = ds["gamma_sim"].sel(omegaz=3.6).values
    tau = ds.tau.values
    # change of energy per particle per orbital period: 2 pi (9/4) nu and 2 pi Gamma / tau
    np.testing.assert_allclose(terms["total"][0], 2 * np.pi * 2.25 * nu)
    np.testing.assert_allclose(terms["gamma"][0], 2 * np.pi * gamma / tau)
    np.testing.assert_allclose(terms["gamma"][0], terms["total"][0])  # synthetic balance


#: per steady figure: dataset quantity -> how the figure plots it against tau
PLOTTED_QUANTITIES = {
    "fig06": {"nu": lambda ds: 2 * np.pi * 2.25 * ds["nu"]},
    "fig11": {
        "T": lambda ds: ds["T"],
        "nu": lambda ds: ds["nu"],
        "p/tau": lambda ds: ds["p"] / ds.tau,
    },
    "fig12": {"c1": lambda ds: ds["c1"], "c3": lambda ds: ds["c3"]},
}


def _is_plotted(series, x, y) -> bool:
    """True if one of the plotted (x, y) series is ``x`` against ``y`` (NaN where y is)."""
    return any(
        xs.shape == x.shape
        and np.allclose(xs, x)
        and np.allclose(ys, y, rtol=1e-12, equal_nan=True)
        for xs, ys in series
    )


def _plotted_series(fig) -> list[tuple[np.ndarray, np.ndarray]]:
    """(x, y) of every line drawn in the figure's axes (error-bar lines included)."""
    out = []
    for ax in fig.axes:
        for line in ax.get_lines():
            x = np.asarray(line.get_xdata(), float)
            y = np.asarray(line.get_ydata(), float)
            if x.size and x.size == y.size:
                out.append((x, y))
    return out


@pytest.mark.parametrize("name", ["fig06", "fig11", "fig12"])
def test_figures_written_with_provenance(name, steady_files, tmp_path, monkeypatch):
    """The files carry the provenance, and what is plotted is the dataset's values."""
    from matplotlib.figure import Figure
    from PIL import Image

    saved = []
    original = Figure.savefig

    def capture(self, *args, **kwargs):
        saved.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", capture)
    module = load_script(name)
    pdf, png = tmp_path / f"{name}.pdf", tmp_path / f"{name}.png"
    rc = module.main(
        [
            "--config",
            "config/config.yaml",
            "--label",
            "paper",
            "--paper-quality",
            "--out",
            str(pdf),
            "--out",
            str(png),
            *steady_files.values(),
        ]
    )
    assert rc == 0
    assert pdf.stat().st_size > 5000 and png.stat().st_size > 5000
    assert pdf.read_bytes()[:5] == b"%PDF-"
    with Image.open(png) as im:
        assert "config/config.yaml" in im.text["Description"]
        assert provenance.git_commit() in im.text["Description"]
    assert sorted(p.name for p in tmp_path.glob(f"*{name}*")) == [f"{name}.pdf", f"{name}.png"]
    # the plotted data are the dataset's: each quantity of each Omega_z against tau
    ds = load_script("_common").load_steady(list(steady_files.values()))
    series = _plotted_series(saved[0])
    for quantity, of in PLOTTED_QUANTITIES[name].items():
        for oz in ds.omegaz.values:
            want = np.asarray(of(ds).sel(omegaz=oz).values, float)
            found = _is_plotted(series, ds.tau.values, want)
            assert found, f"{name}: {quantity} at Omega_z/Omega = {oz} is not plotted"


# --------------------------------------------------------------------------- transport
PUBLISHED2 = REPO / "src" / "ringsim" / "data" / "table2_published.csv"
PUB_TAUS = [0.25, 0.5, 1.0, 1.5, 2.0]
STEADY_COLS = ("wc_over_omega", "T", "p", "pl_over_p", "nu", "Dp_Dtau", "beta")
TRANSPORT_COLS = {"bulk": ("zeta",), "heat": ("kappa",), "tderiv": ("Dp_DT", "Dnu_DT", "E_T")}


def published_table1() -> dict[tuple[float, float], dict[str, float]]:
    text = "".join(ln for ln in PUBLISHED.read_text().splitlines(True) if ln[:1] != "#")
    return {
        (float(r["omegaz_over_omega"]), float(r["tau"])): {
            k: float(v) for k, v in r.items() if k not in ("omegaz_over_omega", "tau")
        }
        for r in csv.DictReader(io.StringIO(text))
    }


def combined(oz: float, taus, values: dict, vc: float = 1.0, rel_err: float = 0.01):
    """A combined (omegaz, tau) dataset of one Omega_z: ``values[name]`` = list over tau."""
    ds = xr.Dataset(coords={"omegaz": [oz], "tau": list(taus)})
    for name, vals in values.items():
        v = np.asarray(vals, float)[None, :]
        ds[name] = (("omegaz", "tau"), v, {"units": "1", "long_name": name})
        ds[f"{name}_err"] = (("omegaz", "tau"), rel_err * np.abs(v), {"units": "1"})
    shape = (1, len(taus))
    ds["vc_ratio"] = (("omegaz", "tau"), np.full(shape, vc), {"units": "1"})
    ds["n_seeds"] = (("omegaz", "tau"), np.ones(shape, int), {"units": "1"})
    ds.attrs = {"input_git_commits": "feedc0de" * 5}
    return ds


def assert_md_tables_well_formed(text: str) -> None:
    """Every row of each Markdown table has as many cells as its header."""
    width = None
    for line in text.splitlines():
        if not line.startswith("|"):
            width = None
            continue
        n = line.count("|")
        if width is None:
            width = n
        assert n == width, line


def table1_transport_inputs(tmp_path, change=None):
    """Steady, bulk, heat and tderiv datasets (Omega_z 3.6, 1.0) holding the published
    Table I; ``change[(oz, tau, name)]`` replaces a value. The plain zeta is 0.8 of the
    published one (only zeta_smoothed matches)."""
    pub = published_table1()
    change = change or {}
    files = {"steady": [], "bulk": [], "heat": [], "tderiv": []}
    for oz in (3.6, 1.0):

        def col(name, factor=1.0, oz=oz):
            return [
                change.get((oz, t, name), factor * pub[(oz, t)][name.replace("_smoothed", "")])
                for t in PUB_TAUS
            ]

        parts = {
            "steady": {q: col(q) for q in STEADY_COLS},
            "bulk": {"zeta": col("zeta", 0.8), "zeta_smoothed": col("zeta_smoothed")},
            "heat": {"kappa": col("kappa")},
            "tderiv": {q: col(q) for q in TRANSPORT_COLS["tderiv"]},
        }
        for kind, values in parts.items():
            path = tmp_path / f"{kind}_omegaz{oz}.nc"
            files[kind].append(write(combined(oz, PUB_TAUS, values), path))
    return files


def run_table1(tmp_path, files, *extra):
    """Table I with the transport columns of ``files`` (Omega_z 3.6 and 1.0, published tau);
    outputs t.csv, t.md, t.tex (the table) and c.csv, c.md (the comparison)."""
    opts = ["--bulk", *files["bulk"], "--heat", *files["heat"], "--tderiv", *files["tderiv"]]
    f = run_table1_script(
        tmp_path / "out",
        files["steady"],
        *opts,
        *extra,
        omegaz=("3.6", "1.0"),
        tau=tuple(map(str, PUB_TAUS)),
        quality="--paper-quality",
    )
    short = {"table1.csv": "t.csv", "table1.md": "t.md", "table1.tex": "t.tex"}
    short.update({"cmp.csv": "c.csv", "cmp.md": "c.md"})
    return {short[k]: v for k, v in f.items()}


def test_table1_transport_columns_match_published(tmp_path):
    f = run_table1(tmp_path, table1_transport_inputs(tmp_path))
    _, rows = _read_csv(f["t.csv"])
    assert len(rows) == 10
    r = next(r for r in rows if (r["omegaz_over_omega"], r["tau"]) == ("3.6", "1.0"))
    assert float(r["zeta"]) == pytest.approx(8.27)  # smoothed variant by default
    assert float(r["zeta_err"]) == pytest.approx(0.0827)
    assert float(r["kappa"]) == pytest.approx(16.1)
    assert float(r["E_T"]) == pytest.approx(2.50)
    assert float(r["Dnu_DT"]) == pytest.approx(-0.12)

    comments, cmp_rows = _read_csv(f["c.csv"])
    quantities = {r["quantity"] for r in cmp_rows}
    # every coefficient column of the published table (ringsim.stability's layout)
    assert quantities == set(linear.TABLE_COLUMNS) - {"omegaz_over_omega", "tau"}
    assert len(cmp_rows) == 10 * 12
    for r in cmp_rows:
        assert float(r["deviation"]) == pytest.approx(0.0, abs=1e-9), r
        assert float(r["deviation_percent"]) == pytest.approx(0.0, abs=1e-7), r
        assert float(r["deviation_sigma"]) == pytest.approx(0.0, abs=1e-6), r
        if r["quantity"] == "pl_over_p":
            assert r["criterion"] == "" and r["meets_criterion"] == ""
        else:
            assert r["meets_criterion"] == "yes", r
    assert any("criteria met: 110/110" in ln for ln in comments)
    assert any("zeta: smoothed variant" in ln for ln in comments)
    cmp_md = f["c.md"].read_text()
    assert "**Criteria met: 110/110" in cmp_md and "**no**" not in cmp_md
    assert "NOT paper quality" not in cmp_md
    md = f["t.md"].read_text()
    for text in (md, cmp_md):
        assert_md_tables_well_formed(text)
    assert "Zeta: smoothed variant" in md and "8.270 ± 0.083" in md
    tex = f["t.tex"].read_text()
    assert "smoothed variant" in tex and r"$16.10 \pm 0.16$" in tex


def test_table1_transport_criteria_fail_and_missing(tmp_path):
    change = {
        (3.6, 1.0, "zeta_smoothed"): 8.27 * 1.2,  # +20 %: fails (15 %)
        (1.0, 0.5, "Dp_DT"): 0.82 + 0.2,  # +0.20: fails (0.15 absolute)
        (1.0, 1.0, "Dnu_DT"): 0.17 + 0.1,  # +0.10 (+59 %): meets the absolute criterion
        (3.6, 2.0, "E_T"): 4.50 * 1.2,  # +20 %: meets (25 %)
        (3.6, 0.5, "T"): 2.54 * 1.04,  # +4 %: fails (3 %)
        (3.6, 1.5, "kappa"): float("nan"),  # missing point
    }
    f = run_table1(tmp_path, table1_transport_inputs(tmp_path, change))
    comments, cmp_rows = _read_csv(f["c.csv"])
    by = {(r["omegaz_over_omega"], r["tau"], r["quantity"]): r for r in cmp_rows}
    z = by[("3.6", "1.0", "zeta")]
    assert float(z["deviation_percent"]) == pytest.approx(20.0)
    assert z["meets_criterion"] == "no"
    d = by[("1.0", "0.5", "Dp_DT")]
    assert float(d["deviation"]) == pytest.approx(0.2) and d["meets_criterion"] == "no"
    n = by[("1.0", "1.0", "Dnu_DT")]
    assert float(n["deviation"]) == pytest.approx(0.1) and n["meets_criterion"] == "yes"
    assert float(n["deviation_percent"]) > 50
    assert by[("3.6", "2.0", "E_T")]["meets_criterion"] == "yes"
    assert by[("3.6", "0.5", "T")]["meets_criterion"] == "no"
    k = by[("3.6", "1.5", "kappa")]
    assert k["reproduced"] == "" and k["published"] == "27.7" and k["meets_criterion"] == ""
    assert any("criteria met: 106/109" in ln for ln in comments)
    cmp_md = f["c.md"].read_text()
    assert "| ζ [r²Ω] | ±15 % | 10 | 9 | 1 |" in cmp_md
    assert "| ∂ln ν/∂ln T | ±0.15 (abs.) | 10 | 10 | 0 |" in cmp_md
    assert "| +0.20 |" in cmp_md and "**no**" in cmp_md
    md = f["t.md"].read_text()
    row = next(ln for ln in md.splitlines() if ln.startswith("| 3.6 | 1.5 |"))
    assert " — " in row  # the missing kappa
    assert r"---" in f["t.tex"].read_text()

    # the plain zeta fit (0.8 of the published values) fails everywhere
    f = run_table1(tmp_path / "plain", table1_transport_inputs(tmp_path), "--zeta-variant", "plain")
    _, cmp_rows = _read_csv(f["c.csv"])
    zeta = [r for r in cmp_rows if r["quantity"] == "zeta"]
    assert all(float(r["deviation_percent"]) == pytest.approx(-20.0) for r in zeta)
    assert all(r["meets_criterion"] == "no" for r in zeta)
    assert "Zeta: plain variant" in f["t.md"].read_text()


# --------------------------------------------------------------------------- table 2
def table2_inputs(tmp_path, skip=()):
    """Steady/bulk/heat datasets at v_c/v_B = 1, 5 and Omega_z/Omega = 1.0, 3.6.

    v_c/v_B = 1 holds the published Table II (steady tau grid 0.5, 1, 1.5 with beta;
    bulk/heat at tau 0.25, 1); v_c/v_B = 5 made-up values (steady at tau = 1 only, no
    beta; bulk/heat at tau = 1).
    """
    pub = {1.0: (1.57, 1.42, 4.2, 13.6, 0.51), 3.6: (1.31, 3.87, 8.3, 16.1, 1.15)}
    files = []
    for vc in (1.0, 5.0):
        for oz in (1.0, 3.6):
            sqrt_T, nu, zeta, kappa, beta = pub[oz]
            if vc == 5.0:
                sqrt_T, nu, zeta, kappa = 2 * sqrt_T, 3 * nu, 2.5 * zeta, 4 * kappa
            T = sqrt_T**2
            if vc == 1.0:
                steady_taus = [0.5, 1.0, 1.5]
                steady = {"T": [1, T, 1], "p": [1, 2, 3], "nu": [1, nu, 1], "beta": [0, beta, 0]}
                taus = [0.25, 1.0]
                bulk = {"zeta": [1, 0.7 * zeta], "zeta_smoothed": [1, zeta]}
                heat = {"kappa": [1, kappa]}
            else:
                steady_taus, taus = [1.0], [1.0]
                steady = {"T": [T], "p": [2], "nu": [nu]}
                bulk = {"zeta": [0.7 * zeta], "zeta_smoothed": [zeta]}
                heat = {"kappa": [kappa]}
            sets = {"steady": (steady_taus, steady), "bulk": (taus, bulk), "heat": (taus, heat)}
            for kind, (tt, values) in sets.items():
                if (kind, vc, oz) in skip:
                    continue
                path = tmp_path / f"vc{vc}_{kind}_omegaz{oz}.nc"
                files.append(write(combined(oz, tt, values, vc=vc), path))
    return files


def run_table2(tmp_path, files, *extra):
    table2 = load_script("table2")
    out = tmp_path / "out"
    f = {n: out / n for n in ("t2.csv", "t2.md", "t2.tex")}
    rc = table2.main(
        [
            "--config",
            "config/ci.yaml",
            "--label",
            "synthetic",
            "--not-paper-quality",
            "--published",
            str(PUBLISHED2),
            "--out-csv",
            str(f["t2.csv"]),
            "--out-md",
            str(f["t2.md"]),
            "--out-tex",
            str(f["t2.tex"]),
            *extra,
            *files,
        ]
    )
    assert rc == 0
    return f


def test_table2_rows_and_published_comparison(tmp_path):
    files = table2_inputs(tmp_path)
    f = run_table2(tmp_path, files[::-1])  # order of the inputs does not matter
    commit = provenance.require_known(provenance.git_commit())
    for name, mark in (("t2.csv", "#"), ("t2.md", "<!--"), ("t2.tex", "%")):
        head = [ln for ln in f[name].read_text().splitlines() if ln.startswith(mark)]
        assert any("config/ci.yaml" in ln for ln in head), name
        assert any(commit in ln for ln in head), name
        assert any("NOT paper quality" in ln for ln in head), name
        assert any("smoothed variant" in ln for ln in head), name

    _, rows = _read_csv(f["t2.csv"])
    assert [(r["vc_over_vB"], r["omegaz_over_omega"], r["tau"]) for r in rows] == [
        ("1.0", "1.0", "1.0"),
        ("1.0", "3.6", "1.0"),
        ("5.0", "1.0", "1.0"),
        ("5.0", "3.6", "1.0"),
    ]
    r = rows[1]  # v_c/v_B = 1, Omega_z/Omega = 3.6: the published values
    for q, v in (("sqrt_T", 1.31), ("nu", 3.87), ("zeta", 8.3), ("kappa", 16.1), ("beta", 1.15)):
        assert float(r[q]) == pytest.approx(v), q
        assert float(r[f"{q}_deviation_sigma"]) == pytest.approx(0, abs=1e-9), q
        assert float(r[f"{q}_deviation_percent"]) == pytest.approx(0, abs=1e-9), q
    assert float(r["sqrt_T_err"]) == pytest.approx(0.01 * 1.31**2 / (2 * 1.31), rel=1e-5)
    assert float(r["kappa_over_nu"]) == pytest.approx(16.1 / 3.87, rel=1e-5)
    assert float(r["kappa_over_nu_err"]) == pytest.approx(
        16.1 / 3.87 * math.sqrt(2) * 0.01, rel=1e-5
    )
    assert r["kappa_over_nu_published"] == "4.2"
    assert float(r["kappa_over_nu_deviation_percent"]) == pytest.approx(
        100 * (16.1 / 3.87 - 4.2) / 4.2, rel=1e-5
    )
    assert float(r["zeta_over_nu"]) == pytest.approx(8.3 / 3.87, rel=1e-5)
    assert r["zeta_over_nu_published"] == "2.1"
    assert r["n_seeds_heat"] == "1"
    r5 = rows[3]  # v_c/v_B = 5: not published, no beta (single steady tau)
    assert float(r5["sqrt_T"]) == pytest.approx(2 * 1.31)
    assert float(r5["nu"]) == pytest.approx(3 * 3.87)
    assert float(r5["zeta"]) == pytest.approx(2.5 * 8.3)
    assert float(r5["kappa"]) == pytest.approx(4 * 16.1)
    assert float(r5["zeta_over_nu"]) == pytest.approx(2.5 * 8.3 / (3 * 3.87), rel=1e-5)
    assert r5["beta"] == "" and r5["nu_published"] == "" and r5["nu_deviation_sigma"] == ""

    md = f["t2.md"].read_text()
    assert_md_tables_well_formed(md)
    lines = md.splitlines()
    i = lines.index(next(ln for ln in lines if ln.startswith("| 1.0 | 3.6 | reproduced |")))
    assert lines[i + 1].startswith("|  |  | published | 1.31 | 3.87 | 8.3 | 16.1 | 4.2 | 2.1 |")
    assert "+0.0σ (+0.0 %)" in lines[i + 2]
    row5 = next(ln for ln in lines if ln.startswith("| 5.0 | 3.6 | reproduced |"))
    assert row5.rstrip().endswith("| — |")  # beta
    assert "**NOT paper quality**" in md
    tex = f["t2.tex"].read_text()
    assert r"\label{tab:table2}" in tex and r"$3.870 \pm 0.039$" in tex and "published" in tex

    # the plain zeta fit
    f = run_table2(tmp_path / "plain", files, "--zeta-variant", "plain")
    _, rows = _read_csv(f["t2.csv"])
    assert float(rows[1]["zeta"]) == pytest.approx(0.7 * 8.3)
    assert float(rows[1]["zeta_deviation_percent"]) == pytest.approx(-30.0)


def test_table2_input_errors(tmp_path):
    table2 = load_script("table2")
    files = table2_inputs(tmp_path, skip={("heat", 5.0, 3.6)})
    with pytest.raises(ValueError, match=r"no heat dataset .*v_c/v_B = 5, Omega_z/Omega = 3.6"):
        run_table2(tmp_path, files)
    # only v_c/v_B = 1: bulk and heat share tau = 0.25 and 1.0
    (tmp_path / "x").mkdir()
    files = [p for p in table2_inputs(tmp_path / "x") if "vc1.0" in Path(p).name]
    with pytest.raises(ValueError, match="ambiguous.*pass --tau"):
        run_table2(tmp_path, files)
    f = run_table2(tmp_path, files, "--tau", "1.0")
    assert len(_read_csv(f["t2.csv"])[1]) == 2
    bad = write(combined(1.0, [1.0], {"x": [1.0]}), tmp_path / "bad.nc")
    with pytest.raises(ValueError, match="cannot tell"):
        table2.index_inputs([bad])


def test_coefficient_table_feeds_the_stability_analysis(tmp_path):
    """coefficients.py rebuilds the published Table I from (omegaz, tau) datasets, and
    ringsim.stability reads it (the extra _err columns are ignored) with the same result."""
    from ringsim.theory import linear

    files = table1_transport_inputs(tmp_path)
    out = tmp_path / "coefficients.csv"
    rc = load_script("coefficients").main(
        [
            "--not-paper-quality",
            "--out",
            str(out),
            *files["steady"],
            "--bulk",
            *files["bulk"],
            "--heat",
            *files["heat"],
            "--tderiv",
            *files["tderiv"],
        ]
    )
    assert rc == 0
    text = out.read_text()
    assert "NOT paper quality" in text and "smoothed" in text
    for oz in (3.6, 1.0):
        ours = linear.load_coefficients(out, oz)
        pub = linear.load_coefficients(PUBLISHED, oz)
        assert [c.tau for c in ours] == [c.tau for c in pub]
        for a, b in zip(ours, pub, strict=True):
            assert a == b
    mu = linear.most_unstable(linear.interpolate(ours := linear.load_coefficients(out, 3.6), 1.0))
    assert abs(mu["growth_rate"] - 0.0045) < 0.0003 and 80 < mu["wavelength"] < 100
    assert len(ours) == len(PUB_TAUS)


def test_temperature_density_derivative_and_constant_t_conversion(tmp_path):
    """T = tau^-0.5 and p = tau^1.5 T on the grid: DT_Dtau = -0.5 and the constant-T
    Dp_Dtau = Dp_Dtau - Dp_DT DT_Dtau (with Dp_DT = 1 for p = tau T) recovers 1.5."""
    taus = (0.5, 1.0, 2.0)
    paths = []
    for tau in taus:
        T = tau**-0.5
        vals = {"T": T, "p": tau * T * tau**0.5, "nu": tau, "gamma_sim": 2.25 * tau * tau}
        paths.append(write(make_measured(3.6, tau, 1, vals), tmp_path / f"s{tau}.nc"))
    ds = combine.combine_runs(paths)
    np.testing.assert_allclose(ds["DT_Dtau"].values, -0.5, atol=1e-9)
    np.testing.assert_allclose(ds["Dp_Dtau"].values, 1.0, atol=1e-9)  # total: p = tau
    table1 = load_script("table1")
    rows = [
        {
            "omegaz_over_omega": 3.6,
            "tau": 1.0,
            "Dp_Dtau": 1.0,
            "Dp_Dtau_err": 0.01,
            "Dp_DT": 1.0,
            "Dp_DT_err": 0.0,
        }
    ]
    assert table1.constant_temperature_dp_dtau(rows, ds)
    assert abs(rows[0]["Dp_Dtau"] - 1.5) < 1e-9


# ------------------------------------------------------- the coefficient figures 13, 14, 17
def coefficient_figure_inputs(tmp_path) -> dict[str, list[str]]:
    """Combined steady, bulk and heat datasets (Omega_z 3.6 and 1.0) with local and
    nonlocal parts, w_c and the filling factor."""
    t = np.array(PUB_TAUS)
    files = {"steady": [], "bulk": [], "heat": []}
    for oz in (3.6, 1.0):
        nu_l, nu_nl = 0.3 * t + 0.1, 0.5 * t**2 * oz / 3
        zeta_l, zeta_nl = 0.2 * t, 1.5 * t**2
        kappa_l, kappa_nl = 0.9 * t + 0.2, 2.5 * t**2
        parts = {
            "steady": {
                "nu": nu_l + nu_nl,
                "nu_local": nu_l,
                "nu_nonlocal": nu_nl,
                "wc_over_omega": 3 * t * oz**0.8,
                "filling_factor": 0.1 + 0.15 * t,
            },
            "bulk": {
                "zeta": zeta_l + zeta_nl,
                "zeta_local": zeta_l,
                "zeta_nonlocal": zeta_nl,
                "zeta_plain": 0.8 * (zeta_l + zeta_nl),
                "zeta_local_plain": 0.8 * zeta_l,
                "zeta_nonlocal_plain": 0.8 * zeta_nl,
            },
            "heat": {
                "kappa": kappa_l + kappa_nl,
                "kappa_local": kappa_l,
                "kappa_nonlocal": kappa_nl,
            },
        }
        for kind, values in parts.items():
            path = tmp_path / f"{kind}_omegaz{oz}.nc"
            files[kind].append(write(combined(oz, PUB_TAUS, values), path))
    return files


#: per coefficient figure: (x variable or None for tau, y of the dataset, Omega_z shown)
COEFFICIENT_FIGURE_SERIES = {
    "fig13": [
        (None, lambda ds, q=q: ds[q], (3.6,))
        for q in ("nu", "zeta", "kappa", "nu_local", "zeta_nonlocal", "kappa_local")
    ],
    "fig14": [
        (x, lambda ds, q=q: ds[q] / ds["nu"], (3.6, 1.0))
        for x in (None, "wc_over_omega")
        for q in ("kappa", "zeta")
    ],
    "fig17": [
        (x, lambda ds, q=q: ds[q] / ds["nu"], (3.6, 1.0))
        for x in ("wc_over_omega", "filling_factor")
        for q in ("kappa", "zeta")
    ],
}


@pytest.mark.parametrize("name", sorted(COEFFICIENT_FIGURE_SERIES))
@pytest.mark.parametrize("variant", ["smoothed", "plain"])
def test_coefficient_figures_plot_the_gathered_datasets(name, variant, tmp_path, monkeypatch):
    """Figs. 13, 14, 17 (one loader, ``_coefficients.load_bulk_heat``): the plotted data
    are the datasets' (zeta of the chosen variant), and the provenance lists every input."""
    from matplotlib.figure import Figure

    saved = []
    original = Figure.savefig
    monkeypatch.setattr(
        Figure, "savefig", lambda self, *a, **k: (saved.append(self), original(self, *a, **k))[1]
    )
    files = coefficient_figure_inputs(tmp_path)
    png = tmp_path / f"{name}.png"
    argv = ["--config", "config/ci.yaml", "--label", "t", "--not-paper-quality"]
    argv += ["--out", str(png), "--zeta-variant", variant]
    # the steady datasets last, as the workflow writes them (swallowed by --heat, handed back)
    argv += ["--bulk", *files["bulk"], "--heat", *files["heat"], *files["steady"]]
    assert load_script(name).main(argv) == 0
    # what the figure loaded: the provenance names every input file given
    module = load_script(name)
    parser = load_script("_common").base_parser(name)
    module.co.add_dataset_options(parser, bulk=True, heat=True, published="optional")
    if name == "fig13":
        parser.add_argument("--omegaz", type=float, default=None)
    loaded = module.co.load_bulk_heat(parser, argv, ["nu"])
    assert loaded.args.inputs == files["steady"]
    assert loaded.prov.inputs == [*files["steady"], *files["bulk"], *files["heat"]]
    assert 3.6 in loaded.published and "kappa" in loaded.published[3.6]
    common = load_script("_common")
    steady, bulk, heat = (common.load_steady(files[k]) for k in ("steady", "bulk", "heat"))
    suffix = "" if variant == "smoothed" else "_plain"
    ds = xr.merge(
        [
            steady,
            bulk[[f"zeta{c}{suffix}" for c in ("", "_local", "_nonlocal")]].rename(
                {f"zeta{c}{suffix}": f"zeta{c}" for c in ("", "_local", "_nonlocal")}
            ),
            heat[["kappa", "kappa_local", "kappa_nonlocal"]],
        ],
        compat="override",
    )
    series = _plotted_series(saved[0])
    for x_name, of, omegaz in COEFFICIENT_FIGURE_SERIES[name]:
        for oz in omegaz:
            want = np.asarray(of(ds).sel(omegaz=oz).values, float)
            x = ds.tau.values if x_name is None else ds[x_name].sel(omegaz=oz).values
            found = _is_plotted(series, x, want)
            assert found, f"{name}: a series at Omega_z/Omega = {oz} is not plotted"
