"""Rerun the Table I steady states of a config and compare them with the committed table.

An engine change that is not bit for bit the same (a different rounding anywhere) gives
new, statistically independent trajectories; its steady states must then agree with the
committed ones within their errors. This reruns every (Omega_z, tau) cell of the config's
``table1`` section with the config's ``steady`` settings (N, orbits, relaxation, error
blocks, seeds, law), combines the seeds as ``ringsim combine`` does (unweighted mean; error
the larger of the propagated and the scatter estimate) and compares each steady quantity
with the committed ``figures/table1.csv``:

    z = (X_new - X_committed) / sqrt(err_new^2 + err_committed^2)

For independent runs z is about standard normal: among the 75 values of the laptop
config's 15 cells a few beyond 2 are expected, beyond 3 rarely, beyond 4 never.

    python benchmarks/steady_check.py --config config/laptop.yaml --jobs 2

Prints the table of z values and writes it, with the runs' settings and the code's
commit, to benchmarks/out/steady-check-<commit>.json. Exit status 1 if any |z| > 4.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
#: the steady quantities of Table I (columns of figures/table1.csv, each with ``_err``)
QUANTITIES = ["wc_over_omega", "T", "p", "pl_over_p", "nu"]


def one_run(job: dict) -> dict:
    """One steady run: its scalars and their errors."""
    from ringsim.experiments.steady import run_steady

    ds = run_steady(
        job["omegaz"], job["tau"], job["n"], job["orbits"], job["relax"], job["seed"],
        law=job["law"], vc_ratio=job["vc_ratio"], block_orbits=job["block_orbits"],
    )  # fmt: skip
    out = dict(job)
    for q in QUANTITIES:
        out[q] = float(ds[q])
        out[q + "_err"] = float(ds[q + "_err"])
    return out


def combine_seeds(runs: list[dict], q: str) -> tuple[float, float]:
    """Mean over seeds and max(propagated error, seed scatter / sqrt(n)) (ringsim.combine)."""
    x = np.array([r[q] for r in runs])
    e = np.array([r[q + "_err"] for r in runs])
    err = np.sqrt(np.sum(e**2)) / x.size
    if x.size >= 2:
        err = max(err, np.std(x, ddof=1) / np.sqrt(x.size))
    return float(x.mean()), float(err)


def committed_table(path: Path) -> dict:
    """(omegaz, tau) -> row of the committed table1.csv."""
    import csv

    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    return {
        (float(row["omegaz_over_omega"]), float(row["tau"])): row for row in csv.DictReader(lines)
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", default="config/laptop.yaml", help="workflow config")
    parser.add_argument(
        "--table", default="figures/table1.csv", help="committed table to compare with"
    )
    parser.add_argument("--jobs", type=int, default=2, help="runs at once (one core each)")
    parser.add_argument("--out", default=None, help="JSON output (default benchmarks/out/)")
    args = parser.parse_args(argv)

    from ringsim.provenance import git_commit

    cfg = yaml.safe_load((ROOT / args.config).read_text())
    st, t1 = cfg["steady"], cfg["table1"]
    jobs = [
        {
            "omegaz": float(oz),
            "tau": float(tau),
            "n": int(st["n"]),
            "orbits": float(st["orbits"]),
            "relax": float(st["relax"]),
            "block_orbits": float(st["block_orbits"]),
            "seed": int(seed),
            "law": st["law"],
            "vc_ratio": float(st["vc_ratio"]),
        }  # fmt: skip
        for oz in t1["omegaz"]
        for tau in t1["tau"]
        for seed in st["seeds"]
    ]
    print(f"{len(jobs)} runs on {args.jobs} processes ...", file=sys.stderr, flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        runs = list(pool.map(one_run, jobs))
    table = committed_table(ROOT / args.table)
    rows = []
    for oz in t1["omegaz"]:
        for tau in t1["tau"]:
            cell = [r for r in runs if r["omegaz"] == float(oz) and r["tau"] == float(tau)]
            old = table[(float(oz), float(tau))]
            row = {"omegaz": float(oz), "tau": float(tau)}
            for q in QUANTITIES:
                x, e = combine_seeds(cell, q)
                x0, e0 = float(old[q]), float(old[q + "_err"])
                row[q] = x
                row[q + "_err"] = e
                row[q + "_z"] = (x - x0) / np.hypot(e, e0)
            rows.append(row)
    z = np.array([[row[q + "_z"] for q in QUANTITIES] for row in rows])
    print("Omega_z/Omega  tau  " + "  ".join(f"{q:>14}" for q in QUANTITIES))
    for row in rows:
        print(
            f"{row['omegaz']:13.1f} {row['tau']:4.2f}  "
            + "  ".join(f"{row[q + '_z']:+14.2f}" for q in QUANTITIES)
        )
    summary = {
        "values": int(z.size),
        "beyond_2": int(np.sum(np.abs(z) > 2)),
        "beyond_3": int(np.sum(np.abs(z) > 3)),
        "beyond_4": int(np.sum(np.abs(z) > 4)),
        "mean_z": float(z.mean()),
        "rms_z": float(np.sqrt(np.mean(z**2))),
    }
    print(
        f"z: {summary['values']} values, rms {summary['rms_z']:.2f}, mean {summary['mean_z']:+.2f};"
        f" |z| > 2: {summary['beyond_2']}, > 3: {summary['beyond_3']}, > 4: {summary['beyond_4']}"
    )
    commit = git_commit() or "unknown"
    default = ROOT / "benchmarks" / "out" / f"steady-check-{commit[:7]}.json"
    out = Path(args.out) if args.out else default
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(
        json.dumps(
            {
                "config": args.config,
                "table": args.table,
                "commit": commit,
                "summary": summary,
                "cells": rows,
                "runs": runs,
            },
            indent=1,
        )  # fmt: skip
    )
    print(f"wrote {out}", file=sys.stderr)
    return 1 if summary["beyond_4"] else 0


if __name__ == "__main__":
    sys.exit(main())
