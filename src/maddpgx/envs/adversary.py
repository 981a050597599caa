"""Physical deception, mpe2 1.1.1's ``simple_adversary`` (N = 2 good agents), for B worlds.

One adversary and N good agents near N landmarks, one of them the goal. Good agents observe the goal;
the adversary does not. No body collides. Rewards (shaped, as mpe2 computes them): good agents all
get −min over good agents of the distance to the goal + the adversary's distance to it; the
adversary −its distance to the goal.
"""

from __future__ import annotations

import numpy as np

from maddpgx.envs import physics
from maddpgx.envs.base import VectorGame

AGENT_SIZE, LANDMARK_SIZE = 0.15, 0.08


class VectorAdversary(VectorGame):
    name = "simple_adversary"

    def __init__(self, batch: int, vector: bool = False, num_good: int = 2) -> None:
        super().__init__(batch, vector)
        self.num_good = num_good
        n = num_good + 1
        self.agents = ["adversary_0"] + [f"agent_{i}" for i in range(num_good)]
        self.teams = ["adversary"] + ["good"] * num_good
        # adversary: landmarks, others; good: goal, landmarks, others
        self.obs_dims = [2 * num_good + 2 * (n - 1)] + [2 + 2 * num_good + 2 * (n - 1)] * num_good
        self.moves, self.speech = [True] * n, [0] * n
        self.pos = np.zeros((batch, n, 2))
        self.vel = np.zeros((batch, n, 2))
        self.landmarks = np.zeros((batch, num_good, 2))
        self.goal = np.zeros(batch, dtype=np.int64)
        self.reset()

    def _reset_world(self, b: int, rng: np.random.Generator) -> None:
        self.goal[b] = int(rng.integers(self.num_good))
        for i in range(self.num_good + 1):
            self.pos[b, i] = rng.uniform(-1, +1, 2)
        self.vel[b] = 0.0
        for k in range(self.num_good):
            self.landmarks[b, k] = rng.uniform(-1, +1, 2)

    def goal_position(self) -> np.ndarray:
        return self.landmarks[np.arange(self.batch), self.goal]  # [B, 2]

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        physics.integrate(self.pos, self.vel, self.force(actions))
        goal = self.goal_position()[:, None]
        dist = physics.distance(self.pos, goal)  # [B, N]
        adversary = -dist[:, 0]
        good = -dist[:, 1:].min(axis=1) + (0 + dist[:, 0])  # mpe2: pos_rew + sum(adversaries' distances)
        rewards = np.concatenate([adversary[:, None], np.repeat(good[:, None], self.num_good, axis=1)], axis=1)
        return self._observations(), rewards

    def _observations(self) -> list[np.ndarray]:
        n = self.num_good + 1
        out = []
        for i in range(n):
            own = self.pos[:, i : i + 1]
            landmarks = (self.landmarks - own).reshape(self.batch, -1)
            others = (self.pos[:, [j for j in range(n) if j != i]] - own).reshape(self.batch, -1)
            parts = [landmarks, others]
            if i > 0:
                parts.insert(0, self.goal_position() - own[:, 0])
            out.append(np.concatenate(parts, axis=1).astype(np.float32))
        return out

    def distances(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: the nearest good agent's distance to the goal, and the adversary's."""
        dist = physics.distance(self.pos, self.goal_position()[:, None])
        return dist[:, 1:].min(axis=1), dist[:, 0]

    def outcome(self, threshold: float = 2 * LANDMARK_SIZE) -> tuple[np.ndarray, np.ndarray]:
        """Per world: whether a good agent, and whether the adversary, is within ``threshold`` of the
        goal now (the MADDPG paper's success measure; the unshaped reward's 2 × landmark size)."""
        good, adversary = self.distances()
        return good < threshold, adversary < threshold
