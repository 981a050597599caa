"""DVC stage games_probe: #36's two links on the games grid: does a MADDPGX side's approximator predict
its enemies' actions, and does its actor use the predictions? (issue #51)

Reads params.games.yaml (the trained configurations and extensions, `probe`, the plan's thresholds),
each game's params file (stage games_params) and the final policies of every trained configuration
with a MADDPGX side (data/games/summary/<game>/policies/<config>.pt; an extension's under
data/games/summary/<game>/seeds<a>-<b>/), plays each (maddpgx.analysis.probe: probe.episodes per seed and
condition, greedy and exploring) and writes reports/games_probe_quality.csv (link 1: one row per game,
configuration, seed, play, side agent and tracked agent) and reports/games_probe_use.csv (link 2: one
row per game, configuration, seed and input condition: the game's measures at its stated threshold and
the share of the side's actions the condition changes). With nothing to probe it writes the headers.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from maddpgx import summary
from maddpgx.analysis.games import check_plan
from maddpgx.analysis.probe import maddpgx_side, probe
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.games_params import GAMES_DIR, extension_params_file, game_params_file, load_games
from maddpgx.rl.train import configure_process

KEYS = ["game", "config", "side"]
QUALITY_COLUMNS = [*KEYS, "seed", "mode", "agent", "tracked", "relation", "loglik", "accuracy", "confidence",
                   "loglik_uniform", "accuracy_uniform", "loglik_freq", "accuracy_freq"]  # fmt: skip
USE_COLUMNS = [*KEYS, "seed", "condition", "actions_changed"]  # then the measures, by name


@guarded
def main() -> None:
    args = stage_args(__doc__, games="params.games.yaml", params_dir=GAMES_DIR, summary_dir="data/games/summary",
                      out_dir="reports")  # fmt: skip
    games, _ = load_games(args.games)
    if games.probe is None or games.plan is None:
        raise ParamsError(f"{args.games}: no probe (or plan) section: nothing says how to probe")
    check_plan(games.plan, args.games)
    # Every run to probe, all loaded before anything plays or is written: (game, config, params, models).
    teams = []
    folders = [(r.game, r.config, game_params_file(r.game, args.params_dir), Path(r.game))
               for r in games.trained.values()]  # fmt: skip
    folders += [(e.game, e.config, extension_params_file(e, args.params_dir), Path(e.game) / e.block)
                for e in games.extensions.values()]  # fmt: skip
    for game, config, params_file, folder in folders:
        params = load_params(params_file)
        if maddpgx_side(params, config) is not None:
            models = summary.load_models(Path(args.summary_dir) / folder / "policies" / f"{config}.pt")
            teams.append((game, config, params, models))
    configure_process()
    qualities, uses = [pd.DataFrame(columns=QUALITY_COLUMNS)], [pd.DataFrame(columns=USE_COLUMNS)]
    for game, config, params, models in teams:
        thresholds = games.plan.thresholds.get(game, [])
        quality, use = probe(params, config, models, games.probe.episodes, games.probe.seed, thresholds)
        keys = {"game": game, "config": config, "side": maddpgx_side(params, config)}
        qualities.append(quality.assign(**keys))
        uses.append(use.assign(**keys))
    quality = pd.concat(qualities, ignore_index=True)[QUALITY_COLUMNS]
    use = pd.concat(uses, ignore_index=True)
    use = use[USE_COLUMNS + sorted(c for c in use if c not in USE_COLUMNS)]
    sort = [*KEYS, "seed"]
    write_text(Path(args.out_dir) / "games_probe_quality.csv",
               quality.sort_values(sort, kind="stable").to_csv(index=False))  # fmt: skip
    write_text(Path(args.out_dir) / "games_probe_use.csv", use.sort_values(sort, kind="stable").to_csv(index=False))


if __name__ == "__main__":
    sys.exit(main())
