#!/usr/bin/env bash
# Lay out a scratch copy of this repository that runs the pipeline with another params file:
#   scripts/pipeline_copy.sh DIR PARAMS_FILE
# The copy holds the working tree's tracked and untracked-but-not-ignored files except the kept
# results (data/store, data/summary, data/maddpg/summary: another params file's runs), PARAMS_FILE
# as its params.yaml and params.maddpg.yaml written from it, no dvc.lock, and a git repository of
# its own (DVC needs one). Used by `make smoke` and by the end-to-end tests, so that both run
# exactly the project's stages.
set -euo pipefail
dir=$1
params=$2
root=$(git rev-parse --show-toplevel)
rm -rf "$dir"
mkdir -p "$dir"
(cd "$root" && git ls-files -co --exclude-standard -z -- . ':!data/store' ':!data/summary' ':!data/maddpg/summary' | tar --null -T - -cf -) | tar -xf - -C "$dir"
cp "$params" "$dir/params.yaml"
rm -f "$dir/dvc.lock"
rm -rf "$dir/reports" && mkdir -p "$dir/reports"
cd "$dir"
python stages/grid_params.py  # the maddpg grid's params follow the copy's params.yaml (src/maddpgx/grids.py)
git init -q
git add -A
git -c user.email=pipeline@localhost -c user.name=pipeline commit -qm "pipeline copy"
