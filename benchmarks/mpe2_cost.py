"""The cost of training against stepping mpe2 (#53's measure): a short real run of each configuration
through ``stages/train.py``, timed against mpe2's own simple_tag stepped as many world-episodes with
random actions, in the same run.

Each configuration trains ``--seeds`` seeds (0..S-1) for ``--episodes`` episodes from a copy of
``--params`` (train.warmup_steps ``--warmup-steps``, everything else as the file has it: batch, the
update schedule) in a scratch folder: a whole process, imports and writing the outputs included.
The reference steps ``mpe2.simple_tag_v3.parallel_env`` for seeds x episodes episodes with uniform
random actions. The cost is the ratio of the two times; each figure is the best of ``--repeats``.

    python benchmarks/mpe2_cost.py                      # normal pred pred_online pred_online_all
    python benchmarks/mpe2_cost.py --configs normal --repeats 3
"""

from __future__ import annotations

import argparse
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from mpe2 import simple_tag_v3

from maddpgx.config import load_params

ROOT = Path(__file__).resolve().parents[1]


def mpe2_seconds(episodes: int, max_cycles: int) -> float:
    """Wall time of ``episodes`` episodes of mpe2's simple_tag (3 predators, 1 prey, 2 obstacles), random actions."""
    env = simple_tag_v3.parallel_env(max_cycles=max_cycles)
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    for episode in range(episodes):
        env.reset(seed=episode)
        for _ in range(max_cycles):
            picks = rng.integers(0, 5, len(env.agents))
            env.step(dict(zip(env.agents, picks.tolist(), strict=True)))
    return time.perf_counter() - t0


def train_seconds(params_file: Path, config: str, seeds: int, episodes: int, warmup: int, scratch: Path) -> float:
    """Wall time of ``stages/train.py`` on a copy of ``params_file`` cut to ``seeds`` x ``episodes``."""
    raw = yaml.safe_load(params_file.read_text())
    raw["train"].update(seeds=list(range(seeds)), episodes=episodes, warmup_steps=warmup)
    short = scratch / "params.yaml"
    short.write_text(yaml.safe_dump(raw, sort_keys=False))
    cmd = [sys.executable, str(ROOT / "stages" / "train.py"), "--config", config, "--params", str(short),
           "--out-dir", str(scratch / "summary"), "--checkpoints-dir", str(scratch / "checkpoints")]  # fmt: skip
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=scratch, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", type=Path, default=ROOT / "params.yaml")
    parser.add_argument("--configs", nargs="+", default=["normal", "pred", "pred_online", "pred_online_all"])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--warmup-steps", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args()
    if args.seeds < 1 or args.episodes < 1 or args.repeats < 1:
        parser.error("--seeds, --episodes and --repeats must be at least 1")
    params = load_params(args.params)  # a mistyped file or configuration fails here, before any timing
    for name in args.configs:
        params.config(name)
    print(f"# {platform.processor() or platform.machine()}; {args.seeds} seeds x {args.episodes} episodes, "
          f"warm-up {args.warmup_steps} steps, {args.params.name}; best of {args.repeats}")  # fmt: skip
    ref = min(mpe2_seconds(args.seeds * args.episodes, params.env.max_cycles) for _ in range(args.repeats))
    print(f"mpe2 simple_tag, {args.seeds * args.episodes} episodes, random actions: {ref:.1f} s\n")
    print("| config | train s | cost (train / mpe2) |")
    print("|---|---|---|")
    costs = {}
    for name in args.configs:
        times = []
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as scratch:
                times.append(train_seconds(args.params, name, args.seeds, args.episodes, args.warmup_steps,
                                           Path(scratch)))  # fmt: skip
        costs[name] = min(times) / ref
        print(f"| {name} | {min(times):.1f} | {costs[name]:.2f} |", flush=True)
    mean = sum(costs.values()) / len(costs)
    print(f"\nmean cost {mean:.2f}, largest {max(costs.values()):.2f}", end="")
    if "pred" in costs and "pred_online" in costs:
        print(f"; pred_online / pred {costs['pred_online'] / costs['pred']:.2f}", end="")
    print()


if __name__ == "__main__":
    main()
