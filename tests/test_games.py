"""The competitive games' vector twins (issue #42): bit-identical to mpe2, and mpe2's envs pass
PettingZoo's API tests."""

from __future__ import annotations

import numpy as np
import pytest
from mpe2 import simple_adversary_v3, simple_crypto_v3, simple_push_v3
from pettingzoo.test import api_test, parallel_api_test

from maddpgx.games import GAMES, VectorAdversary, VectorCrypto, VectorPush

MPE2 = {"simple_adversary": simple_adversary_v3, "simple_push": simple_push_v3, "simple_crypto": simple_crypto_v3}
STEPS = 25


def _mpe2_worlds(name: str, seeds: list[int]):
    envs = [MPE2[name].parallel_env(max_cycles=STEPS) for _ in seeds]
    first = [env.reset(seed=s)[0] for env, s in zip(envs, seeds, strict=True)]
    return envs, first


def _stack(obs: list[dict[str, np.ndarray]], agents: list[str]) -> list[np.ndarray]:
    return [np.stack([o[a] for o in obs]) for a in agents]


@pytest.mark.parametrize("name", list(GAMES))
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
    good, adv = adversary.success()
    assert good.tolist() == [True] and adv.tolist() == [False]
    push = VectorPush(1)
    push.reset([0])
    push.pos[0] = [push.goal_position()[0] + 0.01, push.goal_position()[0] + 0.5]
    reached, pushed = push.outcome()
    assert reached.tolist() == [False] and pushed.tolist() == [True]
    crypto = VectorCrypto(2)
    crypto.reset([0, 1])
    goal = crypto.goal.copy()
    crypto.step(np.stack([1 - goal, goal, np.zeros(2, dtype=int)], axis=1))  # Eve wrong, Bob right
    bob, eve = crypto.reconstructed()
    assert bob.tolist() == [True, True] and eve.tolist() == [False, False]


@pytest.mark.parametrize("name", list(GAMES))
def test_mpe2s_env_for_each_game_passes_pettingzoos_api_tests(name):
    api_test(MPE2[name].env(max_cycles=STEPS), num_cycles=10)
    parallel_api_test(MPE2[name].parallel_env(max_cycles=STEPS), num_cycles=10)


def test_reset_needs_a_seed_per_world():
    with pytest.raises(ValueError, match="needs 2 seeds"):
        VectorCrypto(2).reset([1])
