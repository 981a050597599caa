"""DVC stage paper_eval@<game>-<setup>-<config>: issue #62's evaluation of one run (data/paper_plan.md).

    python stages/paper_eval.py --run simple_tag-openai-adversary_maddpg

The run's final policies (data/paper/summary/<game>-<setup>/policies/<config>.pt) play plan.stochastic_episodes
episodes a seed acting as in training (each agent samples its Gumbel-softmax policy, nothing learns: the MADDPG
paper's evaluation, openai/maddpg's benchmark mode) and plan.greedy_episodes greedily, from resets no training
episode used; with the last plan.window training episodes (its episodes file), every seed's plan measures
(maddpgx.analysis.paper_values.seed_values) in each of the three windows go to data/paper/eval/<key>.csv.
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from maddpgx import compact, summary
from maddpgx.analysis.paper_values import long_values, seed_values
from maddpgx.atomic import write_text
from maddpgx.cli import guarded
from maddpgx.config import load_params, read_yaml
from maddpgx.errors import ParamsError
from maddpgx.paper_params import PAPER_DIR, PAPER_FILE, parse_paper
from maddpgx.rl.greedy import greedy_episodes
from maddpgx.rl.train import configure_process


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", required=True, help="a key of params.paper.yaml's paper_runs or paper_extensions")
    parser.add_argument("--paper", default=PAPER_FILE)
    parser.add_argument("--params-dir", default=PAPER_DIR)
    parser.add_argument("--summary-dir", default="data/paper/summary")
    parser.add_argument("--out-dir", default="data/paper/eval")
    args = parser.parse_args()
    paper = parse_paper(read_yaml(args.paper), source=args.paper)  # the grid's params file is not read here
    if paper.plan is None:
        raise ParamsError(f"{args.paper}: no plan: nothing says how many evaluation episodes to play")
    run, where, params_file, stage = paper.locate(args.run, args.params_dir)
    plan, folder = paper.plan, f"{args.summary_dir}/{where}"
    params = load_params(params_file)
    episodes = compact.read_compact(f"{folder}/episodes/{run.config}.parquet", stage)
    if plan.window > episodes.episode.max() + 1:
        raise ParamsError(f"{args.paper}: plan.window ({plan.window}) is longer than the run ({args.run})")
    configure_process()
    models = summary.load_models(f"{folder}/policies/{run.config}.pt")
    windows = {
        "stochastic": greedy_episodes(params, run.config, models, plan.stochastic_episodes, explore=True),
        "greedy": greedy_episodes(params, run.config, models, plan.greedy_episodes),
        "training": episodes[episodes.episode > episodes.episode.max() - plan.window],
    }
    steps = params.env.max_cycles
    table = pd.concat([long_values(seed_values(rows, run.game, steps), run.game, run.setup, run.config, window)
                       for window, rows in windows.items()], ignore_index=True)  # fmt: skip
    write_text(f"{args.out_dir}/{args.run}.csv", table.to_csv(index=False))


if __name__ == "__main__":
    sys.exit(main())
