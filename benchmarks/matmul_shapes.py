"""Why an update round stops near 40 % of the matmul peak: the throughput of each batched matmul shape
its networks run (issue #53).

For every layer of one agent of each configuration (actor, critic, approximator: the stacks
``[S, in, out]`` the learner builds), times the three batched matmuls autograd runs at the minibatch
size B: forward ``[S, B, in] x [S, in, out]`` (baddbmm, as the networks do), the input gradient
``[S, B, out] x [S, out, in]`` and the weight gradient ``[S, in, B] x [S, B, out]``. Each is printed as
GFLOP/s and as a share of a 2048^3 single-thread matmul measured in the same run, for S seeds alone
and for S times a team's size (what stacking a team's agents into one network would run).

    python benchmarks/matmul_shapes.py --params params.maddpg.yaml --config normal --seeds 8 --stack 3
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import torch
from update_flops import fresh_learner, matmul_peak  # this folder's: the same learner and peak

from maddpgx.config import load_params
from maddpgx.rl.train import configure_process


def best_seconds(fn: Callable[[], object], repeats: int) -> float:
    fn()
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeats):
            fn()
        best = min(best, (time.perf_counter() - t0) / repeats)
    return best


def shape_throughput(stack: int, batch: int, fan_in: int, fan_out: int, repeats: int) -> dict[str, float]:
    """GFLOP/s of the forward, input-gradient and weight-gradient matmuls of one stacked layer."""
    g = torch.Generator().manual_seed(0)
    x = torch.randn(stack, batch, fan_in, generator=g)
    w = torch.randn(stack, fan_in, fan_out, generator=g)
    b = torch.randn(stack, 1, fan_out, generator=g)
    d = torch.randn(stack, batch, fan_out, generator=g)
    flops = 2 * stack * batch * fan_in * fan_out / 1e9
    ops = {"forward": lambda: torch.baddbmm(b, x, w), "input grad": lambda: torch.bmm(d, w.mT),
           "weight grad": lambda: torch.bmm(x.mT, d)}  # fmt: skip
    return {name: flops / best_seconds(op, repeats) for name, op in ops.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", default="params.maddpg.yaml")
    parser.add_argument("--config", default="normal")
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--stack", type=int, default=3, help="a team's size: also time S x this many stacks")
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()
    configure_process()
    params = load_params(args.params)
    learner = fresh_learner(params, args.config, args.seeds)
    tp = learner.train
    peak = matmul_peak()
    print(f"# large-matmul peak (2048^3, 1 thread): {peak:.1f} GFLOP/s; {args.params} `{args.config}`, "
          f"batch {tp.batch_size}; % of that peak, S = {args.seeds} seeds | S x {args.stack}")  # fmt: skip
    print("| agent | net | layer [in, out] | forward | input grad | weight grad |")
    print("|---|---|---|---|---|---|")
    seen: set[tuple[int, int]] = set()
    for agent in (a for a in learner.agents if a.learns):
        nets = {"actor": agent.actor, "critic": agent.critic}
        if agent.approximator is not None:
            nets["approximator"] = agent.approximator.net
        for name, net in nets.items():
            for w in net.weights:
                fan_in, fan_out = w.shape[-2:]
                if (fan_in, fan_out) in seen:  # the same shape times the same
                    continue
                seen.add((fan_in, fan_out))
                cells = []
                for stack in (args.seeds, args.seeds * args.stack):
                    rates = shape_throughput(stack, tp.batch_size, fan_in, fan_out, args.repeats)
                    cells.append(rates)
                row = " | ".join(f"{100 * a / peak:.0f} % / {100 * b / peak:.0f} %"
                                 for a, b in zip(cells[0].values(), cells[1].values(), strict=True))  # fmt: skip
                print(f"| {agent.name} | {name} | [{fan_in}, {fan_out}] | {row} |", flush=True)


if __name__ == "__main__":
    main()
