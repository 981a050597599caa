"""DVC stages games_greedy@<game>-<config> and games_greedy_grid: the secondary window of issue #51's
plan, greedy play of final policies.

    python stages/games_greedy.py --game simple_push --config ddpg     # a trained configuration
    python stages/games_greedy.py --grid-runs                          # plan.grid_runs (the grid's runs)
    python stages/games_greedy.py --extension simple_push-ddpg-seeds8-15  # an extension's seeds

Plays the configuration's final policies (data/games/summary/<game>/policies/<config>.pt; a grid run's
from its grid's summary) greedily for plan.greedy_episodes episodes a run, from resets no training
episode used, and writes every run's measures (maddpgx.analysis.games.run_measures over all of them)
to data/games/greedy/<game>-<config>.csv (an extension's: data/games/greedy/<key>.csv).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from maddpgx import summary
from maddpgx.analysis.games import check_plan, run_measures
from maddpgx.atomic import write_text
from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.games_params import (
    GAMES_DIR,
    GAMES_FILE,
    GamesPlan,
    extension_params_file,
    game_params_file,
    load_games,
    stage_key,
)
from maddpgx.grids import grid
from maddpgx.rl.greedy import greedy_episodes
from maddpgx.rl.train import configure_process


def measured(plan: GamesPlan, game: str, config: str, policies: Path, params_file: str) -> str:
    params = load_params(params_file)
    episodes = greedy_episodes(params, config, summary.load_models(policies), plan.greedy_episodes)
    measures = run_measures(episodes, game, plan.greedy_episodes, list(plan.thresholds.get(game, [])))
    return measures.assign(game=game, config=config).to_csv(index=False)


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--game")
    parser.add_argument("--config")
    parser.add_argument("--grid-runs", action="store_true", help="every run of plan.grid_runs")
    parser.add_argument("--extension", help="a key of extensions: its seeds' final policies")
    parser.add_argument("--games", default=GAMES_FILE)
    parser.add_argument("--params-dir", default=GAMES_DIR, help="the games' params files (stage games_params)")
    parser.add_argument("--summary-dir", default="data/games/summary")
    parser.add_argument("--out-dir", default="data/games/greedy")
    args = parser.parse_args()
    games, _ = load_games(args.games)
    plan = games.plan
    if plan is None:
        raise ParamsError(f"{args.games}: no plan: nothing says how many greedy episodes to play")
    check_plan(plan, args.games)
    todo: dict[str, tuple[str, str, Path, str]] = {}  # key -> game, configuration, policies, params file
    summary_dir = Path(args.summary_dir)
    if args.grid_runs:
        spec = grid(games.grid)
        policies_dir = Path(spec.episodes_dir).parent / "policies"
        for game, configs in plan.grid_runs.items():
            for config, grid_config in configs.items():
                policies = policies_dir / f"{grid_config}.pt"
                todo[stage_key(game, config)] = (game, config, policies, game_params_file(game, args.params_dir))
    elif args.extension is not None:
        ext = games.extensions.get(args.extension)
        if ext is None:
            raise ParamsError(f"{args.games}: extensions has no {args.extension}: nothing to play")
        policies = summary_dir / ext.game / ext.block / "policies" / f"{ext.config}.pt"
        todo[args.extension] = (ext.game, ext.config, policies, extension_params_file(ext, args.params_dir))
    else:
        key = stage_key(str(args.game), str(args.config))
        if key not in games.trained:
            raise ParamsError(f"{args.games}: trained has no {key}: nothing to play (or pass --grid-runs)")
        policies = summary_dir / args.game / "policies" / f"{args.config}.pt"
        todo[key] = (args.game, args.config, policies, game_params_file(args.game, args.params_dir))
    configure_process()
    pages = {key: measured(plan, *run) for key, run in todo.items()}
    for key, text in pages.items():  # every run played before anything is written
        write_text(Path(args.out_dir) / f"{key}.csv", text)


if __name__ == "__main__":
    sys.exit(main())
