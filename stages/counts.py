"""DVC stage counts: the paper's two counts per configuration and seed.

Reads data/summary/episodes/<config>.parquet for every configuration in params.yaml; writes
reports/counts.csv (tidy: per seed), reports/metrics/<config>.json (the headline for dvc metrics:
runs, each count's median and mean, the share of runs whose prey escaped) and reports/outcomes.md
(that share per configuration, with its interval).
"""

from __future__ import annotations

import json
import sys

from maddpgx.analysis.metrics import headline_metrics, outcome_shares, tidy_counts
from maddpgx.atomic import write_folder, write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.pages.outcomes import outcome_markdown
from maddpgx.summary import read_episodes


@guarded
def main() -> None:
    args = stage_args(__doc__, episodes_dir="data/summary/episodes", out_dir="reports")

    params = load_params(args.params)
    # Every summary is read and checked before anything is written.
    episodes = {name: read_episodes(f"{args.episodes_dir}/{name}.parquet") for name in params.configs}
    tidy = tidy_counts(episodes)
    write_text(f"{args.out_dir}/counts.csv", tidy.to_csv(index=False))
    metrics = {f"{config}.json": json.dumps(m, indent=2) + "\n" for config, m in headline_metrics(tidy).items()}
    write_folder(f"{args.out_dir}/metrics", metrics)
    write_text(f"{args.out_dir}/outcomes.md", outcome_markdown(outcome_shares(tidy)))


if __name__ == "__main__":
    sys.exit(main())
