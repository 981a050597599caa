"""simple_world_comm, mpe2 1.1.1's (its default sizes), for B worlds.

Four adversaries (a leader, ``leadadversary_0``, and three followers) chase two faster good agents among
one obstacle (it collides), two food landmarks and two forests (neither collides). Only the leader speaks:
its action is mpe2's product of a move (5) and a word (4), a = move + 5 × word (Discrete(20)); the others
move (Discrete(5)). Everybody collides with everybody and with the obstacle (mpe2's softplus contact force),
accelerates 3 (adversaries) or 4 and is capped at speed 1.0 or 1.3. Observations hide an agent inside a
forest from anyone outside it, except from the leader; adversaries hear the leader's word. Rewards, as mpe2
computes them: an adversary −0.1 × its distance to the nearest good agent + 5 per adversary-good contact
(anyone's); a good agent −5 per adversary touching it, −2 × mpe2's boundary penalty per axis, +2 per food it
is on, −0.05 × its distance to the nearest food.
"""

from __future__ import annotations

import numpy as np

from maddpgx.envs import physics
from maddpgx.envs.base import VectorGame

DIM_C, MOVES = 4, 5
ADVERSARIES, GOOD, FOOD, FORESTS = 4, 2, 2, 2
ADVERSARY_SIZE, GOOD_SIZE = 0.075, 0.045
OBSTACLE_SIZE, FOOD_SIZE, FOREST_SIZE = 0.2, 0.03, 0.3


