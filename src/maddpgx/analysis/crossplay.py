"""Cross-play: every configuration's trained predators against every configuration's trained prey.

Training counts come from co-adapted pairs; here each final predator team meets prey it never
trained with. Every (predator config, predator seed) meets every (prey config, prey seed): all
seed pairs, not seed s against seed s, because a seed index means nothing across configurations
and 8 × 8 opponents per pairing say more than 8. The pairing with the same configuration and the
same seed is that run's greedy self-play.

A team is a configuration's policies with the params its grid trained them on (:class:`Team`), so
that one matrix can hold both grids (#20): every predator team of both against every prey of both.

All pairings play at once on the vector backend: world ``(p, i, q, j)`` holds predator config p's
seed i and prey config q's seed j. Each actor runs as the stacked network it was trained as, on a
batch that is every world it plays in. World ``(p, i, q, j)`` resets from a seed derived from
``(crossplay.seed, i, j)``, so every pairing of the same seed pair starts from the same states
(common random numbers) and no training episode's start is reused (another stream).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
import torch
from scipy import stats

from maddpgx.analysis.metrics import read_checked_csv
from maddpgx.config import Params
from maddpgx.envs import BatchedEnv, make_batched_env
from maddpgx.errors import LogError, ParamsError
from maddpgx.rl.learner import Learner
from maddpgx.rl.rollout import load_learner

# A stream of its own beside maddpgx.rng.STREAMS (1-7), kept here so that cross-play touches no
# module the train stage depends on.
CROSSPLAY_STREAM = 101


def pair_seed(seed: int, i: int, j: int) -> int:
    """The first-reset seed of every world where predator seed index i meets prey seed index j."""
    return int(np.random.SeedSequence([seed, CROSSPLAY_STREAM, i, j]).generate_state(1, dtype=np.uint32)[0])


def world_seeds(seed: int, n_configs: int, n_seeds: int) -> list[int]:
    """The first-reset seed of world (p, i, q, j), in that order: it depends on (i, j) only."""
    per_pair = [[pair_seed(seed, i, j) for j in range(n_seeds)] for i in range(n_seeds)]
    return [per_pair[i][j] for _p in range(n_configs) for i in range(n_seeds) for _q in range(n_configs)
            for j in range(n_seeds)]  # fmt: skip


class Team(NamedTuple):
    """One configuration's final policies (a trained learner's models or a policies file), with the
    params its grid trained them on: the networks a learner is built as come from those."""

    params: Params
    config: str
    models: dict


def teams_of(params: Params, models: Mapping[str, dict]) -> dict[str, Team]:
    """One grid's teams, labelled by configuration."""
    return {name: Team(params, name, model) for name, model in models.items()}


def _learners(teams: Mapping[str, Team], env: BatchedEnv) -> tuple[list[int], dict[str, Learner]]:
    """Every team's final policies; all must be of the same seeds (the worlds' layout)."""
    first = next(iter(teams.values()))
    seeds = list(first.models["seeds"])
    for label, team in teams.items():
        if list(team.models["seeds"]) != seeds:
            raise LogError(f"{label}: its models are of seeds {list(team.models['seeds'])}, the others' of {seeds}")
        if team.params.env != first.params.env:
            raise LogError(f"{label}: trained on other env params than the other teams; cross-play needs one game")
    learners = {label: load_learner(t.params, t.config, t.models, env) for label, t in teams.items()}
    return seeds, learners


