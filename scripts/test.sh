#!/usr/bin/env bash
# Set up the environment and run the whole test suite (unit, physics, regression,
# workflow incl. a reduced end-to-end Snakemake run).  Extra arguments go to pytest.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit 1
export NUMBA_NUM_THREADS=1
.venv/bin/python -m pytest -ra --durations=25 "$@"
rc=$?
if [ "$rc" -eq 5 ]; then
  echo "pytest collected no tests: failing on purpose" >&2
  exit 1
fi
exit "$rc"
