"""DVC stage games: reports/GAMES.md, issue #51's plan (data/games_plan.md) read on the games grid.

Reads params.games.yaml (the grid, its trained configurations and the plan), each trained
configuration's episodes and machine record (data/games/summary/<game>/, an extension's seeds under
data/games/summary/<game>/seeds<a>-<b>/), the grid runs the plan
reads for a game (simple_tag's `maddpg`: the maddpg grid's `normal`) and the findings written by hand
(data/games/findings.md), every run's greedy measures (stage games_greedy: data/games/greedy), the
cross-play within each game (stage games_crossplay: reports/games_crossplay.csv) and #36's two links on
its MADDPGX configurations (stage games_probe: reports/games_probe_quality.csv, games_probe_use.csv); writes
reports/GAMES.md, reports/games_measures.csv (every run's measures), reports/games_readings.csv and
reports/games_greedy_readings.csv (the plan's readings on either window), the figures in reports/games/ and
reports/games_metrics/<game>-<config>.json (dvc metrics: each side's primary measure, mean over the runs).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd

from maddpgx.analysis.games import (
    all_measures,
    check_plan,
    curve_columns,
    favoured_side,
    headline_metrics,
    paper_agreement,
    readings,
    sign_agreement,
)
from maddpgx.atomic import write_folder, write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.extra_runs import load_extra
from maddpgx.games_params import load_games, stage_key
from maddpgx.grids import grid
from maddpgx.pages import plots
from maddpgx.pages.approximator import quality_table, use_table
from maddpgx.pages.common import read_machine, read_stage_episodes, read_upstream, read_upstream_csv
from maddpgx.pages.games import plot_curves, plot_outcomes, plot_thresholds, probe_outcomes, render

GREEDY_COLUMNS = ["game", "config", "seed", "measure", "threshold", "value"]


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, games="params.games.yaml", summary_dir="data/games/summary",
                      extra="params.extra.yaml", greedy_dir="data/games/greedy",
                      crossplay="reports/games_crossplay.csv", probe_quality="reports/games_probe_quality.csv",
                      probe_use="reports/games_probe_use.csv", findings="data/games/findings.md",
                      out_dir="reports")  # fmt: skip
    games, _ = load_games(args.games)
    plan = games.plan
    if plan is None:
        raise ParamsError(f"{args.games}: no plan; stage games reads data/games_plan.md's `plan`")
    spec = grid(games.grid)
    grid_cpu = load_extra(args.extra)[0].grid_machine
    # Everything is read and checked before anything is written.
    runs: dict[tuple[str, str], pd.DataFrame] = {}
    machines: dict[tuple[str, str], str] = {}
    for game, configs in plan.grid_runs.items():
        for config, grid_config in configs.items():
            runs[(game, config)] = read_stage_episodes(Path(spec.episodes_dir) / f"{grid_config}.parquet",
                                                       f"train{spec.stage_suffix}@{grid_config}")  # fmt: skip
            where = f"{grid_cpu.cpu}, {grid_cpu.vector_capability}" if grid_cpu else "not recorded"
            machines[(game, config)] = f"the {games.grid} grid's `{grid_config}`, {where}"
    for key, run in games.trained.items():
        folder = Path(args.summary_dir) / run.game
        runs[(run.game, run.config)] = read_stage_episodes(folder / "episodes" / f"{run.config}.parquet",
                                                           f"train_games@{key}")  # fmt: skip
        m = read_machine(folder / "machine" / f"{run.config}.json", f"train_games@{key}")
        machines[(run.game, run.config)] = f"{m['cpu']}, {m['vector_capability']}"
    for key, ext in games.extensions.items():  # the pilot's extra seeds join their configuration's runs
        folder = Path(args.summary_dir) / ext.game / ext.block
        more = read_stage_episodes(folder / "episodes" / f"{ext.config}.parquet", f"train_games_extension@{key}")
        runs[(ext.game, ext.config)] = pd.concat([runs[(ext.game, ext.config)], more], ignore_index=True)
        m = read_machine(folder / "machine" / f"{ext.config}.json", f"train_games_extension@{key}")
        machines[(ext.game, ext.config)] += f"; seeds {ext.first}–{ext.last}: {m['cpu']}, {m['vector_capability']}"
    check_plan(plan, args.games, {run: int(episodes.episode.max()) + 1 for run, episodes in runs.items()})
    greedy = []
    for game, config in runs:
        key = stage_key(game, config)
        stage = "games_greedy_grid" if config in plan.grid_runs.get(game, {}) else f"games_greedy@{key}"
        greedy.append(read_upstream_csv(Path(args.greedy_dir) / f"{key}.csv", GREEDY_COLUMNS, stage))
    for key in games.extensions:
        stage = f"games_greedy_extension@{key}"
        greedy.append(read_upstream_csv(Path(args.greedy_dir) / f"{key}.csv", GREEDY_COLUMNS, stage))
    crossplay = read_upstream_csv(args.crossplay, ["game"], "games_crossplay")
    probe_quality = read_upstream_csv(args.probe_quality, ["game", "config", "seed", "relation"], "games_probe")
    probe_use = read_upstream_csv(args.probe_use, ["game", "config", "seed", "condition"], "games_probe")
    findings = read_upstream(args.findings)
    trained = {g: [c for c in configs if (g, c) in runs] for g, configs in games.grid_configs.items()}
    for game, configs in plan.grid_runs.items():
        trained[game] = [*configs, *trained.get(game, [])]
    measures = all_measures(runs, plan)
    table = readings(measures, plan, trained)
    greedy_measures = (
        pd.concat(greedy, ignore_index=True)[GREEDY_COLUMNS] if greedy else pd.DataFrame(columns=GREEDY_COLUMNS)
    )
    greedy_table = readings(greedy_measures, plan, trained, pilot=measures)  # at the primary window's N
    agreement = paper_agreement(table)
    signs = sign_agreement(table, greedy_table)
    favoured = favoured_side(measures, plan, trained)
    if favoured.empty:
        favoured = pd.DataFrame(columns=["game"])
    # #36's two links, per game (probe_report's tables read a game as a grid).
    report = load_params(spec.params_file).require_report()
    q_tables, u_tables = [pd.DataFrame(columns=["grid"])], [pd.DataFrame(columns=["grid"])]
    for game in dict.fromkeys(probe_quality.game):
        q = probe_quality[probe_quality.game == game].rename(columns={"game": "grid"})
        u = probe_use[probe_use.game == game].rename(columns={"game": "grid"})
        q_tables.append(quality_table(q, report.bootstrap_resamples, report.bootstrap_seed))
        u_tables.append(use_table(u, report.bootstrap_resamples, report.bootstrap_seed, probe_outcomes(game)))
    probe = (pd.concat(q_tables, ignore_index=True), pd.concat(u_tables, ignore_index=True))
    probe_episodes = games.probe.episodes if games.probe else 0
    figures: dict[str, list[str]] = {}
    out = Path(args.out_dir)
    pictures = {}
    for game, configs in trained.items():
        if not configs:
            continue
        names = [f"games/{game}_{kind}.png" for kind in ("outcomes", "thresholds", "curves")]
        if game not in plan.thresholds:
            names.remove(f"games/{game}_thresholds.png")
        figures[game] = names
        pictures[names[0]] = plot_outcomes(measures, game, configs)
        if game in plan.thresholds:
            pictures[names[1]] = plot_thresholds(table, game)
        pictures[names[-1]] = plot_curves({c: curve_columns(runs[(game, c)], game) for c in configs}, game, plan.window)
    page = render(games, trained, measures, table, greedy_table, crossplay, agreement, favoured, machines, figures,
                  findings, probe, probe_episodes, signs)  # fmt: skip
    for name, fig in pictures.items():
        plots.save(fig, out / name)
    write_text(out / "games_measures.csv", measures.to_csv(index=False))
    write_text(out / "games_readings.csv", table.to_csv(index=False))
    write_text(out / "games_greedy_readings.csv", greedy_table.to_csv(index=False))
    metrics = {f"{game}-{config}.json": json.dumps(values, indent=2) + "\n"
               for (game, config), values in headline_metrics(measures, plan).items()}  # fmt: skip
    write_folder(out / "games_metrics", metrics)
    write_text(out / "GAMES.md", page)


if __name__ == "__main__":
    sys.exit(main())
