"""The workflow on SLURM: the profile's checks, and a real one-node SLURM on localhost.

``scripts/slurm-local.sh`` installs Debian's SLURM, munge and MariaDB when they are
missing, brings up munged, MariaDB, slurmdbd, slurmctld and slurmd, runs Table I of
config/slurm-test.yaml through ``--profile workflow/profiles/slurm`` and through the
local executor, and checks that the tables are equal and that the heat run, stopped by
SLURM at its 1-minute limit (SIGTERM), resumed from its checkpoint in the retry. It
needs root and apt-get (or the packages); CI runs it (root, a fresh Debian machine).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SCRIPT = REPO / "scripts" / "slurm-local.sh"
PROFILE = REPO / "workflow" / "profiles" / "slurm" / "config.yaml"
PACKAGES = ("slurm-wlm", "slurmdbd", "munge", "mariadb-server")


def _snakemake_cmd() -> list[str]:
    exe = Path(sys.executable).parent / "snakemake"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "snakemake"]


def _local_profile(tmp_path: Path) -> Path:
    """The SLURM profile with the local executor (the plugin is an optional extra)."""
    local = tmp_path / "profile"
    local.mkdir(exist_ok=True)
    text = PROFILE.read_text().replace("executor: slurm", "executor: local")
    (local / "config.yaml").write_text(text)
    return local


def _dry_run(tmp_path: Path, env_extra: dict, *args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("RINGSIM_SLURM_")}
    env.update(env_extra)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    work = tmp_path / "work"
    work.mkdir(exist_ok=True)
    return subprocess.run(
        [
            *_snakemake_cmd(),
            "--snakefile",
            str(REPO / "Snakefile"),
            "--directory",
            str(work),
            "-n",
            *args,
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


def test_profile_takes_account_and_partition_from_the_environment():
    profile = yaml.safe_load(PROFILE.read_text())
    res = profile["default-resources"]
    assert res["slurm_account"] == "$RINGSIM_SLURM_ACCOUNT"
    assert res["slurm_partition"] == "$RINGSIM_SLURM_PARTITION"
    assert profile["retries"] >= 1  # a timed-out simulation resumes in its retry


def test_dry_run_without_account_says_so(tmp_path):
    """The profile without RINGSIM_SLURM_ACCOUNT/PARTITION: an error naming both, no jobs."""
    res = _dry_run(tmp_path, {}, "--profile", str(_local_profile(tmp_path)))
    out = res.stdout + res.stderr
    assert res.returncode != 0, out
    assert "RINGSIM_SLURM_ACCOUNT" in out and "RINGSIM_SLURM_PARTITION" in out, out
    res = _dry_run(
        tmp_path, {"RINGSIM_SLURM_ACCOUNT": "abc"}, "--profile", str(_local_profile(tmp_path))
    )
    out = res.stdout + res.stderr
    assert res.returncode != 0 and "RINGSIM_SLURM_PARTITION" in out, out
    assert "RINGSIM_SLURM_ACCOUNT=" not in out, out


def test_dry_run_with_account_and_cost_model_runtimes(tmp_path):
    """Set: the dry run passes; steady jobs get the cost model's runtime, not 720 min."""
    env = {"RINGSIM_SLURM_ACCOUNT": "abc", "RINGSIM_SLURM_PARTITION": "short"}
    res = _dry_run(tmp_path, env, "--profile", str(_local_profile(tmp_path)))
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-3000:]
    assert "slurm_account=abc" in out and "slurm_partition=short" in out
    sys.path.insert(0, str(REPO / "benchmarks"))
    import workflow_cost

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    st = cfg["steady"]
    jobs = re.findall(
        r"rule steady_simulate:\n(?:.*\n)*?\s+wildcards: oz=([\d.]+), tau=([\d.]+), seed=\d+\n"
        r"\s+resources: .*?runtime=(\d+)",
        out,
    )
    assert len(jobs) == len(st["omegaz"]) * len(st["tau"]) * len(st["seeds"])
    for oz, tau, minutes in jobs:
        seconds = workflow_cost.orbit_cost(float(tau), st["n"], float(oz)) * (
            st["orbits"] + st["relax"]
        )
        expected = max(10, -(-3 * seconds // 60))
        assert int(minutes) == expected, (oz, tau, minutes, expected)
    assert max(int(m) for _, _, m in jobs) < 720


def _cannot_run_slurm() -> str | None:
    if os.geteuid() != 0:
        return "scripts/slurm-local.sh needs root (it installs packages and starts daemons)"
    installed = (
        all(
            subprocess.run(
                ["dpkg-query", "-W", "-f=${Status}", p], capture_output=True, text=True
            ).stdout.endswith("install ok installed")
            for p in PACKAGES
        )
        if shutil.which("dpkg-query")
        else False
    )
    if not installed and shutil.which("apt-get") is None:
        return f"neither the Debian packages {PACKAGES} nor apt-get to install them"
    for f in ("slurm.conf", "slurmdbd.conf"):
        path = Path("/etc/slurm") / f
        if path.exists() and "ringsim scripts/slurm-local.sh" not in path.read_text()[:200]:
            return f"{path} belongs to a real SLURM on this machine: not starting another"
    return None


def test_workflow_on_a_local_slurm():
    """Table I through --executor slurm equals the local run; a timed-out job resumes."""
    reason = _cannot_run_slurm()
    if reason:
        pytest.skip(reason)
    start = time.monotonic()
    res = subprocess.run(
        ["bash", str(SCRIPT)], cwd=REPO, capture_output=True, text=True, timeout=1500
    )
    elapsed = time.monotonic() - start
    out = res.stdout + res.stderr
    print(out[-4000:])
    print(f"scripts/slurm-local.sh: {elapsed:.0f} s")
    assert res.returncode == 0, out[-6000:]
    assert re.search(r"\d+ tables equal \(SLURM run = local run\)", out), out[-3000:]
    assert "TIMEOUT" in out and "resumed from" in out, out[-3000:]
    assert "all checks passed" in out
    # everything it started is stopped, and its configs are gone
    assert not Path("/etc/slurm/slurm.conf").exists()
    left = subprocess.run(["pgrep", "-x", "slurmctld"], capture_output=True, text=True)
    assert left.stdout.strip() == "", left.stdout


def test_slurm_test_config_is_valid(tmp_path):
    """config/slurm-test.yaml (what scripts/slurm-local.sh runs) passes validation, and
    its heat run gets the 1-minute limit in the first attempt (the SIGTERM test)."""
    cfg = REPO / "config" / "slurm-test.yaml"
    res = _dry_run(
        tmp_path, {}, "results/figures/table1.csv", "--cores", "1", "--configfile", str(cfg)
    )
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-3000:]
    heat = re.search(r"rule heat_simulate:\n(?:.*\n)*?\s+resources: .*?runtime=(\d+)", out)
    assert heat and heat.group(1) == "1", out[-3000:]
