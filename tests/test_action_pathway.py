"""The original MPE's action pathway (issue #19): the env takes the agent's 5-vector as the force,
discrete actors may act by the soft Gumbel-softmax sample, continuous ones by tanh plus Gaussian or
Ornstein-Uhlenbeck noise. Every option is off by default (tests/test_vector_env.py keeps the
default input bit-identical to mpe2; scripts/certify_logs.py the committed grid's logs)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from maddpgx.config import ApproximatorParams, EnvParams, Params, parse_params
from maddpgx.envs import make_batched_env
from maddpgx.envs.mpe2_tag import env_seeds, make_env
from maddpgx.envs.tag import PREDATOR_ACCEL, PREY_ACCEL, VectorTagEnv
from maddpgx.errors import ParamsError
from maddpgx.rl.approximator import OpponentApproximator, SharedApproximators, tracked_agents
from maddpgx.rl.learner import EnvSpec, Learner
from maddpgx.rl.networks import init_generators
from maddpgx.rl.train import run

from .conftest import tiny_params, tiny_raw

FORCE = {"action_input": "force", "backend": "vector"}


def _params(env: dict, **train) -> Params:
    raw = tiny_raw(**train)
    raw["env"] = env
    return parse_params(raw)


def test_force_input_is_the_original_mpe_force_unclipped():
    """u = (a[1] - a[2], a[3] - a[4]) * accel from any real vector: negatives and values above 1 count."""
    env = VectorTagEnv(EnvParams(action_input="force"), 3)
    env.reset([0, 1, 2])
    a = np.random.default_rng(0).uniform(-2.0, 2.0, (3, 4, 5)).astype(np.float32)
    accel = np.array([PREDATOR_ACCEL] * 3 + [PREY_ACCEL])
    expected = np.stack([(a[..., 1] - a[..., 2]).astype(np.float64), (a[..., 3] - a[..., 4]).astype(np.float64)], -1)
    np.testing.assert_array_equal(env._action_force(a), expected * accel[None, :, None])
    # A one-hot: component 1 pushes +x here (the original MPE's sign), where mpe2's index 1 is -x.
    one_hot = np.zeros((3, 4, 5), dtype=np.float32)
    one_hot[..., 1] = 1.0
    assert (env._action_force(one_hot)[..., 0] == accel[None]).all()


def test_force_input_pettingzoo_env_takes_any_vector():
    env = make_env(action_input="force")
    env.reset(seed=0)
    space = env.action_space(env.agents[0])
    assert space.shape == (5,) and np.isneginf(space.low).all() and np.isposinf(space.high).all()
    raw = env.unwrapped
    action = np.array([0.0, -1.0, 0.5, 2.0, 0.0], dtype=np.float32)  # outside mpe2's Box(0, 1)
    env.step({a: action for a in env.agents})
    prey = raw.world.agents[-1]  # the force mpe2's world applied, from the vector as given
    u = np.array([-1.0 - 0.5, 2.0 - 0.0]) * prey.accel
    assert np.allclose(prey.action.u, u, rtol=0, atol=1e-6)


@pytest.mark.parametrize("continuous", [False, True])
def test_force_input_both_backends_bit_identical(continuous):
    params = EnvParams(action_input="force", continuous_actions=continuous)
    ref, vec = make_batched_env(params, 4), make_batched_env(params.model_copy(update={"backend": "vector"}), 4)
    rng = np.random.default_rng(3)
    for episode in range(3):
        seeds = [7, 8, 9, 10] if episode == 0 else None
        ref.reset(seeds), vec.reset(seeds)
        for _ in range(25):
            actions = rng.normal(0.3, 1.0, (4, 4, 5)).astype(np.float32)
            o_ref, r_ref, t_ref = ref.step(actions)
            o_vec, r_vec, t_vec = vec.step(actions)
            assert all(np.array_equal(a, b) for a, b in zip(o_ref, o_vec, strict=True))
            assert np.array_equal(r_ref, r_vec) and np.array_equal(t_ref, t_vec)


def _learner(env: dict, **train) -> tuple[Learner, list[torch.Tensor]]:
    params = _params(env, **train)
    batched = make_batched_env(params.env, 2)
    learner = Learner(params.config("pred"), params.train, EnvSpec.of(batched, params.env), [0, 1])
    return learner, [torch.from_numpy(o) for o in batched.reset(env_seeds([0, 1]))]


def test_gumbel_soft_sends_and_stores_the_soft_sample():
    learner, obs = _learner(FORCE, explore="gumbel_soft")
    batch_obs = [o.unsqueeze(1) for o in obs]
    with torch.no_grad():
        logits = torch.stack([a.actor(a.actor_input(batch_obs)).squeeze(1) for a in learner.agents], dim=1).numpy()
    gumbel = learner.explore_rng.gumbel_np(5)
    learner.explore_rng.counter = 0  # act replays the same draw
    acting = learner.act(obs)
    z = logits + gumbel
    soft = np.exp(z - z.max(-1, keepdims=True))
    soft /= soft.sum(-1, keepdims=True)
    np.testing.assert_allclose(acting.actions, soft, rtol=1e-6, atol=1e-7)
    assert acting.env_actions is acting.actions  # the env gets the vector itself
    assert np.allclose(acting.actions.sum(-1), 1.0) and (acting.actions < 1.0).all()  # soft, not one-hot
    # The actor loss differentiates the soft sample itself (no straight-through), the target draws one.
    action, _ = learner.agents[0].policy_action(batch_obs)
    assert action.requires_grad and (action < 1.0).all()
    target = learner.agents[0].target_action(batch_obs)
    assert torch.allclose(target.sum(-1), torch.ones(())) and (target < 1.0).all()


def test_discrete_one_hot_goes_as_a_vector_on_the_force_input():
    learner, obs = _learner(FORCE)
    acting = learner.act(obs)
    assert acting.env_actions.shape == (2, 4, 5) and set(np.unique(acting.env_actions)) == {0.0, 1.0}


def test_tanh_actions_on_the_force_input_are_unclipped():
    learner, obs = _learner({**FORCE, "continuous_actions": True}, noise_std=2.0)
    action = learner.act(obs).actions
    assert action.min() < -1.0 and action.max() > 1.0  # tanh in [-1, 1] plus noise, not clipped
    greedy = learner.agents[0].greedy([o.unsqueeze(1) for o in obs])
    assert (greedy.abs() < 1.0).all() and (greedy < 0).any()  # tanh: the negative half too


@pytest.mark.parametrize("action_input", ["mpe2", "force"])
def test_ou_noise_with_theta_one_is_the_gaussian_noise_and_restarts_each_episode(action_input):
    env = {"action_input": action_input, "backend": "vector", "continuous_actions": True}
    gauss, obs = _learner(env, noise="gaussian")
    ou, _ = _learner(env, noise="ou", ou_theta=1.0)
    for _ in range(3):  # x <- 0 * x + sigma * eps: the same draws, the same actions
        np.testing.assert_array_equal(gauss.act(obs).actions, ou.act(obs).actions)
    slow, _ = _learner(env, noise="ou", ou_theta=0.05, noise_std=1.0)
    first = slow.act(obs).actions
    assert np.abs(slow._ou_state).max() > 0
    for _ in range(20):
        slow.act(obs)
    wander = np.abs(slow._ou_state).mean()  # the process accumulates: its spread grows past sigma
    assert wander > 1.3
    slow.start_episode()
    assert not slow._ou_state.any()
    assert first.shape == (2, 4, 5)


@pytest.mark.parametrize("signed", [False, True])
def test_shared_continuous_approximators_step_as_separate_ones(signed):
    """The hand-written online step for continuous actions ((tanh + 1) / 2, or tanh on the force
    input) takes the steps autograd takes for each approximator alone."""
    rng = np.random.default_rng(4)
    obs_dims, s = [16, 16, 16, 14], 2

    def approximators() -> list[OpponentApproximator]:
        teams = ["predator"] * 3 + ["prey"]
        params = ApproximatorParams(update="online")
        return [
            OpponentApproximator(i, tracked_agents(i, teams, "enemies"), params, obs_dims, 5, 16, 0.01, True,
                                 init_generators([0, 1], i), signed=signed)
            for i in range(3)
        ]  # fmt: skip

    alone, members = approximators(), approximators()
    shared = SharedApproximators(members)
    low = -1.5 if signed else 0.0
    for _ in range(20):
        obs = [torch.from_numpy(rng.normal(size=(s, 1, d)).astype(np.float32)) for d in obs_dims]
        actions = [torch.from_numpy(rng.uniform(low, 1.0, (s, 1, 5)).astype(np.float32)) for _ in obs_dims]
        losses = shared.step(obs, actions)
        for a, loss in zip(alone, losses, strict=True):
            torch.testing.assert_close(a.update(obs, actions), loss, rtol=1e-6, atol=1e-7)
    for a, m in zip(alone, members, strict=True):
        torch.testing.assert_close(a.predict(obs), m.predict(obs), rtol=1e-5, atol=1e-6)
        if signed:
            assert (a.predict(obs) < 0).any()  # tanh reaches the negative half of the actions


@pytest.mark.parametrize(
    ("env", "train"),
    [
        (FORCE, {"explore": "gumbel_soft"}),
        ({**FORCE, "continuous_actions": True}, {"noise": "ou"}),
    ],
)
def test_force_input_trains_every_kind_of_agent(env, train):
    params = _params(env, **train)
    for name in ("pred", "pred_online_all", "prey_dropout_critic"):
        log = run(params, name)
        assert np.isfinite(log["reward"]).all() and len(log) == 8 * 2 * 4


@pytest.mark.parametrize(
    ("env", "train", "words"),
    [
        ({}, {"explore": "gumbel_soft"}, "needs env.action_input: force"),
        ({"action_input": "force", "continuous_actions": True}, {"explore": "gumbel_soft"}, "discrete actors"),
        ({}, {"noise": "ou"}, "needs env.continuous_actions: true"),
        ({"action_input": "vector"}, {}, "env.action_input"),
        ({}, {"ou_theta": 0.0}, "train.ou_theta"),
    ],
)
def test_inconsistent_pathway_is_a_one_line_error(env, train, words):
    with pytest.raises(ParamsError, match=words.replace(".", r"\.")) as err:
        _params(env, **train)
    assert "\n" not in str(err.value)


def test_defaults_are_todays_pathway():
    params = tiny_params()
    assert params.env.action_input == "mpe2" and params.train.noise == "gaussian" and not params.env.vector_actions
