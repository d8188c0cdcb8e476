# Shared set-up of the ringsim workflow: config validation (before any job), wildcard
# constraints, target lists and helper functions. No rules are defined in this file.

import json
import math
import os
import re
import shlex
import sys
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("8.0")

#: the repository root (directory of the Snakefile); scripts and data are found from here
REPO = Path(workflow.basedir)
SCHEMA_FILE = REPO / "workflow" / "schemas" / "config.schema.yaml"
PUBLISHED_TABLE1 = str(REPO / "src" / "ringsim" / "data" / "table1_published.csv")
PUBLISHED_TABLE2 = str(REPO / "src" / "ringsim" / "data" / "table2_published.csv")


# --------------------------------------------------------------------------- validation
try:
    from ringsim.workflow_config import cross_key_errors, grid_name, os_run_specs, schema_errors
except ImportError:  # snakemake from outside the project's environment (e.g. --use-conda)
    sys.path.insert(0, str(REPO / "src"))
    from ringsim.workflow_config import cross_key_errors, grid_name, os_run_specs, schema_errors
from ringsim.selfgravity_runs import (
    SelfGravityRun,
    cut_runs,
    fig03_run,
    fig05_runs as fig05_run_specs,
    main_run,
    selfgravity_runs,
    wake_history_runs,
)


def _config_error_lines(cfg):
    """One line per schema violation, each naming the offending config key."""
    return schema_errors(cfg, CONFIG_SCHEMA)


def _config_files():
    """The config file(s) in effect, relative to the repository (or working directory)."""
    files = list(getattr(workflow, "overwrite_configfiles", None) or []) or list(
        workflow.configfiles
    )
    out = []
    for f in files:
        p = Path(f).resolve()
        for base in (REPO.resolve(), Path.cwd().resolve()):
            try:
                p = p.relative_to(base)
                break
            except ValueError:
                continue
        out.append(str(p))
    return out or ["(none)"]


_NL = "\n  "  # separator of the error lines

with open(SCHEMA_FILE) as _fh:
    CONFIG_SCHEMA = yaml.safe_load(_fh)

#: the configuration run without --configfile
DEFAULT_CONFIG = REPO / "config" / "config.yaml"
if not workflow.overwrite_configfiles:
    # No `configfile:` directive: Snakemake would merge a --configfile over it and fill
    # every key the user left out from the full-statistics file (quality label included).
    # Here a --configfile is the whole configuration; a missing key is an error (or takes
    # its schema default), and only a bare `snakemake` reads config/config.yaml.
    with open(DEFAULT_CONFIG) as _fh:
        _base = yaml.safe_load(_fh)
    _base.update(config)  # --config KEY=VALUE still overrides
    config.clear()
    config.update(_base)
    workflow.configfiles.append(str(DEFAULT_CONFIG))

try:
    validate(config, "../schemas/config.schema.yaml")
except Exception as _exc:  # WorkflowError or jsonschema.ValidationError
    _lines = _config_error_lines(config) or [str(_exc)]
    raise WorkflowError(
        f"invalid configuration ({', '.join(_config_files())}; schema "
        f"workflow/schemas/config.schema.yaml):\n  {_NL.join(_lines)}"
    ) from None


# --------------------------------------------------------------------------- interpreter
def _conda():
    try:
        from snakemake.settings.types import DeploymentMethod

        return DeploymentMethod.CONDA in workflow.deployment_settings.deployment_method
    except (ImportError, AttributeError):
        return False


#: the interpreter running this workflow (a venv's snakemake brings its venv)
PYTHON = sys.executable
if not _conda():
    # `python` in every rule is the interpreter running the workflow, not whatever python
    # comes first on PATH (a new user's shell has no venv on it); under --use-conda each
    # job's environment provides python instead
    # (braces doubled twice: once for the f-string, once for Snakemake's formatting)
    shell.prefix(f'set -euo pipefail; python() {{{{ {shlex.quote(PYTHON)} "$@"; }}}}; ')

