"""DVC stage counts: the paper's two counts per configuration and seed.

Reads data/summary/episodes/<config>.parquet for every configuration in params.yaml; writes
reports/metrics.json (for dvc metrics), reports/counts.csv (tidy) and reports/outcomes.md
(the share of runs whose prey escaped, per configuration).
"""

from __future__ import annotations

import json
import sys

from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.metrics import metrics_json, outcome_markdown, outcome_shares, tidy_counts
from maddpgx.summary import read_episodes


@guarded
def main() -> None:
    args = stage_args(__doc__, episodes_dir="data/summary/episodes", out_dir="reports")

    params = load_params(args.params)
    # Every summary is read and checked before anything is written.
    episodes = {name: read_episodes(f"{args.episodes_dir}/{name}.parquet") for name in params.configs}
    tidy = tidy_counts(episodes)
    write_text(f"{args.out_dir}/counts.csv", tidy.to_csv(index=False))
    write_text(f"{args.out_dir}/metrics.json", json.dumps(metrics_json(tidy), indent=2) + "\n")
    write_text(f"{args.out_dir}/outcomes.md", outcome_markdown(outcome_shares(tidy)))


if __name__ == "__main__":
    sys.exit(main())
