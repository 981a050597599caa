"""simple_tag for B worlds as numpy arrays, bit-identical to mpe2 1.1.1 (``env.backend: vector``).

Not merely close: positions, velocities, float32 observations, rewards, touches and
resets equal mpe2's to the last bit. What that takes, in mpe2's order:

* reset: one numpy Generator per world, seeded as gymnasium seeds mpe2's; agents'
  positions ``uniform(-1, 1)`` then obstacles' ``uniform(-0.9, 0.9)``, in world order;
* step: action force ``u * accel`` (+ 0.0, mpe2's zero noise), then a softplus contact
  force for *every* entity pair a < b, overlapping or not, summed into each body in
  mpe2's pair-loop order (another order changes the last bits); then integration:
  position with the *old* velocity, ``v *= 0.75``, ``v += f * dt``, rescale to max speed;
* rewards term by term in mpe2's order (each ``+ 10`` a separate addition);
* physics in float64, observations cast to float32 at the end.

``np.where`` evaluates both branches: the boundary penalty's ``exp`` overflows far out of
bounds, so those warnings are silenced; the branch taken never holds a NaN.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from gymnasium.utils import seeding

from maddpgx.config import EnvParams
from maddpgx.env import PREDATOR, PREY

# mpe2 1.1.1's simple_tag and World constants.
PREDATOR_SIZE, PREY_SIZE, OBSTACLE_SIZE = 0.075, 0.05, 0.2
PREDATOR_ACCEL, PREY_ACCEL = 3.0, 4.0
PREDATOR_MAX_SPEED, PREY_MAX_SPEED = 1.0, 1.3
DT, DAMPING, CONTACT_FORCE, CONTACT_MARGIN = 0.1, 0.25, 1e2, 1e-3


class VectorTagEnv:
    """The batched interface of :class:`maddpgx.env.BatchedTagEnv`, computed on arrays."""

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
        contact = self._predator_prey_contacts()
        rewards = self._rewards(contact)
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
        if self.params.continuous_actions:
            # mpe2 clips to the float32 Box(0, 1) and subtracts in float32.
            a = np.clip(actions.astype(np.float32), np.float32(0.0), np.float32(1.0))
            u[..., 0] += a[..., 2] - a[..., 1]
            u[..., 1] += a[..., 4] - a[..., 3]
        else:
            u[..., 0] = np.where(actions == 1, -1.0, np.where(actions == 2, 1.0, 0.0))
            u[..., 1] = np.where(actions == 3, -1.0, np.where(actions == 4, 1.0, 0.0))
        u *= self.accel[None, :, None]
        return u + 0.0  # mpe2 adds its (zero) action noise

    def _add_contact_forces(self, force: np.ndarray) -> None:
        entities = np.concatenate([self.pos, self.obstacles], axis=1)
        n, total = self.n_agents, self.n_agents + self.n_obstacles
        for a in range(min(n, total)):  # pairs of two obstacles move nothing
            for b in range(a + 1, total):
                delta = entities[:, a] - entities[:, b]
                dist = np.sqrt(np.sum(np.square(delta), axis=-1))
                dist_min = self.size[a] + self.size[b]
                penetration = np.logaddexp(0, -(dist - dist_min) / CONTACT_MARGIN) * CONTACT_MARGIN
                f = CONTACT_FORCE * delta / dist[:, None] * penetration[:, None]
                force[:, a] = +f + force[:, a]
                if b < n:
                    force[:, b] = -f + force[:, b]

    def _integrate(self, force: np.ndarray) -> None:
        self.pos += self.vel * DT
        self.vel = self.vel * (1 - DAMPING)
        self.vel += (force / 1.0) * DT
        speed = np.sqrt(np.square(self.vel[..., 0]) + np.square(self.vel[..., 1]))
        over = speed > self.max_speed[None, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            capped = self.vel / speed[..., None] * self.max_speed[None, :, None]
        self.vel = np.where(over[..., None], capped, self.vel)

    # -- rewards, term by term in mpe2's order ----------------------------------------------
    def _distance(self, i: int, j: int) -> np.ndarray:
        return np.sqrt(np.sum(np.square(self.pos[:, i] - self.pos[:, j]), axis=-1))

    def _predator_prey_contacts(self) -> np.ndarray:
        """``[B, predators, prey]``: mpe2's is_collision for every pair."""
        out = np.zeros((self.batch, len(self.pred_idx), len(self.prey_idx)), dtype=bool)
        for k, p in enumerate(self.pred_idx):
            for m, q in enumerate(self.prey_idx):
                out[:, k, m] = self._distance(p, q) < self.size[p] + self.size[q]
        return out

    def _rewards(self, contact: np.ndarray) -> np.ndarray:
        shaped = self.params.shaped_reward
        rewards = np.zeros((self.batch, self.n_agents))
        # Predators (one team reward, computed as mpe2 computes it for each).
        team = np.zeros(self.batch)
        if shaped:
            for p in self.pred_idx:
                nearest = np.min(np.stack([self._distance(q, p) for q in self.prey_idx]), axis=0)
                team = team - 0.1 * nearest
        for m in range(len(self.prey_idx)):
            for k in range(len(self.pred_idx)):
                team = team + np.where(contact[:, k, m], 10.0, 0.0)
        rewards[:, self.pred_idx] = team[:, None]
        # Prey.
        for m, q in enumerate(self.prey_idx):
            rew = np.zeros(self.batch)
            if shaped:
                for p in self.pred_idx:
                    rew = rew + 0.1 * self._distance(q, p)
            for k in range(len(self.pred_idx)):
                rew = rew - np.where(contact[:, k, m], 10.0, 0.0)
            for dim in range(2):
                rew = rew - _bound(np.abs(self.pos[:, q, dim]))
            rewards[:, q] = rew
        return rewards

    # -- observations ------------------------------------------------------------------------
    def _observations(self) -> list[np.ndarray]:
        out = []
        for i in range(self.n_agents):
            own = self.pos[:, i : i + 1]
            others = [j for j in range(self.n_agents) if j != i]
            parts = [
                self.vel[:, i],
                self.pos[:, i],
                (self.obstacles - own).reshape(self.batch, -1),
                (self.pos[:, others] - own).reshape(self.batch, -1),
                self.vel[:, [j for j in others if self.is_prey[j]]].reshape(self.batch, -1),
            ]
            out.append(np.concatenate(parts, axis=1).astype(np.float32))
        return out


def _bound(x: np.ndarray) -> np.ndarray:
    """mpe2's boundary penalty: 0 below 0.9, then linear to 1, then min(exp(2x - 2), 10)."""
    with np.errstate(over="ignore"):
        far = np.minimum(np.exp(2 * x - 2), 10)
    return np.where(x < 0.9, 0.0, np.where(x < 1.0, (x - 0.9) * 10, far))
