"""Which self-gravitating runs a workflow configuration asks for (docs §6.2).

One place for the Snakefile (which names and schedules the runs) and the cost model
(benchmarks/workflow_cost.py, which prices them). A run is a :class:`SelfGravityRun`:
internal density, tau, impact law (``vc<v_c/v_B>``: Bridges' law with the physical
v_c/v_B; ``eps<e>``: constant eps_n), sizes (``mono``: identical r = r_rho / rho;
``powerlaw``: ``selfgravity.sizes``), gravity variant and radial box in lambda_cr. A run
that several products ask for runs to the longest of their orbits.
"""

from __future__ import annotations

from typing import NamedTuple


class SelfGravityRun(NamedTuple):
    rho: float
    tau: float
    law: str
    sizes: str
    gravity: str
    lx_lambda: float


def _run(sg: dict, rho, tau=None, law="vc1.0", sizes="mono", gravity="full", lx_lambda=None):
    return SelfGravityRun(
        float(rho),
        float(sg["tau"] if tau is None else tau),
        law,
        sizes,
        gravity,
        float(sg["lx_lambda"] if lx_lambda is None else lx_lambda),
    )


def law_tag(kind: str, value: float) -> str:
    """'vc1.0' (Bridges, v_c/v_B) or 'eps0.1' (constant eps_n) as in the file names."""
    text = f"{float(value):g}"
    return f"{kind}{text if '.' in text else text + '.0'}"


def fig05_runs(cfg: dict) -> list[SelfGravityRun]:
    """Fig. 5's runs: the tau x v_c/v_B survey, then the size-distribution runs."""
    sg = cfg["selfgravity"]
    f5 = sg["fig05"]
    runs = [
        _run(sg, f5["rho"], tau, law_tag("vc", vc), "mono", "full", f5["lx_lambda"])
        for vc in f5["vc_ratio"]
        for tau in f5["tau"]
    ]
    sd = f5["size_distribution"]
    laws = [law_tag("vc", v) for v in sd["vc_ratio"]] + [law_tag("eps", e) for e in sd["epsilon"]]
    lx_sizes = sd.get("lx_lambda", f5["lx_lambda"])
    runs += [_run(sg, f5["rho"], sd["tau"], law, "powerlaw", "full", lx_sizes) for law in laws]
    return runs


def selfgravity_runs(cfg: dict) -> dict[SelfGravityRun, float]:
    """Every self-gravity run of the configuration, with its orbits after the seed."""
    sg = cfg["selfgravity"]
    specs: list[tuple[SelfGravityRun, float]] = []
    for rho in sg["fig01"]["rho"] + sg["fig04a"]["rho"]:
        specs.append((_run(sg, rho), sg["orbits"]))
    cut = sg["gravity_cut"]
    for rho in cut["rho"]:
        specs.append((_run(sg, rho, gravity="cut", lx_lambda=cut.get("lx_lambda")), cut["orbits"]))
    for gravity in ("full", "vertical"):
        specs.append((_run(sg, sg["fig02ab"]["rho"], gravity=gravity), sg["orbits"]))
    specs.append((_run(sg, sg["fig04b"]["rho"], gravity="vertical"), sg["orbits"]))
    f3 = sg["fig03"]
    specs.append((_run(sg, f3["rho"], lx_lambda=f3["lx_lambda"]), f3["orbits"]))
    for run in fig05_runs(cfg):
        specs.append((run, sg["fig05"]["orbits"]))
    orbits: dict[SelfGravityRun, float] = {}
    for run, n in specs:
        orbits[run] = max(float(n), orbits.get(run, 0.0))
    return orbits
