"""DVC stage tables: the paper's six tables from our counts, each beside the paper's numbers.

Writes reports/tables/table<N>.md and .csv, laid out as params.yaml's report.tables says.
"""

from __future__ import annotations

import sys

from maddpgx.analysis.metrics import read_counts
from maddpgx.analysis.tables import our_table, paper_table, read_paper_tables, side_by_side
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.pages.tables import render_markdown


@guarded
def main() -> None:
    args = stage_args(__doc__, counts="reports/counts.csv", out_dir="reports/tables")

    params = load_params(args.params)
    report = params.require_report()
    counts = read_counts(args.counts)
    paper = read_paper_tables(report.paper_tables)
    outputs: dict[str, str] = {}
    for spec in report.tables:
        ours, theirs = our_table(counts, spec, params.train.seeds), paper_table(paper, spec)
        outputs[f"table{spec.number}.md"] = render_markdown(ours, theirs, spec, params.train.seeds)
        outputs[f"table{spec.number}.csv"] = side_by_side(ours, theirs).to_csv(index=False)
    for name, text in outputs.items():  # written only once every table is built
        write_text(f"{args.out_dir}/{name}", text)


if __name__ == "__main__":
    sys.exit(main())
