"""DVC stage paper_chance: predator-prey's trained sides against opponents that do not learn (issue #62's
diagnostic beside data/paper_plan.md; maddpgx.rl.chance).

Each predator-prey run of the plan's setup in params.paper.yaml's paper_runs (data/paper/chance_runs.yaml,
which stage paper_params writes, lists them: this stage's dependency, so that another game's run does not
replay it) plays each of maddpgx.rl.chance's PAIRINGS with a side of its own (its predators against a prey
that stands still or plays at chance; a scripted chaser and chance predators against its prey) for
plan.greedy_episodes episodes a seed, from resets no training episode used; the environment's references
(the chaser against a still prey, chance against chance, and the chaser against a still prey at the
accelerations simple_tag.py leaves commented out) play once.
Writes data/paper/chance/simple_tag.csv (maddpgx.rl.chance.COLUMNS: a seed's mean touches an episode a row).
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from maddpgx import summary
from maddpgx.atomic import write_text
from maddpgx.chance_runs import CHANCE_RUNS, read_chance_runs
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params, read_yaml
from maddpgx.errors import ParamsError
from maddpgx.paper_params import PAPER_DIR, parse_paper
from maddpgx.rl.chance import COLUMNS, ENVIRONMENT, PAIRINGS, touches
from maddpgx.rl.train import configure_process


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, paper="params.paper.yaml", runs=CHANCE_RUNS, params_dir=PAPER_DIR,
                      summary_dir="data/paper/summary", out="data/paper/chance/simple_tag.csv")  # fmt: skip
    paper = parse_paper(read_yaml(args.paper), source=args.paper)
    if paper.plan is None:
        raise ParamsError(f"{args.paper}: no plan: nothing says how many episodes to play")
    runs = read_chance_runs(args.runs, paper)
    configure_process()
    rows = []
    for i, key in enumerate(runs):
        run, where, params_file, _ = paper.locate(key, args.params_dir)
        params = load_params(params_file)
        models = summary.load_models(f"{args.summary_dir}/{where}/policies/{run.config}.pt")
        for n, (predators, prey, world) in enumerate(PAIRINGS):
            own = "trained" in (predators, prey)
            if not own and i:  # the environment's references: once, whichever run's learner steps the worlds
                continue
            rng = np.random.default_rng(n)  # a pairing's noise, the same whichever run plays it
            per_seed = touches(params, run.config, models, paper.plan.greedy_episodes, predators, prey, rng, world)
            rows += [{"run": key if own else ENVIRONMENT, "config": run.config if own else ENVIRONMENT,
                      "predators": predators, "prey": prey, "world": world, "seed": int(seed), "touches": float(t)}
                     for seed, t in zip(models["seeds"], per_seed, strict=True)]  # fmt: skip
    write_text(args.out, pd.DataFrame(rows, columns=COLUMNS).to_csv(index=False))


if __name__ == "__main__":
    sys.exit(main())