#: where the tables and figures go: figures/ (committed) only for a paper-quality
#: configuration, so a reduced run never overwrites the committed products
PRODUCTS = "figures" if config["paper_quality"] else "results/figures"


def _check_config(cfg):
    """Cross-key checks the schema cannot express (ringsim.workflow_config.cross_key_errors)."""
    lines = cross_key_errors(cfg)
    if lines:
        raise WorkflowError(
            f"invalid configuration ({', '.join(_config_files())}):\n  {_NL.join(lines)}"
        )


_os_run_specs = os_run_specs


# --------------------------------------------------------------------------- naming
def fmt(value):
    """Grid value as it appears in file names: 1 -> '1.0', 0.25 -> '0.25', 3.6 -> '3.6'."""
    try:
        return grid_name(value)
    except ValueError as exc:
        raise WorkflowError(str(exc)) from None


_check_config(config)


wildcard_constraints:
    rho=r"\d+\.\d+",
    lxl=r"\d+\.\d+",
    lyl=r"\d+\.\d+",
    gravity=r"full|vertical|cut",
    law=r"(vc|eps)\d+\.\d+",
    sizes=r"mono|powerlaw",
    oz=r"\d+\.\d+",
    tau=r"\d+\.\d+",
    vc=r"\d+\.\d+",
    seed=r"\d+",
    lx=r"\d+",
    experiment=r"bulk|heat|tderiv",


STEADY = config["steady"]
STEADY_OMEGAZ = [fmt(v) for v in STEADY["omegaz"]]
STEADY_TAU = [fmt(v) for v in STEADY["tau"]]
STEADY_SEEDS = [int(s) for s in STEADY["seeds"]]

STEADY_RUN = "results/steady/runs/omegaz{oz}_tau{tau}_seed{seed}.nc"
STEADY_MEASURED = "results/steady/measured/omegaz{oz}_tau{tau}_seed{seed}.nc"
STEADY_COMBINED = "results/steady/steady_omegaz{oz}.nc"
STEADY_RAW = "results/steady/raw/steady_omegaz{oz}_seeds.nc"

TRANSPORT = config["transport"]
TRANSPORT_OMEGAZ = [fmt(v) for v in TRANSPORT["omegaz"]]
TRANSPORT_TAU = [fmt(v) for v in TRANSPORT["tau"]]
TRANSPORT_SEEDS = [int(s) for s in TRANSPORT["seeds"]]
#: v_c/v_B of the main grid (steady and transport runs)
MAIN_VC = fmt(STEADY["vc_ratio"])
TABLE2 = config["table2"]
TABLE2_TAU = fmt(TABLE2["tau"])
TABLE2_OMEGAZ = [fmt(v) for v in TABLE2["omegaz"]]
TABLE2_VC = [fmt(v) for v in TABLE2["vc_ratio"]]
TABLE2_EXTRA_VC = [vc for vc in TABLE2_VC if vc != MAIN_VC]
TABLE2_STEADY_TAU = [fmt(v) for v in TABLE2["steady_tau"]]

# transport runs: one file per run (fit + raw zone data), seeds combined per Omega_z
TRANSPORT_RUN = "results/transport/vc{vc}/{experiment}/omegaz{oz}_tau{tau}_seed{seed}.nc"
TRANSPORT_COMBINED = "results/transport/vc{vc}/{experiment}_omegaz{oz}.nc"
# a run's fit with its fitted lines (ringsim bulk-fit | heat-fit | tderiv-fit; the input of
# the example figures 7, 8 and 10)
TRANSPORT_FIT = "results/transport/vc{vc}/{experiment}_fit/omegaz{oz}_tau{tau}_seed{seed}.nc"
# steady runs at a v_c/v_B other than the main grid's (Table II's beta)
VC_STEADY_RUN = "results/table2/steady/vc{vc}/runs/omegaz{oz}_tau{tau}_seed{seed}.nc"
VC_STEADY_MEASURED = "results/table2/steady/vc{vc}/measured/omegaz{oz}_tau{tau}_seed{seed}.nc"
VC_STEADY_COMBINED = "results/table2/steady/vc{vc}/steady_omegaz{oz}.nc"
VC_STEADY_RAW = "results/table2/steady/vc{vc}/raw/steady_omegaz{oz}_seeds.nc"

