"""DVC stage train@<config>: train one configuration over train.seeds; write what git keeps of it.

Writes data/summary/episodes/<config>.parquet (the per-episode reward log: one row per seed and
episode) and data/summary/policies/<config>.pt (the final actors and approximators, loadable with
torch.load(weights_only=True)), both committed to git (`cache: false`), so that a fresh clone's
`dvc repro` sees every trained configuration as up to date (docs/durable-results.md). A stopped run
resumes from its checkpoint in data/checkpoints/<config> (scratch, git-ignored).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from maddpgx import summary
from maddpgx.atomic import check_writable
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.rl.train import configure_process, train_config


@guarded
def main() -> None:
    args = stage_args(__doc__, config=True, out_dir="data/summary", checkpoints_dir="data/checkpoints")

    params = load_params(args.params)
    params.config(args.config)  # an unknown name fails here, before anything runs
    out_dir = Path(args.out_dir)
    for folder in (out_dir / "episodes", out_dir / "policies", Path(args.checkpoints_dir)):
        check_writable(folder)  # hours of training must not end in an unwritable folder
    configure_process()
    checkpoints = Path(args.checkpoints_dir) / args.config
    result = train_config(params, args.config, checkpoint_dir=checkpoints)
    summary.write_summary(result.log, {"seeds": params.train.seeds, "agents": result.models}, args.config, out_dir)
    # The outputs are safely written: the checkpoint has done its job.
    shutil.rmtree(checkpoints, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
