"""DVC stage plots: learning curves, the tables as pictures, one episode of trained policies.

Writes PNGs to reports/figures/ and learning-curve CSVs (for `dvc plots show`) to reports/curves/.
"""

from __future__ import annotations

import sys

import torch

from maddpgx.analysis.metrics import read_counts
from maddpgx.analysis.tables import our_table, paper_table, read_paper_tables
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.pages import plots
from maddpgx.rl.rollout import play_episode
from maddpgx.summary import load_models, read_episodes


@guarded
def main() -> None:
    args = stage_args(
        __doc__,
        episodes_dir="data/summary/episodes",
        policies_dir="data/summary/policies",
        counts="reports/counts.csv",
        figures_dir="reports/figures",
        curves_dir="reports/curves",
    )

    params = load_params(args.params)
    report = params.require_report()
    torch.set_num_threads(1)  # small networks: see stages/train.py
    counts = read_counts(args.counts)
    paper = read_paper_tables(report.paper_tables)
    episodes = {name: read_episodes(f"{args.episodes_dir}/{name}.parquet") for name in params.configs}
    models = {name: load_models(f"{args.policies_dir}/{name}.pt") for name in params.configs}

    for name, ep in episodes.items():
        per_seed = plots.seed_curves(ep, report.rolling_window)
        curve = plots.learning_curves(per_seed)
        write_text(f"{args.curves_dir}/{name}.csv", plots.thin(curve).to_csv(index=False))
        plots.save(plots.plot_curves(curve, name, per_seed), f"{args.figures_dir}/curves_{name}.png")
        traj = play_episode(params, name, models[name])
        plots.save(plots.plot_episode(traj, name), f"{args.figures_dir}/episode_{name}.png")
    for spec in report.tables:
        fig = plots.plot_table(our_table(counts, spec, params.train.seeds), paper_table(paper, spec), spec)
        plots.save(fig, f"{args.figures_dir}/table{spec.number}.png")


if __name__ == "__main__":
    sys.exit(main())
