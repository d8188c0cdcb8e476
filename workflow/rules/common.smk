# Shared set-up of the ringsim workflow: config validation (before any job), wildcard
# constraints, target lists and helper functions. No rules are defined in this file.

import json
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

min_version("8.0")

#: the repository root (directory of the Snakefile); scripts and data are found from here
REPO = Path(workflow.basedir)
SCHEMA_FILE = REPO / "workflow" / "schemas" / "config.schema.yaml"
PUBLISHED_TABLE1 = str(REPO / "src" / "ringsim" / "data" / "table1_published.csv")


# --------------------------------------------------------------------------- validation
def _dotted(path):
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _resolve(sub):
    """Follow a local ``#/$defs/...`` reference of the config schema."""
    ref = sub.get("$ref", "") if isinstance(sub, dict) else ""
    if ref.startswith("#/$defs/"):
        return {**CONFIG_SCHEMA["$defs"][ref[len("#/$defs/") :]], **{
            k: v for k, v in sub.items() if k != "$ref"
        }}
    return sub


def _allowed(sub):
    """Human-readable description of what a schema node allows."""
    sub = _resolve(sub)
    parts = []
    if "enum" in sub:
        choices = ", ".join(map(str, sub["enum"]))
        parts.append(f"one of {choices}")
    if "type" in sub:
        types = sub["type"] if isinstance(sub["type"], list) else [sub["type"]]
        parts.append(f"type {' or '.join(types)}")
    for key, sym in (
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
    ):
        if key in sub:
            parts.append(f"{sym} {sub[key]}")
    if "minItems" in sub:
        parts.append(f"at least {sub['minItems']} item(s)")
    if sub.get("uniqueItems"):
        parts.append("no repeated values")
    if "items" in sub and isinstance(sub["items"], dict):
        inner = _allowed(sub["items"])
        if inner:
            parts.append(f"items: {inner}")
    if "description" in sub:
        parts.append(f"({sub['description'].strip()})")
    return ", ".join(parts)


def _config_error_lines(cfg):
    """One line per schema violation, each naming the offending config key."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(CONFIG_SCHEMA)
    lines = []
    errors = sorted(validator.iter_errors(cfg), key=lambda e: [str(p) for p in e.absolute_path])
    for err in errors:
        key = _dotted(err.absolute_path)
        if err.validator == "additionalProperties" and isinstance(err.instance, dict):
            known = sorted(err.schema.get("properties", {}))
            for extra in sorted(set(err.instance) - set(known)):
                name = f"{key}.{extra}" if key else str(extra)
                lines.append(
                    f"config key '{name}' is not allowed (unknown key; allowed keys"
                    f"{f' under {key!r}' if key else ''}: {', '.join(known)})"
                )
        elif err.validator == "required" and isinstance(err.instance, dict):
            for missing in err.validator_value:
                if missing not in err.instance:
                    name = f"{key}.{missing}" if key else str(missing)
                    sub = _resolve(err.schema.get("properties", {}).get(missing, {}))
                    lines.append(
                        f"config key '{name}' is missing (required; allowed: "
                        f"{_allowed(sub) or 'see the schema'})"
                    )
        else:
            lines.append(
                f"config key '{key}': {err.message}; allowed: {_allowed(err.schema) or '?'}"
            )
    return lines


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

try:
    validate(config, "../schemas/config.schema.yaml")
except Exception as _exc:  # WorkflowError or jsonschema.ValidationError
    _lines = _config_error_lines(config) or [str(_exc)]
    raise WorkflowError(
        f"invalid configuration ({', '.join(_config_files())}; schema "
        f"workflow/schemas/config.schema.yaml):\n  {_NL.join(_lines)}"
    ) from None


def _close(a, b):
    return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(b)))


def _check_config(cfg):
    """Cross-key checks the schema cannot express."""
    lines = []
    st = cfg["steady"]
    block = st.get("block_orbits")
    if block is not None and st["orbits"] < 2 * block:
        lines.append(
            f"config key 'steady.orbits' = {st['orbits']} must be at least two error "
            f"blocks, 2 * 'steady.block_orbits' = {2 * block} (allowed: orbits >= 2 * "
            "block_orbits)"
        )
    for key in ("omegaz", "tau"):
        for i, value in enumerate(cfg["table1"][key]):
            if not any(_close(value, v) for v in st[key]):
                lines.append(
                    f"config key 'table1.{key}[{i}]' = {value} is not in 'steady.{key}' "
                    f"{st[key]} (allowed: values of the steady grid)"
                )
    if lines:
        raise WorkflowError(
            f"invalid configuration ({', '.join(_config_files())}):\n  {_NL.join(lines)}"
        )


_check_config(config)


# --------------------------------------------------------------------------- naming
def fmt(value):
    """Grid value as it appears in file names: 1 -> '1.0', 0.25 -> '0.25', 3.6 -> '3.6'."""
    s = f"{float(value):g}"
    if "e" in s:
        raise WorkflowError(f"grid value {value} cannot be written as a plain decimal")
    return s if "." in s else f"{s}.0"


wildcard_constraints:
    oz=r"\d+\.\d+",
    tau=r"\d+\.\d+",
    seed=r"\d+",


STEADY = config["steady"]
STEADY_OMEGAZ = [fmt(v) for v in STEADY["omegaz"]]
STEADY_TAU = [fmt(v) for v in STEADY["tau"]]
STEADY_SEEDS = [int(s) for s in STEADY["seeds"]]

STEADY_RUN = "results/steady/runs/omegaz{oz}_tau{tau}_seed{seed}.nc"
STEADY_MEASURED = "results/steady/measured/omegaz{oz}_tau{tau}_seed{seed}.nc"
STEADY_COMBINED = "results/steady/steady_omegaz{oz}.nc"
STEADY_RAW = "results/steady/raw/steady_omegaz{oz}_seeds.nc"

PAPER_PRODUCTS = {
    "table1": [
        "figures/table1.csv",
        "figures/table1.md",
        "figures/table1.tex",
        "figures/table1_comparison.csv",
        "figures/table1_comparison.md",
    ],
    "fig06": ["figures/fig06.pdf", "figures/fig06.png"],
    "fig11": ["figures/fig11.pdf", "figures/fig11.png"],
    "fig12": ["figures/fig12.pdf", "figures/fig12.png"],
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


def all_targets():
    return [*steady_combined(), *expand(STEADY_RAW, oz=STEADY_OMEGAZ), *paper_targets()]


# --------------------------------------------------------------------------- rule helpers
_RESOURCE_DEFAULTS = {"threads": 1, "mem_mb": 2000, "runtime": 30}


def res(kind, key):
    """Configured resource ``key`` (threads, mem_mb, runtime) for rule group ``kind``."""
    return config.get("resources", {}).get(kind, {}).get(key, _RESOURCE_DEFAULTS[key])


def runtime(kind):
    """Runtime in minutes, growing with the attempt number (for --retries)."""
    base = res(kind, "runtime")
    return lambda wildcards, attempt: base * attempt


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
