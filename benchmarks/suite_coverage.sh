#!/usr/bin/env bash
# Line coverage of src/ and stages/ by the suite as `make test` runs it, the stage processes that DVC,
# make and the tests start included, as a coverage.py JSON report:
#   benchmarks/suite_coverage.sh OUT.json [PYTEST_ARGS ...]
#   python benchmarks/coverage_compare.py BEFORE.json AFTER.json     (per module: covered lines, lost, gained)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: benchmarks/suite_coverage.sh OUT.json [PYTEST_ARGS ...]" >&2
  exit 2
fi
out=$(realpath "$1")
shift
cd "$(dirname "$0")/.."
COVERAGE_DATA_DIR=$(mktemp -d)
export COVERAGE_DATA_DIR
python -m pytest -q --cov --cov-config=benchmarks/coverage.toml --cov-report="json:$out" "$@"
