"""Each game's small profile (issue #42; `make smoke` runs it in its scratch copy): every configuration
of every game's params file, the competitive games' and the one-team games' (issue #61), trained as the
train stage trains it, then read with the game's measures.

    python scripts/games_profile.py --params-dir data/games/params data/teams/params --out-dir data/games/profile

In the smoke copy the params files are the smoke profile's (stages games_params and team_params write them
from its params.maddpg.yaml), so a profile takes seconds per configuration. Per game and configuration it writes
the train stage's two files under ``--out-dir/<game>`` and prints the episodes' measures (the two counts
and the game's outcome, maddpgx.analysis.measures) beside greedy play's (maddpgx.rl.greedy.greedy_episodes, which
keeps a history reader's window).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from maddpgx import summary
from maddpgx.analysis.measures import episode_measures
from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.rl.greedy import greedy_episodes
from maddpgx.rl.train import configure_process, train_config


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    folders = [Path("data/games/params"), Path("data/teams/params")]
    parser.add_argument("--params-dir", type=Path, nargs="+", default=folders)
    parser.add_argument("--out-dir", type=Path, default=Path("data/games/profile"))
    parser.add_argument("--greedy-episodes", type=int, default=10)
    args = parser.parse_args()
    files = [f for folder in args.params_dir for f in sorted(folder.glob("*.yaml"))]
    if not files:
        folders = ", ".join(str(f) for f in args.params_dir)
        raise ParamsError(f"{folders}: no game params files (stages games_params and team_params write them)")
    games = {f.stem: load_params(f) for f in files}  # every file checked before anything trains
    configure_process()
    rows = []
    for game, params in games.items():
        for config in params.configs:
            result = train_config(params, config, progress=False)
            models = {"seeds": params.train.seeds, "agents": result.models}
            summary.write_summary(result.log, models, config, args.out_dir / game)
            episodes = summary.read_episodes(args.out_dir / game / "episodes" / f"{config}.parquet")
            trained = episode_measures(episodes).mean().add_prefix("train_")
            # greedy_episodes keeps each history reader's window (#51's adversary_history; greedy_measures
            # refuses them), read with the episodes file's measures
            greedy = episode_measures(greedy_episodes(params, config, models, args.greedy_episodes)).mean()
            rows.append({"game": game, "config": config, **trained.round(3), **greedy.add_prefix("greedy_").round(3)})
            print(f"{game} {config}: done", file=sys.stderr, flush=True)
    table = pd.DataFrame(rows)
    for game, part in table.groupby("game", sort=False):  # one table a game: its own measures' columns
        print(f"\n{game}\n" + part.drop(columns="game").dropna(axis=1, how="all").to_string(index=False))


if __name__ == "__main__":
    sys.exit(main())
