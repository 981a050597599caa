"""DVC stage grids: reports/GRIDS.md, the paper's claims on both grids beside its own numbers (#20).

Reads each grid's counts (reports/counts.csv, reports/maddpg/counts.csv) and episode summaries
(data/summary/episodes, data/maddpg/summary/episodes; src/maddpgx/grids.py), the cross-play
over both (reports/grids_crossplay.csv), the extra runs' readings (reports/extra_readings.csv, stage
extra_runs), the paper's tables and the hand-written findings (data/grids/findings.md); writes
reports/GRIDS.md and reports/grids_claims.csv (one row per claim, table, comparison and source: the
paper or a grid).
"""

from __future__ import annotations

import sys

import pandas as pd

from maddpgx.analysis import crossplay
from maddpgx.analysis.claims import CLAIMS
from maddpgx.analysis.metrics import read_counts
from maddpgx.analysis.tables import our_table, paper_table, read_paper_tables
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.grids import GRIDS
from maddpgx.pages import grids as grids_page
from maddpgx.pages import reproduction
from maddpgx.pages.common import read_upstream, read_upstream_csv
from maddpgx.pages.extra_runs import render_claims_at_n
from maddpgx.rl.rollout import random_play
from maddpgx.summary import read_episodes

RANDOM_PLAY_EPISODES = 100  # per seed: touches per episode to ±0.03


def _extra_readings(path: str) -> pd.DataFrame:
    """Stage extra_runs' readings: none without a plan; each read comparison's, the grid's name first."""
    return read_upstream_csv(path, ["grid", "comparison", "metric"], "extra_runs")


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, out_dir="reports", findings="data/grids/findings.md",
                      extra_readings="reports/extra_readings.csv")  # fmt: skip
    grids = {g.name: load_params(g.params_file) for g in GRIDS}
    first = grids[GRIDS[0].name]
    report = first.require_report()
    # Everything is read and checked before anything is written.
    paper = read_paper_tables(report.paper_tables)
    extra_readings = _extra_readings(args.extra_readings)
    counts = {g.name: read_counts(f"{g.reports_dir}/counts.csv") for g in GRIDS}
    episodes = {
        g.name: {c: read_episodes(f"{g.episodes_dir}/{c}.parquet") for c in grids[g.name].configs} for g in GRIDS
    }
    tables = {"paper": {t.number: paper_table(paper, t) for t in report.tables}}
    for name, p in grids.items():
        tables[name] = {t.number: our_table(counts[name], t, p.train.seeds) for t in report.tables}
    claims = grids_page.claims_by_source(tables, report.bootstrap_resamples, report.bootstrap_seed)
    modes = {name: reproduction.mode_table(counts[name], paper, list(p.configs)) for name, p in grids.items()}
    collapse = {name: reproduction.collapse_table(episodes[name]) for name in grids}
    touches = {name: grids_page.late_touches(episodes[name]) for name in grids}
    random_touches = float(random_play(first, RANDOM_PLAY_EPISODES)["greedy_touches"].mean())
    blocks = crossplay.grid_blocks(
        crossplay.read_results(f"{args.out_dir}/grids_crossplay.csv"), report.bootstrap_resamples, report.bootstrap_seed
    )
    metric_of_table = {t.number: t.metric for t in report.tables}
    more_runs = render_claims_at_n(claims, extra_readings, metric_of_table, {c.key: c.statement for c in CLAIMS})
    findings = read_upstream(args.findings)
    page = grids_page.render_markdown(
        grids, claims, modes, collapse, touches, random_touches, blocks, findings, more_runs
    )
    write_text(f"{args.out_dir}/grids_claims.csv", claims.to_csv(index=False))
    write_text(f"{args.out_dir}/GRIDS.md", page)


if __name__ == "__main__":
    sys.exit(main())
