"""Why MADDPGX does not beat MADDPG: the two links of its mechanism, probed on trained policies (#36).

MADDPGX's actor reads its observation and the opponent approximator's predictions m (the predicted
action probabilities of each tracked agent). The mechanism can break at either link:

1. **Does the approximator predict?** On episodes of a configuration's own trained teams (the MADDPGX
   side against the opponents it trained with, same seed), the approximator's log-likelihood of the
   action each tracked agent took and the accuracy of its most likely action, beside two baselines:
   uniform over actions, and the tracked agent's own action frequencies over the same episodes (the
   best prediction that ignores the state). Played greedy, and with the training exploration
   (``train.explore``), which is what the approximator learned from.
2. **Does the actor use the predictions?** Greedy play with the MADDPGX side's m replaced:
   ``oracle``, the enemies' true actions at that step (one-hot; an ally's block, with ``track: all``,
   keeps its prediction: allies act on their own m at the same time); ``neutral``, uniform over
   actions; ``shuffled``, the predictions made at the same step of another episode (a state the
   actor is not in). Per seed: touches per episode and the prey's two counts (another game: each
   team's success at a threshold and the good team's two counts), against the unchanged team from
   the same resets; and on the unchanged episodes' own states, the share of the side's
   actions that each replacement changes (how much the actor leans on m at all, free of the
   outcome noise).

Every other configuration's one MADDPGX side plays plain MADDPG opponents, whose greedy actions
depend only on their own observations, so the true actions are computed before the side acts.
Resets: run seed s's worlds start as cross-play's same-seed pairing (:func:`maddpgx.analysis.crossplay.pair_seed`
of (s, s); a grid's seeds 0..7 are their own indices there), so the unchanged greedy episodes are the
runs' cross-play self-play. A team whose actors or approximators read a history plays with the
windows kept here (:mod:`maddpgx.rl.history`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
import torch

from maddpgx.analysis.crossplay import pair_seed
from maddpgx.analysis.games import run_measures
from maddpgx.config import Params
from maddpgx.envs import make_batched_env
from maddpgx.errors import ParamsError
from maddpgx.rl.history import ObsWindows
from maddpgx.rl.learner import Agent, Learner
from maddpgx.rl.networks import log_softmax
from maddpgx.rl.rollout import load_learner

REPLACEMENTS = ("oracle", "neutral", "shuffled")
CONDITIONS = ("unchanged", *REPLACEMENTS)
TAG_OUTCOMES = ("touches", "prey_above_zero", "prey_above_predator_sum")
# A stream of its own for the shuffle's permutation, beside crossplay's (101).
PROBE_STREAM = 102


def maddpgx_side(params: Params, config: str) -> str | None:
    """The side that runs MADDPGX in ``config`` (by its game's names: "predator" or "prey" on simple_tag,
    "adversary" or "good" on the other games); None for none. Both is an error: the oracle needs
    opponents whose actions do not depend on predictions."""
    run = params.config(config)
    sides = [side for side in run.sides if run.side(side).algo == "maddpgx"]
    if len(sides) == 2:
        raise ParamsError(f"configs.{config}: both sides run MADDPGX; the probe needs plain opponents")
    return sides[0] if sides else None


def derangement(n: int, rng: np.random.Generator) -> np.ndarray:
    """A random permutation of range(n) with no fixed point (n >= 2): every episode reads another's."""
    if n < 2:
        raise ValueError(f"shuffling across episodes needs at least 2 episodes, got {n}")
    while True:
        perm = rng.permutation(n)
        if not (perm == np.arange(n)).any():
            return perm


@dataclass
class _Side:
    agents: list[Agent]  # the MADDPGX side's learning agents
    others: list[Agent]  # everyone else (plain MADDPG or random)
    enemy_rows: list[np.ndarray]  # per side agent: which of its tracked agents are enemies (bool [K])


def _side(learner: Learner, teams: Sequence[str], side: str) -> _Side:
    agents = [a for a in learner.agents if teams[a.index] == side and a.approximator is not None]
    others = [a for a in learner.agents if teams[a.index] != side or a.approximator is None]
    if any(teams[o.index] == side for o in others):
        raise ParamsError("the probe needs every agent of the MADDPGX side to have an approximator")
    enemy = [np.array([teams[j] != side for j in a.approximator.tracked]) for a in agents]  # type: ignore[union-attr]
    return _Side(agents, others, enemy)


def _one_hot(index: torch.Tensor, act_dim: int) -> torch.Tensor:
    return torch.nn.functional.one_hot(index, act_dim).float()


