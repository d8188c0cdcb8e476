"""Combine, Table I and figure scripts on synthetic datasets with known values."""

from __future__ import annotations

import argparse
import csv
import importlib.util
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from ringsim import combine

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
    combine.register(parser.add_subparsers())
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


def test_git_commit_string():
    commit = combine.git_commit()
    assert commit == "unknown" or len(commit.split("+")[0].split("-")[0]) == 40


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


def test_table1_products(steady_files, tmp_path):
    table1 = load_script("table1")
    out = tmp_path / "figures"
    names = ["table1.csv", "table1.md", "table1.tex", "cmp.csv", "cmp.md"]
    f = {n: out / n for n in names}
    rc = table1.main(
        [
            "--config",
            "config/ci.yaml",
            "--label",
            "synthetic",
            "--not-paper-quality",
            "--published",
            str(PUBLISHED),
            "--omegaz",
            "3.6",
            "2.0",
            "1.0",
            "--tau",
            "0.25",
            "1.0",
            "--out-csv",
            str(f["table1.csv"]),
            "--out-md",
            str(f["table1.md"]),
            "--out-tex",
            str(f["table1.tex"]),
            "--out-comparison-csv",
            str(f["cmp.csv"]),
            "--out-comparison-md",
            str(f["cmp.md"]),
            *steady_files.values(),
        ]
    )
    assert rc == 0
    # provenance in every format
    commit = combine.git_commit()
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


@pytest.mark.parametrize("name", ["fig06", "fig11", "fig12"])
def test_figures_written_with_provenance(name, steady_files, tmp_path):
    from PIL import Image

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
        assert combine.git_commit() in im.text["Description"]
    assert sorted(p.name for p in tmp_path.glob(f"*{name}*")) == [f"{name}.pdf", f"{name}.png"]
