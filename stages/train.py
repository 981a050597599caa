"""DVC stage train@<config>: train one configuration over train.seeds.

Writes data/runs/<config>.parquet (the reward log) and data/models/<config>.pt
(final state_dicts, loadable with torch.load(weights_only=True)).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import torch

from maddpgx.atomic import atomic_path, check_writable
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.logs import write_log
from maddpgx.train import configure_process, train_config


@guarded
def main() -> None:
    args = stage_args(
        __doc__,
        config=True,
        runs_dir="data/runs",
        models_dir="data/models",
        checkpoints_dir="data/checkpoints",
    )

    params = load_params(args.params)
    params.config(args.config)  # an unknown name fails here, before anything runs
    for folder in (args.runs_dir, args.models_dir, args.checkpoints_dir):
        check_writable(folder)  # hours of training must not end in an unwritable folder
    configure_process()
    checkpoints = Path(args.checkpoints_dir) / args.config
    result = train_config(params, args.config, checkpoint_dir=checkpoints)
    write_log(result.log, f"{args.runs_dir}/{args.config}.parquet")
    with atomic_path(f"{args.models_dir}/{args.config}.pt") as tmp:
        torch.save({"seeds": params.train.seeds, "agents": result.models}, tmp)
    # The outputs are safely written: the checkpoint has done its job.
    shutil.rmtree(checkpoints, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
