"""Per env step, at 8 seeds: acting (every agent's action, approximators included) and the online
approximators' step (the paper's "V": one optimizer step on the actions just taken), per configuration.

The inputs are random observations and actions of the right shapes (the cost does not depend on
their values, except that weights with zero Adam moments are cheaper now); each figure is the best
of 3 timings of 300 calls.

    python benchmarks/online_step.py [--configs normal pred pred_online pred_online_all prey_online]
"""

from __future__ import annotations

import argparse
import time

import torch
import torch.nn.functional as F

from maddpgx.config import load_params
from maddpgx.envs import make_batched_env
from maddpgx.rl.learner import EnvSpec, Learner
from maddpgx.rl.train import configure_process


def best_ms(fn, calls: int = 300, repeats: int = 3) -> float:
    for _ in range(20):  # warm-up: first calls allocate (and the optimizer's moments leave zero)
        fn()
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    default = ["normal", "pred", "pred_online", "pred_online_all", "prey_online"]
    parser.add_argument("--configs", nargs="+", default=default)
    parser.add_argument("--seeds", type=int, default=8)
    args = parser.parse_args()
    configure_process()
    params = load_params()
    env = make_batched_env(params.env, args.seeds)
    spec = EnvSpec.of(env, params.env)
    gen = torch.Generator().manual_seed(0)
    obs = [torch.randn(args.seeds, d, generator=gen) for d in spec.obs_dims]
    actions = [F.one_hot(torch.randint(spec.act_dim, (args.seeds,), generator=gen), spec.act_dim).float()
               for _ in spec.obs_dims]  # fmt: skip
    print(f"# {args.seeds} seeds, ms per env step (best of 3 x 300 calls)")
    print("| config | acting | online step | online weights |")
    print("|---|---|---|---|")
    for name in args.configs:
        learner = Learner(params.config(name), params.train, spec, list(range(args.seeds)))
        act = best_ms(lambda learner=learner: learner.act(obs))
        weights = sum(p.numel() for shared in learner.online for p in shared.net.parameters())
        online = best_ms(lambda learner=learner: learner.observe(obs, actions)) if learner.online else float("nan")
        print(f"| {name} | {act:.2f} | {online:.2f} | {weights:,} |", flush=True)


if __name__ == "__main__":
    main()