def _replace(
    m: torch.Tensor, condition: str, enemy: np.ndarray, truth: Sequence[torch.Tensor], other: torch.Tensor,
    act_dims: Sequence[int],
) -> torch.Tensor:
    """m ``[S, B, sum(act_dims)]`` (a block per tracked agent, of its action size) with the condition's input in
    place of the predictions. ``truth``: each tracked agent's true action ``[S, B, A_k]``; ``other``: the
    predictions recorded in another episode."""
    if condition == "unchanged":
        return m
    if condition == "shuffled":
        return other
    blocks = list(m.split(list(act_dims), dim=-1))
    for k, d in enumerate(act_dims):
        if condition == "neutral":
            blocks[k] = torch.full_like(blocks[k], 1.0 / d)
        elif enemy[k]:  # oracle: the enemies' blocks become their true actions
            blocks[k] = truth[k]
    return torch.cat(blocks, dim=-1)


@torch.no_grad()
def _side_actions(side: _Side, obs: Sequence[torch.Tensor], m: Sequence[torch.Tensor]) -> list[torch.Tensor]:
    """Each side agent's greedy action index ``[S, B]`` on its observation and the given m."""
    return [a.actor(torch.cat([a.own_input(obs), mi], dim=-1)).argmax(-1) for a, mi in zip(side.agents, m, strict=True)]


def _truths(agent: Agent, actions: torch.Tensor) -> list[torch.Tensor]:
    """The agent's tracked agents' actions, one-hots ``[S, B, A_k]``, from every agent's action index ``[S, B, N]``."""
    approximator = agent.approximator
    return [_one_hot(actions[..., j], d) for j, d in zip(approximator.tracked, approximator.act_dims, strict=True)]  # type: ignore[union-attr]


@dataclass
class _Quality:
    """Sums over steps, per side agent: log-likelihood and hits of the predictions, and the tracked
    agents' action counts (for the frequency baseline)."""

    loglik: list[np.ndarray]  # [S, K] each
    hits: list[np.ndarray]
    confidence: list[np.ndarray]  # the largest predicted probability
    counts: list[np.ndarray]  # [S, K, A]: A the widest tracked agent's action size
    steps: int = 0

    @classmethod
    def empty(cls, side: _Side, seeds: int) -> _Quality:
        ks = [(len(a.approximator.tracked), a.approximator.act_dim) for a in side.agents]  # type: ignore[union-attr]
        return cls(
            [np.zeros((seeds, k)) for k, _ in ks],
            [np.zeros((seeds, k)) for k, _ in ks],
            [np.zeros((seeds, k)) for k, _ in ks],
            [np.zeros((seeds, k, act_dim)) for k, act_dim in ks],
        )

    def add(self, side: _Side, obs: Sequence[torch.Tensor], actions: torch.Tensor) -> None:
        for n, a in enumerate(side.agents):
            raw = a.approximator.raw(obs)[..., 0, :]  # type: ignore[union-attr]  # [K, S, A]
            taken = actions[:, 0, a.approximator.tracked].T  # type: ignore[union-attr]  # [K, S]
            logp = log_softmax(raw)
            lp = logp.gather(-1, taken.unsqueeze(-1)).squeeze(-1)
            self.loglik[n] += lp.T.double().numpy()
            self.hits[n] += (raw.argmax(-1) == taken).T.double().numpy()
            self.confidence[n] += logp.max(-1).values.exp().T.double().numpy()
            self.counts[n] += _one_hot(taken, a.approximator.act_dim).permute(1, 0, 2).double().numpy()  # type: ignore[union-attr]
        self.steps += 1

    def rows(self, side: _Side, names: Sequence[str], seeds: Sequence[int], mode: str) -> list[dict]:
        out = []
        for n, a in enumerate(side.agents):
            f = self.counts[n] / self.steps  # [S, K, A]
            with np.errstate(divide="ignore", invalid="ignore"):
                freq_ll = np.where(f > 0, f * np.log(f), 0.0).sum(-1)
            for s, seed in enumerate(seeds):
                for k, j in enumerate(a.approximator.tracked):  # type: ignore[union-attr]
                    act_dim = a.approximator.act_dims[k]  # type: ignore[union-attr]
                    out.append(
                        {
                            "seed": seed,
                            "mode": mode,
                            "agent": names[a.index],
                            "tracked": names[j],
                            "relation": "enemy" if side.enemy_rows[n][k] else "ally",
                            "loglik": self.loglik[n][s, k] / self.steps,
                            "accuracy": self.hits[n][s, k] / self.steps,
                            "confidence": self.confidence[n][s, k] / self.steps,
                            "loglik_uniform": -np.log(act_dim),
                            "accuracy_uniform": 1.0 / act_dim,
                            "loglik_freq": freq_ll[s, k],
                            "accuracy_freq": f[s, k].max(),
                        }
                    )
        return out