class VectorWorldComm(VectorGame):
    name = "simple_world_comm"
    contacts = "touches"

    def __init__(self, batch: int, vector: bool = False) -> None:
        super().__init__(batch, vector)
        n = ADVERSARIES + GOOD
        self.n = n
        self.agents = ["leadadversary_0", *(f"adversary_{i}" for i in range(ADVERSARIES - 1)),
                       *(f"agent_{i}" for i in range(GOOD))]  # fmt: skip
        self.teams = ["adversary"] * ADVERSARIES + ["good"] * GOOD
        landmarks = 1 + FOOD + FORESTS
        adversary_obs = 2 + 2 + 2 * landmarks + 2 * (n - 1) + 2 * GOOD + FORESTS + DIM_C
        good_obs = 2 + 2 + 2 * landmarks + 2 * (n - 1) + FORESTS + 2 * (GOOD - 1)
        self.obs_dims = [adversary_obs] * ADVERSARIES + [good_obs] * GOOD
        self.moves, self.speech = [True] * n, [DIM_C] + [0] * (n - 1)  # the leader speaks
        self.size = np.array([ADVERSARY_SIZE] * ADVERSARIES + [GOOD_SIZE] * GOOD)
        self.accel = np.array([3.0] * ADVERSARIES + [4.0] * GOOD)
        self.max_speed = np.array([1.0] * ADVERSARIES + [1.3] * GOOD)
        self.pos = np.zeros((batch, n, 2))
        self.vel = np.zeros((batch, n, 2))
        self.obstacle = np.zeros((batch, 2))
        self.food = np.zeros((batch, FOOD, 2))
        self.forests = np.zeros((batch, FORESTS, 2))
        self.said = np.zeros((batch, DIM_C))  # the leader's c
        # mpe2's dist_min = size_a + size_b, every pair of bodies that collide (agents, then the obstacle)
        sizes = np.append(self.size, OBSTACLE_SIZE)
        self._dist_min = self.size[:, None] + sizes[None, :]
        self._is_self = np.eye(n, n + 1, dtype=bool)
        self.reset()

    def _reset_world(self, b: int, rng: np.random.Generator) -> None:
        for i in range(self.n):
            self.pos[b, i] = rng.uniform(-1, +1, 2)
        self.vel[b] = 0.0
        self.said[b] = 0.0
        # mpe2 draws every landmark (the obstacle, the food, the forests), then the food and the forests again
        self.obstacle[b] = rng.uniform(-0.9, +0.9, 2)
        for _ in range(FOOD + FORESTS):
            rng.uniform(-0.9, +0.9, 2)
        for k in range(FOOD):
            self.food[b, k] = rng.uniform(-0.9, +0.9, 2)
        for k in range(FORESTS):
            self.forests[b, k] = rng.uniform(-0.9, +0.9, 2)

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
        """Observations, rewards ``[B, N]`` and the adversary-good contacts after the step ``[B]`` (mpe2's
        benchmark_data, summed over the adversaries)."""
        force = self.force(actions, self.accel)
        # every body collides with every other and with the obstacle (the other agents, then the obstacle)
        bodies = np.concatenate([self.pos, self.obstacle[:, None]], axis=1)
        physics.add_contact_forces(force, self.pos, bodies, self._dist_min, self._is_self)
        self.vel = physics.integrate_capped(self.pos, self.vel, force, self.max_speed)
        self.said = self.said_by(actions, 0)
        to_good = self._to_good()
        touching = to_good < ADVERSARY_SIZE + GOOD_SIZE  # [B, adversaries, good]: mpe2's is_collision
        return self._observations(), self._rewards(to_good, touching), touching.sum(axis=(1, 2))

    def _to_good(self) -> np.ndarray:
        """``[B, adversaries, good]``: each adversary's distance to each good agent."""
        return physics.distance(self.pos[:, :ADVERSARIES, None], self.pos[:, None, ADVERSARIES:])

    def _rewards(self, to_good: np.ndarray, touching: np.ndarray) -> np.ndarray:
        rewards = np.zeros((self.batch, self.n))
        for a in range(ADVERSARIES):
            rew = 0 - 0.1 * to_good[:, a].min(axis=1)
            for g in range(GOOD):  # mpe2: for ag in agents: for adv in adversaries: rew += 5, each its own addition
                for k in range(ADVERSARIES):
                    rew = rew + 5.0 * touching[:, k, g]
            rewards[:, a] = rew
        to_food = physics.distance(self.pos[:, ADVERSARIES:, None], self.food[:, None])  # [B, 2, food]
        for g in range(GOOD):
            rew = np.zeros(self.batch)
            for a in range(ADVERSARIES):
                rew = rew - 5.0 * touching[:, a, g]
            for p in range(2):
                rew = rew - 2 * physics.boundary_penalty(np.abs(self.pos[:, ADVERSARIES + g, p]))
            for k in range(FOOD):
                rew = rew + 2.0 * (to_food[:, g, k] < GOOD_SIZE + FOOD_SIZE)
            rewards[:, ADVERSARIES + g] = rew - 0.05 * to_food[:, g].min(axis=1)
        return rewards

    def _in_forests(self) -> np.ndarray:
        """``[B, N, forests]``: agent j inside forest f (mpe2's is_collision, sizes summed)."""
        d = physics.distance(self.pos[:, :, None], self.forests[:, None])
        return d < (self.size + FOREST_SIZE)[None, :, None]

    def _observations(self) -> list[np.ndarray]:
        landmarks = np.concatenate([self.obstacle[:, None], self.food, self.forests], axis=1)  # [B, 5, 2]
        inside = self._in_forests()
        out = []
        for i in range(self.n):
            own = self.pos[:, i : i + 1]
            others = [j for j in range(self.n) if j != i]
            # who i sees: both in one forest; or neither i nor j in any forest; or i is the leader
            shared = (inside[:, i, None, :] & inside[:, others, :]).any(-1)  # [B, N - 1]
            outside = ~inside[:, i].any(-1)[:, None] & ~inside[:, others].any(-1)
            seen = shared | outside | (i == 0)
            rel = np.where(seen[..., None], self.pos[:, others] - own, 0.0)  # [B, N - 1, 2]
            good = [k for k, j in enumerate(others) if j >= ADVERSARIES]
            vel = np.where(seen[:, good, None], self.vel[:, [others[k] for k in good]], 0.0)
            forest = np.where(inside[:, i], 1.0, -1.0)
            parts = [self.vel[:, i], self.pos[:, i], (landmarks - own).reshape(self.batch, -1),
                     rel.reshape(self.batch, -1)]  # fmt: skip
            if i < ADVERSARIES:
                parts += [vel.reshape(self.batch, -1), forest, self.said]
            else:
                parts += [forest, vel.reshape(self.batch, -1)]
            out.append(np.concatenate(parts, axis=1).astype(np.float32))
        return out

    def distances(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: the good agents' nearest distance to a food, and the adversaries' to a good agent."""
        to_food = physics.distance(self.pos[:, ADVERSARIES:, None], self.food[:, None])
        return to_food.min(axis=(1, 2)), self._to_good().min(axis=(1, 2))

    def outcome(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: whether a good agent is on a food, and whether an adversary touches a good agent."""
        good, adversary = self.distances()
        return good < GOOD_SIZE + FOOD_SIZE, adversary < ADVERSARY_SIZE + GOOD_SIZE
