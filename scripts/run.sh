#!/usr/bin/env bash
# Set up the environment and run the workflow.  Default: the reduced CI configuration
# (every rule, minutes on 2 cores; its products go to results/figures/, and only a
# paper-quality configuration writes the committed figures/).  Usage: scripts/run.sh [CONFIG.yaml] [snakemake args]
#   scripts/run.sh                       # reduced configuration
#   scripts/run.sh config/laptop.yaml    # the committed figures/ (hours)
#   scripts/run.sh config/config.yaml    # the paper at full statistics (cluster)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
config=${1:-config/ci.yaml}
shift || true
# a syntax error or a missing key is reported with its file and line before any job
.venv/bin/python -m ringsim check-config "$config"
exec .venv/bin/snakemake --cores all --configfile "$config" "$@"
