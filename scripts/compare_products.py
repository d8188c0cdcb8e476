"""Rebuild the paper products from existing results and compare two builds.

    python scripts/compare_products.py build TREE OUT [--configfile config/ci.yaml]
    python scripts/compare_products.py compare OLD NEW [--skip betacr]

``build`` runs the product rules of the workflow in the checkout TREE (its ``src`` on
PYTHONPATH, the interpreter running this script) over the results already in
``TREE/results`` (nothing is simulated: the simulation outputs must be there), with
``scripts/product_data`` on PYTHONPATH so that every saved figure also writes its plotted
data (``FILE.data.json``), and copies the products to OUT. ``compare`` checks that the
tables of two such folders are equal line for line (provenance comment lines aside: they
name commits and times) and that the figures' plotted data are equal (to 1e-9 relative),
and prints one line per product; the exit status is 1 if any product differs.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: rules that make products from results only (no simulation), and the files they write
PRODUCT_RULES = [
    "coefficients",
    "table1",
    "table2",
    "fig06",
    "fig07",
    "fig08",
    "fig09",
    "fig10",
    "fig11",
    "fig12",
    "fig13",
    "fig14",
    "fig15",
    "fig16",
    "fig17",
    "fig02c",
    "fig03",
    "fig04b",
    "onset",
    "betacr",
]
#: rules rerun with the products (not targets: they have wildcards) that make their inputs
#: from results only: the inputs of Figs. 7, 8 and 10, the example bulk, heat and tderiv
#: runs' fits
INPUT_RULES = ["transport_fit"]
#: the text products (compared line by line)
TEXT_SUFFIXES = (".csv", ".md", ".tex")
#: provenance lines of the text products (commits, times, input lists)
PROVENANCE_PREFIXES = ("#", "<!--", "%", "> ")


def build(tree: Path, out: Path, configfile: str) -> int:
    tree = tree.resolve()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE / "product_data"), str(tree / "src")])
    env["RINGSIM_FIGURE_DATA"] = "1"
    env["RINGSIM_GIT_COMMIT"] = "compare-products"
    snakemake = Path(sys.executable).with_name("snakemake")
    cmd = [
        str(snakemake),
        "--configfile",
        configfile,
        "--cores",
        "1",
        "--forcerun",
        *INPUT_RULES,
        *PRODUCT_RULES,
        "--rerun-triggers",
        "mtime",
        "--",
        *PRODUCT_RULES,  # the rules as targets: every file they write
    ]
    print(" ".join(cmd))
    rc = subprocess.call(cmd, cwd=tree, env=env)
    if rc:
        return rc
    out.mkdir(parents=True, exist_ok=True)
    for src in (tree / "results" / "figures").iterdir():
        if src.is_file():
            shutil.copy2(src, out / src.name)
    shutil.copy2(tree / "results" / "stability" / "coefficients.csv", out / "coefficients.csv")
    return 0


def _text_lines(path: Path) -> list[str]:
    return [
        line
        for line in path.read_text().splitlines()
        if not line.lstrip().startswith(PROVENANCE_PREFIXES)
    ]


def _equal(a, b, rtol: float = 1e-9) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k], rtol) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_equal(x, y, rtol) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float):
        return math.isclose(a, b, rel_tol=rtol, abs_tol=1e-300)
    return a == b


def compare(old: Path, new: Path, skip: list[str]) -> int:
    """Compare every product of the build OLD with its namesake in NEW."""
    bad = 0
    for a in sorted(old.iterdir()):
        name = a.name
        if any(name.startswith(s) for s in skip):
            continue
        b = new / name
        if a.suffix in TEXT_SUFFIXES:
            what, same = "text, provenance lines aside", None
            if b.exists():
                same = _text_lines(a) == _text_lines(b)
        elif name.endswith(".data.json"):
            what, same = "plotted data", None
            if b.exists():
                same = _equal(json.loads(a.read_text()), json.loads(b.read_text()))
        else:
            continue  # PDF and PNG bytes hold times and commits: their data are compared
        label = "MISSING" if same is None else "same" if same else "DIFFERS"
        print(f"{label} {name.removesuffix('.data.json')} ({what})")
        bad += not same
    print(f"{bad} product(s) differ or are missing" if bad else "all products equal")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build")
    b.add_argument("tree", type=Path)
    b.add_argument("out", type=Path)
    b.add_argument("--configfile", default="config/ci.yaml")
    c = sub.add_parser("compare")
    c.add_argument("old", type=Path)
    c.add_argument("new", type=Path)
    c.add_argument("--skip", nargs="*", default=[])
    args = parser.parse_args(argv)
    if args.command == "build":
        return build(args.tree, args.out, args.configfile)
    return compare(args.old, args.new, args.skip)


if __name__ == "__main__":
    raise SystemExit(main())
