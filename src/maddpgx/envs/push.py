"""Keep-away, mpe2 1.1.1's ``simple_push``, for B worlds.

One adversary and one good agent, two landmarks, one of them the good agent's goal; the adversary is
not told which. The two agents collide (mpe2's softplus contact force); landmarks do not. Rewards:
the good agent −its distance to the goal; the adversary the good agent's distance minus its own.
"""

from __future__ import annotations

import numpy as np

from maddpgx.envs import physics
from maddpgx.envs.base import VectorGame

AGENT_SIZE, LANDMARK_SIZE = 0.05, 0.05  # mpe2's Entity default size; both collide only with each other
LANDMARK_COLORS = np.array([[0.1, 0.9, 0.1], [0.1, 0.1, 0.9]])  # mpe2: 0.1 each, + 0.8 on channel i + 1


class VectorPush(VectorGame):
    name = "simple_push"

    def __init__(self, batch: int, vector: bool = False) -> None:
        super().__init__(batch, vector)
        self.agents = ["adversary_0", "agent_0"]
        self.teams = ["adversary", "good"]
        # adversary: own velocity, landmarks, the other; good: own velocity, goal, own colour (3),
        # landmarks, their colours (3 each), the other
        self.obs_dims = [2 + 4 + 2, 2 + 2 + 3 + 4 + 6 + 2]
        self.moves, self.speech = [True, True], [0, 0]
        self.pos = np.zeros((batch, 2, 2))
        self.vel = np.zeros((batch, 2, 2))
        self.landmarks = np.zeros((batch, 2, 2))
        self.goal = np.zeros(batch, dtype=np.int64)
        self.reset()

    def _reset_world(self, b: int, rng: np.random.Generator) -> None:
        self.goal[b] = int(rng.integers(2))
        for i in range(2):
            self.pos[b, i] = rng.uniform(-1, +1, 2)
        self.vel[b] = 0.0
        for k in range(2):
            self.landmarks[b, k] = rng.uniform(-1, +1, 2)

    def goal_position(self) -> np.ndarray:
        return self.landmarks[np.arange(self.batch), self.goal]

    def good_color(self) -> np.ndarray:
        """``[B, 3]``: mpe2's 0.25 grey with + 0.5 on the goal's channel."""
        color = np.full((self.batch, 3), 0.25)
        color[np.arange(self.batch), self.goal + 1] += 0.5
        return color

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        force = self.force(actions)
        on_adversary = physics.contact(self.pos[:, 0], self.pos[:, 1], 2 * AGENT_SIZE)
        force[:, 0] = on_adversary + force[:, 0]  # mpe2: p_force[a] = f_a + p_force[a]
        force[:, 1] = -on_adversary + force[:, 1]
        physics.integrate(self.pos, self.vel, force)
        goal = self.goal_position()
        good_dist = physics.distance(self.pos[:, 1], goal)
        adversary = good_dist - physics.distance(goal, self.pos[:, 0])
        return self._observations(), np.stack([adversary, -good_dist], axis=1)

    def _observations(self) -> list[np.ndarray]:
        adversary, good = self.pos[:, 0], self.pos[:, 1]
        colors = np.broadcast_to(LANDMARK_COLORS.reshape(1, -1), (self.batch, 6))
        obs_adversary = [self.vel[:, 0], *(self.landmarks - adversary[:, None]).transpose(1, 0, 2), good - adversary]
        obs_good = [self.vel[:, 1], self.goal_position() - good, self.good_color(),
                    *(self.landmarks - good[:, None]).transpose(1, 0, 2), colors, adversary - good]  # fmt: skip
        return [np.concatenate(obs_adversary, axis=1).astype(np.float32),
                np.concatenate(obs_good, axis=1).astype(np.float32)]  # fmt: skip

    def distances(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: the good agent's distance to its goal, and the adversary's."""
        goal = self.goal_position()
        return physics.distance(self.pos[:, 1], goal), physics.distance(self.pos[:, 0], goal)

    def outcome(self, threshold: float = 2 * LANDMARK_SIZE) -> tuple[np.ndarray, np.ndarray]:
        """Per world: whether the good agent is within ``threshold`` of its goal, and whether the adversary is
        (the MADDPG paper's keep-away measures: reaching the goal, and holding it)."""
        good, adversary = self.distances()
        return good < threshold, adversary < threshold
