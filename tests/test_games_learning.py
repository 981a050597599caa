"""The games' learning checks (slow: minutes; `make test-slow`), beside tests/test_learning.py's on
simple_tag. On each of the MADDPG paper's other competitive games, a MADDPG good team trained against
random adversaries succeeds at the game's own outcome (docs/games.md: reaching the goal, Bob's
reconstruction) clearly more often than a random good team does against the same; and on keep-away a
DDPG good agent (the decentralised baseline, issue #42) learns the same way. The figures are those of
exploring play over the last episodes, printed with -s."""

from __future__ import annotations

import pytest
import torch

from maddpgx.config import parse_params
from maddpgx.rl.train import run
from maddpgx.summary import episode_table

SCHEDULE = {"seeds": [0, 1, 2, 3], "batch_size": 256, "update_every": 25, "warmup_steps": 2500}
EPISODES, LAST = 2000, 500
CHECKS = [  # (game, good team's algo)
    ("simple_adversary", "maddpg"),
    ("simple_push", "maddpg"),
    ("simple_push", "ddpg"),
    ("simple_crypto", "maddpg"),
]


def _success(game: str, good: str) -> dict[str, float]:
    torch.set_num_threads(1)
    params = parse_params({
        "env": {"scenario": game, "backend": "vector"}, "train": {**SCHEDULE, "episodes": EPISODES},
        "configs": {"run": {"adversary": {"algo": "random"}, "good": {"algo": good}}},
    })  # fmt: skip
    episodes = episode_table(run(params, "run"))
    last = episodes[episodes.episode >= EPISODES - LAST]
    return {"good_success": float(last.good_success.mean()), "per_seed": last.groupby("seed").good_success.mean()}


@pytest.fixture(scope="module")
def random_success() -> dict[str, float]:
    out = {game: _success(game, "random") for game in {g for g, _ in CHECKS}}
    print(f"\nrandom good teams (last {LAST} of {EPISODES} episodes): " + ", ".join(
        f"{g} {r['good_success']:.3f}" for g, r in out.items()))  # fmt: skip
    return {g: r["good_success"] for g, r in out.items()}


@pytest.mark.slow
@pytest.mark.parametrize(("game", "good"), CHECKS, ids=[f"{g}-{a}" for g, a in CHECKS])
def test_a_trained_good_team_beats_a_random_one_at_its_games_outcome(game, good, random_success):
    trained = _success(game, good)
    per_seed = trained["per_seed"].round(3).tolist()
    print(f"\n{game}, {good} good team against random adversaries: success {trained['good_success']:.3f} "
          f"(per seed {per_seed}); random good team {random_success[game]:.3f}")  # fmt: skip
    assert trained["good_success"] >= 2 * random_success[game] and (trained["per_seed"] > random_success[game]).all()


TEAM_CHECKS = [("simple", "maddpg"), ("simple_spread", "maddpg"), ("simple_speaker_listener", "maddpg"),
               ("simple_reference", "maddpg")]


def _team_distance(game: str, algo: str) -> dict[str, object]:
    """A one-team game's own distance (docs/games.md) over the last episodes: the listener's to its goal, the
    landmarks' to their nearest agents (summed), simple's agent's to its landmark; lower is better."""
    torch.set_num_threads(1)
    params = parse_params({
        "env": {"scenario": game, "backend": "vector"}, "train": {**SCHEDULE, "episodes": EPISODES},
        "configs": {"run": {"good": {"algo": algo}}},
    })  # fmt: skip
    episodes = episode_table(run(params, "run"))
    last = episodes[episodes.episode >= EPISODES - LAST]
    per_seed = last.groupby("seed").good_distance.mean().astype(float)
    return {"distance": float(per_seed.mean()), "per_seed": per_seed, "success": float(last.good_success.mean())}


@pytest.mark.slow
@pytest.mark.parametrize(("game", "algo"), TEAM_CHECKS, ids=[f"{g}-{a}" for g, a in TEAM_CHECKS])
def test_a_trained_team_beats_random_play_at_its_games_distance(game, algo):
    """Issue #61's learning check per new game: every seed of a trained team ends nearer its goal than random
    play does on average, and the team's mean distance is at most 0.7 of random play's."""
    random, trained = _team_distance(game, "random"), _team_distance(game, algo)
    print(f"\n{game}, {algo} team: end distance {trained['distance']:.3f} (per seed "
          f"{trained['per_seed'].round(3).tolist()}), success {trained['success']:.3f}; random play "
          f"{random['distance']:.3f}, success {random['success']:.3f} (last {LAST} of {EPISODES})")  # fmt: skip
    assert trained["distance"] <= 0.7 * random["distance"]
    assert (trained["per_seed"] < random["distance"]).all()
