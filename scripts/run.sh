#!/usr/bin/env bash
# Set up the environment and run the workflow.  Default: the reduced CI configuration
# (every rule, minutes on 2 cores).  Usage: scripts/run.sh [CONFIG.yaml] [snakemake args]
#   scripts/run.sh                       # reduced configuration
#   scripts/run.sh config/laptop.yaml    # the committed figures/ (hours)
#   scripts/run.sh config/config.yaml    # the paper at full statistics (cluster)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
config=${1:-config/ci.yaml}
shift || true
exec .venv/bin/snakemake --cores all --configfile "$config" "$@"
