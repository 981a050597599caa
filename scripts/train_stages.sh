# Sourced by worker.sh and keep.sh with their CONFIG arguments: checks them (a usage line or one
# error line, exit 2) and sets `stages` to their train@<config> stage names.
if [ $# -eq 0 ]; then
  echo "usage: scripts/$(basename "$0") CONFIG [CONFIG ...]" >&2
  exit 2
fi
python "$(dirname "${BASH_SOURCE[0]}")/check_configs.py" "$@"
stages=()
for c in "$@"; do stages+=("train@$c"); done