OVERSTABILITY = config["overstability"]
OS_RUN = "results/overstability/runs/omegaz{oz}_tau{tau}_lx{lx}.nc"
OS_ANALYSIS = "results/overstability/analysis/omegaz{oz}_tau{tau}_lx{lx}.nc"
OS_ORBITS = {(oz, tau, lx): orbits for oz, tau, lx, orbits in _os_run_specs(config)}
#: the project's own coefficient table (Table I layout), input of the stability analysis
COEFFICIENTS = "results/stability/coefficients.csv"
#: analysis choices of the products (config key analysis; every key has a schema default)
ANALYSIS = config.get("analysis") or {}
#: which bulk-viscosity fit the products use (ringsim bulk: smoothed, the estimate, or plain)
ZETA_VARIANT = ANALYSIS.get("zeta_variant", "smoothed")
#: the beta_cr comparison's bands: sampled coefficient tables and their seed
BETACR_BAND = {"samples": 100, "seed": 1, **(ANALYSIS.get("betacr_band") or {})}
OS_SURVEYS = [
    (fmt(s["omegaz"]), [fmt(t) for t in s["tau"]], int(s["lx"])) for s in OVERSTABILITY["surveys"]
]

SELFGRAVITY = config["selfgravity"]
#: a run: internal density, tau, impact law (vc{v_c/v_B}: Bridges; eps{e}: constant
#: eps_n), sizes (mono: identical r = r_rho / rho; powerlaw: selfgravity.sizes), gravity
#: variant (full | vertical | cut), box in lambda_cr (radial, azimuthal)
SG_NAME = "rho{rho}_tau{tau}_{law}_{sizes}_{gravity}_lx{lxl}_ly{lyl}"
SG_RUN = f"results/selfgravity/runs/{SG_NAME}.nc"
SG_ANALYSIS = f"results/selfgravity/analysis/{SG_NAME}.nc"


SG_KEY_NAMES = ("rho", "tau", "law", "sizes", "gravity", "lxl", "lyl")


def sg_run_key(run):
    """The wildcards (rho, tau, law, sizes, gravity, lxl, lyl) of a SelfGravityRun."""
    return (
        fmt(run.rho),
        fmt(run.tau),
        run.law,
        run.sizes,
        run.gravity,
        fmt(run.lx_lambda),
        fmt(run.ly_lambda),
    )


def fig05_keys(cfg=config):
    """Fig. 5's runs (ringsim.selfgravity_runs.fig05_runs) as wildcards."""
    return [sg_run_key(run) for run in fig05_run_specs(cfg)]


#: orbits of each self-gravity run: the longest any product asks for
SG_ORBITS = {sg_run_key(run): orbits for run, orbits in selfgravity_runs(config).items()}


def sg_file(pattern, run):
    """``pattern`` (SG_RUN or SG_ANALYSIS) for the SelfGravityRun ``run``."""
    return sg_path(pattern, sg_run_key(run))


def sg_main(pattern, rho, gravity="full"):
    """``pattern`` for the main-series run at ``rho`` (selfgravity_runs.main_run)."""
    return sg_file(pattern, main_run(config, rho, gravity))


def sg_path(pattern, key):
    return pattern.format(**dict(zip(SG_KEY_NAMES, key)))


def sg_wildcard_key(wildcards):
    return tuple(getattr(wildcards, name) for name in SG_KEY_NAMES)


def sg_orbits(wildcards):
    key = sg_wildcard_key(wildcards)
    if key not in SG_ORBITS:
        raise WorkflowError(
            "no self-gravity run "
            + ", ".join(f"{n}={v}" for n, v in zip(SG_KEY_NAMES, key))
            + " in the config (selfgravity.fig01 ... fig05, gravity_cut)"
        )
    return SG_ORBITS[key]