class _Outcomes:
    """What the probe reports of each seed's episodes under one condition. simple_tag: touches per
    episode and the shares of episodes the prey's two counts count (:data:`TAG_OUTCOMES`). Another
    game: every measure maddpgx.analysis.games reads of it, at its stated threshold (the first of
    ``thresholds``), from the episodes' columns in the train stage's episodes file's names."""

    def __init__(self, params: Params, env, seeds: Sequence[int], thresholds: Sequence[float]) -> None:
        self.env, self.seeds, self.thresholds = env, list(seeds), list(thresholds)
        self.game = params.env.scenario
        self.tag = self.game == "simple_tag"
        adversaries, good = params.env.sides
        self.good = [i for i, t in enumerate(env.teams) if t == good]
        self.adversaries = [i for i, t in enumerate(env.teams) if t == adversaries]
        self.touches = np.zeros(len(seeds))
        self.episodes: list[dict[str, object]] = []

    def step(self, stepped: tuple) -> None:
        if self.tag:
            self.touches += stepped[2]

    def end_episode(self, reward: np.ndarray) -> None:
        good, adversaries = reward[:, self.good].sum(1), reward[:, self.adversaries].sum(1)
        row: dict[str, object] = {"seed": self.seeds, "episode": len(self.episodes), "good_above_zero": good > 0,
                                  "good_above_adversaries": good > adversaries}  # fmt: skip
        if not self.tag:
            success, distance = self.env.outcome(), self.env.distances()
            row |= {"good": good, "adversary_sum": adversaries, "good_success": success[0],
                    "adversary_success": success[1], "good_distance": distance[0],
                    "adversary_distance": distance[1]}  # fmt: skip
        self.episodes.append(row)

    def rows(self) -> list[dict[str, float]]:
        """Per seed (in ``seeds``' order), its values by name: per episode or as shares of the episodes."""
        episodes = pd.concat([pd.DataFrame(e) for e in self.episodes], ignore_index=True)
        n = len(self.episodes)
        if self.tag:
            per_seed = episodes.groupby("seed", sort=False)[["good_above_zero", "good_above_adversaries"]].sum()
            return [{"touches": self.touches[s] / n,  # shares of episodes, as in cross-play
                     "prey_above_zero": per_seed.good_above_zero[seed] / n,
                     "prey_above_predator_sum": per_seed.good_above_adversaries[seed] / n}
                    for s, seed in enumerate(self.seeds)]  # fmt: skip
        measures = run_measures(episodes, self.game, n, self.thresholds)
        stated = measures.threshold.isna() | (measures.threshold == (self.thresholds or [np.nan])[0])
        wide = measures[stated].pivot(index="seed", columns="measure", values="value")
        return [wide.loc[seed].to_dict() for seed in self.seeds]


