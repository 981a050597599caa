"""Wall time of the crossplay stage at the paper's grid: 10 configurations × 8 seeds a side.

Untrained networks of full size (what cross-play costs does not depend on what they learned):
every configuration's models as `train@` writes them, then `crossplay.play` for a few episodes,
extrapolated to `crossplay.episodes` of params.yaml.

    python benchmarks/crossplay_speed.py              # 2 timed episodes
    python benchmarks/crossplay_speed.py --episodes 5
"""

from __future__ import annotations

import argparse
import platform
import time

from maddpgx.analysis import crossplay
from maddpgx.config import load_params
from maddpgx.envs import make_batched_env
from maddpgx.rl.learner import EnvSpec, Learner
from maddpgx.rl.train import configure_process


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--episodes", type=int, default=2)
    args = parser.parse_args()
    configure_process()
    params = load_params(args.params)
    seeds = params.train.seeds
    env = make_batched_env(params.env, 1)
    spec = EnvSpec.of(env, params.env)
    models = {
        name: {"seeds": seeds, "agents": Learner(params.config(name), params.train, spec, seeds).state_dict()}
        for name in params.configs
    }
    c, s = len(models), len(seeds)
    t0 = time.perf_counter()
    crossplay.play(crossplay.teams_of(params, models), args.episodes, params.require_crossplay().seed)
    seconds = time.perf_counter() - t0
    per_episode = seconds / args.episodes
    total = params.require_crossplay().episodes
    print(f"{platform.processor() or platform.machine()}, one torch thread")
    print(f"{c} configs × {s} seeds a side: {c * s} predator teams × {c * s} prey = {(c * s) ** 2:,} worlds")
    print(f"{per_episode:.1f} s per episode of all pairings; {total} episodes: {per_episode * total / 60:.1f} min")


if __name__ == "__main__":
    main()
