"""Which self-gravitating runs a workflow configuration asks for (docs §6.2).

One place for the Snakefile (which names and schedules the runs, and which runs each
product reads) and the cost model (benchmarks/workflow_cost.py, which prices them). A run
is a :class:`SelfGravityRun`: internal density, tau, impact law (``vc<v_c/v_B>``: Bridges'
law with the physical v_c/v_B; ``eps<e>``: constant eps_n), sizes (``mono``: identical
r = r_rho / rho; ``powerlaw``: ``selfgravity.sizes``), gravity variant and box (L_x and
L_y in lambda_cr). A run that several products ask for runs to the longest of their orbits.

The box: every run has ``selfgravity.ly_lambda`` azimuthally unless it is one of the
main series (Figs. 1, 2a/b, 4a, 4b: tau, law, sizes and L_x of the config) at a density
listed in ``selfgravity.wide_box.rho``, which then gets ``wide_box.ly_lambda``. This lets a
small config run the paper's 4 lambda_cr only where it matters: at rho = 450 the wakes
are inclined by ~20 deg, which a 2 lambda_cr box (smallest azimuthal wavenumber
2 pi / (2 lambda_cr)) cannot hold for lambda_cr-long wakes.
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
    ly_lambda: float


def _run(
    sg: dict,
    rho,
    tau=None,
    law="vc1.0",
    sizes="mono",
    gravity="full",
    lx_lambda=None,
    ly_lambda=None,
) -> SelfGravityRun:
    return SelfGravityRun(
        float(rho),
        float(sg["tau"] if tau is None else tau),
        law,
        sizes,
        gravity,
        float(sg["lx_lambda"] if lx_lambda is None else lx_lambda),
        float(sg["ly_lambda"] if ly_lambda is None else ly_lambda),
    )


def main_run(cfg: dict, rho, gravity: str = "full") -> SelfGravityRun:
    """A run of the main series (Figs. 1, 2a/b, 4a, 4b) at ``rho`` with ``gravity``.

    Its azimuthal box is ``wide_box.ly_lambda`` where ``rho`` is in ``wide_box.rho``.
    """
    sg = cfg["selfgravity"]
    wide = sg.get("wide_box") or {}
    ly = wide["ly_lambda"] if float(rho) in [float(r) for r in wide.get("rho", [])] else None
    return _run(sg, rho, gravity=gravity, ly_lambda=ly)


def cut_runs(cfg: dict) -> list[SelfGravityRun]:
    """The gravity-cut runs (drawn in Fig. 4a), in their own radial box if one is given."""
    sg = cfg["selfgravity"]
    cut = sg["gravity_cut"]
    return [_run(sg, rho, gravity="cut", lx_lambda=cut.get("lx_lambda")) for rho in cut["rho"]]


def fig03_run(cfg: dict) -> SelfGravityRun:
    """Fig. 3 (left): the long radial box."""
    sg = cfg["selfgravity"]
    return _run(sg, sg["fig03"]["rho"], lx_lambda=sg["fig03"]["lx_lambda"])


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


def wake_history_runs(cfg: dict) -> list[SelfGravityRun]:
    """The main-series runs that also store snapshots for the wakes' history.

    They are the full-gravity main runs at ``selfgravity.wake_history.rho``, run with
    ``--snapshots wake_history.every`` (snapshots do not change a run, so Fig. 1 and the
    others read the same file).
    """
    return [main_run(cfg, rho) for rho in cfg["selfgravity"]["wake_history"]["rho"]]


def selfgravity_runs(cfg: dict) -> dict[SelfGravityRun, float]:
    """Every self-gravity run of the configuration, with its orbits after the seed."""
    sg = cfg["selfgravity"]
    specs: list[tuple[SelfGravityRun, float]] = []
    for rho in sg["fig01"]["rho"] + sg["fig04a"]["rho"]:
        specs.append((main_run(cfg, rho), sg["orbits"]))
    for run in wake_history_runs(cfg):
        specs.append((run, sg["orbits"]))
    for run in cut_runs(cfg):
        specs.append((run, sg["gravity_cut"]["orbits"]))
    for gravity in ("full", "vertical"):
        specs.append((main_run(cfg, sg["fig02ab"]["rho"], gravity), sg["orbits"]))
    specs.append((main_run(cfg, sg["fig04b"]["rho"], "vertical"), sg["orbits"]))
    specs.append((fig03_run(cfg), sg["fig03"]["orbits"]))
    for run in fig05_runs(cfg):
        specs.append((run, sg["fig05"]["orbits"]))
    orbits: dict[SelfGravityRun, float] = {}
    for run, n in specs:
        orbits[run] = max(float(n), orbits.get(run, 0.0))
    return orbits
