"""DVC stage crossplay: every configuration's final predators against every configuration's final prey.

Reads data/summary/policies/<config>.pt for every configuration; writes reports/crossplay.csv (tidy: one row
per predator config and seed, prey config and seed), reports/crossplay.md (the matrices and the
rankings with bootstrap intervals) and reports/crossplay.png (the heatmap).
"""

from __future__ import annotations

import sys

import torch

from maddpgx.analysis import crossplay
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.pages import crossplay as crossplay_page
from maddpgx.pages import plots
from maddpgx.summary import load_models


@guarded
def main() -> None:
    args = stage_args(__doc__, policies_dir="data/summary/policies", out_dir="reports")

    params = load_params(args.params)
    settings, report = params.require_crossplay(), params.require_report()
    torch.set_num_threads(1)  # small networks: see stages/train.py
    models = {name: load_models(f"{args.policies_dir}/{name}.pt") for name in params.configs}  # all, before writing
    results = crossplay.play(crossplay.teams_of(params, models), settings.episodes, settings.seed)
    write_text(f"{args.out_dir}/crossplay.csv", results.to_csv(index=False))
    page = crossplay_page.render_markdown(results, report.bootstrap_resamples, report.bootstrap_seed)
    write_text(f"{args.out_dir}/crossplay.md", page)
    plots.save(plots.plot_crossplay(crossplay.matrix(results, "touches")), f"{args.out_dir}/crossplay.png")


if __name__ == "__main__":
    sys.exit(main())
