"""Workflow configuration files: reading them and explaining what is wrong with them.

Used by the Snakemake workflow (``workflow/rules/common.smk``) and by
``ringsim check-config`` (which ``scripts/run.sh`` calls before Snakemake, because
Snakemake's own reader reports a YAML syntax error without its file or line).
"""

from __future__ import annotations

import os
from pathlib import Path

import yaml

#: the schema, relative to the repository root
SCHEMA_RELATIVE = Path("workflow") / "schemas" / "config.schema.yaml"


def load_config(path: str | os.PathLike) -> dict:
    """Read a YAML configuration; errors name the file (and line and column).

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    ValueError
        A YAML syntax error (with its position), an empty file or a file whose top level
        is not a mapping of keys.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"config file {path} does not exist")
    text = path.read_text()
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f", line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        context = getattr(exc, "context", None)
        detail = f"{problem} ({context})" if context else problem
        raise ValueError(f"{path}{where}: YAML syntax error: {detail}") from None
    if data is None:
        raise ValueError(
            f"{path} is empty: a configuration sets every key of the schema "
            f"({SCHEMA_RELATIVE}); start from config/ci.yaml or config/config.yaml"
        )
    if not isinstance(data, dict):
        raise ValueError(
            f"{path}: the top level must be a mapping of keys (run_label: ..., steady: ...), "
            f"got a {type(data).__name__}"
        )
    return data


def load_schema(path: str | os.PathLike) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def _dotted(path) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _resolve(schema: dict, sub):
    """Follow a local ``#/$defs/...`` reference of the schema."""
    ref = sub.get("$ref", "") if isinstance(sub, dict) else ""
    if ref.startswith("#/$defs/"):
        target = schema["$defs"][ref[len("#/$defs/") :]]
        return {**target, **{k: v for k, v in sub.items() if k != "$ref"}}
    return sub


def allowed(schema: dict, sub) -> str:
    """Human-readable description of what a schema node allows."""
    sub = _resolve(schema, sub)
    parts = []
    if "enum" in sub:
        parts.append(f"one of {', '.join(map(str, sub['enum']))}")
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
        inner = allowed(schema, sub["items"])
        if inner:
            parts.append(f"items: {inner}")
    if "description" in sub:
        parts.append(f"({sub['description'].strip()})")
    return ", ".join(parts)


