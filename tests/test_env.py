"""The shaped simple_tag env, its PettingZoo API, and the batched interface."""

from __future__ import annotations

import numpy as np
import pytest
from mpe2 import simple_tag_v3
from pettingzoo.test import parallel_api_test

from maddpgx.config import EnvParams
from maddpgx.envs.mpe2_tag import BatchedTagEnv, make_env


def _random_actions(env, rng):
    return {a: int(rng.integers(5)) for a in env.agents}


def _expected(world, form: str = "mpe2", boundary: bool = True) -> dict[str, float]:
    """The shaped rewards recomputed from world positions: mpe2's shape=True branch, or the
    paper's eq. 15 (prey: c * (-10) + 0.1 * sum of distances, c a boolean) and eq. 16
    (predator: 10 * all contacts - 0.1 * its own distance to the nearest prey)."""
    preds = [a for a in world.agents if a.adversary]
    preys = [a for a in world.agents if not a.adversary]

    def dist(a, b) -> float:
        return float(np.linalg.norm(a.state.p_pos - b.state.p_pos))

    def touching(a, b) -> bool:
        return dist(a, b) < a.size + b.size

    def bound(x: float) -> float:
        return 0.0 if x < 0.9 else (x - 0.9) * 10 if x < 1.0 else min(np.exp(2 * x - 2), 10)

    hits = sum(touching(p, q) for p in preds for q in preys)
    team = -0.1 * sum(min(dist(q, p) for q in preys) for p in preds) + 10 * hits
    if form == "paper":
        out = {p.name: 10 * hits - 0.1 * min(dist(q, p) for q in preys) for p in preds}
    else:
        out = {p.name: team for p in preds}
    for q in preys:
        caught = sum(touching(p, q) for p in preds)
        r = 0.1 * sum(dist(q, p) for p in preds) - 10 * (min(caught, 1) if form == "paper" else caught)
        if boundary:
            r -= sum(bound(abs(x)) for x in q.state.p_pos)
        out[q.name] = r
    return out


def test_parallel_api():
    parallel_api_test(make_env(**EnvParams().model_dump()), num_cycles=200)


def test_make_env_rejects_unknown_keys():
    with pytest.raises(ValueError, match="num_preys"):
        make_env(num_preys=2)


@pytest.mark.parametrize(("form", "boundary"), [("mpe2", True), ("paper", True), ("paper", False)])
def test_shaped_rewards_match_independent_computation(form, boundary):
    env = make_env(**EnvParams(reward=form, prey_boundary_penalty=boundary).model_dump())
    rng = np.random.default_rng(0)
    seen_touch = seen_bound = False
    for episode in range(30):
        env.reset(seed=episode)
        world = env.unwrapped.world
        for _ in range(25):
            _, rewards, _, _, _ = env.step(_random_actions(env, rng))
            expected = _expected(world, form, boundary)
            for name, r in rewards.items():
                assert r == pytest.approx(expected[name], abs=1e-12), name
            seen_touch |= rewards["adversary_0"] > 5
            prey = world.agents[-1]
            seen_bound |= bool(np.any(np.abs(prey.state.p_pos) > 0.9))
    assert seen_touch and seen_bound, "the episodes never exercised collisions or the boundary"


def test_unshaped_rewards_equal_mpe2():
    ours = make_env(**EnvParams(shaped_reward=False).model_dump())
    theirs = simple_tag_v3.parallel_env()
    rng = np.random.default_rng(1)
    for episode in range(10):
        o1, _ = ours.reset(seed=episode)
        o2, _ = theirs.reset(seed=episode)
        for _ in range(25):
            actions = _random_actions(ours, rng)
            o1, r1, *_ = ours.step(actions)
            o2, r2, *_ = theirs.step(actions)
            assert r1 == r2
            for a in o1:
                np.testing.assert_array_equal(o1[a], o2[a])


def test_batched_env_matches_single_envs():
    params = EnvParams()
    batched = BatchedTagEnv(params, 3)
    singles = [make_env(**params.model_dump()) for _ in range(3)]
    seeds = [11, 12, 13]
    obs = batched.reset(seeds)
    for b, env in enumerate(singles):
        o, _ = env.reset(seed=seeds[b])
        for i, a in enumerate(batched.agents):
            np.testing.assert_array_equal(obs[i][b], o[a])
    rng = np.random.default_rng(2)
    for _ in range(2):  # two episodes: the second reset continues each world's RNG
        for _ in range(25):
            actions = rng.integers(0, 5, size=(3, 4))
            obs, rewards, touches = batched.step(actions)
            assert obs[0].dtype == np.float32 and rewards.shape == (3, 4) and touches.shape == (3,)
            for b, env in enumerate(singles):
                o, r, *_ = env.step({a: actions[b, i] for i, a in enumerate(batched.agents)})
                np.testing.assert_array_equal(rewards[b], [r[a] for a in batched.agents])
                world = env.unwrapped.world
                preds, prey = world.agents[:3], world.agents[3]
                hits = sum(np.linalg.norm(p.state.p_pos - prey.state.p_pos) < p.size + prey.size for p in preds)
                assert touches[b] == hits
        obs = batched.reset()
        for b, env in enumerate(singles):
            o, _ = env.reset()
            np.testing.assert_array_equal(obs[-1][b], o["agent_0"])


@pytest.mark.parametrize("form", ["mpe2", "paper"])
def test_two_predators_on_the_prey(form):
    """The forms differ where eq. 15-16 says: c is a boolean for the prey, distances are per predator."""
    env = make_env(**EnvParams(reward=form).model_dump())
    env.reset(seed=0)
    world, scenario = env.unwrapped.world, env.unwrapped.scenario
    preds, prey = world.agents[:3], world.agents[3]
    prey.state.p_pos = np.array([0.2, 0.1])
    preds[0].state.p_pos = np.array([0.25, 0.1])  # touching (0.05 < 0.075 + 0.05)
    preds[1].state.p_pos = np.array([0.2, 0.2])  # touching
    preds[2].state.p_pos = np.array([-0.6, 0.1])  # 0.8 away
    expected = _expected(world, form)
    for agent in world.agents:
        assert scenario.reward(agent, world) == pytest.approx(expected[agent.name], abs=1e-12)
    prey_reward, far_predator = scenario.reward(prey, world), scenario.reward(preds[2], world)
    distances = 0.1 * (0.05 + 0.1 + 0.8)
    if form == "paper":
        assert prey_reward == pytest.approx(distances - 10)  # caught once, by two
        assert far_predator == pytest.approx(20 - 0.1 * 0.8)  # both contacts, its own distance
    else:
        assert prey_reward == pytest.approx(distances - 20)
        assert far_predator == pytest.approx(20 - distances)
