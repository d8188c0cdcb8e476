"""The Snakemake workflow: dry runs, lint, config validation, profile, CI end-to-end run.

Every Snakemake call runs in a temporary working directory (``--directory``) with the
repository's Snakefile, so nothing is written into the repository.
"""

from __future__ import annotations

import csv
import io
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr
import yaml
from _report import build_report

REPO = Path(__file__).resolve().parents[1]
SNAKEFILE = REPO / "Snakefile"
CONFIGS = {name: REPO / "config" / f"{name}.yaml" for name in ("config", "ci")}
#: figures of the transport and overstability experiments (one rule each)
NEW_FIGURES = (
    "fig02c",
    "fig03",
    "fig04b",
    "fig07",
    "fig08",
    "fig09",
    "fig10",
    "fig13",
    "fig14",
    "fig15",
    "fig16",
    "fig17",
    "onset",
    "betacr",
)
#: figures of the self-gravity experiment (docs §6.2)
SELFGRAVITY_FIGURES = ("fig01", "fig02ab", "fig03sg", "fig04a", "fig05")
#: tables and figures of a full workflow run, relative to its products directory
PRODUCTS = [
    "table1.csv",
    "table1.md",
    "table1.tex",
    "table1_comparison.csv",
    "table1_comparison.md",
    "fig06.pdf",
    "fig06.png",
    "fig11.pdf",
    "fig11.png",
    "fig12.pdf",
    "fig12.png",
    "table2.csv",
    "table2.md",
    "table2.tex",
    *(f"{name}.{ext}" for name in NEW_FIGURES for ext in ("pdf", "png")),
    "betacr.csv",
    "betacr.md",
    "betacr.tex",
    *(f"{name}.{ext}" for name in SELFGRAVITY_FIGURES for ext in ("pdf", "png")),
    "selfgravity_summary.csv",
    "wake_history.csv",
    "wake_history.pdf",
    "wake_history.png",
]
#: where a reduced (not paper-quality) configuration puts them: never the committed figures/
REDUCED_PRODUCTS = "results/figures"
#: the only lint we accept: no conda env / container per rule (the project is pip-installed)
ALLOWED_LINTS = {"Specify a conda environment or container for each rule."}


def _snakemake_cmd() -> list[str]:
    exe = Path(sys.executable).parent / "snakemake"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "snakemake"]


