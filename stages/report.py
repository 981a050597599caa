"""DVC stage report: join tables, claims and figures into reports/README.md."""

from __future__ import annotations

import sys
from pathlib import Path

from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.pages.common import read_upstream
from maddpgx.pages.readme import build_report


@guarded
def main() -> None:
    args = stage_args(__doc__, reports_dir="reports")

    params = load_params(args.params)
    report = params.require_report()
    root = Path(args.reports_dir)
    tables = {t.number: read_upstream(root / "tables" / f"table{t.number}.md") for t in report.tables}
    claims = read_upstream(root / "claims.md")
    figures = sorted(p.name for p in (root / "figures").glob("*.png"))
    outcomes, crossplay = read_upstream(root / "outcomes.md"), read_upstream(root / "crossplay.md")
    write_text(root / "README.md", build_report(params, tables, claims, figures, outcomes, crossplay))


if __name__ == "__main__":
    sys.exit(main())
