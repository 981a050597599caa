"""mpe2's games as mpe2 ships them (the competitive ones, and issue #61's one-team ones and world_comm): their
teams and sizes, and world steps per second.

Groundwork for #42 (the MADDPG paper's other competitive games): whether a game needs a vector twin
(as simple_tag has, maddpgx.envs.tag) depends on what stepping mpe2 itself costs. Each game's
parallel env (25-step episodes, discrete actions) is stepped in ``--worlds`` copies, one after
another as maddpgx's mpe2 backend steps its worlds, with uniform random actions; a figure is the best
of ``--repeats`` timings. The last column is what stepping alone would cost one configuration of the
paper's schedule (8 seeds x 25,000 episodes x 25 steps), before any network runs. Where maddpgx has a
vector twin of the game (maddpgx.envs; simple_tag's maddpgx.envs.tag), the twin is timed too: the
same worlds stepped as one batch of arrays, with the same random actions' distribution.

python benchmarks/games_env_speed.py --worlds 8
"""

from __future__ import annotations

import argparse
import importlib
import time

import numpy as np

from maddpgx.config import EnvParams
from maddpgx.envs import GAMES as TWINS
from maddpgx.envs.tag import VectorTagEnv

GAMES = ("simple_tag_v3", "simple_adversary_v3", "simple_push_v3", "simple_crypto_v3", "simple_world_comm_v3",
         "simple_v3", "simple_spread_v3", "simple_speaker_listener_v4", "simple_reference_v3")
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


def make_twin(game: str, worlds: int):
    """maddpgx's vector twin of ``game`` (its mpe2 module name), or None."""
    name = game.rsplit("_v", 1)[0]
    if name == "simple_tag":
        return VectorTagEnv(EnvParams(backend="vector"), worlds)
    return TWINS[name](worlds) if name in TWINS else None


def twin_steps_per_second(twin, seconds: float, rng: np.random.Generator) -> float:
    n, t0 = 0, time.perf_counter()
    shape = (twin.batch, len(twin.agents))
    while time.perf_counter() - t0 < seconds:
        twin.reset([int(s) for s in rng.integers(1 << 30, size=twin.batch)])
        for _ in range(25):
            twin.step(rng.integers(twin.act_dims, size=shape))  # each agent its own action size
        n += 25 * twin.batch
    return n / (time.perf_counter() - t0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--worlds", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=2.0, help="per timing")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print(f"| game | agents: observation/actions | mpe2: world steps/s ({args.worlds} worlds) | stepping one "
          "configuration | vector twin: world steps/s | stepping one configuration |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    for game in GAMES:
        envs = make_worlds(game, args.worlds)
        best = max(steps_per_second(envs, args.seconds, rng) for _ in range(args.repeats))
        minutes = RUN_WORLD_STEPS / best / 60
        twin = make_twin(game, args.worlds)
        cells = "no twin | –"
        if twin is not None:
            fast = max(twin_steps_per_second(twin, args.seconds, rng) for _ in range(args.repeats))
            cells = f"{fast:,.0f} | {RUN_WORLD_STEPS / fast / 60:,.1f} min"
        print(f"| {game} | {describe(envs[0])} | {best:,.0f} | {minutes:,.0f} min | {cells} |", flush=True)


if __name__ == "__main__":
    main()
