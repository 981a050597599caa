"""The cost of training against stepping mpe2 (#53's measure): a short real run of each configuration
through ``stages/train.py``, timed against mpe2's own simple_tag stepped as many world-episodes with
random actions, in the same run.

Each configuration trains ``--seeds`` seeds (0..S-1) for ``--episodes`` episodes from a copy of
``--params`` (train.warmup_steps ``--warmup-steps``, everything else as the file has it: batch, the
update schedule) in a scratch folder: a whole process, imports and writing the outputs included.
The reference steps ``mpe2.simple_tag_v3.parallel_env`` (the params file's agents, obstacles and episode
length) for seeds x episodes episodes with uniform random actions. The cost is the ratio of the two
times. Each figure is the best of ``--repeats`` rounds, and each round times the reference and every
configuration in turn, so that a slow spell of a shared host falls on all of them alike.
``--compare-src`` times each configuration in each round with another tree's ``src`` too (e.g. a ``git
archive`` of the commit before a change): before and after from the same rounds.

    python benchmarks/mpe2_cost.py                      # normal pred pred_online pred_online_all
    python benchmarks/mpe2_cost.py --configs normal --repeats 3
    git archive 00899db src | tar -x -C /tmp/before && python benchmarks/mpe2_cost.py --compare-src /tmp/before/src
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from mpe2 import simple_tag_v3

from maddpgx.config import EnvParams, load_params
from maddpgx.errors import ParamsError

ROOT = Path(__file__).resolve().parents[1]


def mpe2_seconds(episodes: int, env_params: EnvParams) -> float:
    """Wall time of ``episodes`` episodes of mpe2's own simple_tag with ``env_params``' agents, obstacles and
    episode length (mpe2's reward), random actions."""
    env = simple_tag_v3.parallel_env(
        num_good=env_params.num_prey, num_adversaries=env_params.num_predators,
        num_obstacles=env_params.num_obstacles, max_cycles=env_params.max_cycles,
    )  # fmt: skip
    max_cycles = env_params.max_cycles
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    for episode in range(episodes):
        env.reset(seed=episode)
        for _ in range(max_cycles):
            picks = rng.integers(0, 5, len(env.agents))
            env.step(dict(zip(env.agents, picks.tolist(), strict=True)))
    return time.perf_counter() - t0


def train_seconds(
    params_file: Path, config: str, seeds: int, episodes: int, warmup: int, scratch: Path, src: Path | None = None
) -> float:
    """Wall time of ``stages/train.py`` on a copy of ``params_file`` cut to ``seeds`` x ``episodes``
    (with ``src``, that tree's library in place of this one's)."""
    raw = yaml.safe_load(params_file.read_text())
    raw["train"].update(seeds=list(range(seeds)), episodes=episodes, warmup_steps=warmup)
    short = scratch / "params.yaml"
    short.write_text(yaml.safe_dump(raw, sort_keys=False))
    cmd = [sys.executable, str(ROOT / "stages" / "train.py"), "--config", config, "--params", str(short),
           "--out-dir", str(scratch / "summary"), "--checkpoints-dir", str(scratch / "checkpoints")]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(src)} if src is not None else None
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=scratch, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", type=Path, default=ROOT / "params.yaml")
    parser.add_argument("--configs", nargs="+", default=["normal", "pred", "pred_online", "pred_online_all"])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--warmup-steps", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=1, help="rounds; each figure is the best of them")
    parser.add_argument("--compare-src", type=Path, help="another tree's src/, timed beside this one's")
    args = parser.parse_args()
    if args.seeds < 1 or args.episodes < 1 or args.repeats < 1:
        parser.error("--seeds, --episodes and --repeats must be at least 1")
    if args.compare_src is not None and not (args.compare_src / "maddpgx" / "rl" / "train.py").is_file():
        parser.error(f"--compare-src {args.compare_src}: not a src/ folder holding maddpgx")
    try:  # a mistyped file or configuration fails here, in one line, before any timing
        params = load_params(args.params)
        for name in args.configs:
            params.config(name)
    except ParamsError as error:
        parser.error(str(error))
    trees: dict[str, Path | None] = {"this tree": None}
    if args.compare_src is not None:
        trees = {str(args.compare_src): args.compare_src.resolve(), **trees}
    print(f"# {platform.processor() or platform.machine()}; {args.seeds} seeds x {args.episodes} episodes, "
          f"warm-up {args.warmup_steps} steps, {args.params.name}; best of {args.repeats} rounds")  # fmt: skip
    ref = float("inf")
    best = {(tree, name): float("inf") for tree in trees for name in args.configs}
    for _ in range(args.repeats):
        ref = min(ref, mpe2_seconds(args.seeds * args.episodes, params.env))
        for name in args.configs:
            for tree, src in trees.items():
                with tempfile.TemporaryDirectory() as scratch:
                    seconds = train_seconds(args.params, name, args.seeds, args.episodes, args.warmup_steps,
                                            Path(scratch), src)  # fmt: skip
                best[tree, name] = min(best[tree, name], seconds)
    print(f"mpe2 simple_tag, {args.seeds * args.episodes} episodes, random actions: {ref:.1f} s")
    for tree in trees:
        print(f"\n{tree}:\n\n| config | train s | cost (train / mpe2) |\n|---|---|---|")
        costs = {name: best[tree, name] / ref for name in args.configs}
        for name in args.configs:
            print(f"| {name} | {best[tree, name]:.1f} | {costs[name]:.2f} |")
        mean = sum(costs.values()) / len(costs)
        line = f"\nmean cost {mean:.2f}, largest {max(costs.values()):.2f}"
        if "pred" in costs and "pred_online" in costs:
            line += f"; pred_online / pred {costs['pred_online'] / costs['pred']:.2f}"
        print(line, flush=True)


if __name__ == "__main__":
    main()
