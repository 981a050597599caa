"""Wall time per 100 episodes at the paper's schedule (batch 1024, an update round every 100 steps).

Times, for each seed count and configuration, (a) the rollout of 100 episodes through the real
training loop (acting, env stepping, buffer writes, online approximator steps, numerics checks)
and (b) the 25 update rounds those 2,500 steps trigger at the paper's schedule, run on the
buffer they filled. Prints one row each.

    python benchmarks/train_speed.py --seeds 1 8 --configs normal pred pred_online [--backend mpe2]
"""

from __future__ import annotations

import argparse
import platform
import time

import torch

from maddpgx.config import load_params
from maddpgx.train import train_config


def measure(params, config: str, n_seeds: int, episodes: int) -> tuple[float, float, int]:
    """(a) The real training loop with learning held off (warm-up beyond the run): the rollout.
    (b) The update rounds those steps would trigger at the schedule, on the buffer they filled."""
    tp = params.train
    rollout_only = tp.model_copy(update={"seeds": list(range(n_seeds)), "episodes": episodes,
                                         "warmup_steps": 10**9, "checkpoint_every": 0})  # fmt: skip
    t0 = time.perf_counter()
    result = train_config(params.model_copy(update={"train": rollout_only}), config, progress=False)
    rollout = time.perf_counter() - t0
    rounds = episodes * params.env.max_cycles // tp.update_every
    t0 = time.perf_counter()
    for _ in range(rounds):
        result.learner.update(result.buffer)
    return rollout, time.perf_counter() - t0, rounds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 8])
    parser.add_argument("--configs", nargs="+", default=["normal", "pred_online"])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--backend", choices=["mpe2", "vector"], help="override env.backend")
    args = parser.parse_args()
    torch.set_num_threads(1)
    params = load_params(args.params)
    if args.backend:
        params = params.model_copy(update={"env": params.env.model_copy(update={"backend": args.backend})})
    print(f"# {platform.machine()}, torch {torch.__version__}, 1 thread, backend {params.env.backend}")
    tp = params.train
    print(f"# batch {tp.batch_size}, update every {tp.update_every} steps, hidden {tp.hidden}")
    print(
        "| config | seeds | rollout s / 100 ep | update s / 100 ep (rounds) | total s / 100 ep | full run (25k ep) h |"
    )
    print("|---|---|---|---|---|---|")
    for config in args.configs:
        for n in args.seeds:
            rollout, update, rounds = measure(params, config, n, args.episodes)
            scale = 100 / args.episodes
            total = (rollout + update) * scale
            print(
                f"| {config} | {n} | {rollout * scale:.1f} | {update * scale:.1f} ({rounds}) | {total:.1f} "
                f"| {total * 250 / 3600:.2f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
