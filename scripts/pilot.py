"""Train one calibration pilot of `normal` (issue #12); see data/calibration/pilots.yaml.

    python scripts/pilot.py port --out pilots/port            # full scale (params.yaml's episodes)
    python scripts/pilot.py port --episodes 5000 --out ...    # a screen

Writes OUT/params.yaml (what ran), OUT/normal.parquet (the reward log) and OUT/counts.csv.
Resumes from OUT/checkpoints after a crash, as the train stage does.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from ruamel.yaml import YAML

from maddpgx.atomic import atomic_path, check_writable
from maddpgx.calibration import per_seed_counts, pilot_params
from maddpgx.cli import guarded
from maddpgx.config import read_yaml
from maddpgx.logs import write_log
from maddpgx.train import configure_process, train_config


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", help="a pilot of data/calibration/pilots.yaml")
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--episodes", type=int, help="a screen: train this many episodes only")
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--spec", default="data/calibration/pilots.yaml")
    args = parser.parse_args()

    params = pilot_params(read_yaml(args.params), read_yaml(args.spec), args.name, args.episodes)
    check_writable(args.out)
    with atomic_path(args.out / "params.yaml") as tmp:
        YAML().dump(params.model_dump(mode="json"), tmp)
    configure_process()
    result = train_config(params, "normal", checkpoint_dir=args.out / "checkpoints")
    write_log(result.log, args.out / "normal.parquet")
    with atomic_path(args.out / "counts.csv") as tmp:
        per_seed_counts(result.log).to_csv(tmp)
    shutil.rmtree(args.out / "checkpoints", ignore_errors=True)  # up to GBs; the outputs are written


if __name__ == "__main__":
    sys.exit(main())
