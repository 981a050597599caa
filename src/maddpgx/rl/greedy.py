"""Greedy play of a games-grid configuration's final policies (issue #51's secondary window), and stochastic
evaluation (the policies acting as in training, the MADDPG paper's; issue #62).

Each agent plays its argmax action (or, evaluating stochastically, its exploring one); an agent whose actor
or approximator reads a history keeps its own window (maddpgx.rl.history), so every configuration of the grid
plays, #43's included. Episodes start from
resets no training episode used (``rollout.unused_resets``). The result has the columns of the train
stage's episodes file that ``maddpgx.analysis.games.run_measures`` reads, so both windows are read alike.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import torch

from maddpgx.config import Params
from maddpgx.envs import make_batched_env
from maddpgx.rl.history import ObsWindows
from maddpgx.rl.rollout import agents_actions, load_learner, unused_resets

# Stochastic evaluation's exploration draws continue the training's stream this far on, past any draw a run
# makes (60,000 episodes x 25 steps x 2 calls a step < 2^22), so that no evaluation episode replays training's noise.
EVALUATION_DRAWS = 2**40


@torch.no_grad()
def greedy_episodes(
    params: Params, config: str, models: dict[str, object], episodes: int, explore: bool = False
) -> pd.DataFrame:
    """One row per seed and episode of greedy play: the teams' summed rewards, the two counts, and (another
    game) each team's outcome at the game's threshold and distance from it at the episode's end, or
    (simple_tag) touches, in the episodes file's column names; a one-team game's team reward, outcome,
    distance and contacts. With ``explore``, the policies act as in training instead (``Learner.act``:
    the MADDPG paper's evaluation, openai/maddpg's benchmark mode), nothing learning, their draws from
    ``EVALUATION_DRAWS`` on."""
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    learner = load_learner(params, config, models, env, windows=True)
    learner.explore_rng.counter = EVALUATION_DRAWS
    windows = ObsWindows(learner.windows.lengths, env.obs_dims)
    one_team = params.env.one_team
    adversaries, good = params.env.sides[0], params.env.sides[-1]
    good_idx = [i for i, t in enumerate(env.teams) if t == good]
    adversary_idx = [i for i, t in enumerate(env.teams) if t == adversaries and not one_team]
    tag = params.env.scenario == "simple_tag"
    frames = []
    obs = env.reset(unused_resets(seeds))
    for episode in range(episodes):
        if episode:
            obs = env.reset()
        reward = np.zeros((len(seeds), len(env.agents)))
        touches = np.zeros(len(seeds), dtype=np.int64)
        distance_sum = np.zeros(len(seeds))
        learner.start_episode()
        for t in range(params.env.max_cycles):
            if explore:  # the learner keeps its own history windows
                actions = learner.act([torch.from_numpy(o) for o in obs]).env_actions
            else:
                current = [torch.from_numpy(o).unsqueeze(1) for o in obs]
                read = windows.start(current) if t == 0 else windows.push(current)
                actions = agents_actions(learner, [a.greedy(read).squeeze(1) for a in learner.agents],
                                         vectors=params.env.vector_actions)  # fmt: skip
            stepped = env.step(actions)
            obs = stepped[0]
            reward += stepped[1]
            if len(stepped) > 2:  # simple_tag's touches, simple_spread's collisions
                touches += stepped[2]
            if one_team:
                distance_sum += env.distances()[0]  # type: ignore[union-attr]
        good_sum, adversary_sum = reward[:, good_idx].sum(1), reward[:, adversary_idx].sum(1)
        frame = {"seed": seeds, "episode": episode}
        if tag:
            frame |= {"prey": good_sum, "predator_sum": adversary_sum, "prey_above_zero": good_sum > 0,
                      "prey_above_predator_sum": good_sum > adversary_sum, "touches": touches}  # fmt: skip
        elif one_team:
            success, distance = env.outcome(), env.distances()  # type: ignore[union-attr]
            frame |= {"good": good_sum, "good_success": success[0], "good_distance": distance[0],
                      "good_distance_mean": distance_sum / params.env.max_cycles, "collisions": touches}
        else:
            success, distance = env.outcome(), env.distances()  # type: ignore[union-attr]
            frame |= {"good": good_sum, "adversary_sum": adversary_sum, "good_above_zero": good_sum > 0,
                      "good_above_adversaries": good_sum > adversary_sum, "good_success": success[0],
                      "adversary_success": success[1], "good_distance": distance[0],
                      "adversary_distance": distance[1]}  # fmt: skip
            if getattr(env, "contacts", None) == "touches":  # simple_world_comm's
                frame["touches"] = touches
        frames.append(pd.DataFrame(frame))
    return pd.concat(frames, ignore_index=True).sort_values(["seed", "episode"], ignore_index=True)