def sg_law_options(wildcards):
    """ringsim selfgravity options of the law and sizes wildcards."""
    law = wildcards.law
    if law.startswith("vc"):
        opts = f"--law bridges --vc-ratio {law[2:]}"
    else:
        opts = (
            f"--law constant --epsilon {law[3:]} --elastic-below {SELFGRAVITY['elastic_below']}"
            f" --contact-time {SELFGRAVITY['contact_time_s']}"
        )
    if wildcards.gravity == "cut":
        opts += f" --rcut-lambda {SELFGRAVITY['gravity_cut']['rcut_lambda']}"
    if wildcards.sizes == "powerlaw":
        sd = SELFGRAVITY["sizes"]
        opts += f" --r-min {sd['r_min']} --r-max {sd['r_max']} --size-exponent {sd['q']}"
    return opts


def sg_snapshot_option(wildcards):
    """``--snapshots EVERY`` for the runs of the wakes' history, else nothing."""
    key = sg_wildcard_key(wildcards)
    for run in wake_history_runs(config):
        if sg_run_key(run) == key:
            return f"--snapshots {float(SELFGRAVITY['wake_history']['every']):g}"
    return ""


def wake_history_inputs():
    """The runs of the wakes' history (selfgravity.wake_history)."""
    return [sg_file(SG_RUN, run) for run in wake_history_runs(config)]


def sg_all_analyses(pattern=SG_ANALYSIS):
    """Every self-gravity run the config asks for, analysed (the summary's inputs)."""
    return [sg_path(pattern, key) for key in sorted(SG_ORBITS)]


def sg_all_runs():
    """Every self-gravity run the config asks for (in the order of sg_all_analyses)."""
    return sg_all_analyses(SG_RUN)


def fig05_analyses():
    return [sg_path(SG_ANALYSIS, key) for key in fig05_keys()]


def fig05_runs():
    return [sg_path(SG_RUN, key) for key in fig05_keys()]


PAPER_PRODUCTS = {
    "table1": [
        f"{PRODUCTS}/table1.csv",
        f"{PRODUCTS}/table1.md",
        f"{PRODUCTS}/table1.tex",
        f"{PRODUCTS}/table1_comparison.csv",
        f"{PRODUCTS}/table1_comparison.md",
    ],
    "table2": [f"{PRODUCTS}/table2.csv", f"{PRODUCTS}/table2.md", f"{PRODUCTS}/table2.tex"],
    # every figure: PDF and PNG (the figure rules take their outputs from here)
    **{
        name: [f"{PRODUCTS}/{name}.pdf", f"{PRODUCTS}/{name}.png"]
        for name in (
            *("fig06", "fig11", "fig12"),
            *("fig07", "fig08", "fig09", "fig10", "fig13", "fig14", "fig15", "fig16", "fig17"),
            *("fig02c", "fig03", "fig04b", "onset"),
            *("fig01", "fig04a", "fig02ab", "fig03sg", "fig05"),
        )
    },
    "selfgravity_summary": [f"{PRODUCTS}/selfgravity_summary.csv"],
    "wake_history": [
        f"{PRODUCTS}/wake_history.csv",
        f"{PRODUCTS}/wake_history.pdf",
        f"{PRODUCTS}/wake_history.png",
    ],
    "betacr": [
        f"{PRODUCTS}/betacr.csv",
        f"{PRODUCTS}/betacr.md",
        f"{PRODUCTS}/betacr.tex",
        f"{PRODUCTS}/betacr.pdf",
        f"{PRODUCTS}/betacr.png",
    ],
}


def steady_measured_inputs(wildcards):
    """Measured single-run files that make up the combined dataset of one Omega_z/Omega."""
    return expand(STEADY_MEASURED, oz=wildcards.oz, tau=STEADY_TAU, seed=STEADY_SEEDS)