def schema_errors(config: dict, schema: dict) -> list[str]:
    """One line per schema violation, each naming the offending key and what is allowed."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    lines = []
    errors = sorted(validator.iter_errors(config), key=lambda e: [str(p) for p in e.absolute_path])
    for err in errors:
        key = _dotted(err.absolute_path)
        if err.validator == "additionalProperties" and isinstance(err.instance, dict):
            known = sorted(err.schema.get("properties", {}))
            for extra in sorted(set(err.instance) - set(known)):
                name = f"{key}.{extra}" if key else str(extra)
                under = f" under {key!r}" if key else ""
                lines.append(
                    f"config key '{name}' is not allowed (unknown key; allowed keys{under}: "
                    f"{', '.join(known)})"
                )
        elif err.validator == "required" and isinstance(err.instance, dict):
            for missing in err.validator_value:
                if missing not in err.instance:
                    name = f"{key}.{missing}" if key else str(missing)
                    sub = err.schema.get("properties", {}).get(missing, {})
                    lines.append(
                        f"config key '{name}' is missing (required; allowed: "
                        f"{allowed(schema, sub) or 'see the schema'})"
                    )
        else:
            lines.append(
                f"config key '{key}': {err.message}; allowed: {allowed(schema, err.schema) or '?'}"
            )
    return lines


def find_schema(start: str | os.PathLike) -> Path:
    """The schema of the repository holding ``start`` (or the current directory)."""
    for base in (Path(start).resolve(), Path.cwd().resolve()):
        for parent in (base, *base.parents):
            candidate = parent / SCHEMA_RELATIVE
            if candidate.is_file():
                return candidate
    here = Path(__file__).resolve().parents[2] / SCHEMA_RELATIVE  # source checkout
    if here.is_file():
        return here
    raise FileNotFoundError(f"cannot find {SCHEMA_RELATIVE}; give --schema")


# --------------------------------------------------------------------------- cross-key checks
def grid_name(value) -> str:
    """Grid value as it appears in file names: 1 -> '1.0', 0.25 -> '0.25', 3.6 -> '3.6'."""
    s = f"{float(value):g}"
    if "e" in s:
        raise ValueError(f"grid value {value} cannot be written as a plain decimal")
    return s if "." in s else f"{s}.0"


def _close(a, b) -> bool:
    return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(b)))


def cross_key_errors(cfg: dict) -> list[str]:
    """The cross-key checks the schema cannot express: one line per problem, naming the
    config key, its value and what is allowed (an empty list for a good config).

    ``cfg`` must be valid against the schema (:func:`schema_errors` first).
    """
    lines = []
    st = cfg["steady"]
    block = st.get("block_orbits")
    if block is not None and st["orbits"] < 2 * block:
        lines.append(
            f"config key 'steady.orbits' = {st['orbits']} must be at least two error "
            f"blocks, 2 * 'steady.block_orbits' = {2 * block} (allowed: orbits >= 2 * "
            "block_orbits)"
        )
    tr, t2 = cfg["transport"], cfg["table2"]
    steady_grid = "allowed: values of the steady grid"

    def check(key: str, values, grid_key: str, grid, note: str = "") -> None:
        """A line per value of config key ``key`` (a list, or one value) not in ``grid``."""
        items = enumerate(values) if isinstance(values, list) else [(None, values)]
        for i, value in items:
            if not any(_close(value, v) for v in grid):
                name = key if i is None else f"{key}[{i}]"
                tail = f" ({note})" if note else ""
                lines.append(f"config key '{name}' = {value} is not in '{grid_key}' {grid}{tail}")

    for key in ("omegaz", "tau"):
        check(f"table1.{key}", cfg["table1"][key], f"steady.{key}", st[key], steady_grid)
    for key in ("omegaz", "tau"):
        check(
            f"transport.{key}",
            tr[key],
            f"steady.{key}",
            st[key],
            f"{steady_grid}, which gives p_c(tau)",
        )
    for i, extra in enumerate(tr.get("extra", [])):
        check(f"transport.extra[{i}].omegaz", extra["omegaz"], "transport.omegaz", tr["omegaz"])
        check(f"transport.extra[{i}].tau", extra["tau"], "steady.tau", st["tau"], steady_grid)
    check(
        "table1.omegaz",
        cfg["table1"]["omegaz"],
        "transport.omegaz",
        tr["omegaz"],
        "Table I's transport columns come from those runs",
    )
    check("table2.tau", t2["tau"], "transport.tau", tr["tau"])
    if not any(_close(t2["tau"], v) for v in t2["steady_tau"]):
        lines.append(
            f"config key 'table2.steady_tau' {t2['steady_tau']} must contain 'table2.tau' "
            f"= {t2['tau']}"
        )
    check("table2.omegaz", t2["omegaz"], "transport.omegaz", tr["omegaz"])
    for name, point in cfg["examples"].items():
        for key in ("omegaz", "tau"):
            check(f"examples.{name}.{key}", point[key], f"transport.{key}", tr[key])
    seen = {}
    for i, survey in enumerate(cfg["overstability"]["surveys"]):
        oz = grid_name(survey["omegaz"])
        if oz in seen:
            lines.append(
                f"config key 'overstability.surveys[{i}].omegaz' = {survey['omegaz']} repeats "
                f"surveys[{seen[oz]}] (allowed: one survey per Omega_z/Omega)"
            )
        seen[oz] = i
    kmax = cfg["overstability"]["kmax"]
    for _, _, lx, _ in os_run_specs(cfg):
        if round(lx / 4) < 2 * kmax:
            lines.append(
                f"config key 'overstability.kmax' = {kmax} is too large for the run with "
                f"L_x = {lx} r (allowed: kmax <= round(L_x / 4) / 2 = {round(lx / 4) // 2})"
            )
            break
    orbits_of = {}
    for oz, tau, lx, orbits in os_run_specs(cfg):
        if orbits_of.setdefault((oz, tau, lx), orbits) != orbits:
            lines.append(
                f"overstability run omegaz={oz}, tau={tau}, lx={lx} is asked for with "
                f"{orbits_of[(oz, tau, lx)]} and {orbits} orbits (surveys / fig02c / fig03 / "
                "fig04b); give them the same orbits, or a different tau or lx"
            )
    return lines


def os_run_specs(cfg: dict) -> list[tuple[str, str, int, float]]:
    """(omegaz, tau, lx, orbits) of every large-box run the config asks for."""
    os_cfg = cfg["overstability"]
    specs = []
    for survey in os_cfg["surveys"]:
        for tau in survey["tau"]:
            specs.append(
                (grid_name(survey["omegaz"]), grid_name(tau), int(survey["lx"]), survey["orbits"])
            )
    for key in ("fig02c", "fig03"):
        run = os_cfg[key]
        specs.append(
            (grid_name(run["omegaz"]), grid_name(run["tau"]), int(run["lx"]), run["orbits"])
        )
    run = os_cfg["fig04b"]
    for oz in run["omegaz"]:
        specs.append((grid_name(oz), grid_name(run["tau"]), int(run["lx"]), run["orbits"]))
    return specs
