"""The steady-state command line: output contents, checkpoint/resume, bad input."""

import numpy as np
import pytest
import xarray as xr

from ringsim.cli import main
from ringsim.config import BoxConfig, RunConfig
from ringsim.experiments.common import Runner
from ringsim.experiments.steady import run_steady, run_steady_full

ARGS = [
    "--omegaz",
    "3.6",
    "--tau",
    "0.5",
    "--n",
    "200",
    "--relax",
    "1",
    "--orbits",
    "2",
    "--seed",
    "3",
    "--progress",
    "0",
]


def test_steady_writes_every_contract_variable(tmp_path):
    out = tmp_path / "run.nc"
    assert main(["steady", *ARGS, "--block-orbits", "0.5", "--out", str(out)]) == 0
    ds = xr.open_dataset(out)
    for name in [
        "T",
        "p",
        "p_local",
        "p_nonlocal",
        "pl_over_p",
        "nu",
        "nu_local",
        "nu_nonlocal",
        "wc_over_omega",
        "gamma_sim",
        "c1",
        "c2",
        "c3",
        "delta",
    ]:
        assert name in ds and f"{name}_err" in ds, name
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
        assert np.isfinite(float(ds[name]))
    assert ds["T_series"].dims == ("orbit",) and ds["T_series"].size == 3
    assert int(ds["overlap_count"]) == 0 and float(ds["max_overlap_depth"]) < 1e-9
    assert float(ds["wall_time_s"]) > 0 and float(ds["n_impacts"]) > 0
    for key in ("ringsim_version", "git_commit", "config", "seed", "created"):
        assert key in ds.attrs
    assert ds["loc_sums"].dims == ("interval", "zone", "loc_column")
    assert not (tmp_path / "run.nc.ckpt.npz").exists()  # removed once the result is safe
    # p = p_local + p_nonlocal and p_local = tau T hold exactly
    assert float(ds.p) == pytest.approx(float(ds.p_local) + float(ds.p_nonlocal))
    assert float(ds.p_local) == pytest.approx(float(ds.tau) * float(ds["T"]))
    # measure re-derives the same scalars from the raw sums
    m = tmp_path / "m.nc"
    assert main(["measure", str(out), "--out", str(m), "--block-orbits", "0.5"]) == 0
    dm = xr.open_dataset(m)
    assert float(dm["nu"]) == pytest.approx(float(ds["nu"]), rel=1e-12)


def test_killed_run_resumes_bit_identically(tmp_path):
    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=0.5, n=200), seed=3)
    full, _ = run_steady_full(cfg, 2.0, 1.0, 0.5, None, 1e9, 0)
    ckpt = tmp_path / "c.npz"
    # a first attempt that dies after 23 intervals, having checkpointed there
    first = Runner(cfg, ckpt, {"experiment": "steady", "orbits": 2.0, "relax": 1.0}, 1e9, 0)
    first.run_to(23)
    first.save()
    del first
    resumed, runner = run_steady_full(cfg, 2.0, 1.0, 0.5, ckpt, 1e9, 0)
    assert runner.resumed
    for name in ("loc_sums", "coll_sums", "T", "nu", "wc_over_omega"):
        assert np.array_equal(full[name].values, resumed[name].values), name


def test_checkpoint_of_another_configuration_is_refused(tmp_path):
    ckpt = tmp_path / "c.npz"
    cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=0.5, n=200), seed=3)
    r = Runner(cfg, ckpt, {"experiment": "steady"}, 1e9, 0)
    r.run_to(1)
    r.save()
    other = RunConfig(box=BoxConfig(omegaz=3.6, tau=0.5, n=200), seed=4)
    with pytest.raises(ValueError, match="different configuration"):
        Runner(other, ckpt, {"experiment": "steady"}, 1e9, 0)


def test_run_steady_api_matches_seed_determinism():
    a = run_steady(3.6, 0.5, 200, 1.0, 0.5, seed=2, block_orbits=0.5)
    b = run_steady(3.6, 0.5, 200, 1.0, 0.5, seed=2, block_orbits=0.5)
    assert float(a["T"]) == float(b["T"]) and float(a["n_impacts"]) == float(b["n_impacts"])


@pytest.mark.parametrize(
    "bad,message",
    [
        (["--tau", "-1"], "tau must be > 0, got -1.0"),
        (["--tau", "0"], "tau must be > 0, got 0.0"),
        (["--omegaz", "0.5"], "must be >= 1, got 0.5"),
        (["--n", "60", "--tau", "5"], "n = 60 is too small for tau = 5.0"),
        (["--relax", "0.033"], "--relax = 0.033 orbits is not a whole number"),
    ],
)
def test_bad_cli_values_are_rejected_with_the_value(bad, message, tmp_path, capsys):
    args = [
        "steady",
        "--n",
        "200",
        "--orbits",
        "1",
        "--relax",
        "0",
        *bad,
        "--out",
        str(tmp_path / "x.nc"),
    ]
    assert main(args) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x.nc").exists()


def test_unknown_law_is_rejected(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["steady", "--law", "foo", "--out", str(tmp_path / "x.nc")])
    assert exc.value.code == 2
    assert "invalid choice: 'foo'" in capsys.readouterr().err


def test_every_option_shows_its_parser_default_once():
    """One source of defaults: each option's help states the default at most once, and
    where the help does not describe it in words, the formatter states the parser's."""
    import argparse
    import re

    from ringsim import cli

    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, p in sub.choices.items():
        formatter = p._get_formatter()
        for action in p._actions:
            if not action.option_strings or action.help in (None, argparse.SUPPRESS):
                continue
            text = " ".join(formatter._format_action(action).split())
            assert len(re.findall(r"\(default", text)) <= 1, (name, text)
            shown = action.default not in (None, argparse.SUPPRESS) and action.nargs != 0
            if "default" not in action.help and shown and not action.required:
                # no hand-written default: the formatter states the parser's
                assert f"(default: {action.default})" in text, (name, text)


def test_frames_per_orbit_default_is_one_constant():
    import inspect

    from ringsim import cli
    from ringsim.experiments.overstability import run_overstability_full
    from ringsim.experiments.selfgravity import run_selfgravity

    # one source: the dataclass; every command and run function takes it from there
    assert RunConfig.frames_per_orbit == 100
    parser = cli.build_parser()
    for command in ("steady", "bulk", "heat", "tderiv", "overstability", "selfgravity"):
        args = parser.parse_args([command, "--out", "x.nc"])
        assert args.frames_per_orbit == RunConfig.frames_per_orbit, command
    for run in (run_steady, run_overstability_full, run_selfgravity):
        default = inspect.signature(run).parameters["frames_per_orbit"].default
        assert default == RunConfig.frames_per_orbit, run.__name__
