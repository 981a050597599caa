"""simple_tag for B worlds as numpy arrays, bit-identical to mpe2 1.1.1 (``env.backend: vector``).

Not merely close: positions, velocities, float32 observations, rewards, touches and
resets equal mpe2's to the last bit. What that takes, in mpe2's order:

* reset: one numpy Generator per world, seeded as gymnasium seeds mpe2's; agents'
  positions ``uniform(-1, 1)`` then obstacles' ``uniform(-0.9, 0.9)``, in world order;
* step: action force ``u * accel`` (+ 0.0, mpe2's zero noise; ``action_input: force`` takes u
  from the unclipped 5-vector as the original MPE does), then a softplus contact
  force for *every* entity pair a < b, overlapping or not, summed into each body in
  mpe2's pair-loop order (another order changes the last bits); then integration:
  position with the *old* velocity, ``v *= 0.75``, ``v += f * dt``, rescale to max speed;
* rewards term by term in mpe2's order (each ``+ 10`` a separate addition);
* physics in float64, observations cast to float32 at the end.

``np.where`` evaluates both branches, so no branch may produce a NaN or an overflow: divisors
are replaced by 1 where their branch is not taken and the boundary penalty's exponent is capped.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from gymnasium.utils import seeding

from maddpgx.config import EnvParams
from maddpgx.envs import physics
from maddpgx.envs.mpe2_tag import PREDATOR, PREY

# mpe2 1.1.1's simple_tag and World constants.
PREDATOR_SIZE, PREY_SIZE, OBSTACLE_SIZE = 0.075, 0.05, 0.2
PREDATOR_ACCEL, PREY_ACCEL = 3.0, 4.0
PREDATOR_MAX_SPEED, PREY_MAX_SPEED = 1.0, 1.3
# Discrete action index -> u: no-op, -x, +x, -y, +y.
_DISCRETE_MOVES = np.array([[0.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])


class VectorTagEnv:
    """The batched interface of :class:`maddpgx.envs.mpe2_tag.BatchedTagEnv`, computed on arrays."""

    def __init__(self, params: EnvParams, batch: int) -> None:
        self.params = params
        self.batch = batch
        n_pred, n_prey = params.num_predators, params.num_prey
        self.n_agents = n_pred + n_prey
        self.agents = [f"adversary_{i}" for i in range(n_pred)] + [f"agent_{i}" for i in range(n_prey)]
        self.teams = [PREDATOR] * n_pred + [PREY] * n_prey
        self.is_prey = np.array([t == PREY for t in self.teams])
        self.pred_idx = np.flatnonzero(~self.is_prey)
        self.prey_idx = np.flatnonzero(self.is_prey)
        self.n_obstacles = params.num_obstacles
        self.size = np.array([PREY_SIZE if p else PREDATOR_SIZE for p in self.is_prey]
                             + [OBSTACLE_SIZE] * self.n_obstacles)  # fmt: skip
        self.accel = np.where(self.is_prey, PREY_ACCEL, PREDATOR_ACCEL)
        self.max_speed = np.where(self.is_prey, PREY_MAX_SPEED, PREDATOR_MAX_SPEED)
        n = self.n_agents
        # own vel, own pos, obstacles, other agents' positions, the prey's velocities (not one's own)
        self.obs_dims = [4 + 2 * self.n_obstacles + 2 * (n - 1) + 2 * (n_prey - int(p)) for p in self.is_prey]
        self.act_dim = 5
        self.act_dims: list[int] = [self.act_dim] * len(self.agents)
        self._is_self = np.eye(n, n + self.n_obstacles, dtype=bool)
        others = [[j for j in range(n) if j != i] for i in range(n)]
        self._others = [np.array(o) for o in others]
        self._other_prey = [np.array([j for j in o if self.is_prey[j]], dtype=np.int64) for o in others]
        self._obs_index = self._observation_index()
        self._dist_min = self.size[:n, None] + self.size[None, :]
        self.rngs = [seeding.np_random(None)[0] for _ in range(batch)]
        self.pos = np.zeros((batch, n, 2))
        self.vel = np.zeros((batch, n, 2))
        self.obstacles = np.zeros((batch, self.n_obstacles, 2))
        self._reset_worlds()

    # -- the batched interface -------------------------------------------------------
    def reset(self, seeds: Sequence[int] | None = None) -> list[np.ndarray]:
        if seeds is not None:
            if len(seeds) != self.batch:
                raise ValueError(f"reset needs {self.batch} seeds, got {len(seeds)}")
            self.rngs = [seeding.np_random(int(s))[0] for s in seeds]
        self._reset_worlds()
        return self._observations()

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
        force = self._action_force(np.asarray(actions))
        self._add_contact_forces(force)
        self._integrate(force)
        _, dist = self._pair_geometry()
        contact = self._predator_prey_contacts(dist)
        rewards = self._rewards(dist, contact)
        return self._observations(), rewards, contact.sum(axis=(1, 2)).astype(np.int64)

    def positions(self) -> tuple[np.ndarray, np.ndarray]:
        return self.pos.copy(), self.obstacles.copy()

    def sizes(self) -> tuple[np.ndarray, float]:
        return self.size[: self.n_agents].copy(), OBSTACLE_SIZE

    def rng_states(self) -> list[dict[str, object]]:
        return [rng.bit_generator.state for rng in self.rngs]

    def set_rng_states(self, states: Sequence[dict[str, object]]) -> None:
        for rng, state in zip(self.rngs, states, strict=True):
            rng.bit_generator.state = state

    # -- mpe2's reset_world, one Generator per world ---------------------------------------
    def _reset_worlds(self) -> None:
        for b, rng in enumerate(self.rngs):
            self.pos[b] = rng.uniform(-1, +1, (self.n_agents, 2))
            self.obstacles[b] = rng.uniform(-0.9, +0.9, (self.n_obstacles, 2))
        self.vel[:] = 0.0

    # -- mpe2's World.step ------------------------------------------------------------------
    def _action_force(self, actions: np.ndarray) -> np.ndarray:
        u = np.zeros((self.batch, self.n_agents, 2))
        if self.params.action_input == "force":
            # The original MPE: the 5-vector, unclipped, u = (a[1] - a[2], a[3] - a[4]), in float32.
            a = actions.astype(np.float32)
            u[..., 0] += a[..., 1] - a[..., 2]
            u[..., 1] += a[..., 3] - a[..., 4]
        elif self.params.continuous_actions:
            # mpe2 clips to the float32 Box(0, 1) and subtracts in float32.
            a = np.clip(actions.astype(np.float32), np.float32(0.0), np.float32(1.0))
            u[..., 0] += a[..., 2] - a[..., 1]
            u[..., 1] += a[..., 4] - a[..., 3]
        else:
            if actions.min() < 0 or actions.max() >= len(_DISCRETE_MOVES):  # mpe2 asserts the same
                raise ValueError(f"discrete actions must be in 0..4, got {actions.min()}..{actions.max()}")
            u = _DISCRETE_MOVES[actions]
        u = u * self.accel[None, :, None]
        return u + 0.0  # mpe2 adds its (zero) action noise

    def _pair_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """``delta[b, j, e] = pos_j - entity_e`` ``[B, N, E, 2]`` and its norm ``[B, N, E]``."""
        entities = np.concatenate([self.pos, self.obstacles], axis=1)
        delta = self.pos[:, :, None, :] - entities[:, None, :, :]
        return delta, np.sqrt(np.sum(np.square(delta), axis=-1))

    def _add_contact_forces(self, force: np.ndarray) -> None:
        bodies = np.concatenate([self.pos, self.obstacles], axis=1)
        physics.add_contact_forces(force, self.pos, bodies, self._dist_min, self._is_self)

    def _integrate(self, force: np.ndarray) -> None:
        self.vel = physics.integrate_capped(self.pos, self.vel, force, self.max_speed)

    # -- rewards, term by term in mpe2's order ----------------------------------------------
    def _predator_prey_contacts(self, dist: np.ndarray) -> np.ndarray:
        """``[B, predators, prey]``: mpe2's is_collision for every pair."""
        d = dist[:, self.pred_idx][:, :, self.prey_idx]
        return d < self.size[self.pred_idx][:, None] + self.size[self.prey_idx][None, :]

    def _rewards(self, dist: np.ndarray, contact: np.ndarray) -> np.ndarray:
        """maddpgx.envs.mpe2_tag.TagScenario's rewards (``shaped_reward``, ``reward``, ``prey_boundary_penalty``)."""
        shaped, paper = self.params.shaped_reward, self.params.reward == "paper"
        rewards = np.zeros((self.batch, self.n_agents))
        pred_prey = dist[:, self.pred_idx][:, :, self.prey_idx]  # [B, P, Q]
        bonus = 10.0 * contact  # exactly 10.0 or 0.0; each is its own addition below, as in mpe2
        # Predators: +10 per contact for each; the distance term is the team's (mpe2) or its own (paper).
        nearest = 0.1 * pred_prey.min(axis=2)  # [B, P]
        if shaped and paper:
            pred = 0.0 - nearest  # as the scenario computes it (0 - x, never -0.0)
        else:
            team = np.zeros(self.batch)
            if shaped:
                for k in range(len(self.pred_idx)):
                    team = team - nearest[:, k]
            pred = np.repeat(team[:, None], len(self.pred_idx), axis=1)
        for m in range(len(self.prey_idx)):
            for k in range(len(self.pred_idx)):
                pred = pred + bonus[:, k, m][:, None]
        rewards[:, self.pred_idx] = pred
        # Prey.
        for m, q in enumerate(self.prey_idx):
            rew = np.zeros(self.batch)
            if shaped:
                far = 0.1 * pred_prey[:, :, m]
                for k in range(len(self.pred_idx)):
                    rew = rew + far[:, k]
            if paper:
                rew = rew - 10.0 * contact[:, :, m].any(axis=1)
            else:
                for k in range(len(self.pred_idx)):
                    rew = rew - bonus[:, k, m]
            if self.params.prey_boundary_penalty:
                penalty = physics.boundary_penalty(np.abs(self.pos[:, q]))
                rew = rew - penalty[:, 0]
                rew = rew - penalty[:, 1]
            rewards[:, q] = rew
        return rewards

    # -- observations ------------------------------------------------------------------------
    def _observations(self) -> list[np.ndarray]:
        """Each agent's observation gathered from one feature row per world (mpe2's layout)."""
        rel_obstacles = self.obstacles[:, None] - self.pos[:, :, None]  # [B, N, L, 2]: entity - agent
        rel_agents = self.pos[:, None] - self.pos[:, :, None]  # [B, N, N, 2]
        features = np.concatenate(
            [self.vel.reshape(self.batch, -1), self.pos.reshape(self.batch, -1),
             rel_obstacles.reshape(self.batch, -1), rel_agents.reshape(self.batch, -1)], axis=1,
        )  # fmt: skip
        return [features[:, idx].astype(np.float32) for idx in self._obs_index]

    def _observation_index(self) -> list[np.ndarray]:
        """Per agent, the columns of the feature row that make its observation, in mpe2's order."""
        n, n_obs = self.n_agents, self.n_obstacles
        vel, pos = 0, 2 * n
        rel_obs, rel_ag = 4 * n, 4 * n + 2 * n * n_obs

        def xy(start: int) -> list[int]:
            return [start, start + 1]

        index = []
        for i in range(n):
            cols = xy(vel + 2 * i) + xy(pos + 2 * i)
            cols += [c for k in range(n_obs) for c in xy(rel_obs + 2 * (i * n_obs + k))]
            cols += [c for j in self._others[i] for c in xy(rel_ag + 2 * (i * n + j))]
            cols += [c for j in self._other_prey[i] for c in xy(vel + 2 * j)]
            index.append(np.array(cols))
        return index

