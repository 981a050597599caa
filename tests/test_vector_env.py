"""The vector backend is bit-identical to mpe2: np.array_equal, never allclose."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from maddpgx.config import EnvParams
from maddpgx.envs.mpe2_tag import BatchedTagEnv
from maddpgx.envs.tag import VectorTagEnv
from maddpgx.rl.train import run

from .conftest import tiny_params


def _toward(delta: np.ndarray) -> np.ndarray:
    """Discrete action moving along the larger component of ``delta`` [..., 2]."""
    horizontal = np.abs(delta[..., 0]) > np.abs(delta[..., 1])
    return np.where(horizontal, np.where(delta[..., 0] > 0, 2, 1), np.where(delta[..., 1] > 0, 4, 3))


def _chase_and_flee(pos: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Predators chase the prey, the prey flees the nearest predator (out of bounds, often); 20 % random."""
    prey = pos[:, 3]
    actions = np.zeros(pos.shape[:2], dtype=np.int64)
    actions[:, :3] = _toward(prey[:, None] - pos[:, :3])
    nearest = pos[np.arange(len(pos)), np.argmin(np.linalg.norm(pos[:, :3] - prey[:, None], axis=-1), axis=1)]
    actions[:, 3] = _toward(prey - nearest)
    noise = rng.random(actions.shape) < 0.2
    return np.where(noise, rng.integers(0, 5, actions.shape), actions)


def _compare(params: EnvParams, episodes: int, batch: int, policy: str) -> dict[str, bool]:
    ref, vec = BatchedTagEnv(params, batch), VectorTagEnv(params, batch)
    rng = np.random.default_rng(123)
    seen = {"touch": False, "speed_clip": False, "bound_low": False, "bound_mid": False, "bound_far": False}
    seeds = list(range(100, 100 + batch))
    for episode in range(episodes):
        o_ref = ref.reset(seeds if episode == 0 else None)
        o_vec = vec.reset(seeds if episode == 0 else None)
        for a, b in zip(o_ref, o_vec, strict=True):
            assert np.array_equal(a, b)
        for _ in range(params.max_cycles):
            if params.continuous_actions:
                actions = rng.uniform(-0.2, 1.2, (batch, 4, 5)).astype(np.float32)  # out of range: clipped
            elif policy == "random":
                actions = rng.integers(0, 5, (batch, 4))
            else:
                actions = _chase_and_flee(vec.pos, rng)
            o_ref, r_ref, t_ref = ref.step(actions)
            o_vec, r_vec, t_vec = vec.step(actions)
            for a, b in zip(o_ref, o_vec, strict=True):
                assert a.dtype == b.dtype == np.float32 and np.array_equal(a, b)
            assert np.array_equal(r_ref, r_vec) and np.array_equal(t_ref, t_vec)
            pos_ref, _ = ref.positions()
            assert np.array_equal(pos_ref, vec.pos)
            vel_ref = np.array([[ag.state.p_vel for ag in e.unwrapped.world.agents] for e in ref.envs])
            assert np.array_equal(vel_ref, vec.vel)
            speed = np.linalg.norm(vec.vel, axis=-1)
            seen["speed_clip"] |= bool(np.any(np.isclose(speed, vec.max_speed[None], rtol=0, atol=1e-12)))
            seen["touch"] |= bool(t_vec.any())
            x = np.abs(vec.pos[:, 3])
            seen["bound_low"] |= bool((x < 0.9).any())
            seen["bound_mid"] |= bool(((x >= 0.9) & (x < 1.0)).any())
            seen["bound_far"] |= bool((x >= 1.0).any())
    return seen


@pytest.mark.parametrize("policy", ["random", "chase_and_flee"])
def test_bit_identical_to_mpe2(policy):
    # 3,000 world steps each; every case `seen` names shows up within the first 5 episodes of both policies
    seen = _compare(EnvParams(), episodes=15, batch=8, policy=policy)
    assert all(seen.values()), seen


def test_bit_identical_unshaped_continuous_and_paper_rewards():
    variants = (
        EnvParams(shaped_reward=False),
        EnvParams(continuous_actions=True),
        EnvParams(reward="paper"),
        EnvParams(reward="paper", prey_boundary_penalty=False),
        EnvParams(shaped_reward=False, reward="paper", prey_boundary_penalty=False),
    )
    for params in variants:
        _compare(params, episodes=8, batch=8, policy="chase_and_flee")


def test_same_interface():
    for name in ("reset", "step", "rng_states", "set_rng_states", "positions", "sizes"):
        assert inspect.signature(getattr(VectorTagEnv, name)) == inspect.signature(getattr(BatchedTagEnv, name))
    a, b = BatchedTagEnv(EnvParams(), 2), VectorTagEnv(EnvParams(), 2)
    assert (a.agents, a.teams, a.obs_dims, a.act_dim, a.batch) == (b.agents, b.teams, b.obs_dims, b.act_dim, b.batch)


def test_both_backends_write_identical_logs():
    ours = {}
    for backend in ("mpe2", "vector"):
        params = tiny_params()
        params = params.model_copy(update={"env": params.env.model_copy(update={"backend": backend})})
        ours[backend] = run(params, "pred_online_all")
    assert ours["mpe2"].equals(ours["vector"])


def test_out_of_range_discrete_action_is_refused():
    env = VectorTagEnv(EnvParams(), 2)
    env.reset([0, 1])
    with pytest.raises(ValueError, match=r"0\.\.4"):
        env.step(np.array([[0, 1, 2, 5], [0, 0, 0, 0]]))
    with pytest.raises(ValueError, match=r"0\.\.4"):
        env.step(np.array([[0, 1, 2, -1], [0, 0, 0, 0]]))
