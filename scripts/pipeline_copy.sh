#!/usr/bin/env bash
# Lay out a scratch copy of this repository that runs the pipeline with another params file:
#   scripts/pipeline_copy.sh DIR PARAMS_FILE [EXTRA_FILE]
# The copy holds the working tree's tracked and untracked-but-not-ignored files except the trained
# results (data/summary, data/maddpg/summary, data/extra/summary, data/games/summary and greedy,
# data/paper/summary: another params file's runs; params.games.yaml's trained and extensions and
# params.paper.yaml's paper_runs and paper_extensions are emptied, the games' greedy window 10 episodes, their training
# window at most the copy's episodes), PARAMS_FILE
# as its params.yaml and params.maddpg.yaml written from it, EXTRA_FILE as its params.extra.yaml (without
# it, no extra blocks) and their params files, no dvc.lock, and a git repository of
# its own (DVC needs one). Used by `make smoke` and by the end-to-end tests, so that both run
# exactly the project's stages.
set -euo pipefail
dir=$1
params=$2
extra=${3:-}
root=$(git rev-parse --show-toplevel)
rm -rf "$dir"
mkdir -p "$dir"
(cd "$root" && git ls-files -co --exclude-standard -z -- . ':!data/summary' ':!data/maddpg/summary' ':!data/extra/summary' \
  ':!data/games/summary' ':!data/games/greedy' ':!data/paper/summary' | tar --null -T - -cf -) | tar -xf - -C "$dir"
cp "$params" "$dir/params.yaml"
if [ -n "$extra" ]; then
  cp "$extra" "$dir/params.extra.yaml"
else
  # history_probe: null -- stage history_probe tracks the key, so every params.extra.yaml has it
  printf '# No extra blocks in this copy (scripts/pipeline_copy.sh).\ngrid: maddpg\nhistory_probe: null\nblocks: {}\n' \
    >"$dir/params.extra.yaml"
fi
mkdir -p "$dir/data/extra/summary" && touch "$dir/data/extra/summary/.gitkeep"  # stage extra_runs reads the folder
# No games-grid runs either (their stages would train at the committed scale), a short greedy window, and a
# training window no longer than the copy's runs (stage games refuses a window longer than the runs).
python - "$dir/params.games.yaml" "$dir/params.yaml" <<'PY'
import re, sys
from ruamel.yaml import YAML
path, params = sys.argv[1:]
episodes = YAML(typ="safe", pure=True).load(open(params))["train"]["episodes"]
text = open(path).read()
for key in ("trained", "extensions"):
    text = re.sub(rf"^{key}:\n(?:  .*\n)*", f"{key}: {{}}\n", text, flags=re.M)
text = re.sub(r"greedy_episodes: \d+", "greedy_episodes: 10", text)
text = re.sub(r"(\n  window: )(\d+)", lambda m: m[1] + str(min(int(m[2]), episodes)), text)
open(path, "w").write(text)
PY
# Nor issue #62's paper runs (60,000 episodes each) and their extensions.
python - "$dir/params.paper.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
for key in ("paper_runs", "paper_extensions"):  # the extensions extend those runs
    text = re.sub(rf"^{key}:\n(?:  .*\n)*", f"{key}: {{}}\n", text, flags=re.M)
open(sys.argv[1], "w").write(text)
PY
# (paper_chance depends on the setup's predator-prey folder, data/paper/summary/simple_tag-openai, alone)
for folder in data/games/summary data/games/greedy data/paper/summary/simple_tag-openai data/paper/eval; do
  mkdir -p "$dir/$folder" && touch "$dir/$folder/.gitkeep"
done
rm -f "$dir/dvc.lock"
rm -rf "$dir/reports" && mkdir -p "$dir/reports"
cd "$dir"
python stages/grid_params.py  # the maddpg grid's params follow the copy's params.yaml (src/maddpgx/grids.py)
python stages/extra_params.py  # and the extra blocks' follow the grid's
git init -q
git add -A
git -c user.email=pipeline@localhost -c user.name=pipeline commit -qm "pipeline copy"