@torch.no_grad()
def play(teams: Mapping[str, Team], episodes: int, seed: int) -> pd.DataFrame:
    """Greedy episodes of every pairing; one row per (predator team, seed, prey team, seed), the
    teams named by their labels in ``teams``. On another game (``env.scenario``) the sides are its
    adversaries and good team, and the measures that game's (maddpgx.analysis.measures) with each team's
    mean reward per episode."""
    names = list(teams)
    c = len(names)
    params = next(iter(teams.values())).params  # the game's: every team's env params are these (_learners)
    if params.env.one_team:
        raise ParamsError(f"cross-play pairs one side's teams with the other's; {params.env.scenario} has one team")
    env_params = params.env.model_copy(update={"backend": "vector"})  # bit-identical to mpe2, and batched
    s = len(next(iter(teams.values())).models["seeds"])
    env = make_batched_env(env_params, c * s * c * s)
    seeds, learners = _learners(teams, env)
    adversaries, good = params.env.sides
    tag = params.env.scenario == "simple_tag"
    prey_idx = [k for k, t in enumerate(env.teams) if t == good]
    pred_idx = [k for k, t in enumerate(env.teams) if t == adversaries]
    touches = np.zeros(env.batch)
    success = np.zeros((env.batch, 2))
    above_zero = np.zeros(env.batch)
    above_sum = np.zeros(env.batch)
    good_reward, adversary_reward = np.zeros(env.batch), np.zeros(env.batch)  # summed over episodes
    obs = env.reset(world_seeds(seed, c, s))
    for episode in range(episodes):
        if episode:
            obs = env.reset()
        episode_reward = np.zeros((env.batch, len(env.agents)))
        for _ in range(params.env.max_cycles):
            actions = _actions(obs, learners, names, s, pred_idx, prey_idx, env.act_dim, params.env.vector_actions)
            stepped = env.step(actions)
            obs, rewards = stepped[0], stepped[1]
            episode_reward += rewards
            if tag:
                touches += stepped[2]
        if not tag:
            success += np.stack(env.outcome(), axis=-1)  # type: ignore[union-attr]
        prey, predators = episode_reward[:, prey_idx].sum(1), episode_reward[:, pred_idx].sum(1)
        above_zero += prey > 0
        above_sum += prey > predators
        good_reward += prey
        adversary_reward += predators
    p, i, q, j = np.unravel_index(np.arange(env.batch), (c, s, c, s))
    pairing = {
        f"{adversaries}_config": np.asarray(names, dtype=object)[p],
        f"{adversaries}_seed": np.asarray(seeds)[i],
        f"{good}_config": np.asarray(names, dtype=object)[q],
        f"{good}_seed": np.asarray(seeds)[j],
        "episodes": episodes,
    }
    if tag:
        counts = {"touches": touches, "prey_above_zero": above_zero, "prey_above_predator_sum": above_sum}
    else:
        counts = {"good_above_zero": above_zero, "good_above_adversaries": above_sum,
                  "good_success": success[:, 0], "adversary_success": success[:, 1], "good_reward": good_reward,
                  "adversary_reward": adversary_reward}  # fmt: skip
    return pd.DataFrame({**pairing, **{name: n / episodes for name, n in counts.items()}})


def _actions(
    obs: Sequence[np.ndarray],
    learners: Mapping[str, Learner],
    names: list[str],
    s: int,
    pred_idx: list[int],
    prey_idx: list[int],
    act_dim: int,
    vectors: bool,
) -> np.ndarray:
    """Every agent's greedy action in every world, each team from its own configuration's networks."""
    c = len(names)
    shaped = [torch.from_numpy(o).view(c, s, c, s, -1) for o in obs]  # world (p, i, q, j)
    out = np.zeros((c, s, c, s, len(obs), act_dim), dtype=np.float32)
    for p, name in enumerate(names):
        # Predator config p: its stack is its seeds i, its batch every (q, j) it meets.
        view = [o[p].reshape(s, c * s, -1) for o in shaped]
        for k in pred_idx:  # an agent narrower than the widest fills its own columns (its one-hot's argmax)
            agent = learners[name].agents[k]
            out[p, :, :, :, k, : agent.act_dim] = agent.greedy(view).view(s, c, s, -1).numpy()
    for q, name in enumerate(names):
        # Prey config q: its stack is its seeds j, its batch every (p, i) it meets.
        view = [o[:, :, q].permute(2, 0, 1, 3).reshape(s, c * s, -1) for o in shaped]
        for k in prey_idx:
            agent = learners[name].agents[k]
            out[:, :, q, :, k, : agent.act_dim] = agent.greedy(view).view(s, c, s, -1).permute(1, 2, 0, 3).numpy()
    actions = out.reshape(c * s * c * s, len(obs), act_dim)
    return actions if vectors else actions.argmax(-1)


