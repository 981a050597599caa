"""How saturated a tanh-actor pilot's final policies are where they act (issue #19's question:
does a saturated tanh, whose gradient 1 - tanh^2 vanishes, hold a collapsed run in place?).

    python scripts/tanh_saturation.py pilots/es_port_tanh_gauss_every_step

Reads OUT/params.yaml and OUT/models.pt as scripts/pilot.py wrote them, plays greedy episodes from
the resets greedy_stats uses, and prints per seed (CSV) each agent's share of action components with
|tanh| above the threshold, beside the share of steps the prey spends beyond the arena's edge.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.envs import make_batched_env
from maddpgx.errors import ParamsError
from maddpgx.rl.rollout import greedy_play, load_learner, prey_outside, unused_resets
from maddpgx.summary import load_models


@torch.no_grad()
def saturation(out: Path, config: str, episodes: int, threshold: float) -> pd.DataFrame:
    """Per seed: each learning agent's share of |tanh| > ``threshold`` along greedy play, and the prey's
    share of steps outside the arena (|x| or |y| > 1)."""
    params = load_params(out / "params.yaml")
    if not params.env.continuous_actions:
        raise ParamsError(f"{out / 'params.yaml'}: discrete actions; only tanh actors saturate")
    params.config(config)  # an unknown name fails here
    models = load_models(out / "models.pt")
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    learner = load_learner(params, config, models, env)
    acting = [a for a in learner.agents if getattr(a, "actor", None) is not None]
    prey = [i for i, team in enumerate(env.teams) if team == "prey"]
    saturated = {a.name: np.zeros(len(seeds)) for a in acting}
    outside = np.zeros(len(seeds))
    obs = env.reset(unused_resets(seeds))  # as greedy_stats
    steps = episodes * params.env.max_cycles
    for acted_on, _, _ in greedy_play(learner, env, obs, episodes, params.env):
        tensors = [torch.from_numpy(o).unsqueeze(1) for o in acted_on]
        for agent in acting:
            action = torch.tanh(agent.actor(agent.actor_input(tensors)).squeeze(1))  # [S, act_dim]
            saturated[agent.name] += (action.abs() > threshold).double().mean(-1).numpy()
        outside += prey_outside(env, prey)
    shares = {f"saturated_{name}": counts / steps for name, counts in saturated.items()}
    return pd.DataFrame({"seed": seeds, **shares, "prey_outside": outside / steps})


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", type=Path, help="a pilot's --out folder")
    parser.add_argument("--config", default="normal", help="the configuration it trained (default: normal)")
    parser.add_argument("--episodes", type=int, default=20, help="greedy episodes per seed (default: 20)")
    parser.add_argument("--threshold", type=float, default=0.99, help="|tanh| counted as saturated (default: 0.99)")
    args = parser.parse_args()
    if args.episodes < 1:
        raise ParamsError(f"--episodes must be at least 1, got {args.episodes}")
    if not 0.0 < args.threshold < 1.0:
        raise ParamsError(f"--threshold must lie strictly between 0 and 1, got {args.threshold}")
    print(saturation(args.out, args.config, args.episodes, args.threshold).round(3).to_csv(index=False), end="")


if __name__ == "__main__":
    sys.exit(main())
