#!/usr/bin/env bash
# Keep finished train@ stages: push their outputs and run-cache entries into the local DVC
# remote data/store (git-ignored: its objects are the 4-11 MB logs and models) and stage
# dvc.lock for a git commit.
#   scripts/keep.sh CONFIG [CONFIG ...]        (make keep CONFIGS="normal pred")
# A clone on this machine then restores them with `make repro` (scripts/repro_train.sh) instead of training.
# Outputs go up before the run-cache entries that point at them, as in scripts/worker.sh.
set -euo pipefail
source "$(dirname "$0")/train_stages.sh"
for s in "${stages[@]}"; do
  # Only a stage whose outputs match params, code and dvc.lock now is worth keeping.
  if [ "$(dvc status --json "$s")" != "{}" ]; then
    echo "error: $s is not up to date (train it first: dvc repro -s $s); nothing kept" >&2
    exit 2
  fi
done
dvc push -q -r results "${stages[@]}"
dvc push -q -r results --run-cache "${stages[@]}"
git add dvc.lock
echo "kept ${stages[*]} in data/store; commit dvc.lock now"
