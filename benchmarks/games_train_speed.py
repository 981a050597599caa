"""What one configuration of each game costs to train: 8 seeds x 25,000 and x 60,000 episodes (openai/maddpg's
default) on original MADDPG's recipe (data/games/params/<game>.yaml, from params.games.yaml; a one-team
game's data/teams/params/<game>.yaml, from params.teams.yaml; simple_world_comm, in neither, on the games
grid's recipe and configurations), extrapolated from a short run.

For each game and configuration, as benchmarks/train_speed.py times simple_tag's: (a) the real training
loop over ``--episodes`` episodes with learning held off (acting, stepping the game's vector twin,
buffer writes) and (b) the update rounds those episodes trigger at the recipe's schedule (batch 1024,
one round every 100 steps) on the buffer they filled; both scaled to a full run. The last column is
what stepping mpe2's own env instead of the twin would add (benchmarks/games_env_speed.py's loop over
the worlds, timed here at the same number of worlds), as a share of the run.

    python benchmarks/games_train_speed.py                                # every game, maddpg and ddpg
    python benchmarks/games_train_speed.py --games simple_push --configs maddpg good_maddpgx --episodes 20
"""

from __future__ import annotations

import argparse
import platform

import numpy as np
import torch
from games_env_speed import RUN_WORLD_STEPS, make_worlds, steps_per_second
from train_speed import rollout, updates

from maddpgx.config import SIDES, Params, load_params, parse_params
from maddpgx.games_params import TEAMS_DIR, game_params_file, game_raw, load_games
from maddpgx.rl.train import configure_process

LONG = 60_000  # openai/maddpg's default episodes


def game_params(game: str) -> Params:
    """The params a game trains on: its games-grid file, its one-team file, or (simple_world_comm) the games
    grid's recipe and configurations on it."""
    if len(SIDES[game]) == 1:
        return load_params(game_params_file(game, TEAMS_DIR))
    if game == "simple_world_comm":
        games, base = load_games()
        return parse_params(game_raw(base, game, games))
    return load_params(game_params_file(game))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--games", nargs="+", default=list(SIDES), help="default: all nine")
    parser.add_argument("--configs", nargs="+", default=["maddpg", "ddpg"])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--env-seconds", type=float, default=1.0, help="per timing of mpe2's stepping")
    args = parser.parse_args()
    configure_process()
    rng = np.random.default_rng(0)
    print(f"# {platform.machine()}, torch {torch.__version__}, 1 thread, {args.seeds} seeds, {args.episodes} "
          f"episodes timed per configuration, scaled to 25,000 and {LONG:,}")  # fmt: skip
    print("| game | config | rollout s / 100 ep | update s / 100 ep | full run, min | at 60,000 episodes, min "
          "| mpe2's stepping would add |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for game in args.games:
        params = game_params(game)
        full = params.train.episodes
        envs = make_worlds(f"{game}_v4" if game == "simple_speaker_listener" else f"{game}_v3", args.seeds)
        mpe2_minutes = RUN_WORLD_STEPS / max(steps_per_second(envs, args.env_seconds, rng) for _ in range(2)) / 60
        for config in args.configs:
            rollout(params, config, args.seeds, 2)  # first calls pay for imports and allocations
            roll_s, result = rollout(params, config, args.seeds, args.episodes)
            upd_s = updates(params, result, args.episodes)
            scale = 100 / args.episodes
            minutes = (roll_s + upd_s) * full / args.episodes / 60
            print(f"| {game} | {config} | {roll_s * scale:.1f} | {upd_s * scale:.1f} | {minutes:.0f} | "
                  f"{minutes * LONG / full:.0f} | {mpe2_minutes:.0f} min (+{100 * mpe2_minutes / minutes:.0f} %) |",
                  flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
