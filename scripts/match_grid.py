"""How far this machine reproduces a committed grid: train one configuration's first episodes here, at
the grid's params, and compare them, episode by episode, with the grid's committed episode summary.

    python scripts/match_grid.py --config normal --episodes 2000
    python scripts/match_grid.py --grid maddpg --config pred --episodes 2000

Runs are deterministic on one machine, but their float rounding follows the CPU's BLAS and vector
kernels, so another CPU can part from the grid's numbers after a while (docs/determinism.md). Per
seed this prints the first episode whose prey reward differs from the grid's ("none": identical so
far) and the episodes with prey reward > 0 here and in the grid, per block of 500.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from maddpgx import summary
from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.grids import GRIDS, grid
from maddpgx.rl.train import configure_process, train_config

BLOCK = 500


def first_differences(here: pd.DataFrame, committed: pd.DataFrame) -> pd.DataFrame:
    """Per seed of ``here``: the first episode whose prey reward is not the committed one, bit for bit
    ("none" if none), and the episodes with prey reward > 0 in each, over ``here``'s episodes."""
    keys = ["seed", "episode"]
    both = here[[*keys, "prey", "prey_above_zero"]].merge(
        committed[[*keys, "prey", "prey_above_zero"]], on=keys, suffixes=("", "_grid"), validate="one_to_one"
    )
    if len(both) != len(here):
        raise ParamsError("the committed episode summary lacks some of this run's seeds or episodes")
    rows = []
    for seed, run in both.groupby("seed"):
        differ = run.episode[run.prey != run.prey_grid]
        rows.append({
            "seed": seed,
            "first_differing_episode": str(differ.min()) if len(differ) else "none",
            "prey_above_zero": int(run.prey_above_zero.sum()),
            "prey_above_zero_grid": int(run.prey_above_zero_grid.sum()),
        })  # fmt: skip
    return pd.DataFrame(rows)


def per_block(episodes: pd.DataFrame) -> pd.DataFrame:
    """Episodes with prey reward > 0 per seed (rows) and block of 500 episodes (columns)."""
    return episodes.assign(block=episodes.episode // BLOCK).pivot_table(
        index="seed", columns="block", values="prey_above_zero", aggfunc="sum"
    )


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grid", default="port", choices=[g.name for g in GRIDS])
    parser.add_argument("--config", default="normal")
    parser.add_argument("--episodes", type=int, default=300, help="how many of the run's first episodes")
    args = parser.parse_args()
    if args.episodes < 1:
        raise ParamsError(f"--episodes {args.episodes}: give at least 1")
    chosen = grid(args.grid)
    params = load_params(chosen.params_file)
    params.config(args.config)  # a mistyped name fails here, before any training
    path = Path(chosen.episodes_dir) / f"{args.config}.parquet"
    committed = summary.read_episodes(path)
    # Checked before training, which can take hours: the run must lie inside the committed one.
    missing = sorted(set(params.train.seeds) - set(committed.seed))
    if missing:
        raise ParamsError(f"{path}: no episodes of seeds {missing}, which {chosen.params_file} trains")
    if args.episodes > committed.episode.max() + 1:
        raise ParamsError(f"--episodes {args.episodes}: {path} holds {committed.episode.max() + 1} per seed")
    # The grid's params, cut to the first episodes: the shorter run's buffer is smaller, but it never
    # wraps, so it holds and samples what the full run's does by then.
    train = params.train.model_copy(update={"episodes": args.episodes})
    configure_process()
    log = train_config(params.model_copy(update={"train": train}), args.config, progress=False).log
    here = summary.episode_table(log)
    print(first_differences(here, committed).to_string(index=False))
    print(f"\nepisodes with prey reward > 0 per {BLOCK}, here:\n{per_block(here).to_string()}")
    print(f"\nthe grid's:\n{per_block(committed[committed.episode < args.episodes]).to_string()}")


if __name__ == "__main__":
    sys.exit(main())
