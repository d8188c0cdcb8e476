"""The workflow's configuration messages (ringsim.workflow_config): each names the key,
its value and what is allowed. The workflow (common.smk) and ``ringsim check-config``
print exactly these lines."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from ringsim.cli import main
from ringsim.selfgravity_runs import selfgravity_runs
from ringsim.workflow_config import cross_key_errors, grid_name, load_config, os_run_specs

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def ci() -> dict:
    return load_config(REPO / "config" / "ci.yaml")


def errors_with(cfg: dict, change) -> list[str]:
    cfg = copy.deepcopy(cfg)
    change(cfg)
    return cross_key_errors(cfg)


@pytest.mark.parametrize("name", ["ci.yaml", "laptop.yaml", "config.yaml", "slurm-test.yaml"])
def test_the_shipped_configs_pass(name):
    assert cross_key_errors(load_config(REPO / "config" / name)) == []


def test_grid_names():
    assert [grid_name(v) for v in (1, 0.25, 3.6, 10.0)] == ["1.0", "0.25", "3.6", "10.0"]
    with pytest.raises(ValueError, match="plain decimal"):
        grid_name(1e-7)


def test_block_orbits_message(ci):
    def change(c):
        c["steady"]["block_orbits"] = c["steady"]["orbits"]

    (line,) = errors_with(ci, change)
    assert line.startswith("config key 'steady.orbits' = ")
    assert "2 * 'steady.block_orbits'" in line and "(allowed: orbits >= 2 * block_orbits)" in line


def test_grid_membership_messages(ci):
    def change(c):
        c["table1"]["tau"] = [*c["table1"]["tau"], 0.123]
        c["examples"]["heat"]["omegaz"] = 2.5

    lines = errors_with(ci, change)
    i = len(ci["table1"]["tau"])
    assert f"config key 'table1.tau[{i}]' = 0.123 is not in 'steady.tau'" in lines[0]
    assert lines[0].endswith("(allowed: values of the steady grid)")
    assert any(ln.startswith("config key 'examples.heat.omegaz' = 2.5 is not in") for ln in lines)


def test_overstability_messages(ci):
    def change(c):
        surveys = c["overstability"]["surveys"]
        surveys.append(copy.deepcopy(surveys[0]))
        c["overstability"]["kmax"] = 1000

    lines = errors_with(ci, change)
    assert any("repeats surveys[0] (allowed: one survey per Omega_z/Omega)" in ln for ln in lines)
    assert any(ln.startswith("config key 'overstability.kmax' = 1000 is too large") for ln in lines)


def test_conflicting_orbits_message(ci):
    def change(c):
        os_cfg = c["overstability"]
        run = os_cfg["fig03"]
        survey = os_cfg["surveys"][0]
        run.update(omegaz=survey["omegaz"], tau=survey["tau"][0], lx=survey["lx"])
        run["orbits"] = survey["orbits"] + 1

    lines = errors_with(ci, change)
    assert any("is asked for with" in ln and "give them the same orbits" in ln for ln in lines)


def test_run_specs_name_every_large_box(ci):
    specs = os_run_specs(ci)
    n = sum(len(s["tau"]) for s in ci["overstability"]["surveys"])
    assert len(specs) == n + 2 + len(ci["overstability"]["fig04b"]["omegaz"])
    assert all(isinstance(lx, int) and "." in oz and "." in tau for oz, tau, lx, _ in specs)


def test_check_config_runs_the_cross_key_checks(ci, tmp_path, capsys):
    import yaml

    bad = copy.deepcopy(ci)
    bad["table2"]["tau"] = 0.321
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad))
    schema = REPO / "workflow" / "schemas" / "config.schema.yaml"
    assert main(["check-config", str(path), "--schema", str(schema)]) == 2
    err = capsys.readouterr().err
    assert "config key 'table2.tau' = 0.321 is not in 'transport.tau'" in err


def _rule_blocks(text: str) -> list[str]:
    import re

    return [b for b in re.split(r"(?=^\s*rule\b|^use rule )", text, flags=re.M) if b.strip()]


def test_every_rule_declares_a_benchmark():
    """Every rule that runs a job records its benchmark (``rule all`` only collects)."""
    missing = []
    for path in sorted((REPO / "workflow" / "rules").glob("*.smk")):
        for block in _rule_blocks(path.read_text()):
            head = block.strip().splitlines()[0]
            if head.startswith(("rule", "use rule")) and "benchmark:" not in block:
                missing.append(f"{path.name}: {head}")
    assert not missing, missing


def test_figure_rules_come_from_one_mapping():
    text = (REPO / "workflow" / "rules" / "figures.smk").read_text()
    assert text.count("\n    rule:\n") == 1  # one generated rule, no hand-written copies
    for path in (REPO / "workflow" / "rules").glob("*.smk"):
        if path.name in ("figures.smk", "selfgravity.smk"):
            continue
        for name in ("fig06", "fig07", "fig13", "fig17", "fig02c", "fig03", "onset"):
            assert f"rule {name}:" not in path.read_text(), (path.name, name)


def test_gravity_cut_runs_take_their_own_radial_box(ci):
    """selfgravity.gravity_cut.lx_lambda sets the cut runs' box (default: the common one)."""
    sg = ci["selfgravity"]
    assert "lx_lambda" not in sg["gravity_cut"]
    runs = selfgravity_runs(ci)
    cut = [r for r in runs if r.gravity == "cut"]
    assert cut and all(r.lx_lambda == float(sg["lx_lambda"]) for r in cut)
    cfg = copy.deepcopy(ci)
    cfg["selfgravity"]["gravity_cut"]["lx_lambda"] = 3
    runs3 = selfgravity_runs(cfg)
    assert sorted(r.lx_lambda for r in runs3 if r.gravity == "cut") == [3.0] * len(cut)
    # the other runs keep theirs
    assert {r: n for r, n in runs3.items() if r.gravity != "cut"} == {
        r: n for r, n in runs.items() if r.gravity != "cut"
    }


