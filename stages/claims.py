"""DVC stage claims: the paper's five claims on its numbers and on ours, with intervals.

Writes reports/claims.md and reports/claims.json.
"""

from __future__ import annotations

import json
import sys

from maddpgx.analysis.claims import score_all
from maddpgx.analysis.metrics import read_counts
from maddpgx.analysis.tables import our_table, paper_table, read_paper_tables
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.pages.claims import render_markdown


@guarded
def main() -> None:
    args = stage_args(__doc__, counts="reports/counts.csv", out_dir="reports")

    params = load_params(args.params)
    report = params.require_report()
    counts = read_counts(args.counts)
    paper = read_paper_tables(report.paper_tables)
    ours = {t.number: our_table(counts, t, params.train.seeds) for t in report.tables}
    theirs = {t.number: paper_table(paper, t) for t in report.tables}
    rows = score_all(theirs, ours, report.bootstrap_resamples, report.bootstrap_seed)
    markdown = render_markdown(rows)
    write_text(f"{args.out_dir}/claims.json", json.dumps(rows, indent=2, allow_nan=True) + "\n")
    write_text(f"{args.out_dir}/claims.md", markdown)


if __name__ == "__main__":
    sys.exit(main())
