"""The second command of a train_paper@<game>-<setup>-<config> stage: what git keeps of the run.

    python stages/compact_run.py --config C --full-dir data/paper/full/<game>-<setup> \\
        --entropy-block N --out-dir data/paper/summary/<game>-<setup>

stages/train.py wrote the run's full episodes file and final policies into --full-dir (scratch, git-ignored,
kept for a closer look); this writes them into --out-dir for git: the episodes file compact (maddpgx.compact:
each entropy the mean over --entropy-block episodes, params.paper.yaml's entropy_block; at most 0.5 MB a
run), the policies byte for byte. Both are read and checked before either is written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from maddpgx import compact, summary
from maddpgx.atomic import atomic_path, check_writable
from maddpgx.cli import guarded


def _positive(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number of episodes, got {text!r}")
    return int(text)


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True, help="the run's configuration (its files' stem)")
    parser.add_argument("--full-dir", required=True, help="where stages/train.py wrote episodes/ and policies/")
    parser.add_argument("--out-dir", required=True, help="where git keeps the run: episodes/ and policies/")
    parser.add_argument("--entropy-block", required=True, type=_positive,
                        help="the episodes each entropy value is the mean of (params.paper.yaml's entropy_block)")
    args = parser.parse_args()

    full, out = Path(args.full_dir), Path(args.out_dir)
    episodes = summary.read_episodes(full / "episodes" / f"{args.config}.parquet")
    policies_file = full / "policies" / f"{args.config}.pt"
    summary.load_models(policies_file)  # a missing or foreign file fails here, before anything is written
    policies = policies_file.read_bytes()
    for folder in (out / "episodes", out / "policies"):
        check_writable(folder)
    compact.write_compact(episodes, out / "episodes" / f"{args.config}.parquet", args.entropy_block)
    with atomic_path(out / "policies" / f"{args.config}.pt") as tmp:
        tmp.write_bytes(policies)


if __name__ == "__main__":
    sys.exit(main())