def snakemake(workdir: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    # the rules call `python -m ringsim ...`: make it this interpreter
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("NUMBA_NUM_THREADS", "1")
    return subprocess.run(
        [*_snakemake_cmd(), "--snakefile", str(SNAKEFILE), "--directory", str(workdir), *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
    )


def job_counts(output: str) -> dict[str, int]:
    """Job counts from the 'Job stats' table of a (dry) run."""
    counts: dict[str, int] = {}
    for match in re.finditer(r"^(\w+)\s+(\d+)\s*$", output, re.MULTILINE):
        counts[match.group(1)] = int(match.group(2))
    return counts


def grid(value: float) -> str:
    """Grid value as in the workflow's file names: 1 -> '1.0', 3.6 -> '3.6'."""
    s = f"{float(value):g}"
    return s if "." in s else f"{s}.0"


def load_config(name: str) -> dict:
    with open(CONFIGS[name]) as fh:
        return yaml.safe_load(fh)


def bad_config(tmp_path: Path, mutate) -> Path:
    cfg = load_config("ci")
    mutate(cfg)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


# --------------------------------------------------------------------------- dry runs
@pytest.mark.parametrize("name", ["config", "ci"])
def test_dry_run(name, tmp_path):
    res = snakemake(tmp_path, "-n", "--cores", "2", "--configfile", str(CONFIGS[name]))
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    cfg = load_config(name)["steady"]
    counts = job_counts(out)
    n_runs = len(cfg["omegaz"]) * len(cfg["tau"]) * len(cfg["seeds"])
    assert counts["steady_simulate"] == n_runs
    assert counts["steady_measure"] == n_runs
    assert counts["steady_combine"] == len(cfg["omegaz"])
    for rule in ("table1", "fig06", "fig11", "fig12", "all"):
        assert counts[rule] == 1, rule
    full = load_config(name)
    tr = full["transport"]
    n_tau = {oz: len(tr["tau"]) for oz in tr["omegaz"]}
    for extra in tr.get("extra", []):
        n_tau[extra["omegaz"]] += len(set(extra["tau"]) - set(tr["tau"]))
    n_transport = sum(n_tau.values()) * len(tr["seeds"])
    t2 = full["table2"]
    n_extra_vc = len([vc for vc in t2["vc_ratio"] if vc != full["steady"]["vc_ratio"]])
    n_t2 = n_extra_vc * len(t2["omegaz"]) * len(tr["seeds"])
    assert counts["tderiv_simulate"] == n_transport
    assert counts["bulk_simulate"] == counts["heat_simulate"] == n_transport + n_t2
    assert counts["transport_combine"] == 3 * len(tr["omegaz"]) + 2 * n_extra_vc * len(t2["omegaz"])
    assert counts["table2_steady_simulate"] == (
        n_extra_vc * len(t2["omegaz"]) * len(t2["steady_tau"]) * len(cfg["seeds"])
    )
    os_cfg = full["overstability"]
    runs = {(s["omegaz"], t, s["lx"]) for s in os_cfg["surveys"] for t in s["tau"]}
    runs |= {(os_cfg[k]["omegaz"], os_cfg[k]["tau"], os_cfg[k]["lx"]) for k in ("fig02c", "fig03")}
    runs |= {
        (oz, os_cfg["fig04b"]["tau"], os_cfg["fig04b"]["lx"]) for oz in os_cfg["fig04b"]["omegaz"]
    }
    assert counts["overstability_simulate"] == len(runs)
    for rule in ("table2", "coefficients", *NEW_FIGURES):
        assert counts[rule] == 1, rule
    assert not (tmp_path / "results").exists()


def test_full_config_is_the_paper_grid():
    cfg = load_config("config")
    st = cfg["steady"]
    assert st["omegaz"] == [1.0, 2.0, 3.6]
    assert min(st["tau"]) == 0.1 and max(st["tau"]) == 5.0 and len(st["tau"]) >= 10
    # boxes narrower than the overstable wavelengths (README), statistics from seeds
    assert st["n"] <= 1000 and st["orbits"] >= 200 and len(st["seeds"]) >= 3
    assert (st["law"], st["vc_ratio"]) == ("bridges", 1.0)
    assert cfg["table1"]["tau"] == [0.25, 0.5, 1.0, 1.5, 2.0]
    assert cfg["paper_quality"] is True
    ci = load_config("ci")
    assert ci["paper_quality"] is False and "NOT paper quality" in ci["run_label"]
    assert "NOT PAPER QUALITY" in CONFIGS["ci"].read_text()
    assert set(ci["table1"]["tau"]) <= set(ci["steady"]["tau"])


def test_reduced_config_labels_say_what_it_runs():
    ci = load_config("ci")
    n_tau = len(ci["steady"]["tau"])
    assert f"{n_tau} tau" in ci["run_label"], ci["run_label"]
    assert f"N={ci['steady']['n']}" in ci["run_label"]
    header = CONFIGS["ci"].read_text().split("run_label:")[0]
    assert "every rule" in header.lower() and "only the steady" not in header.lower()


def test_single_product_target(tmp_path):
    res = snakemake(
        tmp_path,
        "-n",
        "--cores",
        "1",
        f"{REDUCED_PRODUCTS}/fig11.pdf",
        "--configfile",
        str(CONFIGS["ci"]),
    )
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    counts = job_counts(out)
    assert counts.get("fig11") == 1
    for other in ("fig06", "fig12", "table1", "all"):
        assert other not in counts, other


def test_lint(tmp_path):
    # (`--lint json` is ignored by the Snakemake 9 CLI, so the text report is parsed)
    res = snakemake(tmp_path, "--lint", "--configfile", str(CONFIGS["ci"]))
    out = res.stdout + res.stderr
    assert "Traceback" not in out and "Error" not in out, out
    found, where = [], None
    for line in out.splitlines():
        header = re.match(r"^Lints for (.+):$", line)
        if header:
            where = header.group(1)
            continue
        item = re.match(r"^    \* (.+):$", line)
        if item:
            found.append((where, item.group(1)))
    unexpected = [f for f in found if f[1] not in ALLOWED_LINTS]
    assert not unexpected, unexpected
    if not found:
        assert res.returncode == 0, out


def test_slurm_profile_parses(tmp_path, monkeypatch):
    """The profile's keys are valid options (executor swapped: the plugin is optional)."""
    monkeypatch.setenv("RINGSIM_SLURM_ACCOUNT", "test")  # required by the profile
    monkeypatch.setenv("RINGSIM_SLURM_PARTITION", "test")
    text = (REPO / "workflow" / "profiles" / "slurm" / "config.yaml").read_text()
    profile = yaml.safe_load(text)
    assert profile["executor"] == "slurm"
    assert {"mem_mb", "runtime"} <= set(profile["default-resources"])
    local = tmp_path / "profile"
    local.mkdir()
    (local / "config.yaml").write_text(text.replace("executor: slurm", "executor: local"))
    work = tmp_path / "work"
    work.mkdir()
    res = snakemake(work, "--profile", str(local), "-n", "--configfile", str(CONFIGS["ci"]))
    assert res.returncode == 0, res.stdout + res.stderr


# --------------------------------------------------------------------------- validation
def _set(path: str, value):
    def mutate(cfg):
        node = cfg
        *parents, leaf = path.split(".")
        for key in parents:
            node = node[key]
        node[leaf] = value

    return mutate


@pytest.mark.parametrize(
    "mutate, expected",
    [
        (_set("steady.tau", [-1, 1.0]), "steady.tau[0]"),
        (_set("steady.tua", [1.0]), "steady.tua"),
        (_set("steady.law", "foo"), "steady.law"),
        (_set("steady.omegaz", [0.5]), "steady.omegaz[0]"),
        (_set("steady.n", 10), "steady.n"),
        (_set("steady.seeds", [1, 1]), "steady.seeds"),
        (_set("typo_key", 1), "typo_key"),
        (_set("table1.tau", [0.25, 2.0]), "table1.tau[1]"),
        (lambda cfg: cfg["steady"].pop("n"), "steady.n"),
        (lambda cfg: cfg.pop("run_label"), "run_label"),
        (lambda cfg: cfg.pop("paper_quality"), "paper_quality"),
        (_set("steady.n", "many"), "steady.n"),
    ],
    ids=[
        "tau<0",
        "unknown-key",
        "law",
        "omegaz<1",
        "n<50",
        "seeds-repeat",
        "top-key",
        "table1",
        "missing",
        "no-label",
        "no-quality",
        "type",
    ],
)
def test_bad_config_fails_before_any_job(mutate, expected, tmp_path):
    cfg = bad_config(tmp_path, mutate)
    work = tmp_path / "work"
    work.mkdir()
    res = snakemake(work, "--cores", "1", "--configfile", str(cfg), timeout=120)
    out = res.stdout + res.stderr
    assert res.returncode != 0
    assert "invalid configuration" in out, out
    assert f"config key '{expected}'" in out, out
    assert "allowed" in out
    # stopped before any job: nothing scheduled, nothing written
    assert "Building DAG" not in out
    assert not (work / "results").exists() and not (work / "logs").exists()


def test_reduced_products_never_go_to_the_committed_figures(tmp_path):
    res = snakemake(tmp_path, "-n", "-p", "--configfile", str(CONFIGS["ci"]))
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    assert f"{REDUCED_PRODUCTS}/table1.csv" in out
    assert not re.search(r"(?<![\w/])figures/", out.replace(f"{REDUCED_PRODUCTS}/", "")), out
    # a paper-quality config writes figures/ (what is committed)
    res = snakemake(tmp_path, "-n", "-p", "--configfile", str(REPO / "config" / "laptop.yaml"))
    assert " figures/table1.csv" in res.stdout + res.stderr


def test_rules_call_the_workflow_interpreter(tmp_path):
    """With a PATH whose `python` cannot import ringsim, the rules still run ringsim."""
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "python").write_text("#!/bin/sh\necho 'No module named ringsim' >&2\nexit 1\n")
    (fake / "python").chmod(0o755)
    work = tmp_path / "work"
    work.mkdir()
    env = dict(os.environ, PATH=f"{fake}:/usr/bin:/bin", NUMBA_NUM_THREADS="1")
    cmd = [*_snakemake_cmd(), "--snakefile", str(SNAKEFILE), "--directory", str(work)]
    # a real job: one steady run of the CI grid, through the fake-python PATH
    target = "results/steady/runs/omegaz3.6_tau0.5_seed1.nc"
    res = subprocess.run(
        [*cmd, target, "--cores", "1", "--configfile", str(CONFIGS["ci"])],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    assert (work / target).is_file()


def test_check_config_reports_file_and_line(tmp_path, capsys):
    from ringsim import cli

    bad = tmp_path / "bad.yaml"
    bad.write_text('run_label: "x"\nsteady: [1, 2\n  n: :\n')
    assert cli.main(["check-config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}, line 3, column" in err and "YAML syntax error" in err
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    assert cli.main(["check-config", str(empty)]) == 2
    assert f"{empty} is empty" in capsys.readouterr().err
    missing = bad_config(tmp_path, lambda cfg: cfg["steady"].pop("n"))
    assert cli.main(["check-config", str(missing)]) == 2
    assert "config key 'steady.n' is missing" in capsys.readouterr().err
    assert cli.main(["check-config", str(CONFIGS["ci"])]) == 0
    # the main command checks the config before Snakemake reads it
    run_sh = (REPO / "scripts" / "run.sh").read_text()
    assert run_sh.index("check-config") < run_sh.index("snakemake --cores")


def test_validation_error_names_the_allowed_range(tmp_path):
    cfg = bad_config(tmp_path, _set("steady.tau", [0.0]))
    res = snakemake(tmp_path, "-n", "--configfile", str(cfg), timeout=120)
    out = res.stdout + res.stderr
    assert res.returncode != 0
    assert "config key 'steady.tau[0]'" in out and "> 0" in out, out


# --------------------------------------------------------------------------- end to end
def readme_main_command() -> str:
    """The README's main command: the first line of its "two commands" block."""
    text = (REPO / "README.md").read_text()
    block = text.split("## The two commands", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    first = block.strip().splitlines()[0]
    return first.split("#", 1)[0].strip()


def check_ci_products(work: Path) -> None:
    """What a run of config/ci.yaml in ``work`` must have produced."""
    for product in PRODUCTS:
        path = work / REDUCED_PRODUCTS / product
        assert path.is_file() and path.stat().st_size > 0, product
    cfg = load_config("ci")
    for oz in cfg["steady"]["omegaz"]:
        with xr.open_dataset(work / f"results/steady/steady_omegaz{grid(oz)}.nc") as ds:
            assert ds["T"].dims == ("omegaz", "tau")
            assert ds.sizes["tau"] == len(cfg["steady"]["tau"])
            assert int(ds["n_seeds"].min()) == len(cfg["steady"]["seeds"])
            assert float(ds["overlap_count"].max()) == 0
            assert "NOT paper quality" in ds.attrs["label"]
    for log in ("logs/paper/table1.log", "logs/paper/fig11.log", "logs/steady/combine"):
        assert (work / log).exists(), log

    lines = (work / REDUCED_PRODUCTS / "table1_comparison.csv").read_text().splitlines()
    head = [ln for ln in lines if ln.startswith("#")]
    assert any("config/ci.yaml" in ln and "NOT paper quality" in ln for ln in head)
    rows = list(csv.DictReader(io.StringIO("\n".join(ln for ln in lines if ln[:1] != "#"))))
    w = next(
        r
        for r in rows
        if r["quantity"] == "wc_over_omega"
        and r["tau"] == "1.0"
        and r["omegaz_over_omega"] == "3.6"
    )
    assert w["published"] == "14.8" and w["reproduced"]
    # reduced statistics, but the impact frequency is robust: within 10 % of the paper
    assert abs(float(w["deviation_percent"])) < 10

    # the beta_cr comparison: theory rows for (i)-(iii) and the runs' row (iv)
    lines = (work / REDUCED_PRODUCTS / "betacr.csv").read_text().splitlines()
    rows = list(csv.DictReader(io.StringIO("\n".join(ln for ln in lines if ln[:1] != "#"))))
    methods = {r["method"] for r in rows if r["table"] == "critical"}
    assert {"i", "ii", "iii", "iv"} <= methods, methods
    survey = [r for r in rows if r["table"] == "survey"]
    assert len(survey) == sum(len(s["tau"]) for s in cfg["overstability"]["surveys"])
    # (v): the self-gravitating onset of the identical-particle tau survey, per v_c/v_B
    sg_onset = [r for r in rows if r["table"] == "selfgravity"]
    assert len(sg_onset) == len(cfg["selfgravity"]["fig05"]["vc_ratio"]), sg_onset
    assert all(r["method"] == "v" for r in sg_onset)
    coeffs = (work / "results/stability/coefficients.csv").read_text()
    assert "zeta" in coeffs and "NOT paper quality" in coeffs
    for log in ("logs/transport/bulk", "logs/transport/tderiv", "logs/overstability/simulate"):
        assert (work / log).is_dir(), log

    # the wakes' history: a row per snapshot of each wake_history run, and time means
    lines = (work / REDUCED_PRODUCTS / "wake_history.csv").read_text().splitlines()
    rows = list(csv.DictReader(io.StringIO("\n".join(ln for ln in lines if ln[:1] != "#"))))
    wh = cfg["selfgravity"]["wake_history"]
    snaps = [r for r in rows if r["kind"] == "snapshot"]
    orbits = cfg["selfgravity"]["orbits"]
    assert len(snaps) == len(wh["rho"]) * (round(orbits / wh["every"]) + 1), snaps
    assert {r["kind"] for r in rows} == {"snapshot", "mean", "stderr"}
    for r in snaps:
        assert 0 <= float(r["acf_pitch_deg"]) <= 90 and float(r["mode_lambda_m"]) > 0

    # one summary row per self-gravity run, with the columns the docs name
    lines = (work / REDUCED_PRODUCTS / "selfgravity_summary.csv").read_text().splitlines()
    rows = list(csv.DictReader(io.StringIO("\n".join(ln for ln in lines if ln[:1] != "#"))))
    sg = cfg["selfgravity"]
    assert {r["gravity"] for r in rows} == {"full", "vertical", "cut"}
    assert {float(r["rho"]) for r in rows} >= set(sg["fig01"]["rho"])
    sized = [r for r in rows if r["size_distribution"] != "identical"]
    sd = sg["fig05"]["size_distribution"]
    assert len(sized) == len(sd["vc_ratio"]) + len(sd["epsilon"]), sized
    assert {r["epsilon_law"] for r in sized} == {"bridges"} | {
        f"constant {e:g}" for e in sd["epsilon"]
    }
    for r in rows:
        assert r["growing"] in ("true", "false") and float(r["lambda_cr"]) > 0
        assert float(r["Q_T"]) > 0 and int(r["dominant_k"]) >= 1
        assert float(r["wake_lambda_m"]) > 0 and 0 <= float(r["wake_pitch_deg"]) <= 90
        assert 0 <= float(r["acf_pitch_deg"]) <= 90 and float(r["acf_axis_ratio"]) >= 1
        assert r["acf_trailing"] in ("true", "false")
        if r["net_force_max"]:
            assert float(r["net_force_max"]) < 1e-10  # gravity conserves momentum
        if r["mode_growth"]:  # blank for runs under two orbits
            assert float(r["mode_growth"]) > 0


def test_the_default_run_includes_the_slow_tests():
    """The end-to-end tests are marked slow (``-m 'not slow'`` skips them locally), and
    CI's plain ``pytest`` (scripts/test.sh) still runs them: nothing deselects them."""
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11

    opts = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert "slow" in " ".join(opts.get("markers", []))
    assert "not slow" not in str(opts.get("addopts", ""))
    test_sh = (REPO / "scripts" / "test.sh").read_text()
    assert "pytest -ra" in test_sh and "not slow" not in test_sh
    marks = [m.name for m in getattr(test_readme_main_command_in_a_fresh_clone, "pytestmark", [])]
    assert "slow" in marks


#: the PATH of a new user's shell: the system's, without this test run's venv
SYSTEM_PATH = "/usr/local/bin:/usr/bin:/bin"


@pytest.mark.slow
def test_readme_main_command_in_a_fresh_clone(tmp_path):
    """The README's main command, verbatim, in a fresh clone, as a new user runs it.

    The clone (of the committed HEAD) has no venv, no Numba cache and no results; the
    command runs with the system's PATH and no variables of this test run, so the rules
    must find ringsim through the interpreter of the workflow, not through PATH. It
    must end with the reduced products in results/figures/ and the clone unmodified.
    """
    command = readme_main_command()
    assert command == "bash scripts/run.sh", command
    clone = tmp_path / "ringsim"
    subprocess.run(["git", "clone", "--quiet", str(REPO), str(clone)], check=True)
    env = {"HOME": os.environ.get("HOME", str(tmp_path)), "PATH": SYSTEM_PATH, "LANG": "C.UTF-8"}
    start = time.monotonic()
    res = subprocess.run(
        ["bash", "-c", command], cwd=clone, env=env, capture_output=True, text=True, timeout=2700
    )
    print(f"README main command in a fresh clone: {time.monotonic() - start:.0f} s")
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-5000:]
    check_ci_products(clone)
    status = subprocess.run(
        ["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True, check=True
    )
    assert status.stdout == "", status.stdout

    # up to date now; forcing one figure re-runs just that rule
    snake = [str(clone / ".venv" / "bin" / "snakemake"), "--configfile", "config/ci.yaml", "-n"]
    target = f"{REDUCED_PRODUCTS}/fig11.pdf"
    res = subprocess.run([*snake, target], cwd=clone, env=env, capture_output=True, text=True)
    assert res.returncode == 0 and "Nothing to be done" in res.stdout + res.stderr
    res = subprocess.run(
        [*snake, target, "--forcerun", "fig11"], cwd=clone, env=env, capture_output=True, text=True
    )
    counts = job_counts(res.stdout + res.stderr)
    assert counts == {"fig11": 1, "total": 1}, res.stdout + res.stderr

    # the report of this run (HTML and zip), opened in Chromium by test_workflow_report.py
    build_report(snake[:-1], clone, tmp_path / "report", env=env)


def test_only_the_wake_history_runs_take_snapshots(tmp_path):
    """selfgravity.wake_history: its full-gravity main runs get ``--snapshots EVERY``
    (which changes nothing in a run), every other self-gravity run none; the product
    reads exactly those runs."""
    res = snakemake(
        tmp_path, "-n", "-p", "--cores", "2", "--configfile", str(CONFIGS["ci"]), "--forceall"
    )
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-3000:]
    wh = load_config("ci")["selfgravity"]["wake_history"]
    commands = [ln for ln in out.splitlines() if "python -m ringsim selfgravity " in ln]
    with_snaps = [c for c in commands if "--snapshots" in c]
    assert commands and len(with_snaps) == len(wh["rho"]), with_snaps
    for c in with_snaps:
        assert f"--snapshots {wh['every']:g} " in c and "--gravity full" in c, c
        assert any(f"--rho {float(r)} " in c for r in wh["rho"]), c
    assert job_counts(out)["wake_history"] == 1