def ranking(results: pd.DataFrame, side: str, metric: str, resamples: int, rng_seed: int) -> pd.DataFrame:
    """Configurations of one side ranked by ``metric`` averaged over every opponent, with a
    percentile-bootstrap 95 % interval over that side's seeds (each seed's mean over opponents)."""
    own = f"{side}_config"
    per_seed = results.groupby([own, f"{side}_seed"])[metric].mean()
    rows = []
    for name, values in per_seed.groupby(level=0):
        x = values.to_numpy()
        low, high = bootstrap_interval((x,), np.mean, resamples, np.random.default_rng(rng_seed))
        rows.append({"config": name, "mean": float(x.mean()), "low": low, "high": high, "seeds": len(x)})
    table = pd.DataFrame(rows)
    # Predators are better with more touches, the prey with fewer.
    return table.sort_values("mean", ascending=(side == "prey")).reset_index(drop=True)


def matrix(results: pd.DataFrame, metric: str) -> pd.DataFrame:
    """Predator configs (rows) × prey configs (columns): ``metric`` averaged over all seed pairs."""
    table = results.pivot_table(index="predator_config", columns="prey_config", values=metric, aggfunc="mean")
    order = list(dict.fromkeys(results["predator_config"]))  # params.yaml's order, not alphabetical
    return table.reindex(index=order, columns=order)


RESULT_COLUMNS = ["predator_config", "predator_seed", "prey_config", "prey_seed", "episodes", "touches",
                  "prey_above_zero", "prey_above_predator_sum"]  # fmt: skip


def read_results(path: str | Path) -> pd.DataFrame:
    """A cross-play CSV (play's frame), checked: reports/grids_crossplay.csv for the grids stage."""
    return read_checked_csv(path, RESULT_COLUMNS, "cross-play file (run its stage first)")


def team_label(grid: str, config: str) -> str:
    """A team's label in a matrix over several grids: ``maddpg/normal``."""
    return f"{grid}/{config}"


def grid_of(label: str) -> str:
    return label.split("/", 1)[0]


def grid_blocks(results: pd.DataFrame, resamples: int, rng_seed: int) -> pd.DataFrame:
    """Each grid's predators against each grid's prey (teams labelled by :func:`team_label`).

    A predator team (configuration, seed) scores its mean over every prey team of the prey grid;
    the block's mean is over its predator teams, with a percentile-bootstrap 95 % interval over
    them. With two grids, ``vs_other`` is the block's mean minus the other grid's predators'
    against the same prey, with its interval (the two groups resampled independently): above zero
    when these predators touch that prey more."""
    frame = results.assign(predator_grid=results.predator_config.map(grid_of),
                           prey_grid=results.prey_config.map(grid_of))  # fmt: skip
    keys = ["predator_grid", "prey_grid", "predator_config", "predator_seed"]
    per_team = frame.groupby(keys)[["touches", "prey_above_zero"]].mean()  # sorted: blocks by .loc
    rng = np.random.default_rng(rng_seed)
    grids = list(dict.fromkeys(frame.predator_grid))
    rows = []
    for prey_grid in grids:
        for predator_grid in grids:
            block = per_team.loc[(predator_grid, prey_grid)]
            x = block["touches"].to_numpy()
            low, high = bootstrap_interval((x,), np.mean, resamples, rng)
            row = {"predator_grid": predator_grid, "prey_grid": prey_grid, "predator_teams": len(x),
                   "touches": float(x.mean()), "touches_low": low, "touches_high": high,
                   "prey_above_zero": float(block["prey_above_zero"].mean())}  # fmt: skip
            if len(grids) == 2:
                other = next(g for g in grids if g != predator_grid)
                y = per_team.loc[(other, prey_grid), "touches"].to_numpy()
                low, high = bootstrap_interval((x, y), _mean_difference, resamples, rng)
                row |= {"vs_other": float(x.mean() - y.mean()), "vs_other_low": low, "vs_other_high": high}
            rows.append(row)
    return pd.DataFrame(rows)


def _mean_difference(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.mean(a, axis=axis) - np.mean(b, axis=axis)  # vectorised: scipy passes axis


def bootstrap_interval(
    samples: tuple[np.ndarray, ...], statistic: Callable[..., Any], resamples: int, rng: np.random.Generator
) -> tuple[float, float]:
    """Percentile-bootstrap 95 % interval of ``statistic``; the point itself where no sample varies."""
    if all(np.ptp(x) == 0 for x in samples):
        point = float(statistic(*samples))
        return point, point
    ci = stats.bootstrap(samples, statistic, n_resamples=resamples, confidence_level=0.95, method="percentile",
                         rng=rng).confidence_interval  # fmt: skip
    return float(ci.low), float(ci.high)
