"""Predator-prey's sides against opponents that do not learn (issue #62's diagnostic beside the plan): how far a
run's trained predators and prey are from chance, and what this environment lets a simple scripted chaser reach.

An opponent is one of ``OPPONENTS``: ``trained`` (the run's final policies, sampling as in training: the plan's
evaluation), ``chance`` (soft samples of a uniform policy, Gumbel noise on zero logits: the policies' start),
``still`` (the no-op one-hot: the side stands where it was reset) and, for predators only, ``chaser`` (each
predator pushes toward the prey under a fixed proportional-derivative law: a reference of what a script
reaches, not an optimum). The env takes the original MPE's force vector (``env.action_input: force``):
u = (a[1] - a[2], a[3] - a[4]) times the agent's acceleration.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from maddpgx.config import Params
from maddpgx.envs import make_batched_env
from maddpgx.envs.tag import VectorTagEnv
from maddpgx.errors import ParamsError
from maddpgx.rl.greedy import EVALUATION_DRAWS
from maddpgx.rl.rollout import load_learner, unused_resets

OPPONENTS = ("trained", "chance", "still", "chaser")
# The chaser's law, force ∝ GAIN (prey - me) - DAMPING * my velocity, clipped to the unit disc: the best of
# gains {1, 3, 10, 30} x dampings {0, 0.3, 1, 3} against a still prey on resets 0-399 (9.8 touches an episode).
GAIN, DAMPING = 30.0, 3.0
# The worlds the pairings play in: the released simple_tag's accelerations (predators 3, prey 4: the runs'),
# and the ones its scenario file leaves commented out beside them (openai/multiagent-particle-envs,
# simple_tag.py: `#agent.accel = 20.0 if agent.adversary else 25.0`), which no run trains with.
RELEASED = "released"
WORLDS: dict[str, tuple[float, float] | None] = {RELEASED: None, "accel 20/25": (20.0, 25.0)}
# The diagnostic's pairings (predators, prey, world): the run's sides against each opponent that tells
# something the plan's evaluation (trained v trained) does not, and the environment's own references.
PAIRINGS = [("trained", "still", RELEASED), ("trained", "chance", RELEASED), ("chaser", "trained", RELEASED),
            ("chance", "trained", RELEASED), ("chaser", "still", RELEASED), ("chance", "chance", RELEASED),
            ("chaser", "still", "accel 20/25")]  # fmt: skip

COLUMNS = ["run", "config", "predators", "prey", "world", "seed", "touches"]  # stage paper_chance's rows: a seed's mean
ENVIRONMENT = "(no run: the environment)"  # the run and configuration of the rows that play no run's policies


def chance_actions(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Soft samples of a uniform policy over the last axis (the softmax of Gumbel noise)."""
    g = -np.log(-np.log(rng.uniform(size=shape)))
    e = np.exp(g - g.max(axis=-1, keepdims=True))
    return e / e.sum(axis=-1, keepdims=True)


def still_actions(shape: tuple[int, ...]) -> np.ndarray:
    """The no-op action, one-hot on its first entry: no force."""
    a = np.zeros(shape)
    a[..., 0] = 1.0
    return a


def chaser_actions(env: VectorTagEnv) -> np.ndarray:
    """``[B, predators, 5]``: each predator's force vector toward the first prey under the chaser's law."""
    pos, vel = env.pos, env.vel
    prey = env.prey_idx[0]
    u = GAIN * (pos[:, prey, None] - pos[:, env.pred_idx]) - DAMPING * vel[:, env.pred_idx]
    u = u / np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), 1.0)
    a = np.zeros((*u.shape[:2], 5))
    a[..., 1], a[..., 2] = np.maximum(u[..., 0], 0), np.maximum(-u[..., 0], 0)
    a[..., 3], a[..., 4] = np.maximum(u[..., 1], 0), np.maximum(-u[..., 1], 0)
    return a


@torch.no_grad()
def touches(params: Params, config: str, models: dict[str, object], episodes: int, predators: str, prey: str,
            rng: np.random.Generator, world: str = RELEASED) -> np.ndarray:  # fmt: skip
    """Each seed's mean touches an episode over ``episodes`` episodes from resets no training episode used, the
    predators and the prey each one of ``OPPONENTS`` (``trained``: the run's policies in ``models``, sampling
    from ``EVALUATION_DRAWS`` on as the plan's evaluation does; the others' noise from ``rng``), in one of
    ``WORLDS``."""
    if params.env.scenario != "simple_tag" or params.env.action_input != "force":
        env = params.env
        raise ParamsError("chance play is predator-prey's on the original force pathway (simple_tag, "
                          f"env.action_input: force), not {env.scenario} with {env.action_input}")  # fmt: skip
    for side, who in (("predators", predators), ("prey", prey)):
        if who not in OPPONENTS or (side == "prey" and who == "chaser"):
            raise ParamsError(f"chance play: the {side} cannot be {who!r}; one of {', '.join(OPPONENTS[:3])}"
                              f"{', chaser' if side == 'predators' else ''}")  # fmt: skip
    if world not in WORLDS:
        raise ParamsError(f"chance play: no world {world!r}; one of {', '.join(WORLDS)}")
    seeds: Sequence[int] = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    assert isinstance(env, VectorTagEnv), "simple_tag's force pathway is the vector backend's"
    accelerations = WORLDS[world]
    if accelerations is not None:  # the twin's per-agent array, as the scenario's other line would set it
        env.accel = np.where(env.is_prey, accelerations[1], accelerations[0])
    learner = load_learner(params, config, models, env)
    learner.explore_rng.counter = EVALUATION_DRAWS
    total = np.zeros(len(seeds))
    obs = env.reset(unused_resets(seeds))
    for episode in range(episodes):
        if episode:
            obs = env.reset()
        learner.start_episode()
        for _ in range(params.env.max_cycles):
            actions = np.array(learner.act([torch.from_numpy(o) for o in obs]).env_actions, dtype=np.float64)
            for idx, who in ((env.pred_idx, predators), (env.prey_idx, prey)):
                shape = (len(seeds), len(idx), actions.shape[-1])
                if who == "chance":
                    actions[:, idx] = chance_actions(rng, shape)
                elif who == "still":
                    actions[:, idx] = still_actions(shape)
                elif who == "chaser":
                    actions[:, idx] = chaser_actions(env)
            obs, _, contact = env.step(actions)
            total += contact
    return total / episodes
