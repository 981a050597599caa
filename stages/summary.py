"""DVC stage summary@<config>: a configuration's results in the small form git keeps.

Reads data/runs/<config>.parquet and data/models/<config>.pt (train@<config>'s outputs, which live
in the DVC cache and data/store); writes data/summary/episodes/<config>.parquet and
data/summary/policies/<config>.pt (maddpgx.summary), which every later stage reads.
"""

from __future__ import annotations

import sys

from maddpgx import summary
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.logs import read_log


@guarded
def main() -> None:
    args = stage_args(__doc__, config=True, runs_dir="data/runs", models_dir="data/models", out_dir="data/summary")

    load_params(args.params).config(args.config)  # an unknown name fails here
    # Both inputs are read and checked before anything is written.
    log = read_log(f"{args.runs_dir}/{args.config}.parquet")
    models_file = f"{args.models_dir}/{args.config}.pt"
    policies = summary.policies_only(summary.load_models(models_file), models_file)
    summary.write_episodes(summary.episode_table(log), f"{args.out_dir}/episodes/{args.config}.parquet")
    summary.write_policies(policies, f"{args.out_dir}/policies/{args.config}.pt")


if __name__ == "__main__":
    sys.exit(main())
