"""Per module of src/ and stages/: the lines two coverage.py JSON reports cover (suite_coverage.sh).

A line counts as lost when the before report covered it and the after report does not cover the same
text in that file (line numbers move when a file is edited; its text does not).

    python benchmarks/coverage_compare.py BEFORE.json AFTER.json [--before-commit REV]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def covered(report: Path) -> dict[str, tuple[set[int], int]]:
    """module path (src/maddpgx/x.py, stages/x.py) -> (covered line numbers, statements)."""
    out: dict[str, tuple[set[int], int]] = {}
    for name, entry in json.loads(report.read_text())["files"].items():
        key = name[name.index("src/maddpgx/") :] if "src/maddpgx/" in name else name[name.index("stages/") :]
        lines, statements = out.get(key, (set(), 0))
        out[key] = (lines | set(entry["executed_lines"]), max(statements, entry["summary"]["num_statements"]))
    return out


def text(module: str, rev: str | None) -> list[str]:
    if rev is None:
        return (ROOT / module).read_text().splitlines()
    shown = subprocess.run(["git", "show", f"{rev}:{module}"], cwd=ROOT, capture_output=True, text=True)
    return shown.stdout.splitlines()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--before-commit", default="HEAD", help="the tree the before report measured")
    args = parser.parse_args()
    for path in (args.before, args.after):
        if not path.is_file():
            print(f"error: {path}: no such coverage report", file=sys.stderr)
            return 2
    before, after = covered(args.before), covered(args.after)
    print("| module | statements | covered before | covered after | lost |")
    print("|---|---|---|---|---|")
    lost_any = 0
    for module in sorted(before.keys() | after.keys()):
        was, _ = before.get(module, (set(), 0))
        now, statements = after.get(module, (set(), 0))
        old, new = text(module, args.before_commit), text(module, None)
        now_text = {new[i - 1].strip() for i in now if i <= len(new)}
        lost = sum(1 for i in was if i <= len(old) and old[i - 1].strip() not in now_text)
        lost_any += lost
        print(f"| `{module}` | {statements} | {len(was)} | {len(now)} | {lost} |")
    return 1 if lost_any else 0


if __name__ == "__main__":
    sys.exit(main())
