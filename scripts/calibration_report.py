"""Build reports/calibration.md (issue #12) from what the pilots kept in reports/calibration/.

    python scripts/calibration_report.py

Reads reports/calibration/{full,screens}/NAME.summary.csv and NAME.greedy.csv (written by
scripts/pilot.py), the pilots' descriptions (data/calibration/pilots.yaml), the findings written
by hand (data/calibration/findings.md) and the paper's tables; writes the page, its figures and
reports/calibration/per_seed_counts.csv.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from maddpgx.analysis.tables import read_paper_tables
from maddpgx.atomic import write_text
from maddpgx.cli import guarded
from maddpgx.config import load_params, read_yaml
from maddpgx.pages import plots
from maddpgx.pages.calibration import render


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", type=Path, default=Path("reports/calibration"))
    parser.add_argument("--spec", default="data/calibration/pilots.yaml")
    parser.add_argument("--findings", type=Path, default=Path("data/calibration/findings.md"))
    parser.add_argument("--paper-tables", default="data/paper/tables.csv")
    parser.add_argument("--params", default="params.yaml", help="its configurations: the pattern's rows")
    parser.add_argument("--out", type=Path, default=Path("reports/calibration.md"))
    args = parser.parse_args()

    page = render(
        args.dir,
        read_yaml(args.spec),
        args.findings.read_text() if args.findings.exists() else "",
        read_paper_tables(args.paper_tables),
        list(load_params(args.params).configs),
    )
    write_text(args.dir / "per_seed_counts.csv", page.per_seed.to_csv())
    for name, figure in page.figures.items():
        plots.save(figure, args.dir / name)
    write_text(args.out, page.text)


if __name__ == "__main__":
    sys.exit(main())
