"""MPE simple_tag from mpe2 with the paper's reward shaping, and a batched interface.

* :func:`make_env` builds a PettingZoo ``ParallelEnv`` on :class:`TagScenario`, a subclass
  of mpe2's scenario that turns on the shaped branch mpe2 hard-codes off, in mpe2's form or
  the paper's eq. 15-16. The installed package is not touched.
* :class:`BatchedTagEnv` steps B worlds for the trainer: ``reset(seeds)`` and
  ``step(actions)`` on arrays. This backend loops over B mpe2 envs; a faster backend
  must drop in behind the same interface.

Seeds: world b is reset once with ``derive_seed(run_seed_b, "env")``; later resets
pass no seed and so continue that world's own numpy Generator, as mpe2 does.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle
from mpe2 import (
    simple_adversary_v3,
    simple_crypto_v3,
    simple_push_v3,
    simple_reference_v3,
    simple_speaker_listener_v4,
    simple_spread_v3,
    simple_v3,
    simple_world_comm_v3,
)
from mpe2._mpe_utils.simple_env import SimpleEnv
from mpe2._mpe_utils.simple_env import make_env as _wrap_aec
from mpe2.simple_tag.simple_tag import Scenario
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import aec_to_parallel
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from maddpgx.config import EnvParams
from maddpgx.rng import derive_seed

PREDATOR, PREY = "predator", "prey"
# The MADDPG paper's other games, as mpe2 builds them (PettingZoo's API): the competitive ones (issue #42) and
# the one-team ones (issue #61).
MPE2_GAMES = {"simple_adversary": simple_adversary_v3, "simple_push": simple_push_v3, "simple_crypto": simple_crypto_v3,
              "simple": simple_v3, "simple_spread": simple_spread_v3,
              "simple_speaker_listener": simple_speaker_listener_v4,
              "simple_reference": simple_reference_v3, "simple_world_comm": simple_world_comm_v3}  # fmt: skip


def _bound(x: float) -> float:
    # mpe2's boundary penalty for the prey, unchanged.
    if x < 0.9:
        return 0
    if x < 1.0:
        return (x - 0.9) * 10
    return min(np.exp(2 * x - 2), 10)


class TagScenario(Scenario):
    """mpe2's simple_tag scenario with its rewards chosen by params (``env:``).

    ``shaped``: the distance terms (mpe2 hard-codes its ``shape`` off); ``form``: ``mpe2``
    (mpe2's shaped branch) or ``paper`` (eq. 15-16 as written); ``boundary``: mpe2's prey
    boundary penalty. The terms are added in mpe2's own order (shaping first, then
    collisions, then the boundary penalty), so that with ``form="mpe2"`` the floats are
    mpe2's, and the vector backend can reproduce every form bit for bit.
    """

    def __init__(self, shaped: bool = True, form: str = "mpe2", boundary: bool = True) -> None:
        super().__init__()
        self.shaped, self.form, self.boundary = shaped, form, boundary

    def agent_reward(self, agent: Any, world: Any) -> float:
        rew = 0
        adversaries = self.adversaries(world)
        if self.shaped:  # prey: +0.1 * distance to each predator
            for adv in adversaries:
                rew += 0.1 * np.sqrt(np.sum(np.square(agent.state.p_pos - adv.state.p_pos)))
        if agent.collide:
            if self.form == "paper":  # eq. 15: c is a boolean, -10 once however many predators touch
                if any(self.is_collision(a, agent) for a in adversaries):
                    rew -= 10
            else:  # mpe2: -10 per touching predator
                for a in adversaries:
                    if self.is_collision(a, agent):
                        rew -= 10
        if self.boundary:
            for p in range(world.dim_p):
                rew -= _bound(abs(agent.state.p_pos[p]))
        return rew

    def adversary_reward(self, agent: Any, world: Any) -> float:
        rew = 0
        agents = self.good_agents(world)
        adversaries = self.adversaries(world)
        if self.shaped:
            if self.form == "paper":  # eq. 16: the predator's own distance to the nearest prey
                rew -= 0.1 * min(np.sqrt(np.sum(np.square(a.state.p_pos - agent.state.p_pos))) for a in agents)
            else:  # mpe2: the team term, -0.1 * sum over predators of the min distance to a prey
                for adv in adversaries:
                    rew -= 0.1 * min(np.sqrt(np.sum(np.square(a.state.p_pos - adv.state.p_pos))) for a in agents)
        # Both forms: +10 for every predator-prey contact, whoever makes it (the paper's c for predators).
        if agent.collide:
            for ag in agents:
                for adv in adversaries:
                    if self.is_collision(ag, adv):
                        rew += 10
        return rew


class TagRawEnv(SimpleEnv, EzPickle):
    """simple_tag as mpe2's ``raw_env`` builds it, with a choice of scenario."""

    def __init__(
        self,
        num_predators: int = 3,
        num_prey: int = 1,
        num_obstacles: int = 2,
        max_cycles: int = 25,
        shaped_reward: bool = True,
        reward: str = "mpe2",
        prey_boundary_penalty: bool = True,
        continuous_actions: bool = False,
        action_input: str = "mpe2",
        render_mode: str | None = None,
    ) -> None:
        EzPickle.__init__(
            self,
            num_predators,
            num_prey,
            num_obstacles,
            max_cycles,
            shaped_reward,
            reward,
            prey_boundary_penalty,
            continuous_actions,
            action_input,
            render_mode,
        )
        scenario = TagScenario(shaped_reward, reward, prey_boundary_penalty)
        world = scenario.make_world(num_prey, num_predators, num_obstacles)
        self.force_input = action_input == "force"
        SimpleEnv.__init__(
            self,
            scenario=scenario,
            world=world,
            render_mode=render_mode,
            max_cycles=max_cycles,
            # The force input reads a 5-vector, which only mpe2's continuous branch passes through.
            continuous_actions=continuous_actions or self.force_input,
        )
        if self.force_input:  # any real 5-vector: the original MPE neither bounds nor clips it
            for agent in self.action_spaces:
                self.action_spaces[agent] = spaces.Box(low=-np.inf, high=np.inf, shape=(5,), dtype=np.float32)
        self.metadata["name"] = "maddpgx_simple_tag"

    def _set_action(self, action: Any, agent: Any, action_space: Any, time: Any = None) -> None:
        if not self.force_input:
            return super()._set_action(action, agent, action_space, time)
        # The original MPE's _set_action for a discrete action space with vector input (its default):
        # u = (a[1] - a[2], a[3] - a[4]) * accel, unclipped; simple_tag's agents are silent.
        agent.action.u = np.zeros(self.world.dim_p)
        agent.action.c = np.zeros(self.world.dim_c)
        agent.action.u[0] += action[0][1] - action[0][2]
        agent.action.u[1] += action[0][3] - action[0][4]
        agent.action.u *= agent.accel


