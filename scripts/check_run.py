"""Check a finished configuration right away: its counts, its learning, and which runs collapsed.

    python scripts/check_run.py CONFIG [CONFIG ...] [--episodes-dir data/summary/episodes]

Per seed: both counts (each within 0 to the run's episodes), the prey's mean reward in the first
and last 500 episodes, and each side's mean action entropy over the last 500 episodes. A side
whose entropy there is below 0.1 nats (uniform over 5 actions is 1.61) acts almost
deterministically: its policy collapsed, as the paper's low-mode runs are expected to.
"""

from __future__ import annotations

import argparse
import sys

from maddpgx.analysis.calibration import binned_summary
from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.errors import LogError
from maddpgx.pages.reproduction import COLLAPSED_BELOW
from maddpgx.summary import read_episodes


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("configs", nargs="+")
    parser.add_argument("--episodes-dir", default="data/summary/episodes")
    args = parser.parse_args()
    params = load_params()
    for name in args.configs:
        params.config(name)
    for name in args.configs:
        summary = binned_summary(read_episodes(f"{args.episodes_dir}/{name}.parquet"))
        episodes = int(summary.groupby("seed")["episodes"].sum().iloc[0])
        print(f"## {name}: {summary['seed'].nunique()} seeds x {episodes:,} episodes\n")
        print("| seed | prey > 0 | prey > predators | prey reward, first / last 500 "
              "| entropy predators / prey, last 500 |")  # fmt: skip
        print("|---|---|---|---|---|")
        for seed, runs in summary.groupby("seed"):
            above, above_sum = int(runs["prey_above_zero"].sum()), int(runs["prey_above_predator_sum"].sum())
            if not (0 <= above <= episodes and 0 <= above_sum <= episodes):
                raise LogError(f"{name}: seed {seed}'s counts {above}, {above_sum} are outside 0-{episodes}")
            first, last = runs.iloc[0], runs.iloc[-1]
            flags = [side for side in ("predator", "prey") if last[f"{side}_entropy"] < COLLAPSED_BELOW]
            note = f" (collapsed: {', '.join(flags)})" if flags else ""
            print(f"| {seed} | {above:,} | {above_sum:,} | {first['prey_reward']:.1f} / {last['prey_reward']:.1f} | "
                  f"{last['predator_entropy']:.3f} / {last['prey_entropy']:.3f}{note} |")  # fmt: skip
        print()


if __name__ == "__main__":
    sys.exit(main())