def steady_combined(omegaz_values=None):
    values = STEADY_OMEGAZ if omegaz_values is None else [fmt(v) for v in omegaz_values]
    return expand(STEADY_COMBINED, oz=values)


def table1_inputs():
    return steady_combined(config["table1"]["omegaz"])


def paper_targets():
    return [path for paths in PAPER_PRODUCTS.values() for path in paths]


def transport_combined(experiment, vc=None, omegaz_values=None):
    values = TRANSPORT_OMEGAZ if omegaz_values is None else [fmt(v) for v in omegaz_values]
    return expand(TRANSPORT_COMBINED, vc=vc or MAIN_VC, experiment=experiment, oz=values)


def transport_taus(oz):
    """tau grid of the transport runs at Omega_z/Omega ``oz`` (grid plus its extras)."""
    taus = list(TRANSPORT_TAU)
    for extra in TRANSPORT.get("extra", []):
        if fmt(extra["omegaz"]) == oz:
            taus += [fmt(t) for t in extra["tau"] if fmt(t) not in taus]
    return sorted(taus, key=float)


def transport_run_inputs(wildcards):
    """Per-seed run files combined into one (vc, experiment, Omega_z) dataset."""
    taus = transport_taus(wildcards.oz) if wildcards.vc == MAIN_VC else [TABLE2_TAU]
    return expand(
        TRANSPORT_RUN,
        vc=wildcards.vc,
        experiment=wildcards.experiment,
        oz=wildcards.oz,
        tau=taus,
        seed=TRANSPORT_SEEDS,
    )


def steady_for_vc(wildcards):
    """Combined steady dataset at the run's v_c/v_B (gives p_c(tau) to ringsim bulk)."""
    if wildcards.vc == MAIN_VC:
        return STEADY_COMBINED.format(oz=wildcards.oz)
    return VC_STEADY_COMBINED.format(vc=wildcards.vc, oz=wildcards.oz)


def vc_steady_measured_inputs(wildcards):
    return expand(
        VC_STEADY_MEASURED,
        vc=wildcards.vc,
        oz=wildcards.oz,
        tau=TABLE2_STEADY_TAU,
        seed=STEADY_SEEDS,
    )


def table2_inputs():
    """Steady and transport datasets of every (v_c/v_B, Omega_z) of Table II."""
    files = []
    for vc in TABLE2_VC:
        for oz in TABLE2_OMEGAZ:
            if vc == MAIN_VC:
                files.append(STEADY_COMBINED.format(oz=oz))
            else:
                files.append(VC_STEADY_COMBINED.format(vc=vc, oz=oz))
            files += [
                TRANSPORT_COMBINED.format(vc=vc, experiment=e, oz=oz) for e in ("bulk", "heat")
            ]
    return files


def example_run(experiment, pattern=TRANSPORT_RUN):
    """The run of the example figure of ``experiment`` (``pattern``: the run itself, or
    a file made from it, e.g. TRANSPORT_FIT)."""
    point = config["examples"][experiment]
    return pattern.format(
        vc=MAIN_VC,
        experiment=experiment,
        oz=fmt(point["omegaz"]),
        tau=fmt(point["tau"]),
        seed=TRANSPORT_SEEDS[0],
    )


def os_run(omegaz, tau, lx, **_):
    return OS_RUN.format(oz=fmt(omegaz), tau=fmt(tau), lx=int(lx))


def os_analysis(omegaz, tau, lx, **_):
    return OS_ANALYSIS.format(oz=fmt(omegaz), tau=fmt(tau), lx=int(lx))


def fig04b_analyses():
    run = OVERSTABILITY["fig04b"]
    return [os_analysis(oz, run["tau"], run["lx"]) for oz in run["omegaz"]]


def os_orbits(wildcards):
    key = (wildcards.oz, wildcards.tau, int(wildcards.lx))
    if key not in OS_ORBITS:
        raise WorkflowError(
            f"no overstability run omegaz={key[0]}, tau={key[1]}, lx={key[2]} in the config "
            "(overstability.surveys / fig02c / fig03 / fig04b)"
        )
    return OS_ORBITS[key]


