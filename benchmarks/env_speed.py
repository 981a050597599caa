"""Env steps per second (world steps: B worlds stepped once count B), mpe2 vs vector, same run.

Each figure is the best of ``--repeats`` timings, taken in turn for the two backends, so that a
noisy moment on a shared machine does not decide a ratio.

python benchmarks/env_speed.py --batch 1 8 64
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from maddpgx.config import EnvParams
from maddpgx.envs.mpe2_tag import BatchedTagEnv
from maddpgx.envs.tag import VectorTagEnv


def steps_per_second(env, batch: int, seconds: float) -> float:
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 5, (256, batch, 4))
    env.reset(list(range(batch)))
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for t in range(25):
            env.step(actions[(n + t) % 256])
        env.reset()
        n += 25
    return n * batch / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, nargs="+", default=[1, 8, 64])
    parser.add_argument("--seconds", type=float, default=1.5, help="per timing")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    params = EnvParams()
    print("| B | mpe2 steps/s | vector steps/s | ratio |")
    print("|---|---|---|---|")
    for b in args.batch:
        envs = {"mpe2": BatchedTagEnv(params, b), "vector": VectorTagEnv(params, b)}
        best = dict.fromkeys(envs, 0.0)
        for _ in range(args.repeats):
            for name, env in envs.items():
                best[name] = max(best[name], steps_per_second(env, b, args.seconds))
        ref, vec = best["mpe2"], best["vector"]
        print(f"| {b} | {ref:,.0f} | {vec:,.0f} | {vec / ref:.1f}x |", flush=True)


if __name__ == "__main__":
    main()