def make_env(render_mode: str | None = None, **env_params: Any) -> ParallelEnv:
    """A PettingZoo ParallelEnv from exactly the keys of params.yaml's ``env:`` section."""
    params = EnvParams.model_validate(env_params)
    if params.scenario != "simple_tag":  # mpe2's own game, with its default sizes (maddpgx.envs' twins)
        # action_input force: the original pathway, each agent's vector through mpe2's continuous mode
        return MPE2_GAMES[params.scenario].parallel_env(max_cycles=params.max_cycles, render_mode=render_mode,
                                                        continuous_actions=params.action_input == "force")
    kwargs = params.model_dump(exclude={"backend", "scenario"})
    if params.action_input == "force":  # mpe2's wrappers would clip the vector to Box(0, 1)
        aec = OrderEnforcingWrapper(TagRawEnv(render_mode=render_mode, **kwargs))
    else:
        aec = _wrap_aec(TagRawEnv)(render_mode=render_mode, **kwargs)
    return aec_to_parallel(aec)


def team_of(agent_name: str) -> str:
    return PREDATOR if agent_name.startswith("adversary") else PREY


def count_touches(world: Any, scenario: Any) -> int:
    """Predator-prey pairs in contact in the world's current state."""
    preys, predators = scenario.good_agents(world), scenario.adversaries(world)
    return sum(scenario.is_collision(a, b) for a in predators for b in preys)