def survey_runs():
    return [os_run(oz, tau, lx) for oz, taus, lx in OS_SURVEYS for tau in taus]


def survey_analyses():
    return [
        OS_ANALYSIS.format(oz=oz, tau=tau, lx=lx) for oz, taus, lx in OS_SURVEYS for tau in taus
    ]


def all_targets():
    return [
        *steady_combined(),
        *expand(STEADY_RAW, oz=STEADY_OMEGAZ),
        *[f for e in ("bulk", "heat", "tderiv") for f in transport_combined(e)],
        *table2_inputs(),
        *survey_analyses(),
        *paper_targets(),
    ]


# --------------------------------------------------------------------------- rule helpers
_RESOURCE_DEFAULTS = {"threads": 1, "mem_mb": 2000, "runtime": 30}
#: ``runtime: auto``: the cost model's estimate of the job times this factor (the model
#: was fitted on a quiet 2-core VM; cluster cores differ, and a job that still runs out
#: of time writes its checkpoint on SIGTERM and resumes in its retry) ...
RUNTIME_SAFETY = 3.0
#: ... and at least this many minutes (start-up, Numba compilation, file system lag)
RUNTIME_FLOOR_MIN = 10


def _configured(kind, key):
    return config.get("resources", {}).get(kind, {}).get(key, _RESOURCE_DEFAULTS[key])


def res(kind, key):
    """Configured resource ``key`` (threads, mem_mb, runtime) for rule group ``kind``.

    ``mem_mb`` grows with the attempt number like the runtime (a job killed for its
    memory gets twice as much in its retry); threads are as configured.
    """
    base = _configured(kind, key)
    if key == "mem_mb":
        return lambda wildcards, attempt: base * attempt
    return base


def _cost_model():
    """benchmarks/workflow_cost.py (the measured cost model), imported once."""
    global _COST_MODEL
    if _COST_MODEL is None:
        import importlib.util

        spec = importlib.util.spec_from_file_location(
            "ringsim_workflow_cost", REPO / "benchmarks" / "workflow_cost.py"
        )
        _COST_MODEL = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(_COST_MODEL)
    return _COST_MODEL


_COST_MODEL = None


def job_cost_seconds(kind, experiment, wildcards):
    """CPU seconds of one simulation job by the cost model (benchmarks/workflow_cost.py)."""
    model = _cost_model()
    if kind != "selfgravity":
        oz, tau = float(wildcards.oz), float(wildcards.tau)
    if kind == "simulate":  # steady runs (main grid and Table II's v_c/v_B)
        orbits = STEADY["orbits"] + STEADY["relax"]
        return model.orbit_cost(tau, STEADY["n"], oz) * orbits
    if kind == "transport":
        t = TRANSPORT[experiment]
        if experiment == "tderiv":
            orbits = t["relax"] + t["steady_orbits"] + model.TDERIV_HOT * len(
                t["factors"]
            ) * t["perturbations"] * t["cycle_orbits"]
        else:
            orbits = t["relax"] + t["orbits"]
        return model.orbit_cost(tau, TRANSPORT["n"], oz) * orbits
    if kind == "selfgravity":
        run = SelfGravityRun(
            float(wildcards.rho),
            float(wildcards.tau),
            wildcards.law,
            wildcards.sizes,
            wildcards.gravity,
            float(wildcards.lxl),
            float(wildcards.lyl),
        )
        return model.selfgravity_cost(config, run, sg_orbits(wildcards))
    if kind == "overstability":
        lx = int(wildcards.lx)
        n = round(tau * lx * OVERSTABILITY["ly"] / math.pi)
        orbits = os_orbits(wildcards) + OVERSTABILITY["relax"]
        return model.orbit_cost(tau, n, oz) * orbits
    raise WorkflowError(f"runtime 'auto' is not available for resources.{kind}")


