"""Paired A/B timing of two ringsim revisions: is a change faster, on a noisy machine?

On a shared VM the same run can vary by tens of per cent within an hour, so two benchmark
runs made one after the other say little about a change of a few per cent. This script
times the two revisions *alternately*, each run in a fresh process (kernels loaded from
their own warm cache), and reports the ratio new/old per round as a mean with its standard
error: the machine's drift cancels in each pair.

    python benchmarks/ab.py --old 5efcc68                 # HEAD's working tree vs 5efcc68
    python benchmarks/ab.py --old v1 --new v2 --cases 1:1000,2:1000,1:100000 --rounds 8

Each case ``tau:N`` relaxes ``--relax`` orbits and times ``--orbits`` orbits (CPU time of
the process; one core, single-threaded BLAS and numba), in microseconds per orbit per
particle. A revision is checked out into a temporary git worktree (removed at the end);
``--new`` defaults to the working tree itself. Both revisions also report the state hash
at the end of each case, so the table says whether the trajectories are the same bit for
bit. Results go to benchmarks/out/ab-<old>-<new>.json.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: one measurement, run in a fresh interpreter with the revision's src on PYTHONPATH
PROGRAM = r"""
import hashlib, sys, time
from ringsim.config import BoxConfig, RunConfig
from ringsim.engine import Simulation
tau, n, relax, orbits, seed = float(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), \
    float(sys.argv[4]), int(sys.argv[5])
cfg = RunConfig(box=BoxConfig(omegaz=3.6, tau=tau, n=n), seed=seed, frames_per_orbit=100)
sim = Simulation(cfg)
sim.run_intervals(max(1, round(relax * cfg.intervals_per_orbit)))
k = max(1, round(orbits * cfg.intervals_per_orbit))
t0 = time.process_time()
sim.run_intervals(k)
t = time.process_time() - t0
print(1e6 * t / (k / cfg.intervals_per_orbit) / n, hashlib.sha1(sim.state.tobytes()).hexdigest())
"""


def parse_cases(text: str) -> list[tuple[float, int]]:
    """``"1:1000,2:1000"`` -> [(1.0, 1000), (2.0, 1000)]."""
    cases = []
    for item in text.split(","):
        tau, _, n = item.partition(":")
        if not n:
            raise argparse.ArgumentTypeError(f"case {item!r} is not tau:N")
        cases.append((float(tau), int(n)))
    return cases


def paired_ratio(new: list[float], old: list[float]) -> tuple[float, float]:
    """Mean and standard error of new_i / old_i over the rounds."""
    ratios = [a / b for a, b in zip(new, old, strict=True)]
    err = statistics.stdev(ratios) / len(ratios) ** 0.5 if len(ratios) > 1 else float("nan")
    return statistics.mean(ratios), err


def measure(src: Path, tau: float, n: int, relax: float, orbits: float, seed: int):
    env = dict(
        os.environ,
        PYTHONPATH=str(src),
        OPENBLAS_NUM_THREADS="1",
        NUMBA_NUM_THREADS="1",
        OMP_NUM_THREADS="1",
        MKL_NUM_THREADS="1",
    )
    out = subprocess.run(
        [sys.executable, "-c", PROGRAM, str(tau), str(n), str(relax), str(orbits), str(seed)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    cost, digest = out.stdout.split()
    return float(cost), digest


def checkout(rev: str, parent: Path) -> Path:
    """A detached worktree of ``rev`` under ``parent``; returns its directory."""
    path = parent / rev.replace("/", "_")
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(path), rev], check=True
    )
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], epilog="Example: python benchmarks/ab.py --old HEAD~1"
    )
    parser.add_argument("--old", required=True, help="git revision of the baseline")
    parser.add_argument("--new", default=None, help="git revision to test (default: working tree)")
    parser.add_argument(
        "--cases",
        type=parse_cases,
        default=parse_cases("1:1000,2:1000"),
        help="comma-separated tau:N (default 1:1000,2:1000)",
    )
    parser.add_argument("--relax", type=float, default=3.0, help="orbits before timing (3)")
    parser.add_argument("--orbits", type=float, default=3.0, help="orbits timed (3)")
    parser.add_argument("--rounds", type=int, default=8, help="paired rounds (8)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default=None, help="JSON output (default benchmarks/out/)")
    args = parser.parse_args(argv)
    if args.rounds < 2:
        parser.error("--rounds must be at least 2 (a standard error needs two pairs)")

    with tempfile.TemporaryDirectory(prefix="ringsim-ab-") as tmp:
        trees = {"old": checkout(args.old, Path(tmp))}
        trees["new"] = checkout(args.new, Path(tmp)) if args.new else ROOT
        try:
            for label, tree in trees.items():  # warm each tree's kernel cache
                print(f"warming {label} ({tree}) ...", file=sys.stderr, flush=True)
                measure(tree / "src", 1.0, 200, 0.1, 0.1, args.seed)
            results = {f"{tau}:{n}": {"old": [], "new": [], "hash": {}} for tau, n in args.cases}
            for r in range(args.rounds):
                order = ["old", "new"] if r % 2 == 0 else ["new", "old"]
                for tau, n in args.cases:
                    cell = results[f"{tau}:{n}"]
                    for label in order:
                        cost, digest = measure(
                            trees[label] / "src", tau, n, args.relax, args.orbits, args.seed
                        )
                        cell[label].append(cost)
                        cell["hash"][label] = digest
                line = "  ".join(
                    f"{k}: {v['old'][-1]:.1f}/{v['new'][-1]:.1f}" for k, v in results.items()
                )
                print(
                    f"round {r + 1}/{args.rounds} (old/new us/orbit/N)  {line}",
                    file=sys.stderr,
                    flush=True,
                )
        finally:
            for tree in trees.values():
                if tree != ROOT:
                    subprocess.run(
                        ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)],
                        check=False,
                    )

    print(
        f"old {args.old}, new {args.new or 'working tree'}; relax {args.relax}, "
        f"timed {args.orbits} orbits, {args.rounds} paired rounds"
    )
    header = f"{'tau:N':>10}  {'old us/orb/N':>13}  {'new us/orb/N':>13}  {'new/old':>16}"
    print(header + "  same trajectory")
    for key, cell in results.items():
        mean, err = paired_ratio(cell["new"], cell["old"])
        cell["ratio"], cell["ratio_err"] = mean, err
        same = cell["hash"]["old"] == cell["hash"]["new"]
        cell["same_trajectory"] = same
        print(
            f"{key:>10}  {statistics.median(cell['old']):13.1f}  "
            f"{statistics.median(cell['new']):13.1f}  {mean:8.3f} +- {err:.3f}  "
            f"{'yes' if same else 'no'}"
        )
    name = f"ab-{args.old}-{args.new or 'worktree'}.json".replace("/", "_")
    out = Path(args.out) if args.out else ROOT / "benchmarks" / "out" / name
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(
        json.dumps(
            {
                "args": {k: v for k, v in vars(args).items() if k != "cases"},
                "cases": [list(c) for c in args.cases],
                "results": results,
            },
            indent=1,
        )
    )
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
