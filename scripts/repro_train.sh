#!/usr/bin/env bash
# The train stages for `make repro`:  scripts/repro_train.sh JOBS
# (every configuration of params.yaml, of both grids: train@normal ... train_maddpg@prey_online). Each is
# - kept in data/store (`make keep`): restored, not trained;
# - its logs and models nowhere (a clone with git alone, which keeps their data/summary), its params
#   and code unchanged: skipped (--allow-missing);
# - changed: restored from the run cache when some machine pushed that run (#7), else trained,
#   JOBS stages at a time (DVC has no `repro --jobs`).
# The first two cases are decided for every stage at once, by one `dvc pull` and one dry run: a clone
# whose stages are all up to date should not pay two dvc calls (seconds each) per stage.
# `repro --pull --allow-missing` alone would skip a kept stage without restoring it, so the kept
# outputs are pulled first; a pull that finds nothing is not an error here.
set -euo pipefail
if [ $# -ne 1 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/repro_train.sh JOBS   (JOBS: how many stages train at a time, a whole number > 0)" >&2
  exit 2
fi
jobs=$1
stages=$(python "$(dirname "$0")/check_configs.py" --all)  # params.yaml checked: one line and exit 2 if bad
# One dvc call for all: each target named on its own costs a second or more (DVC collects it apart),
# a glob per grid does not. Every cached output of the pipeline is a train stage's, so a plain pull
# restores exactly the kept ones.
mapfile -t globs < <(sed 's/@.*/@*/' <<<"$stages" | sort -u)
dvc --wait-for-lock pull -q >/dev/null 2>&1 || true
dry=$(dvc --wait-for-lock repro --dry --allow-missing --glob -s "${globs[@]}")
mapfile -t todo < <(sed -n "s/^Running stage '\(.*\)':$/\1/p" <<<"$dry")  # -s: the globs' stages only
if [ ${#todo[@]} -eq 0 ]; then
  echo "train stages: none to run of $(wc -l <<<"$stages")"
  exit 0
fi
printf '%s\n' "${todo[@]}" | xargs -P "$jobs" -I{} dvc --wait-for-lock repro --pull --allow-missing -s {}
