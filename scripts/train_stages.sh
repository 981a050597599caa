# Sourced by worker.sh with its CONFIG arguments: checks them and GRID (a usage line or
# one error line, exit 2) and sets `stages` to their train stages: train@<config> for the port grid,
# train_maddpg@<config> for the maddpg grid, both unless GRID names one (src/maddpgx/grids.py).
if [ $# -eq 0 ]; then
  echo "usage: [GRID=port|maddpg] scripts/$(basename "$0") CONFIG [CONFIG ...]" >&2
  exit 2
fi
mapfile -t stages < <(python "$(dirname "${BASH_SOURCE[0]}")/check_configs.py" "$@" || echo "!failed")
if [ "${stages[-1]}" = "!failed" ]; then
  exit 2
fi