def runtime(kind, experiment=None):
    """Runtime in minutes, growing with the attempt number (for --retries).

    A number in the config's ``resources.<kind>.runtime`` is taken as it is (times the
    attempt), a list as the minutes of attempt 1, 2, ... (its last entry for any later
    attempt); ``auto``
    (simulation rules: simulate, transport, overstability, selfgravity) is the cost
    model's estimate
    of this job (benchmarks/workflow_cost.py) times RUNTIME_SAFETY, at least
    RUNTIME_FLOOR_MIN minutes.
    """
    base = _configured(kind, "runtime")
    if isinstance(base, list):  # minutes per attempt, the last for every later one
        return lambda wildcards, attempt: base[min(attempt, len(base)) - 1]
    if base != "auto":
        return lambda wildcards, attempt: base * attempt

    def auto(wildcards, attempt):
        minutes = RUNTIME_SAFETY * job_cost_seconds(kind, experiment, wildcards) / 60.0
        return max(RUNTIME_FLOOR_MIN, math.ceil(minutes)) * attempt

    return auto


def script(name):
    """Path of a workflow script (works with --directory elsewhere)."""
    return str(REPO / "workflow" / "scripts" / name)


def block_option():
    value = STEADY.get("block_orbits")
    return "" if value is None else f"--block-orbits {value}"


def simulate_options():
    """Optional ``ringsim steady`` flags set by the config (empty: simulator defaults)."""
    opts = []
    if STEADY["law"] == "constant":
        opts.append(f"--epsilon {STEADY['epsilon']}")
    if STEADY.get("frames_per_orbit") is not None:
        opts.append(f"--frames-per-orbit {STEADY['frames_per_orbit']}")
    value = STEADY.get("block_orbits")
    if value is not None:
        opts.append(f"--block-orbits {value}")
    return " ".join(opts)


#: provenance passed to every product script
PROVENANCE_CONFIG = ",".join(_config_files())
PROVENANCE_LABEL = str(config["run_label"])
PROVENANCE_QUALITY = "--paper-quality" if config["paper_quality"] else "--not-paper-quality"


# --------------------------------------------------------------------------- SLURM
#: where the SLURM account and partition come from (workflow/profiles/slurm)
SLURM_ENV = {"slurm_account": "RINGSIM_SLURM_ACCOUNT", "slurm_partition": "RINGSIM_SLURM_PARTITION"}


def _slurm_requested():
    """True when this invocation submits to SLURM (--executor slurm or the slurm profile)."""
    argv = sys.argv[1:]
    for i, arg in enumerate(argv):
        if arg in ("--executor", "-e") and i + 1 < len(argv) and argv[i + 1] == "slurm":
            return True
        if arg == "--executor=slurm":
            return True
    defaults = workflow.resource_settings.default_resources or {}
    return any(name in defaults for name in SLURM_ENV)


def _check_slurm_settings():
    """Account and partition must be set before anything is submitted (dry runs too)."""
    if not workflow.is_main_process or not _slurm_requested():
        return
    defaults = workflow.resource_settings.default_resources or {}
    lines = []
    for name, env in SLURM_ENV.items():
        if name == "slurm_account" and "--slurm-no-account" in sys.argv:
            continue  # the plugin's option for clusters without accounts
        raw = getattr(defaults.get(name), "raw", None) if name in defaults else None
        value = os.path.expandvars(str(raw)) if raw is not None else ""
        if not value.strip() or "$" in value:
            lines.append(
                f"{name} is not set: export {env}=<your {name.split('_')[1]}> (the profile "
                f"workflow/profiles/slurm reads it), or pass --default-resources "
                f"{name}=<value> (which replaces the profile's default-resources)"
            )
    if lines:
        raise WorkflowError(
            f"SLURM execution needs an account and a partition:{_NL}{_NL.join(lines)}"
        )


_check_slurm_settings()


