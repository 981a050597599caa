"""Would a history approximator predict better than the one-step one? Probed on trained teams (#43).

MADDPGX's approximator reads its agent's current observation (``reports/approximator.md``). Which
enemy actions a few steps of history could predict better is a question about the game and the
trained policies, answerable before any history run trains: play a configuration's final teams
(``train.explore``, as in training, and greedy), record every agent's observations and actions, and
fit, per side, fresh approximators that read the side's agents' latest k observations
(:mod:`maddpgx.rl.history`) for several k, all on the same episodes with the same optimiser steps.
Held-out episodes score them: the log-likelihood (nats per step) of the enemies' taken actions and
the accuracy of the most likely action, beside the enemies' own action frequencies on the training
episodes (the best state-blind prediction). A k whose gain over k = 1 is above zero knows something
from the past that the current observation does not say.

Every seed's teams are probed on their own (the approximators carry a seed dimension, as in
training); episodes reset from cross-play's same-seed worlds (:func:`maddpgx.analysis.crossplay.pair_seed`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch

from maddpgx.analysis.crossplay import pair_seed
from maddpgx.config import ApproximatorParams, Params
from maddpgx.envs import make_batched_env
from maddpgx.errors import ParamsError
from maddpgx.rl.approximator import OpponentApproximator, tracked_agents
from maddpgx.rl.networks import init_generators, log_softmax
from maddpgx.rl.rollout import greedy_actions, load_learner

MODES = ("explore", "greedy")
COLUMNS = ["mode", "side", "history", "seed", "agent", "tracked", "loglik", "loglik_freq", "gain", "accuracy",
           "accuracy_freq"]  # fmt: skip
CHECK_EVERY = 250
# The probe's approximators' initial weights: a stream no training network uses (those are 16 i + 0..2).
INIT_STREAM = 10_000


@dataclass(frozen=True)
class Played:
    """Every agent's observations ``[S, E, T, d_j]`` and action indices ``[S, E, T, N]`` of ``act_dim``."""

    obs: list[torch.Tensor]
    actions: torch.Tensor
    act_dim: int


@torch.no_grad()
def play(params: Params, config: str, models: dict[str, object], episodes: int, seed: int, mode: str) -> Played:
    """``episodes`` episodes per seed of ``config``'s final teams, acting as in training or greedy."""
    if params.env.vector_actions:
        raise ParamsError(f"{config}: the history probe reads action indices (env.action_input: mpe2, discrete)")
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, len(seeds))
    learner = load_learner(params, config, models, env)  # teams that read one observation
    steps = params.env.max_cycles
    obs_log = [torch.zeros(len(seeds), episodes, steps, d) for d in env.obs_dims]
    actions = torch.zeros(len(seeds), episodes, steps, len(env.agents), dtype=torch.long)
    obs_np = env.reset([pair_seed(seed, s, s) for s in seeds])
    for e in range(episodes):
        if e:
            obs_np = env.reset()
        learner.start_episode()
        for t in range(steps):
            for j, o in enumerate(obs_np):
                obs_log[j][:, e, t] = torch.from_numpy(o)
            if mode == "explore":
                acting = learner.act([torch.from_numpy(o) for o in obs_np])
                index, env_actions = acting.actions.argmax(-1), acting.env_actions
            else:
                index = env_actions = greedy_actions(learner, obs_np, vectors=False)
            actions[:, e, t] = torch.from_numpy(np.asarray(index))
            obs_np, _, _ = env.step(env_actions)
    return Played(obs_log, actions, env.act_dim)


def windows(obs: torch.Tensor, k: int) -> torch.Tensor:
    """History windows ``[S, E, T, k * d]`` of recorded observations ``[S, E, T, d]``: newest first, the
    episode's first observation repeated before its k-th step (as :class:`maddpgx.rl.history.ObsWindows`)."""
    steps = obs.shape[2]
    t = torch.arange(steps)
    return torch.cat([obs[:, :, (t - lag).clamp(min=0)] for lag in range(k)], dim=-1)