class BatchedTagEnv:
    """B simple_tag worlds stepped together (the ``mpe2`` backend: a loop over B envs).

    ``reset`` returns observations per agent as float32 arrays ``[B, obs_dim]``;
    ``step`` takes actions ``[B, N]`` (discrete indices) or ``[B, N, 5]`` (continuous
    in [0, 1], or any vector with ``action_input: force``) in the fixed agent order, and
    returns observations, rewards ``[B, N]`` (float64) and touches ``[B]`` (int64,
    predator-prey contacts after the step).
    """

    def __init__(self, params: EnvParams, batch: int) -> None:
        self.params = params
        self.envs = [make_env(**params.model_dump()) for _ in range(batch)]
        first = self.envs[0]
        self.agents: list[str] = list(first.possible_agents)
        self.teams: list[str] = [team_of(a) for a in self.agents]
        self.obs_dims: list[int] = [first.observation_space(a).shape[0] for a in self.agents]
        space = first.action_space(self.agents[0])
        self.act_dim: int = int(space.shape[0]) if params.vector_actions else int(space.n)
        self.act_dims: list[int] = [self.act_dim] * len(self.agents)
        self.batch = batch

    def reset(self, seeds: Sequence[int] | None = None) -> list[np.ndarray]:
        """Reset every world; ``seeds`` (one per world) re-seeds, None continues each world's RNG."""
        if seeds is not None and len(seeds) != self.batch:
            raise ValueError(f"reset needs {self.batch} seeds, got {len(seeds)}")
        per_env = [env.reset(seed=None if seeds is None else int(seeds[b]))[0] for b, env in enumerate(self.envs)]
        return self._stack(per_env)

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
        rewards = np.zeros((self.batch, len(self.agents)), dtype=np.float64)
        touches = np.zeros(self.batch, dtype=np.int64)
        per_env = []
        for b, env in enumerate(self.envs):
            obs, rew, _, _, _ = env.step({a: actions[b, i] for i, a in enumerate(self.agents)})
            per_env.append(obs)
            rewards[b] = [rew[a] for a in self.agents]
            raw = env.unwrapped
            touches[b] = count_touches(raw.world, raw.scenario)
        return self._stack(per_env), rewards, touches

    def positions(self) -> tuple[np.ndarray, np.ndarray]:
        """Agents' ``[B, N, 2]`` and obstacles' ``[B, L, 2]`` positions (for drawing episodes)."""
        worlds = [env.unwrapped.world for env in self.envs]
        agents = np.array([[a.state.p_pos for a in w.agents] for w in worlds])
        obstacles = np.array([[lm.state.p_pos for lm in w.landmarks] for w in worlds]).reshape(self.batch, -1, 2)
        return agents, obstacles

    def sizes(self) -> tuple[np.ndarray, float]:
        world = self.envs[0].unwrapped.world
        return np.array([a.size for a in world.agents]), float(world.landmarks[0].size) if world.landmarks else 0.0

    def rng_states(self) -> list[dict[str, object]]:
        """Each world's numpy Generator state (what a checkpoint needs: worlds are reset per episode)."""
        return [env.unwrapped.np_random.bit_generator.state for env in self.envs]

    def set_rng_states(self, states: Sequence[dict[str, object]]) -> None:
        for env, state in zip(self.envs, states, strict=True):
            env.unwrapped.np_random.bit_generator.state = state

    def _stack(self, per_env: list[dict[str, np.ndarray]]) -> list[np.ndarray]:
        return [np.stack([o[a] for o in per_env]).astype(np.float32) for a in self.agents]


def env_seeds(run_seeds: Sequence[int]) -> list[int]:
    """The first-reset seed of each run's world (see the module docstring)."""
    return [derive_seed(s, "env") for s in run_seeds]
