#!/usr/bin/env bash
# Set everything up on a fresh machine (test tools, Chromium), then run the whole suite.
# Extra arguments go to pytest, e.g. `bash scripts/test.sh -m "not slow"` for a quick run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh dev
REWARDLAB_TEST_POSTGRES_URL="$(bash scripts/postgres.sh)"
export REWARDLAB_TEST_POSTGRES_URL
.venv/bin/ruff check src tests benchmarks notebooks
.venv/bin/mypy
.venv/bin/lint-imports --no-cache
exec .venv/bin/python -m pytest "$@"
