"""The competitive games' vector twins (issue #42): bit-identical to mpe2, and mpe2's envs pass
PettingZoo's API tests."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from mpe2 import simple_adversary_v3, simple_crypto_v3, simple_push_v3
from pettingzoo.test import api_test, parallel_api_test

from maddpgx.analysis.measures import team_counts
from maddpgx.analysis.metrics import counts_per_seed
from maddpgx.envs import GAMES, VectorAdversary, VectorCrypto, VectorPush, physics, push
from maddpgx.rl.train import run
from maddpgx.summary import episode_table

from .conftest import tiny_params

MPE2 = {"simple_adversary": simple_adversary_v3, "simple_push": simple_push_v3, "simple_crypto": simple_crypto_v3}
STEPS = 25


def _mpe2_worlds(name: str, seeds: list[int]):
    envs = [MPE2[name].parallel_env(max_cycles=STEPS) for _ in seeds]
    first = [env.reset(seed=s)[0] for env, s in zip(envs, seeds, strict=True)]
    return envs, first


def _stack(obs: list[dict[str, np.ndarray]], agents: list[str]) -> list[np.ndarray]:
    return [np.stack([o[a] for o in obs]) for a in agents]


@pytest.mark.parametrize("name", list(MPE2))
def test_the_twin_is_bit_identical_to_mpe2_over_episodes_of_random_actions(name):
    seeds = [3, 17, 2024]
    envs, first = _mpe2_worlds(name, seeds)
    twin = GAMES[name](len(seeds))
    assert twin.agents == envs[0].possible_agents
    assert [envs[0].observation_space(a).shape[0] for a in twin.agents] == twin.obs_dims
    assert all(envs[0].action_space(a).n == twin.act_dim for a in twin.agents)
    teams = ["adversary" if a.adversary else "good" for a in envs[0].unwrapped.world.agents]
    assert twin.teams == teams
    rng = np.random.default_rng(0)
    for episode in range(3):
        ours = twin.reset(seeds) if episode == 0 else twin.reset()
        theirs = _stack(first if episode == 0 else [env.reset()[0] for env in envs], twin.agents)
        for o, t in zip(ours, theirs, strict=True):
            assert o.dtype == np.float32 and np.array_equal(o, t), (episode, "reset")
        for step in range(STEPS):
            actions = rng.integers(twin.act_dim, size=(len(seeds), len(twin.agents)))
            ours, rewards = twin.step(actions)
            moves = [dict(zip(twin.agents, a.tolist(), strict=True)) for a in actions]
            results = [env.step(m) for env, m in zip(envs, moves, strict=True)]
            theirs = _stack([r[0] for r in results], twin.agents)
            for o, t in zip(ours, theirs, strict=True):
                assert np.array_equal(o, t), (episode, step)
            want = np.array([[r[1][a] for a in twin.agents] for r in results])
            assert rewards.dtype == np.float64 and np.array_equal(rewards, want), (episode, step)


def _chasing(twin) -> np.ndarray:
    """Purposeful actions, the kind trained policies take: good agents step toward the goal, the adversary
    toward the (first) good agent, so they meet and, in keep-away, collide; in covert communication
    Alice says the goal, Bob and Eve repeat her."""
    if isinstance(twin, VectorCrypto):
        alice = twin.goal
        heard = twin.said[:, 2].argmax(-1)
        return np.stack([heard, heard, alice], axis=1)
    goal = twin.goal_position()[:, None]  # [B, 1, 2]
    target = np.repeat(goal, len(twin.agents), axis=1)
    target[:, 0] = twin.pos[:, 1]  # the adversary chases the first good agent
    gap = target - twin.pos
    horizontal = np.abs(gap[..., 0]) >= np.abs(gap[..., 1])
    return np.where(horizontal, np.where(gap[..., 0] < 0, 1, 2), np.where(gap[..., 1] < 0, 3, 4))


@pytest.mark.parametrize("name", list(MPE2))
def test_the_twin_is_bit_identical_to_mpe2_under_purposeful_play(name):
    """States random actions rarely reach: agents on their goals, the two keep-away agents in contact."""
    seeds = [8, 9, 10, 11]
    envs, _ = _mpe2_worlds(name, seeds)
    twin = GAMES[name](len(seeds))
    twin.reset(seeds)
    closest = np.inf
    for step in range(STEPS):
        actions = _chasing(twin)
        ours, rewards = twin.step(actions)
        results = [
            env.step(dict(zip(twin.agents, a.tolist(), strict=True))) for env, a in zip(envs, actions, strict=True)
        ]
        for o, t in zip(ours, _stack([r[0] for r in results], twin.agents), strict=True):
            assert np.array_equal(o, t), step
        assert np.array_equal(rewards, np.array([[r[1][a] for a in twin.agents] for r in results])), step
        if isinstance(twin, VectorPush):
            closest = min(closest, float(physics.distance(twin.pos[:, 0], twin.pos[:, 1]).min()))
    if isinstance(twin, VectorPush):
        assert closest < 2 * push.AGENT_SIZE  # the contact force acted


def test_push_collides_the_two_agents_as_mpe2_does():
    """Start the agents overlapping and push them together: the contact force holds them apart, as mpe2's."""
    env = simple_push_v3.parallel_env(max_cycles=STEPS)
    env.reset(seed=5)
    twin = VectorPush(1)
    twin.reset([5])
    world = env.unwrapped.world
    for agent, p in zip(world.agents, ([0.0, 0.0], [0.05, 0.0]), strict=True):
        agent.state.p_pos = np.array(p)
    twin.pos[0] = [[0.0, 0.0], [0.05, 0.0]]
    for _ in range(5):
        env.step({"adversary_0": 2, "agent_0": 1})  # toward each other
        twin.step(np.array([[2, 1]]))
    assert np.array_equal(twin.pos[0], np.stack([a.state.p_pos for a in world.agents]))
    # Without the contact force they would have closed 5 steps' worth of a 5.0 push each; overlapping
    # by half, the softplus force (100 x 0.05) holds them apart against it.
    assert twin.pos[0, 1, 0] - twin.pos[0, 0, 0] >= 0.05 - 1e-12


