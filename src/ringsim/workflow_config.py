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
