#!/usr/bin/env bash
# A worker machine: train some configurations and share them through the DVC remote and run cache.
#   scripts/worker.sh CONFIG [CONFIG ...]        (make worker CONFIGS="normal pred"; GRID=port|maddpg for one grid)
# Then any machine assembles the report with `dvc repro --pull` (make assemble), which restores
# these train@ stages from the run cache instead of retraining them.
#
# Order matters for a worker that dies mid-push: the outputs go up first, the run-cache entries
# (which point at them) second, so the remote never holds an entry whose outputs are missing.
# Each object is written to a temporary name and renamed (DVC), so none is ever half-written;
# two workers pushing the same object write the same bytes.
set -euo pipefail
source "$(dirname "$0")/train_stages.sh"
dvc repro -s grid_params extra_params  # the maddpg grid's and the extra blocks' params (the same bytes on every worker)
for s in "${stages[@]}"; do
  dvc repro --pull -s "$s"
done
dvc push "${stages[@]}"
dvc push --run-cache "${stages[@]}"
