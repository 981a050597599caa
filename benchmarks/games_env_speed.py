"""mpe2's competitive games as mpe2 ships them: their teams and sizes, and world steps per second.

Groundwork for #42 (the MADDPG paper's other competitive games): whether a game needs a vector twin
(as simple_tag has, maddpgx.vector_env) depends on what stepping mpe2 itself costs. Each game's
parallel env (25-step episodes, discrete actions) is stepped in ``--worlds`` copies, one after
another as maddpgx's mpe2 backend steps its worlds, with uniform random actions; a figure is the best
of ``--repeats`` timings. The last column is what stepping alone would cost one configuration of the
paper's schedule (8 seeds x 25,000 episodes x 25 steps), before any network runs.

python benchmarks/games_env_speed.py --worlds 8
"""

from __future__ import annotations

import argparse
import importlib
import time

import numpy as np

GAMES = ("simple_tag_v3", "simple_adversary_v3", "simple_push_v3", "simple_crypto_v3", "simple_world_comm_v3")
RUN_WORLD_STEPS = 8 * 25_000 * 25  # one configuration of the paper's grid


def make_worlds(game: str, worlds: int) -> list:
    module = importlib.import_module(f"mpe2.{game}")
    envs = [module.parallel_env(max_cycles=25, continuous_actions=False) for _ in range(worlds)]
    for i, env in enumerate(envs):
        env.reset(seed=i)
    return envs


def describe(env) -> str:
    """Each team's agents (adversaries first, as mpe2 orders them), observation and action sizes."""
    parts = []
    for agent in env.possible_agents:
        obs, act = env.observation_space(agent).shape[0], env.action_space(agent).n
        parts.append(f"{agent} {obs}/{act}")
    return ", ".join(parts)


def steps_per_second(envs: list, seconds: float, rng: np.random.Generator) -> float:
    agents = envs[0].possible_agents
    sizes = {a: envs[0].action_space(a).n for a in agents}
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for env in envs:
            env.reset(seed=int(rng.integers(1 << 30)))
        for _ in range(25):
            for env in envs:
                env.step({a: int(rng.integers(sizes[a])) for a in agents})
        n += 25 * len(envs)
    return n / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--worlds", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=2.0, help="per timing")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print(f"| game | agents: observation/actions | world steps/s ({args.worlds} worlds) | stepping one configuration |")
    print("|---|---|---|---|")
    for game in GAMES:
        envs = make_worlds(game, args.worlds)
        best = max(steps_per_second(envs, args.seconds, rng) for _ in range(args.repeats))
        minutes = RUN_WORLD_STEPS / best / 60
        print(f"| {game} | {describe(envs[0])} | {best:,.0f} | {minutes:,.0f} min |", flush=True)


if __name__ == "__main__":
    main()