def test_each_games_outcome_measures():
    adversary = VectorAdversary(1)
    adversary.reset([0])
    adversary.pos[0, 1] = adversary.goal_position()[0]  # a good agent on the goal, the adversary far
    adversary.pos[0, 0] = adversary.goal_position()[0] + 1.0
    good, adv = adversary.outcome()
    assert good.tolist() == [True] and adv.tolist() == [False]
    keep_away = VectorPush(1)
    keep_away.reset([0])
    keep_away.pos[0] = [keep_away.goal_position()[0] + 0.01, keep_away.goal_position()[0] + 0.5]
    reached, pushed = keep_away.outcome()
    assert reached.tolist() == [False] and pushed.tolist() == [True]
    crypto = VectorCrypto(2)
    crypto.reset([0, 1])
    goal = crypto.goal.copy()
    crypto.step(np.stack([1 - goal, goal, np.zeros(2, dtype=int)], axis=1))  # Eve wrong, Bob right
    bob, eve = crypto.outcome()
    assert bob.tolist() == [True, True] and eve.tolist() == [False, False]


@pytest.mark.parametrize("name", list(MPE2))
def test_mpe2s_env_for_each_game_passes_pettingzoos_api_tests(name):
    api_test(MPE2[name].env(max_cycles=STEPS), num_cycles=10)
    parallel_api_test(MPE2[name].parallel_env(max_cycles=STEPS), num_cycles=10)


def test_reset_needs_a_seed_per_world():
    with pytest.raises(ValueError, match="needs 2 seeds"):
        VectorCrypto(2).reset([1])


def test_the_two_counts_on_simple_tag_are_the_papers():
    log = run(tiny_params(episodes=6), "normal")
    ours = team_counts(log, "simple_tag")
    paper = counts_per_seed(episode_table(log))
    assert ours.to_numpy().tolist() == paper.to_numpy().tolist()


def test_the_two_counts_per_game_and_bad_logs():
    log = pd.DataFrame({
        "seed": [0] * 6, "episode": [0, 0, 0, 1, 1, 1], "agent": ["adversary_0", "agent_0", "agent_1"] * 2,
        "team": ["adversary", "good", "good"] * 2, "reward": [-3.0, 1.0, 1.0, -1.0, -0.4, -0.4],
    })  # fmt: skip
    counts = team_counts(log, "simple_adversary")
    # episode 0: good 2 > 0 and > -3; episode 1: good -0.8 < 0 but > -1
    assert counts.loc[0].tolist() == [1, 2]
    with pytest.raises(ValueError, match="unknown game 'simple_tig'"):
        team_counts(log, "simple_tig")
    with pytest.raises(ValueError, match="not prey and predator"):
        team_counts(log, "simple_tag")
