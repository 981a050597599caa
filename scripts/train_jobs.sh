#!/usr/bin/env bash
# The train stages that `dvc repro` would run, JOBS at a time:  scripts/train_jobs.sh JOBS
# (`make repro` runs it before `dvc repro`, which then finds them done). DVC 3 has no `repro --jobs`;
# it releases its repository lock while a stage's command runs, so several `dvc repro -s` can train at
# once. With JOBS=1, or one stage to train, `dvc repro` alone trains it.
set -euo pipefail
if [ $# -ne 1 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/train_jobs.sh JOBS   (JOBS: how many stages train at a time, a whole number > 0)" >&2
  exit 2
fi
jobs=$1
mapfile -t todo < <(dvc repro --dry | sed -n "s/^Running stage '\(train[a-z_]*@[^']*\)':$/\1/p")
if [ "$jobs" -eq 1 ] || [ ${#todo[@]} -le 1 ]; then
  exit 0
fi
echo "training ${#todo[@]} stages, $jobs at a time: ${todo[*]}"
printf '%s\n' "${todo[@]}" | xargs -P "$jobs" -I{} dvc --wait-for-lock repro -s {}
