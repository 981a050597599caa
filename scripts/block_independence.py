"""Whether a seed's run depends on the block of seeds it trains in, at production size (issue #53).

Trains one configuration for a short schedule twice, as a block of ``--small`` seeds and as one of
``--large`` seeds (the first seeds the same), and compares the shared seeds' reward logs column by
column: exit status 0 where they are identical (float columns: the largest difference is printed),
1 where any differs. tests/test_train.py checks the same on the tiny profile; this checks the
block sizes a grid would use.

    python scripts/block_independence.py --params params.maddpg.yaml --config normal --small 8 --large 16
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from maddpgx.config import load_params
from maddpgx.rl.train import configure_process, run


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", default="params.maddpg.yaml")
    parser.add_argument("--config", default="normal")
    parser.add_argument("--small", type=int, default=8)
    parser.add_argument("--large", type=int, default=16)
    parser.add_argument("--episodes", type=int, default=400)
    parser.add_argument("--warmup-steps", type=int, default=1024)
    args = parser.parse_args()
    if not 0 < args.small < args.large:
        parser.error(f"--small {args.small} must be above 0 and below --large {args.large}")
    configure_process()
    params = load_params(args.params)

    def log(seeds: int) -> pd.DataFrame:
        train = params.train.model_copy(update={"seeds": list(range(seeds)), "episodes": args.episodes,
                                                "warmup_steps": args.warmup_steps, "checkpoint_every": 0})  # fmt: skip
        return run(params.model_copy(update={"train": train}), args.config)

    small = log(args.small).reset_index(drop=True)
    large = log(args.large)
    large = large[large.seed < args.small].reset_index(drop=True)
    same = small.shape == large.shape
    print(f"{args.params} `{args.config}`, {args.episodes} episodes: seeds 0-{args.small - 1} in a block of "
          f"{args.small} and of {args.large}")  # fmt: skip
    for column in small.columns if same else []:
        a, b = small[column], large[column]
        if a.dtype.kind == "f":
            diff = float((a - b).abs().max())
            print(f"{column}: max |difference| {diff:g}")
            same &= diff == 0.0
        else:
            equal = bool((a.values == b.values).all())
            print(f"{column}: {'identical' if equal else 'differs'}")
            same &= equal
    print("identical" if same else "differs")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
