#!/usr/bin/env bash
# One train stage for `make repro`:  scripts/repro_train.sh STAGE   (train@normal, train_maddpg@pred)
# - kept in data/store (`make keep`): restored, not trained;
# - its logs and models nowhere (a clone with git alone, which keeps their data/summary), its params
#   and code unchanged: skipped (--allow-missing);
# - changed: restored from the run cache when some machine pushed that run (#7), else trained.
# `repro --pull --allow-missing` alone would skip a kept stage without restoring it, so the kept
# outputs are pulled first; a pull that finds nothing is not an error here.
set -euo pipefail
stage="$1"
dvc --wait-for-lock pull -q "$stage" >/dev/null 2>&1 || true
exec dvc --wait-for-lock repro --pull --allow-missing -s "$stage"