@torch.no_grad()
def probe(
    params: Params,
    config: str,
    models: dict[str, object],
    episodes: int,
    seed: int,
    thresholds: Sequence[float] = (),
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Both links for one configuration's trained runs: (quality, use).

    quality: one row per seed, mode (greedy, explore), side agent and tracked agent: mean log-likelihood
    per step (nats), accuracy, and both baselines'. use: one row per seed and condition (unchanged,
    oracle, neutral, shuffled): the outcomes (:class:`_Outcomes`: on simple_tag touches per episode and
    the shares of episodes the prey's two counts count; on another game its measures at the first of
    ``thresholds``, the game's stated one), and the share of the side's actions the condition changes
    on the unchanged episodes' states."""
    if params.env.continuous_actions or params.env.vector_actions:
        raise ParamsError(
            f"{config}: the probe reads discrete action probabilities (env.continuous_actions: false, "
            "env.action_input: mpe2)"
        )
    if params.env.one_team:
        raise ParamsError(f"{config}: the probe replaces the enemies' predictions; {params.env.scenario} is a "
                          "one-team game, whose approximators track allies only")  # fmt: skip
    side_name = maddpgx_side(params, config)
    if side_name is None:
        raise ParamsError(f"{config}: no side runs MADDPGX, so there is no approximator to probe")
    seeds = list(models["seeds"])  # type: ignore[call-overload]
    s_n, steps = len(seeds), params.env.max_cycles
    env = make_batched_env(params.env, s_n)
    learner = load_learner(params, config, models, env, windows=True)
    side = _side(learner, env.teams, side_name)
    # Keyed by the run seed (a grid's seeds 0..7 are their own indices): a block's seeds get their own worlds.
    resets = [pair_seed(seed, s, s) for s in seeds]
    perm = derangement(episodes, np.random.default_rng([seed, PROBE_STREAM]))
    # Every reader's history windows (maddpgx.rl.history; the observations themselves where none reads a past).
    windows = ObsWindows(learner.windows.lengths, env.obs_dims)

    greedy_quality = _Quality.empty(side, s_n)
    # The unchanged pass's states: [episode][step] -> (obs, per side agent m, truth, action).
    recorded: list[list[tuple[list[torch.Tensor], list[torch.Tensor], list[torch.Tensor], list[torch.Tensor]]]] = []
    rows = []
    for condition in CONDITIONS:
        outcomes = _Outcomes(params, env, seeds, thresholds)
        obs_np = env.reset(resets)
        for episode in range(episodes):
            if episode:
                obs_np = env.reset()
            reward = np.zeros((s_n, len(env.teams)))
            if condition == "unchanged":
                recorded.append([])
            for t in range(steps):
                current = [torch.from_numpy(o).unsqueeze(1) for o in obs_np]
                obs = windows.start(current) if t == 0 else windows.push(current)
                actions = torch.zeros(s_n, 1, len(env.teams), dtype=torch.long)
                for o in side.others:
                    actions[..., o.index] = o.greedy(obs).argmax(-1)
                m = [a.approximator.predict(obs) for a in side.agents]  # type: ignore[union-attr]
                truth = [_truths(a, actions) for a in side.agents]  # the side's own columns: unused
                other = recorded[perm[episode]][t][1] if condition == "shuffled" else m
                acted = _side_actions(side, obs, _replaced(side, m, condition, truth, other))
                for a, act in zip(side.agents, acted, strict=True):
                    actions[..., a.index] = act
                if condition == "unchanged":
                    recorded[-1].append((obs, m, truth, acted))
                    greedy_quality.add(side, obs, actions)
                stepped = env.step(actions[:, 0].numpy())
                obs_np = stepped[0]
                reward += stepped[1]
                outcomes.step(stepped)
            outcomes.end_episode(reward)
        rows += [{"seed": seed_value, "condition": condition} | values
                 for seed_value, values in zip(seeds, outcomes.rows(), strict=True)]  # fmt: skip
    use = pd.DataFrame(rows)
    # On the unchanged episodes' own states: the share of the side's actions each replacement changes.
    for c in REPLACEMENTS:
        changed = np.zeros(s_n)
        for episode, record in enumerate(recorded):
            for t, (obs, m, truth, acted) in enumerate(record):
                other = recorded[perm[episode]][t][1]
                alt = _side_actions(side, obs, _replaced(side, m, c, truth, other))
                changed += sum((x != y).double().squeeze(1).numpy() for x, y in zip(alt, acted, strict=True))
        share = changed / (episodes * steps * len(side.agents))
        use.loc[use.condition == c, "actions_changed"] = share
    use.loc[use.condition == "unchanged", "actions_changed"] = 0.0
    quality = greedy_quality.rows(side, env.agents, seeds, "greedy")
    explored = _explore_quality(learner, env, side, resets, episodes, steps)
    quality += explored.rows(side, env.agents, seeds, "explore")
    return pd.DataFrame(quality), use


def _replaced(
    side: _Side,
    m: Sequence[torch.Tensor],
    condition: str,
    truth: Sequence[Sequence[torch.Tensor]],
    other: Sequence[torch.Tensor],
) -> list[torch.Tensor]:
    return [
        _replace(mi, condition, enemy, tr, ot, a.approximator.act_dims)  # type: ignore[union-attr]
        for a, mi, enemy, tr, ot in zip(side.agents, m, side.enemy_rows, truth, other, strict=True)
    ]


def _explore_quality(learner: Learner, env, side: _Side, resets: list[int], episodes: int, steps: int) -> _Quality:
    """Prediction quality on episodes where every agent acts as in training (``learner.act``)."""
    quality = _Quality.empty(side, len(resets))
    obs_np = env.reset(resets)
    for episode in range(episodes):
        if episode:
            obs_np = env.reset()
        learner.start_episode()
        for _ in range(steps):
            acting = learner.act([torch.from_numpy(o) for o in obs_np])
            actions = torch.from_numpy(acting.actions.argmax(-1)).unsqueeze(1)  # [S, 1, N]
            read = learner.windows.windows if learner.windows.needed else [torch.from_numpy(o) for o in obs_np]
            quality.add(side, [o.unsqueeze(1) for o in read], actions)  # type: ignore[union-attr]
            obs_np = env.step(acting.env_actions)[0]
    return quality
