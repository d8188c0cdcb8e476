"""The command line as a user meets it: bad input caught before any work, signals,
file modes, locking, the memory guard and help texts that say one thing."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from ringsim import cli
from ringsim.config import BoxConfig, RunConfig
from ringsim.experiments import common
from ringsim.io import OutputLock

TINY = ["--omegaz", "3.6", "--tau", "0.5", "--n", "200", "--relax", "1", "--progress", "0"]
SUBCOMMANDS = ["steady", "measure", "bulk", "heat", "tderiv", "overstability", "onset"]
SUBCOMMANDS += ["bulk-fit", "heat-fit", "tderiv-fit", "combine", "stability"]


@pytest.fixture
def no_simulation(monkeypatch):
    """Any attempt to build a Simulation fails loudly: the checks must come first."""

    def refuse(*_a, **_k):
        raise AssertionError("a simulation was started before the arguments were checked")

    monkeypatch.setattr(common, "Simulation", refuse)


def _run(argv, capsys):
    rc = cli.main(argv)
    return rc, capsys.readouterr().err


# ----------------------------------------------------------------- checks before work
@pytest.mark.parametrize(
    "extra,message",
    [
        (["--orbits", "2", "--block-orbits", "0"], "--block-orbits"),
        (["--orbits", "2", "--block-orbits", "5"], "at least two error blocks"),
        (["--orbits", "2", "--block-orbits", "0.01"], "at least one collection interval"),
        (["--tau", "inf", "--orbits", "2"], "tau must be a finite number"),
        (["--n", "10", "--orbits", "2"], "must be >= 50"),
    ],
)
def test_bad_values_fail_before_the_first_impact(extra, message, tmp_path, capsys, no_simulation):
    out = tmp_path / "x.nc"
    try:
        rc, err = _run(["steady", *TINY, *extra, "--out", str(out)], capsys)
    except SystemExit as exc:  # argparse type errors
        rc, err = exc.code, capsys.readouterr().err
    assert rc == 2
    assert message in err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_unwritable_out_is_named_before_the_run(tmp_path, capsys, no_simulation):
    rc, err = _run(["steady", *TINY, "--orbits", "2", "--out", "/proc/x.nc"], capsys)
    assert rc == 2 and "--out /proc/x.nc" in err and ".tmp" not in err


def test_out_in_a_missing_directory_is_refused_not_created(tmp_path, capsys, no_simulation):
    out = tmp_path / "nonexistent" / "x.nc"
    rc, err = _run(["steady", *TINY, "--orbits", "2", "--out", str(out)], capsys)
    assert rc == 2 and "does not exist" in err and "--out" in err
    assert not out.parent.exists()


def test_out_that_is_a_directory_is_refused(tmp_path, capsys, no_simulation):
    rc, err = _run(["steady", *TINY, "--orbits", "2", "--out", str(tmp_path)], capsys)
    assert rc == 2 and "is a directory" in err


def test_second_writer_of_the_same_out_is_refused(tmp_path, capsys, no_simulation):
    out = tmp_path / "x.nc"
    with OutputLock(out):
        rc, err = _run(["steady", *TINY, "--orbits", "2", "--out", str(out)], capsys)
    assert rc == 2 and "being written by another ringsim run" in err
    assert not (tmp_path / "x.nc.lock").exists()  # released and removed by its holder


def test_memory_guard_refuses_a_run_that_cannot_fit(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(common, "available_memory", lambda: 8 * 2**30)
    cfg = RunConfig(box=BoxConfig(n=10_000_000, tau=1.0))
    assert common.estimated_memory(cfg) > 8 * 2**30
    out = tmp_path / "x.nc"
    argv = ["steady", "--n", "10000000", "--orbits", "4", "--relax", "0", "--out", str(out)]
    rc, err = _run(argv, capsys)
    assert rc == 2 and "GiB of memory" in err and "8.0 GiB is available" in err


def test_memory_estimate_is_modest_for_ordinary_runs():
    cfg = RunConfig(box=BoxConfig(n=100_000, tau=1.0))
    assert common.estimated_memory(cfg, total_intervals=20 * 330) < 2 * 2**30


# ----------------------------------------------------------------- inputs of analyses
def test_non_netcdf_input_names_the_file(tmp_path, capsys):
    bad = tmp_path / "notes.txt"
    bad.write_text("not a dataset\n")
    for argv in (
        ["measure", str(bad), "--out", str(tmp_path / "m.nc")],
        ["onset", str(bad), "--out", str(tmp_path / "o.nc")],
        ["combine", str(bad), "--out", str(tmp_path / "c.nc")],
    ):
        rc, err = _run(argv, capsys)
        assert rc == 2 and str(bad) in err and "Traceback" not in err, argv


def test_measure_reports_what_it_wrote(tmp_path, capsys):
    run = tmp_path / "run.nc"
    argv = ["steady", *TINY, "--orbits", "2", "--block-orbits", "0.5", "--out", str(run)]
    assert cli.main(argv) == 0
    capsys.readouterr()
    m = tmp_path / "m.nc"
    assert cli.main(["measure", str(run), "--out", str(m), "--block-orbits", "0.5"]) == 0
    out = capsys.readouterr().out
    assert f"wrote {m}" in out and "T = " in out and "nu = " in out
    rc, err = _run(["measure", str(run), "--out", str(m), "--block-orbits", "5"], capsys)
    assert rc == 2 and "two error blocks" in err


# ----------------------------------------------------------------- file modes
def test_results_are_readable_by_the_group(tmp_path):
    old = os.umask(0o022)
    try:
        run = tmp_path / "run.nc"
        argv = ["steady", *TINY, "--orbits", "2", "--block-orbits", "0.5", "--out", str(run)]
        assert cli.main(argv) == 0
        assert (run.stat().st_mode & 0o777) == 0o644
        from ringsim.io import save_checkpoint

        ck = tmp_path / "c.npz"
        save_checkpoint(ck, {"a": np.zeros(3)}, {})
        assert (ck.stat().st_mode & 0o777) == 0o644
    finally:
        os.umask(old)


# ----------------------------------------------------------------- signals
LONG = ["--omegaz", "3.6", "--tau", "1.0", "--n", "1000", "--relax", "0", "--orbits", "40"]
LONG += ["--block-orbits", "2", "--seed", "4"]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_writes_a_checkpoint_and_the_rerun_resumes(signum, tmp_path):
    out = tmp_path / "run.nc"
    argv = [sys.executable, "-m", "ringsim", "steady", *LONG, "--out", str(out)]
    proc = subprocess.Popen(
        [*argv, "--progress", "0.05"], stderr=subprocess.PIPE, text=True, cwd=tmp_path
    )
    # wait until the run loop reports progress, then interrupt it
    first = proc.stderr.readline()
    assert "orbits" in first and "%" in first and "remaining" in first, first
    proc.send_signal(signum)
    err = first + proc.stderr.read()
    rc = proc.wait(timeout=120)
    assert rc == 128 + signum, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert signal.Signals(signum).name in last and "rerun the same command to resume" in last
    ckpt = tmp_path / "run.nc.ckpt.npz"
    assert ckpt.exists() and not out.exists()
    # the same command resumes and gives exactly the uninterrupted result
    resumed = subprocess.run(
        [*argv, "--progress", "0"], capture_output=True, text=True, cwd=tmp_path, timeout=300
    )
    assert resumed.returncode == 0, resumed.stderr
    assert "resumed from" in resumed.stderr
    ref = tmp_path / "ref.nc"
    argv_ref = [a if a != str(out) else str(ref) for a in argv]
    subprocess.run([*argv_ref, "--progress", "0"], check=True, capture_output=True, timeout=300)
    with xr.open_dataset(out) as a, xr.open_dataset(ref) as b:
        assert np.array_equal(a["loc_sums"].values, b["loc_sums"].values)
        assert np.array_equal(a["coll_sums"].values, b["coll_sums"].values)
    assert not ckpt.exists()


def test_signal_outside_the_run_loop_stops_without_traceback(tmp_path):
    # the onset analysis has no run loop: a SIGTERM stops it at once, cleanly
    code = (
        "import os, signal, sys\n"
        "from ringsim import cli\n"
        "from ringsim.cli import measure\n"
        "def slow(args):\n"
        "    os.kill(os.getpid(), signal.SIGTERM)\n"
        "    import time; time.sleep(5)\n"
        "    return 0\n"
        "measure._main = slow\n"
        f"sys.exit(cli.main(['measure', 'x.nc', '--out', {str(tmp_path / 'm.nc')!r}]))\n"
    )
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, proc.stderr
    assert "Traceback" not in proc.stderr and "SIGTERM" in proc.stderr
    assert time.perf_counter() - t0 < 30


# ----------------------------------------------------------------- help texts
def _help(command: str) -> str:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices[command].format_help()


@pytest.mark.parametrize("command", SUBCOMMANDS)
def test_help_states_each_default_once(command):
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    p = sub.choices[command]
    formatter = p._get_formatter()
    for action in p._actions:
        if not action.option_strings or action.help is None:
            continue
        text = formatter._expand_help(action)  # the help line exactly as printed
        assert text.lower().count("default") <= 1, (command, action.dest, text)
        assert not re.search(r"\(default [0-9]", text), (command, action.dest, text)
        if action.required:
            assert "(default: None)" not in _help(command)


def test_help_has_no_unused_options_and_consistent_units():
    tderiv = _help("tderiv")
    assert "--orbits" not in tderiv
    assert "--velocity-amplitude" in _help("bulk") and "--amplitude " not in _help("bulk")
    heat = _help("heat")
    assert "--vc-amplitude" in heat and "dimensionless" in heat
    assert "r Omega" in _help("overstability").split("--seed-amplitude")[-1][:200]


def test_stability_defaults_to_the_simulations_omegaz(capsys):
    assert cli.main(["stability", "--tau", "1.0", "--json"]) == 0
    assert "growth_rate" in capsys.readouterr().out


def test_seed_amplitude_is_in_r_omega():
    parser = cli.build_parser()
    args = parser.parse_args(["overstability", "--out", "x.nc"])
    assert args.seed_amplitude == pytest.approx(2e-4 / 1.945e-4)


def test_a_subcommand_that_fails_to_import_is_an_error(monkeypatch):
    monkeypatch.setattr(cli, "SUBCOMMAND_MODULES", (*cli.SUBCOMMAND_MODULES, "ringsim.nope"))
    with pytest.raises(ModuleNotFoundError):
        cli.build_parser()


@pytest.mark.parametrize("value", ["0", "-2", "1.5"])
def test_selfgravity_thread_count_is_checked_before_any_work(value, tmp_path, capsys):
    out = tmp_path / "x.nc"
    with pytest.raises(SystemExit) as exc:
        cli.main(["selfgravity", "--threads", value, "--out", str(out)])
    assert exc.value.code == 2
    assert "argument --threads: must be" in capsys.readouterr().err
    assert not out.exists()
