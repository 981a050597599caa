"""torch.compile on an update round (issue #53): its speed and whether it keeps the results bit-identical.

Two learners of one configuration start from the same state and update on the same replay buffer
(update_flops.py's: random rows); in one, every agent's four networks' forwards
are compiled (``torch.compile(dynamic=False)``). Prints the first compiled round's time (the
compilation), whether the actors' parameters are still bit-identical after ``--rounds`` rounds, and
both learners' best round time.

    python benchmarks/compile_update.py --params params.maddpg.yaml --config normal --seeds 8
"""

from __future__ import annotations

import argparse
import time

import torch
from update_flops import learner_and_buffer  # this folder's: the same learner and buffer

from maddpgx.config import load_params
from maddpgx.rl.learner import Learner
from maddpgx.rl.replay import ReplayBuffer
from maddpgx.rl.train import configure_process

NETS = ("actor", "critic", "target_actor", "target_critic")


def best_round(learner: Learner, buffer: ReplayBuffer, repeats: int = 10) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        learner.update(buffer)
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", default="params.maddpg.yaml")
    parser.add_argument("--config", default="normal")
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=4, help="rounds before the bit-identity check")
    args = parser.parse_args()
    configure_process()
    params = load_params(args.params)
    eager, eager_buffer = learner_and_buffer(params, args.config, args.seeds)
    compiled, compiled_buffer = learner_and_buffer(params, args.config, args.seeds)
    for agent in compiled.agents:
        for name in NETS:
            net = getattr(agent, name)
            net.forward = torch.compile(net.forward, dynamic=False)
    t0 = time.perf_counter()
    compiled.update(compiled_buffer)
    print(f"# torch {torch.__version__}; {args.params} `{args.config}`, {args.seeds} seeds")
    print(f"first compiled round (compiling): {time.perf_counter() - t0:.1f} s")
    eager.update(eager_buffer)
    for _ in range(args.rounds - 1):
        eager.update(eager_buffer)
        compiled.update(compiled_buffer)
    same = all(torch.equal(x, y) for a, b in zip(eager.agents, compiled.agents, strict=True)
               for x, y in zip(a.actor.parameters(), b.actor.parameters(), strict=True))  # fmt: skip
    print(f"actors bit-identical after {args.rounds} rounds: {same}")
    eager_s, compiled_s = best_round(eager, eager_buffer), best_round(compiled, compiled_buffer)
    print(f"eager {eager_s:.3f} s a round, compiled {compiled_s:.3f} s")


if __name__ == "__main__":
    main()
