"""DVC stage crossplay_grids: every predator team of both grids against every prey of both (#20).

Reads each grid's final policies (data/summary/policies, data/maddpg/summary/policies:
src/maddpgx/grids.py); teams are labelled ``grid/config`` (``maddpg/normal``). Writes
reports/grids_crossplay.csv (tidy, as reports/crossplay.csv), reports/grids_crossplay.md (the
grid-against-grid table, the matrices and the rankings) and reports/grids_crossplay.png (the heatmap).
"""

from __future__ import annotations

import sys

import torch

from maddpgx.analysis import crossplay
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.grids import GRIDS
from maddpgx.pages import crossplay as crossplay_page
from maddpgx.pages import plots
from maddpgx.summary import load_models


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, out_dir="reports")
    grids = [(g, load_params(g.params_file)) for g in GRIDS]
    first = grids[0][1]
    settings, report = first.require_crossplay(), first.require_report()
    torch.set_num_threads(1)  # small networks: see stages/train.py
    teams = {}  # all loaded, before anything is written
    for g, p in grids:
        for name in p.configs:
            models = load_models(f"{g.data_dir}/summary/policies/{name}.pt")
            teams[crossplay.team_label(g.name, name)] = crossplay.Team(p, name, models)
    results = crossplay.play(teams, settings.episodes, settings.seed)
    resamples, seed = report.bootstrap_resamples, report.bootstrap_seed
    blocks = crossplay.grid_blocks(results, resamples, seed)
    write_text(f"{args.out_dir}/grids_crossplay.csv", results.to_csv(index=False))
    write_text(f"{args.out_dir}/grids_crossplay.md", crossplay_page.render_markdown(results, resamples, seed, blocks))
    plots.save(plots.plot_crossplay(crossplay.matrix(results, "touches")), f"{args.out_dir}/grids_crossplay.png")


if __name__ == "__main__":
    sys.exit(main())
