"""DVC stage paper: reports/PAPER.md, issue #62's plan (data/paper_plan.md) read on the runs trained so far.

Reads params.paper.yaml (the runs committed, the plan), each run's evaluation (stage paper_eval:
data/paper/eval/<key>.csv), episodes and machine record (data/paper/summary/<game>-<setup>/) and #51's
recipe for the all-at-once screens (data/games/summary/<game>: RECIPE_51's configurations of each screened game,
where params.games.yaml's trained lists them);
writes reports/PAPER.md, reports/paper_values.csv (every seed's measures in every window),
reports/paper_figures.csv, reports/paper_readings.csv, reports/paper_screens.csv,
reports/paper_gaps.csv (what the screens say of each gap), reports/paper_entropy.csv
(each run's end-of-training entropy), reports/paper_public.csv (our runs beside what openai/maddpg's own code
gave its users, as they report it) and reports/paper/<game>.png
(learning curves). A game none of whose runs is trained yet shows "not trained yet".
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from maddpgx.analysis import paper as reading
from maddpgx.analysis.paper_values import VALUE_COLUMNS, long_values, seed_values
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.compact import read_compact
from maddpgx.config import read_yaml
from maddpgx.errors import ParamsError
from maddpgx.games_params import parse_games
from maddpgx.pages import paper as page
from maddpgx.pages import plots
from maddpgx.pages.common import read_machine, read_stage_episodes, read_upstream_csv
from maddpgx.paper_params import SETUP, parse_paper
from maddpgx.rl.chance import COLUMNS as CHANCE_COLUMNS

# #51's runs the all-at-once screens read: predator-prey's two cross pairings, covert communication's MADDPG
# (data/paper_plan.md, revision 4)
RECIPE_51 = {"simple_tag": ("adversary_maddpg", "good_maddpg"), "simple_crypto": ("maddpg",)}


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, paper="params.paper.yaml", games="params.games.yaml",
                      eval_dir="data/paper/eval", summary_dir="data/paper/summary",
                      games_summary="data/games/summary", chance="data/paper/chance/simple_tag.csv",
                      out_dir="reports")  # fmt: skip
    paper = parse_paper(read_yaml(args.paper), source=args.paper)
    plan = paper.plan
    if plan is None:
        raise ParamsError(f"{args.paper}: no plan; stage paper reads data/paper_plan.md's `plan`")
    values, episodes, by_run, machines, sizes = [], {}, {}, {}, {}
    # Every committed run and extension, everything read and checked before anything is written; an extension's
    # seeds join its run's (its evaluation's values, its curves).
    for key in [*paper.paper_runs, *paper.paper_extensions]:
        run, where, _, stage = paper.locate(key)
        evaluation = Path(args.eval_dir) / f"{key}.csv"
        evaluated_by = f"{'paper_eval_extension' if key in paper.paper_extensions else 'paper_eval'}@{key}"
        values.append(read_upstream_csv(evaluation, VALUE_COLUMNS, evaluated_by))
        folder = Path(args.summary_dir) / where
        files = [folder / "episodes" / f"{run.config}.parquet", folder / "policies" / f"{run.config}.pt"]
        by_run[key] = read_compact(files[0], stage)
        if run.setup == SETUP:
            curves_of = episodes.setdefault(run.game, {})
            curve = reading.curve_columns(by_run[key], run.game)
            curves_of[run.config] = pd.concat([curves_of.get(run.config), curve], ignore_index=True)
        m = read_machine(folder / "machine" / f"{run.config}.json", stage)
        machines[key] = f"{m['cpu']}, {m['vector_capability']}"
        sizes[key] = sum(f.stat().st_size for f in files if f.is_file()) / by_run[key].seed.nunique()
    # #51's recipe, its last training episodes, where the games grid trained them (a pipeline copy has none).
    games_trained = parse_games(read_yaml(args.games), source=args.games).trained
    recipe = [(game, config) for game in paper.screen_games for config in RECIPE_51.get(game, ())
              if f"{game}-{config}" in games_trained]  # fmt: skip
    for game, config in recipe:
        ep = read_stage_episodes(Path(args.games_summary) / game / "episodes" / f"{config}.parquet",
                                 f"train_games@{game}-{config}")  # fmt: skip
        last = ep[ep.episode > ep.episode.max() - plan.window]
        # max_cycles only scales spread's collisions, which #51 did not train
        values.append(long_values(seed_values(last, game, 25), game, "recipe_51", config, "training"))
    table = pd.concat(values, ignore_index=True) if values else pd.DataFrame(columns=VALUE_COLUMNS)
    figures = reading.figures(table, plan)
    secondary = {"greedy play": reading.figures(table, plan, "greedy"),
                 "the training window": reading.figures(table, plan, "training")}  # fmt: skip
    readings = reading.comparisons(table, plan)
    direction = reading.direction(readings)
    screens = pd.concat([reading.screens(table, plan, game, paper.screens_of(game), configs, measure)
                         for game, configs in paper.screen_games.items()
                         for measure in plan.screen_measures[game]], ignore_index=True)  # fmt: skip
    screens = reading.mark_cpus(screens, machines)
    gaps = reading.gap_bounds(figures, screens)
    chance = reading.chance_play(read_upstream_csv(Path(args.chance), CHANCE_COLUMNS, "paper_chance"), plan.alpha)
    chaser = reading.beside_chaser(figures, chance)
    out = Path(args.out_dir)
    curves = {}
    for game in paper.games:  # every game's figure, empty until a run of it is trained
        measures = list(dict.fromkeys(f.measure for f in plan.figures if f.game == game))
        plots.save(page.plot_curves(episodes.get(game, {}), measures, game, plan.window), out / "paper" / f"{game}.png")
        curves[game] = f"paper/{game}.png"
    entropies = reading.end_of_training(by_run, plan.window)
    reports = reading.against_reports(episodes, plan.alpha)
    read = page.PaperReading(figures, secondary, readings, direction, screens, gaps, chance, chaser, entropies,
                             reports)
    text = page.render(read, machines, len(paper.paper_runs), len(paper.planned()), curves, sizes, plan.window)
    table.to_csv(out / "paper_values.csv", index=False)
    figures.to_csv(out / "paper_figures.csv", index=False)
    readings.to_csv(out / "paper_readings.csv", index=False)
    screens.to_csv(out / "paper_screens.csv", index=False)
    gaps.to_csv(out / "paper_gaps.csv", index=False)
    chance.to_csv(out / "paper_chance.csv", index=False)
    entropies.to_csv(out / "paper_entropy.csv", index=False)
    reports.to_csv(out / "paper_public.csv", index=False)
    write_text(out / "PAPER.md", text)


if __name__ == "__main__":
    sys.exit(main())
