"""Update-round arithmetic throughput against a large-matmul peak measured in the same run.

FLOPs are counted by torch.utils.flop_counter (matmuls, forward and backward) over one update
round at the paper's batch of 1024; the peak is a 2048^3 single-thread matmul.

    python benchmarks/update_flops.py --seeds 1 8 --configs normal pred
    python benchmarks/update_flops.py --seeds 8 --configs normal --ops    # and where a round's CPU time goes
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import torch
from torch.profiler import ProfilerActivity, profile
from torch.utils.flop_counter import FlopCounterMode

from maddpgx.config import Params, load_params
from maddpgx.envs import make_batched_env
from maddpgx.rl.learner import EnvSpec, Learner
from maddpgx.rl.replay import ReplayBuffer
from maddpgx.rl.train import configure_process

MATMULS = ("aten::bmm", "aten::baddbmm", "aten::mm", "aten::addmm")


def matmul_peak(n: int = 2048, repeats: int = 5) -> float:
    a, b = torch.randn(n, n), torch.randn(n, n)
    a @ b
    best = min(_time(lambda: a @ b) for _ in range(repeats))
    return 2 * n**3 / best / 1e9


def _time(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def fresh_learner(params: Params, config: str, seeds: int) -> Learner:
    """A fresh learner of ``config`` for seeds 0..``seeds``-1 of ``params``' env."""
    tp = params.train.model_copy(update={"seeds": list(range(seeds))})
    spec = EnvSpec.of(make_batched_env(params.env, seeds), params.env)
    return Learner(params.config(config), tp, spec, tp.seeds)


def learner_and_buffer(params: Params, config: str, seeds: int) -> tuple[Learner, ReplayBuffer]:
    """A fresh learner of ``config`` at ``seeds`` seeds and a full buffer of random rows (one-hot actions)."""
    learner = fresh_learner(params, config, seeds)
    spec = learner.spec
    buffer = ReplayBuffer(seeds, 4096, spec.obs_dims, spec.act_dim, "cpu")
    buffer.rows.normal_(generator=torch.Generator().manual_seed(0))
    buffer.size = 4096
    for a in buffer.stored().actions:
        a.zero_()[..., 0] = 1.0
    return learner, buffer


def print_ops(round_fn: Callable[[], object], rounds: int, top: int = 8) -> None:
    """The ops with the most self CPU time over ``rounds`` rounds, as shares of their sum."""
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(rounds):
            round_fn()
    events = prof.key_averages()
    total = sum(e.self_cpu_time_total for e in events)
    matmuls = sum(e.self_cpu_time_total for e in events if e.key in MATMULS)
    print(f"#   under torch.profiler: {total / rounds / 1e3:.0f} ms a round, batched matmuls {matmuls / total:.0%}; "
          + ", ".join(f"{e.key} {e.self_cpu_time_total / total:.0%}"
                      for e in sorted(events, key=lambda e: -e.self_cpu_time_total)[:top]))  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 8])
    parser.add_argument("--configs", nargs="+", default=["normal", "pred"])
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--ops", action="store_true", help="also print the ops taking most of a round (torch.profiler)")
    args = parser.parse_args()
    configure_process()
    params = load_params()
    peak = matmul_peak()
    print(f"# large-matmul peak (2048^3, 1 thread): {peak:.1f} GFLOP/s")
    print("| config | seeds | GFLOP / round | s / round | GFLOP/s | % of peak |")
    print("|---|---|---|---|---|---|")
    for config in args.configs:
        for n in args.seeds:
            learner, buffer = learner_and_buffer(params, config, n)
            learner.update(buffer)  # warm-up
            with FlopCounterMode(display=False) as counter:
                learner.update(buffer)
            flops = counter.get_total_flops() / 1e9
            seconds = min(_time(lambda lrn=learner, buf=buffer: lrn.update(buf)) for _ in range(args.rounds))
            print(f"| {config} | {n} | {flops:.2f} | {seconds:.3f} | {flops / seconds:.1f} "
                  f"| {100 * flops / seconds / peak:.0f} % |", flush=True)  # fmt: skip
            if args.ops:
                print_ops(lambda lrn=learner, buf=buffer: lrn.update(buf), args.rounds)


if __name__ == "__main__":
    main()
