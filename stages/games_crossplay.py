"""DVC stage games_crossplay: every trained adversary team against every good team of the same game.

Reads params.games.yaml (the trained configurations, the grid runs the plan reads, `crossplay`) and their
final policies; writes reports/games_crossplay.csv: one row per game, adversary configuration and seed,
good configuration and seed, greedy (maddpgx.analysis.crossplay.play). A configuration whose agents read a history
(#43's windows) is left out: cross-play feeds each agent its current observation.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from maddpgx import summary
from maddpgx.analysis.crossplay import Team, play
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import RunConfig, load_params
from maddpgx.errors import ParamsError
from maddpgx.games_params import game_params_file, load_games
from maddpgx.grids import grid
from maddpgx.rl.train import configure_process


def reads_history(config: RunConfig) -> bool:
    """Whether any side's actor or approximator reads more than the current observation."""
    sides = [getattr(config, name) for name in config.sides]
    return any(s.actor_history > 1 or s.approximator.history > 1 for s in sides)


@guarded
def main() -> None:
    args = stage_args(
        __doc__, params=False, games="params.games.yaml", summary_dir="data/games/summary", out_dir="reports"
    )
    games, _ = load_games(args.games)
    if games.crossplay is None or games.plan is None:
        raise ParamsError(f"{args.games}: no crossplay (or plan) section: nothing says how to play")
    grid_policies = Path(grid(games.grid).episodes_dir).parent / "policies"
    teams: dict[str, dict[str, Team]] = {}
    for game in games.grid_configs:
        params = load_params(game_params_file(game))
        files = {c: grid_policies / f"{g}.pt" for c, g in games.plan.grid_runs.get(game, {}).items()}
        files |= {r.config: Path(args.summary_dir) / game / "policies" / f"{r.config}.pt"
                  for r in games.trained.values() if r.game == game}  # fmt: skip
        one_step = {c: f for c, f in files.items() if not reads_history(params.config(c))}
        if len(one_step) >= 2:  # every pairing of at least two configurations
            teams[game] = {c: Team(params, c, summary.load_models(f)) for c, f in one_step.items()}
    configure_process()
    frames = []
    for game, game_teams in teams.items():
        adversaries, good = game_teams[next(iter(game_teams))].params.env.sides
        played = play(game_teams, games.crossplay.episodes, games.crossplay.seed)
        names = {f"{side}_{x}": f"{generic}_{x}" for side, generic in ((adversaries, "adversary"), (good, "good"))
                 for x in ("config", "seed")}  # fmt: skip
        renamed = played.rename(columns=names)
        frames.append(renamed.assign(game=game))
    table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["game"])
    write_text(Path(args.out_dir) / "games_crossplay.csv", table.to_csv(index=False))


if __name__ == "__main__":
    sys.exit(main())
