"""DVC stage reproduction: reports/REPRODUCTION.md, the grid against the paper.

Reads reports/counts.csv, reports/claims.json and claims.md, reports/tables/, the paper's tables,
data/summary/episodes/ (for which side's policy collapsed) and the hand-written findings
(data/grid/findings.md); writes reports/REPRODUCTION.md.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from maddpgx.analysis.metrics import read_counts
from maddpgx.analysis.tables import read_paper_tables
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.errors import LogError
from maddpgx.pages import reproduction
from maddpgx.pages.common import read_upstream
from maddpgx.summary import read_episodes


@guarded
def main() -> None:
    args = stage_args(
        __doc__,
        reports_dir="reports",
        episodes_dir="data/summary/episodes",
        findings="data/grid/findings.md",
    )

    params = load_params(args.params)
    report = params.require_report()
    root = Path(args.reports_dir)
    counts = read_counts(root / "counts.csv")
    paper = read_paper_tables(report.paper_tables)
    claims_file = root / "claims.json"
    try:
        claims = json.loads(read_upstream(claims_file))
    except json.JSONDecodeError as exc:
        raise LogError(f"{claims_file}: not valid JSON ({exc.msg}, line {exc.lineno})") from None
    tables = {t.number: read_upstream(root / "tables" / f"table{t.number}.md") for t in report.tables}
    episodes = {name: read_episodes(f"{args.episodes_dir}/{name}.parquet") for name in params.configs}
    findings = read_upstream(args.findings)
    page = reproduction.render_markdown(
        params,
        tables,
        read_upstream(root / "claims.md"),
        claims,
        reproduction.mode_table(counts, paper, list(params.configs)),
        reproduction.collapse_table(episodes),
        findings,
    )
    write_text(root / "REPRODUCTION.md", page)


if __name__ == "__main__":
    sys.exit(main())
