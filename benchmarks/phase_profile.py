"""Where a real training run's time goes, by phase (issue #53): the rollout's acting, env steps, buffer
writes and online approximator steps; an update round's minibatch sampling, approximator, critic target,
critic step, actor step and target updates.

Runs the real training loop (``maddpgx.rl.train.train_config``) on a params file with its own schedule,
8 seeds by default, and times each phase by wrapping the methods that do it (exclusive times: a critic
step's time excludes its target's). The wrappers add ≈ 1 µs a call; "other" is the loop's own work
(numerics checks, logging, tensor bookkeeping between phases).

    python benchmarks/phase_profile.py --configs normal pred pred_online pred_online_all
    python benchmarks/phase_profile.py --params params.maddpg.yaml --episodes 300 --warmup-steps 1024
"""

from __future__ import annotations

import argparse
import functools
import platform
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import torch

import maddpgx.rl.learner as learner_module
from maddpgx.config import load_params
from maddpgx.envs import GAMES, BatchedTagEnv, VectorTagEnv
from maddpgx.rl.approximator import OpponentApproximator
from maddpgx.rl.learner import Learner
from maddpgx.rl.replay import ReplayBuffer
from maddpgx.rl.train import configure_process, train_config

ROLLOUT = ("acting", "env step", "buffer writes", "online approximator")
UPDATE = ("minibatch sampling", "approximator (replay)", "critic target", "critic step", "actor step",
          "target updates")  # fmt: skip


class PhaseClock:
    """Exclusive wall time per phase: time spent in a nested phase counts there, not in its parent."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self._stack: list[list[float]] = []  # per open phase: [start, time in nested phases]

    def wrap(self, phase: str, fn: Callable) -> Callable:
        @functools.wraps(fn)
        def timed(*args, **kwargs):  # type: ignore[no-untyped-def]
            self._stack.append([time.perf_counter(), 0.0])
            try:
                return fn(*args, **kwargs)
            finally:
                start, nested = self._stack.pop()
                spent = time.perf_counter() - start
                self.seconds[phase] += spent - nested
                self.calls[phase] += 1
                if self._stack:
                    self._stack[-1][1] += spent

        return timed


@contextmanager
def instrumented(clock: PhaseClock) -> Iterator[None]:
    """Wrap every phase's method for the duration (the classes are restored after)."""
    targets = [(Learner, "act", "acting"), (Learner, "observe", "online approximator"),
               (ReplayBuffer, "add_row", "buffer writes"), (ReplayBuffer, "sample", "minibatch sampling"),
               (OpponentApproximator, "update", "approximator (replay)"),
               (Learner, "critic_target", "critic target"), (Learner, "critic_step", "critic step"),
               (Learner, "actor_step", "actor step"), (learner_module, "soft_update", "target updates")]  # fmt: skip
    targets += [(env, "step", "env step") for env in (BatchedTagEnv, VectorTagEnv, *GAMES.values())]
    saved = [(owner, name, owner.__dict__[name]) for owner, name, _ in targets if name in owner.__dict__]
    try:
        for owner, name, phase in targets:
            if name in owner.__dict__:
                setattr(owner, name, clock.wrap(phase, owner.__dict__[name]))
        yield
    finally:
        for owner, name, fn in saved:
            setattr(owner, name, fn)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", default="params.maddpg.yaml")
    parser.add_argument("--configs", nargs="+", default=["normal", "pred", "pred_online", "pred_online_all"])
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--warmup-steps", type=int, default=1024, help="update rounds start after this many steps")
    args = parser.parse_args()
    configure_process()
    params = load_params(args.params)
    train = params.train.model_copy(update={"seeds": list(range(args.seeds)), "episodes": args.episodes,
                                            "warmup_steps": args.warmup_steps, "checkpoint_every": 0})  # fmt: skip
    params = params.model_copy(update={"train": train})
    print(f"# {platform.processor() or platform.machine()}, torch {torch.__version__}, 1 thread; {args.params}: "
          f"{args.seeds} seeds x {args.episodes} episodes, warm-up {args.warmup_steps} steps, a round every "
          f"{train.update_every} steps, batch {train.batch_size}")  # fmt: skip
    phases = (*ROLLOUT, *UPDATE, "other")
    print("| config | total s | " + " | ".join(phases) + " |")
    print("|---|---|" + "---|" * len(phases))
    train_config(params, args.configs[0], progress=False)  # first call pays for imports and allocations
    for config in args.configs:
        clock = PhaseClock()
        with instrumented(clock):
            t0 = time.perf_counter()
            train_config(params, config, progress=False)
            total = time.perf_counter() - t0
        clock.seconds["other"] = total - sum(clock.seconds.values())
        cells = [f"{clock.seconds[p]:.2f} ({clock.seconds[p] / total:.0%})" for p in phases]
        print(f"| {config} | {total:.1f} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
