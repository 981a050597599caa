"""DVC stage approximator: does MADDPGX's opponent approximator predict, and does the actor use it (#36)?

Reads both grids' final policies (data/summary/policies, data/maddpg/summary/policies) of every
configuration with a MADDPGX side, and every block of params.extra.yaml's own configurations with one
(#43's history approximators; data/extra/summary/<block>/policies), and plays them (maddpgx.analysis.probe:
crossplay.episodes per seed and condition, from cross-play's same-seed resets); writes reports/approximator_quality.csv,
reports/approximator_use.csv, reports/approximator.png and reports/approximator.md, which ends with
the findings written by hand (data/approximator/findings.md).
"""

from __future__ import annotations

import sys

import pandas as pd
import torch

from maddpgx.analysis.probe import maddpgx_side, probe
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.extra_runs import block_params_file, load_extra
from maddpgx.grids import GRIDS
from maddpgx.pages import plots
from maddpgx.pages.approximator import plot_links, probed_configs, quality_table, render, use_table, variant
from maddpgx.pages.common import read_upstream
from maddpgx.summary import load_models


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, out_dir="reports", findings="data/approximator/findings.md",
                      extra="params.extra.yaml", blocks_dir="data/extra/summary")  # fmt: skip
    grids = [(g, load_params(g.params_file)) for g in GRIDS]
    first = grids[0][1]
    settings, report = first.require_crossplay(), first.require_report()
    findings = read_upstream(args.findings)
    torch.set_num_threads(1)  # small networks: see stages/train.py
    teams = []  # all loaded, before anything plays or is written
    for g, p in grids:
        for name in probed_configs(p):
            teams.append((g.name, name, p, load_models(f"{g.data_dir}/summary/policies/{name}.pt")))
    # params.extra.yaml's own configurations with a MADDPGX side (#43's history approximators): each
    # trained block, on its params file, beside its grid's one-step configurations.
    extra, _ = load_extra(args.extra)
    for block_name, block in extra.blocks.items():
        if block.config in extra.extra_configs:
            p = load_params(block_params_file(block_name))
            if maddpgx_side(p, block.config) is not None:
                models = load_models(f"{args.blocks_dir}/{block_name}/policies/{block.config}.pt")
                teams.append((extra.grid, block.config, p, models))
    qualities, uses = [], []
    for grid, name, p, models in teams:
        quality, use = probe(p, name, models, settings.episodes, settings.seed)
        qualities.append(quality.assign(grid=grid, config=name))
        uses.append(use.assign(grid=grid, config=name, side=maddpgx_side(p, name)))
    quality, use = pd.concat(qualities, ignore_index=True), pd.concat(uses, ignore_index=True)
    resamples, seed = report.bootstrap_resamples, report.bootstrap_seed
    q_table, u_table = quality_table(quality, resamples, seed), use_table(use, resamples, seed)
    variants = {(grid, name): variant(p, name) for grid, name, p, _ in teams}
    page = render(q_table, u_table, variants, settings.episodes, findings, "approximator.png")
    front = ["grid", "config"]
    write_text(
        f"{args.out_dir}/approximator_quality.csv",
        quality[front + [c for c in quality if c not in front]].to_csv(index=False),
    )
    write_text(
        f"{args.out_dir}/approximator_use.csv", use[front + [c for c in use if c not in front]].to_csv(index=False)
    )
    plots.save(plot_links(q_table, u_table), f"{args.out_dir}/approximator.png")
    write_text(f"{args.out_dir}/approximator.md", page)


if __name__ == "__main__":
    sys.exit(main())
