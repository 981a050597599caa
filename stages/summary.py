"""DVC stage summary@<config>: a configuration's results in the small form git keeps.

Reads data/runs/<config>.parquet and data/models/<config>.pt (train@<config>'s outputs, which live
in the DVC cache and data/store); writes data/summary/episodes/<config>.parquet and
data/summary/policies/<config>.pt (maddpgx.summary), which every later stage reads.
"""

from __future__ import annotations

import argparse
import sys

from maddpgx import summary
from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.logs import read_log


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--config", required=True, help="a key of params.yaml's configs")
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--runs-dir", default="data/runs")
    parser.add_argument("--models-dir", default="data/models")
    parser.add_argument("--out-dir", default="data/summary")
    args = parser.parse_args()

    load_params(args.params).config(args.config)  # an unknown name fails here
    # Both inputs are read and checked before anything is written.
    log = read_log(f"{args.runs_dir}/{args.config}.parquet")
    models_file = f"{args.models_dir}/{args.config}.pt"
    policies = summary.policies_only(summary.load_models(models_file), models_file)
    summary.write_episodes(summary.episode_table(log), f"{args.out_dir}/episodes/{args.config}.parquet")
    summary.write_policies(policies, f"{args.out_dir}/policies/{args.config}.pt")


if __name__ == "__main__":
    sys.exit(main())
