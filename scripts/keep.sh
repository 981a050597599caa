#!/usr/bin/env bash
# Keep finished train@ stages: push their outputs and run-cache entries into the local DVC
# remote data/store (git-ignored: its objects are the 4-11 MB logs and models) and stage
# dvc.lock for a git commit.
#   scripts/keep.sh CONFIG [CONFIG ...]        (make keep CONFIGS="normal pred")
# A clone on this machine then restores them with `make repro` (scripts/repro_train.sh) instead of training.
# Outputs go up before the run-cache entries that point at them, as in scripts/worker.sh.
set -euo pipefail
source "$(dirname "$0")/train_stages.sh"
# Only a stage whose outputs match params, code and dvc.lock now is worth keeping (one status call for
# all: each dvc call reads the whole pipeline).
stale=$(dvc status --json "${stages[@]}" | python -c 'import json, sys; print(*sorted(json.load(sys.stdin)))')
if [ -n "$stale" ]; then
  verb=$([ "$stale" = "${stale%% *}" ] && echo is || echo are)
  echo "error: ${stale// /, } $verb not up to date (train first: dvc repro -s ${stale%% *}); nothing kept" >&2
  exit 2
fi
dvc push -q -r results "${stages[@]}"
dvc push -q -r results --run-cache "${stages[@]}"
git add dvc.lock
echo "kept ${stages[*]} in data/store; commit dvc.lock now"
