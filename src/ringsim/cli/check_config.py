"""``ringsim check-config``: a config against the schema (:mod:`ringsim.workflow_config`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ringsim.cli.formatting import add_command
from ringsim.workflow_config import (
    SCHEMA_RELATIVE,
    cross_key_errors,
    find_schema,
    load_config,
    load_schema,
    schema_errors,
)

SUMMARY = "check a workflow configuration file against the schema"
DESCRIPTION = (
    "Read a workflow configuration (YAML) and check it against "
    f"{SCHEMA_RELATIVE}: syntax errors are reported with file, line and column, "
    "and each schema violation with the key and its allowed values; a schema-valid file "
    "then gets the workflow's cross-key checks (docs §8.3). Exit 0 if the file is valid."
)


def register(sub) -> None:
    p = add_command(sub, "check-config", SUMMARY, DESCRIPTION, _main)
    p.add_argument("config", help="YAML configuration file, e.g. config/ci.yaml")
    p.add_argument("--schema", default=None, help="schema file (default: the repository's)")


def _main(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    schema_path = Path(args.schema) if args.schema else find_schema(Path(args.config).parent)
    lines = schema_errors(config, load_schema(schema_path))
    if not lines:  # the cross-key checks need a schema-valid config
        lines = cross_key_errors(config)
    if lines:
        raise ValueError(
            f"invalid configuration {args.config} (schema {schema_path}):\n  " + "\n  ".join(lines)
        )
    print(f"[ringsim] {args.config}: valid ({schema_path})")
    return 0
