#!/usr/bin/env bash
# A worker machine: train some configurations and bundle them for an assembler.
#   scripts/worker.sh CONFIG [CONFIG ...]        (make worker CONFIGS="normal pred"; GRID=port|maddpg for one grid)
# Each stage's bundle (its git-kept outputs and dvc.lock entry, scripts/bundles.py) lands in
# ${BUNDLES:-bundles}/; carry the folders to the assembler (a shared disk, scp, a CI artefact), where
# `make assemble` takes them and runs the rest (docs/several-machines.md).
set -euo pipefail
source "$(dirname "$0")/train_stages.sh"
dvc repro -s grid_params extra_params  # the maddpg grid's and the extra blocks' params (the same bytes on every worker)
for s in "${stages[@]}"; do
  dvc repro -s "$s"
done
python "$(dirname "$0")/bundles.py" make --out "${BUNDLES:-bundles}" "${stages[@]}"