def fit_and_score(
    played: Played,
    teams: Sequence[str],
    side: str,
    history: int,
    split: tuple[int, int],
    fit_steps: int,
    batch: int,
    hidden: int,
    lr: float,
    seeds: Sequence[int],
) -> list[dict]:
    """Fit the side's first agent's approximator of its enemies on the episodes before ``split[0]``,
    reading its own latest ``history`` observations, for at most ``fit_steps`` Adam steps, keeping
    the weights with the best log-likelihood on the episodes from ``split[0]`` to ``split[1]``
    (checked every ``CHECK_EVERY`` steps; per seed); score them on the episodes after. One row per
    seed and enemy."""
    act_dim = played.act_dim
    s_n, _, t_n = played.actions.shape[:3]
    obs_dims = [o.shape[-1] for o in played.obs]
    windowed = [windows(o, history).flatten(1, 2) for o in played.obs]  # [S, E * T, k * d]
    taken = played.actions.flatten(1, 2)  # [S, E * T, N]
    one_hot = torch.nn.functional.one_hot(taken, act_dim).float()
    n_train, n_val = split[0] * t_n, split[1] * t_n
    gen = torch.Generator().manual_seed(INIT_STREAM + history)
    rows = []
    owner = teams.index(side)
    tracked = tracked_agents(owner, teams, "enemies")
    approximator = OpponentApproximator(
        owner, tracked, ApproximatorParams(history=history), obs_dims, act_dim, hidden, lr, False,
        init_generators(seeds, INIT_STREAM + owner),
    )  # fmt: skip
    val = [w[:, n_train:n_val] for w in windowed]
    val_actions = list(one_hot[:, n_train:n_val].unbind(2))
    best = torch.full((s_n,), float("inf"))
    best_state = [p.detach().clone() for p in approximator.net.parameters()]
    for step in range(1, fit_steps + 1):
        idx = torch.randint(n_train, (s_n, batch), generator=gen)
        pick = [w.gather(1, idx.unsqueeze(-1).expand(-1, -1, w.shape[-1])) for w in windowed]
        acts = one_hot.gather(1, idx[..., None, None].expand(-1, -1, *one_hot.shape[2:]))
        approximator.update(pick, list(acts.unbind(2)))
        if step % CHECK_EVERY == 0:
            with torch.no_grad():
                loss = approximator.loss(val, val_actions)  # [S]
                better = loss < best
                best = torch.where(better, loss, best)
                rows_of = better.repeat(len(tracked))  # the network's leading dim: (tracked agent, seed)
                for kept, p in zip(best_state, approximator.net.parameters(), strict=True):
                    kept[rows_of] = p.detach()[rows_of]
    with torch.no_grad():
        for kept, p in zip(best_state, approximator.net.parameters(), strict=True):
            p.copy_(kept)
        logp = log_softmax(approximator.raw([w[:, n_val:] for w in windowed]))  # [K, S, B, A]
    truth = taken[:, n_val:]  # [S, B, N]
    for k, j in enumerate(tracked):
        lp = logp[k].gather(-1, truth[..., j].unsqueeze(-1)).squeeze(-1)  # [S, B]
        hits = logp[k].argmax(-1) == truth[..., j]
        counts = one_hot[:, :n_train, j].sum(1) + 0.5  # add-half: no zero frequency on held-out
        freq = counts / counts.sum(-1, keepdim=True)  # [S, A]
        freq_lp = freq.log().gather(-1, truth[..., j])
        freq_hits = freq.argmax(-1, keepdim=True) == truth[..., j]
        for s, seed in enumerate(seeds):
            rows.append({
                "seed": seed, "side": side, "agent": owner, "tracked": j, "history": history,
                "loglik": float(lp[s].mean()), "accuracy": float(hits[s].float().mean()),
                "loglik_freq": float(freq_lp[s].mean()), "accuracy_freq": float(freq_hits[s].float().mean()),
            })  # fmt: skip
    return rows


def history_probe(
    params: Params,
    config: str,
    models: dict[str, object],
    episodes: int,
    seed: int,
    histories: Sequence[int],
    fit_steps: int,
    batch: int = 256,
    lr: float = 1e-3,
) -> pd.DataFrame:
    """Held-out prediction of each side's enemies by approximators of each history, per mode: 70 % of
    the episodes fit, 10 % choose the stopping step, 20 % score."""
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    env = make_batched_env(params.env, 1)
    teams = list(env.teams)
    split = (round(episodes * 0.7), round(episodes * 0.8))
    if not 0 < split[0] < split[1] < episodes:
        raise ParamsError(f"the history probe needs at least 5 episodes per seed to split, got {episodes}")
    rows: list[dict] = []
    for mode in MODES:
        played = play(params, config, models, episodes, seed, mode)
        for side in dict.fromkeys(teams):
            for k in histories:
                found = fit_and_score(played, teams, side, k, split, fit_steps, batch, params.train.hidden, lr, seeds)
                rows += [{**r, "mode": mode} for r in found]
    out = pd.DataFrame(rows)
    out["gain"] = out.loglik - out.loglik_freq
    return out
