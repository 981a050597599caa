"""Play trained policies for one episode and record where everything went (for the figures)."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch

from maddpgx.config import EnvParams, Params, parse_params
from maddpgx.envs import BatchedEnv, make_batched_env
from maddpgx.envs.mpe2_tag import env_seeds
from maddpgx.errors import ParamsError
from maddpgx.rl.learner import EnvSpec, Learner


@dataclass
class Trajectory:
    agents: list[str]
    teams: list[str]
    positions: np.ndarray  # [T + 1, N, 2], the agents' positions from reset to the last step
    obstacles: np.ndarray  # [L, 2]
    sizes: np.ndarray  # [N] agent radii
    obstacle_size: float
    touches: int


def load_learner(
    params: Params, config: str, models: dict[str, object], env: BatchedEnv, windows: bool = False
) -> Learner:
    """The final policies of ``models`` (a trained learner's models or a policies file), for the
    worlds of ``env``. Greedy play here feeds each agent its current observation, so a configuration
    whose actors or approximators read a history (maddpgx.rl.history) is an error unless the caller keeps
    the windows itself (``windows``: the probe)."""
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    spec = EnvSpec.of(env, params.env)
    learner = Learner(params.config(config), params.train, spec, seeds)
    if learner.windows.needed and not windows:
        raise ParamsError(
            f"{config}: its actors or approximators read a history of observations (actor_history, "
            "approximator.history); greedy play and cross-play feed one observation"
        )
    saved: dict[str, dict[str, object]] = models["agents"]  # type: ignore[assignment]
    # A policies file (maddpgx.summary) keeps only the nets that act; the fresh learner's own
    # critics and targets fill the rest, and acting never reads them.
    learner.load_state_dict({a.name: {**a.state_dict(), **saved[a.name]} for a in learner.agents})
    return learner


@torch.no_grad()
def greedy_actions(learner: Learner, obs: list[np.ndarray], vectors: bool) -> np.ndarray:
    """Every agent's greedy action for the env: ``[S, N]`` indices, or ``[S, N, act_dim]`` vectors
    (continuous actions, or a one-hot for an env that takes the vector: ``EnvParams.vector_actions``)."""
    tensors = [torch.from_numpy(o).unsqueeze(1) for o in obs]
    return agents_actions(learner, [a.greedy(tensors).squeeze(1) for a in learner.agents], vectors)


def agents_actions(learner: Learner, actions: list[torch.Tensor], vectors: bool) -> np.ndarray:
    """Each agent's action ``[S, act_dim_i]`` as the env takes them: ``[S, N]`` indices, or ``[S, N, act_dim]``
    vectors (a narrower agent's zero-padded, as the twins read them)."""
    if vectors:
        if learner.spec.uniform:
            return torch.stack(actions, dim=1).numpy()
        width = learner.spec.act_dim
        return torch.stack([torch.nn.functional.pad(a, (0, width - a.shape[-1])) for a in actions], dim=1).numpy()
    if learner.spec.uniform:
        return torch.stack(actions, dim=1).argmax(-1).numpy()
    return torch.stack([a.argmax(-1) for a in actions], dim=1).numpy()


def unused_resets(seeds: Sequence[int]) -> list[int]:
    """Reset seeds no training episode used, one per run seed: the run's env seed, shifted."""
    return [s + 1 for s in env_seeds(seeds)]


def greedy_play(
    learner: Learner, env: BatchedEnv, obs: list[np.ndarray], episodes: int, env_params: EnvParams
) -> Iterator[tuple[list[np.ndarray], np.ndarray, np.ndarray]]:
    """Greedy episodes of ``learner`` in ``env``, the first from the reset the caller just made (whose
    observations are ``obs``), each later one from the env's next reset: per step, the observations
    acted on, the step's rewards ``[S, N]`` and its touches ``[S]`` (simple_tag; None in another game,
    whose ``env.outcome()`` says who succeeded once an episode's last step is yielded)."""
    for episode in range(episodes):
        if episode:
            obs = env.reset()
        for _ in range(env_params.max_cycles):
            acted_on = obs
            stepped = env.step(greedy_actions(learner, obs, env_params.vector_actions))
            obs, rewards = stepped[0], stepped[1]
            yield acted_on, rewards, stepped[2] if len(stepped) > 2 else None


def prey_outside(env: BatchedEnv, prey: Sequence[int]) -> np.ndarray:
    """Per world, whether a prey is outside the arena (|x| or |y| > 1, where mpe2's boundary penalty
    grows to its cap)."""
    return (np.abs(env.positions()[0][:, prey]).max(-1) > 1.0).any(-1)


@torch.no_grad()
def play_episode(params: Params, config: str, models: dict[str, object], seed_index: int = 0) -> Trajectory:
    """One greedy episode of every seed's final policies, from a fresh reset; returns seed ``seed_index``'s."""
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    learner = load_learner(params, config, models, env)
    obs = env.reset(unused_resets(seeds))
    positions = [env.positions()[0][seed_index]]
    touches = 0
    for _, _, step_touches in greedy_play(learner, env, obs, 1, params.env):
        touches += int(step_touches[seed_index])
        positions.append(env.positions()[0][seed_index])
    agent_sizes, obstacle_size = env.sizes()
    return Trajectory(
        agents=env.agents,
        teams=env.teams,
        positions=np.stack(positions),
        obstacles=env.positions()[1][seed_index],
        sizes=agent_sizes,
        obstacle_size=obstacle_size,
        touches=touches,
    )


@torch.no_grad()
def greedy_stats(
    params: Params, config: str, models: dict[str, object], episodes: int = 20, reset_seeds: Sequence[int] | None = None
) -> pd.DataFrame:
    """Per seed, greedy episodes of its final policies from resets no training episode used
    (by default; ``reset_seeds``: each seed's world's first reset):
    the prey's mean episode reward, touches per episode, and the share of steps the prey spends
    outside the arena (|x| or |y| > 1, where mpe2's boundary penalty grows to its cap)."""
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    learner = load_learner(params, config, models, env)
    prey = [i for i, t in enumerate(env.teams) if t == "prey"]
    reward = np.zeros(len(seeds))
    touches = np.zeros(len(seeds))
    outside = np.zeros(len(seeds))
    obs = env.reset(list(reset_seeds) if reset_seeds is not None else unused_resets(seeds))
    for _, rewards, step_touches in greedy_play(learner, env, obs, episodes, params.env):
        reward += rewards[:, prey].sum(1)
        touches += step_touches
        outside += prey_outside(env, prey)
    steps = episodes * params.env.max_cycles
    return pd.DataFrame(
        {
            "seed": seeds,
            "greedy_prey_reward": reward / episodes,
            "greedy_touches": touches / episodes,
            "greedy_prey_outside": outside / steps,
        }
    )


@torch.no_grad()
def greedy_measures(
    params: Params, config: str, models: dict[str, object], episodes: int = 20, reset_seeds: Sequence[int] | None = None
) -> pd.DataFrame:
    """Per seed, greedy episodes of its final policies on any two-team game (``env.scenario``), from resets no
    training episode used (by default), read with the measures of maddpgx.analysis.measures: the share of
    episodes whose good team's reward is above zero and above the adversaries' sum, and the game's own
    outcome (simple_tag: touches per episode; another game: each team's success at the episode's end)."""
    if params.env.one_team:  # no adversaries: its measures are the episodes file's (maddpgx.rl.greedy)
        raise ParamsError(f"{config}: {params.env.scenario} is a one-team game, whose counts do not apply; "
                          "its greedy measures are maddpgx.rl.greedy.greedy_episodes'")  # fmt: skip
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    learner = load_learner(params, config, models, env)
    adversaries, good = params.env.sides
    good_idx = [i for i, t in enumerate(env.teams) if t == good]
    adversary_idx = [i for i, t in enumerate(env.teams) if t == adversaries]
    tag = params.env.scenario == "simple_tag"
    sums = {name: np.zeros(len(seeds)) for name in ("good_above_zero", "good_above_adversaries")}
    outcomes = {name: np.zeros(len(seeds)) for name in (("touches",) if tag else ("good_success", "adversary_success"))}
    episode_reward = np.zeros((len(seeds), len(env.agents)))
    obs = env.reset(list(reset_seeds) if reset_seeds is not None else unused_resets(seeds))
    for step, (_, rewards, touches) in enumerate(greedy_play(learner, env, obs, episodes, params.env), start=1):
        episode_reward += rewards
        if tag:
            outcomes["touches"] += touches
        if step % params.env.max_cycles:
            continue
        good_sum, adversary_sum = episode_reward[:, good_idx].sum(1), episode_reward[:, adversary_idx].sum(1)
        sums["good_above_zero"] += good_sum > 0
        sums["good_above_adversaries"] += good_sum > adversary_sum
        if not tag:
            success = env.outcome()  # type: ignore[union-attr]
            outcomes["good_success"] += success[0]
            outcomes["adversary_success"] += success[1]
        episode_reward[:] = 0.0
    return pd.DataFrame({"seed": seeds, **{k: v / episodes for k, v in {**sums, **outcomes}.items()}})


def random_play(params: Params, episodes: int = 100) -> pd.DataFrame:
    """greedy_stats of uniform random play on both sides, per seed of ``train.seeds``: the reference
    for how often trained predators touch the prey."""
    raw = params.model_dump(mode="json")
    raw["configs"] = {"random": {"predator": {"algo": "random"}, "prey": {"algo": "random"}}}
    raw["report"] = None  # its tables name the grid's configurations
    random = parse_params(raw, source="random play")
    models = {"seeds": list(params.train.seeds), "agents": defaultdict(dict)}  # random agents have no nets
    return greedy_stats(random, "random", models, episodes)