# --------------------------------------------------------------------------- report
#: categories of `snakemake --report`, by the paper's sections (Snakemake sorts them by
#: name: the numbers keep the paper's order); captions in workflow/report/NAME.rst
REPORT_SECTIONS = {
    "overstability": "1 Overstability in large boxes (Figs. 1-5; docs 6.1, 6.2)",
    "steady": "2 Steady state (Table I; Figs. 6, 11, 12; docs 5.1)",
    "transport": "3 Transport coefficients (Figs. 7-10, 13-17; Table II; docs 5.2-5.5)",
    "stability": "4 Onset of overstability: beta_cr (docs 7)",
}
REPORT_SECTION_OF = {
    **dict.fromkeys(["fig02c", "fig03", "fig04b", "waves"], "overstability"),
    **dict.fromkeys(
        ["fig01", "fig02ab", "fig03sg", "fig04a", "fig05", "selfgravity_summary", "wake_history"],
        "overstability",
    ),
    **dict.fromkeys(["table1", "table1_comparison", "fig06", "fig11", "fig12"], "steady"),
    **dict.fromkeys(
        ["fig07", "fig08", "fig09", "fig10", "fig13", "fig14", "fig15", "fig16", "fig17"],
        "transport",
    ),
    "table2": "transport",
    **dict.fromkeys(["onset", "betacr"], "stability"),
}


def report_figure(path):
    """Figure ``path`` (PRODUCTS/NAME.png) marked for the report: caption NAME.rst, section."""
    name = Path(path).stem
    return report(
        path,
        caption=f"../report/{name}.rst",
        category=REPORT_SECTIONS[REPORT_SECTION_OF[name]],
        subcategory="Figures",
    )


#: tables in the report: name -> section (the CSV product of the same name)
REPORT_TABLES = {
    "selfgravity_summary": "overstability",
    "table1_comparison": "steady",
    "table1": "steady",
    "table2": "transport",
    "betacr": "stability",
}
OS_SNAPSHOT_RUN = "results/overstability/snapshots/omegaz{oz}_tau{tau}_lx{lx}.nc"
#: about this many frames over the animated run
WAVES_FRAMES = 100


def waves_run():
    """The animation's run: the Fig. 2c run, repeated with snapshots."""
    run = OVERSTABILITY["fig02c"]
    return OS_SNAPSHOT_RUN.format(oz=fmt(run["omegaz"]), tau=fmt(run["tau"]), lx=int(run["lx"]))


def snapshot_every(wildcards):
    """Snapshot spacing in orbits: a whole number of 0.05-orbit intervals, ~WAVES_FRAMES."""
    orbits = os_orbits(wildcards)
    return round(max(1, round(orbits / WAVES_FRAMES / 0.05)) * 0.05, 2)


def report_targets():
    return [
        *[f"results/report/{name}.html" for name in REPORT_TABLES],
        f"{PRODUCTS}/waves.gif",
        "results/report/waves.html",
    ]


# provenance in captions
def _product_provenance(path):
    """'made by ringsim V, git commit C, DATE' of a product (CSV header or PNG text)."""
    p = Path(path)
    text = ""
    try:
        if p.suffix == ".png":
            from PIL import Image

            with Image.open(p) as im:
                text = im.text.get("Description", "")
        elif p.suffix in (".csv", ".html"):
            text = p.read_text(errors="replace")[:4000]
    except (OSError, ValueError):
        return ""
    m = re.search(r"made by ringsim \S+, git commit [0-9a-f]+\S*", text)
    return m.group(0).rstrip(",") if m else ""


if "--report" in sys.argv:
    # captions read this (config key "_report", set only while a report is built):
    # the commit recorded in each product by the script that made it
    _prov = {}
    for _rule, _paths in {
        **PAPER_PRODUCTS,
        "waves": ["results/report/waves.html"],
    }.items():
        for _path in _paths:
            if _path.endswith((".png", ".csv", ".html")) and Path(_path).exists():
                _prov[_rule] = _product_provenance(_path)
                break
    for _name in REPORT_TABLES:
        _prov[f"report_{_name}"] = _product_provenance(f"{PRODUCTS}/{_name}.csv")
    config["_report"] = {"provenance": _prov, "configfiles": PROVENANCE_CONFIG}