def test_size_distribution_runs_take_their_own_radial_box(ci):
    """selfgravity.fig05.size_distribution.lx_lambda sets the size runs' box (default:
    fig05.lx_lambda); the onset survey keeps fig05's."""
    f5 = ci["selfgravity"]["fig05"]
    cfg = copy.deepcopy(ci)
    cfg["selfgravity"]["fig05"]["size_distribution"]["lx_lambda"] = 3
    for conf, lx_sizes in ((ci, float(f5["lx_lambda"])), (cfg, 3.0)):
        runs = list(selfgravity_runs(conf))
        sizes = [r for r in runs if r.sizes == "powerlaw"]
        survey = [r for r in runs if r.sizes == "mono" and r.tau in f5["tau"]]
        assert sizes and all(r.lx_lambda == lx_sizes for r in sizes)
        assert any(r.lx_lambda == float(f5["lx_lambda"]) for r in survey)


def test_wide_box_gives_the_main_series_at_its_densities_the_paper_box(ci):
    """selfgravity.wide_box: the runs of Figs. 1, 2a/b, 4a, 4b at the listed densities get
    wide_box.ly_lambda; every other run keeps ly_lambda, with the same orbits."""
    sg = ci["selfgravity"]
    assert "wide_box" not in sg
    runs = selfgravity_runs(ci)
    assert {r.ly_lambda for r in runs} == {float(sg["ly_lambda"])}
    rho = sg["fig04a"]["rho"][-1]
    cfg = copy.deepcopy(ci)
    cfg["selfgravity"]["wide_box"] = {"rho": [rho], "ly_lambda": 3}
    wide = selfgravity_runs(cfg)
    moved = {r._replace(ly_lambda=float(sg["ly_lambda"])): n for r, n in wide.items()}
    assert moved == runs  # the same runs and orbits, only the box changed
    changed = [r for r in wide if r.ly_lambda == 3.0]
    assert changed and all(
        r.rho == float(rho)
        and r.lx_lambda == float(sg["lx_lambda"])
        and r.gravity in ("full", "vertical")
        for r in changed
    )
    # the cut, Fig. 3's and Fig. 5's runs at the same density keep the common box
    assert all(r.ly_lambda == float(sg["ly_lambda"]) for r in wide if r.gravity == "cut")


def test_laptop_config_runs_the_main_series_in_the_paper_box():
    """The committed laptop products of Figs. 1, 2a/b, 4a, 4b are in 10 x 4 lambda_cr; the
    onset survey, the gravity cut and the size distributions keep 2 lambda_cr."""
    laptop = load_config(REPO / "config" / "laptop.yaml")
    sg = laptop["selfgravity"]
    runs = selfgravity_runs(laptop)
    main = {float(r) for r in sg["fig01"]["rho"] + sg["fig04a"]["rho"]} | {
        float(sg["fig02ab"]["rho"]),
        float(sg["fig04b"]["rho"]),
    }
    for r in runs:
        is_main = r.rho in main and r.lx_lambda == 10.0 and r.sizes == "mono" and r.tau == 1.4
        is_main = is_main and r.gravity != "cut" and r.law == "vc1.0"
        assert (r.ly_lambda == 4.0) == is_main, r


def test_the_workflow_compiles_the_kernels_before_any_job(capsys):
    """onstart runs `ringsim compile-kernels`, whose tiny runs are valid commands."""
    from ringsim.cli import build_parser
    from ringsim.cli.compile_kernels import WARM_UP_RUNS

    text = (REPO / "Snakefile").read_text()
    assert "onstart:" in text and "python -m ringsim compile-kernels" in text
    parser = build_parser()
    for argv in WARM_UP_RUNS:
        args = parser.parse_args([*argv, "--out", "x.nc"])
        assert callable(args.func)
