"""Covert communication, mpe2 1.1.1's ``simple_crypto``, for B worlds.

Alice (the speaker) sees the goal's colour and a key, and says one of 4 symbols; Bob sees the key and
what Alice said; Eve, the adversary, hears only what Alice said. Nobody moves: each agent's action is
the symbol it says (``c``, a one-hot of 4). Colours and the key are one-hots of 4 whose index is 0 or 1
(two landmarks). Rewards (as mpe2 computes them; a listener that said nothing is skipped, which
never happens once it has acted): the good agents ‖Eve's c − goal‖² − ‖Bob's c − goal‖²; Eve
−‖Eve's c − goal‖².
"""

from __future__ import annotations

import numpy as np

from maddpgx.envs.base import VectorGame

DIM_C = 4
_ONE_HOT = np.eye(DIM_C)  # symbol index -> the c mpe2 sets


class VectorCrypto(VectorGame):
    name = "simple_crypto"

    def __init__(self, batch: int, vector: bool = False) -> None:
        super().__init__(batch, vector)
        self.agents = ["eve_0", "bob_0", "alice_0"]
        self.teams = ["adversary", "good", "good"]
        self.obs_dims = [DIM_C, 2 * DIM_C, 2 * DIM_C]  # Eve: Alice's c; Bob: key, Alice's c; Alice: goal, key
        self.moves, self.speech = [False] * 3, [DIM_C] * 3
        self.goal = np.zeros(batch, dtype=np.int64)
        self.key = np.zeros(batch, dtype=np.int64)
        self.said = np.zeros((batch, 3, DIM_C))  # every agent's c
        self.reset()

    def _reset_world(self, b: int, rng: np.random.Generator) -> None:
        self.goal[b] = int(rng.integers(2))
        self.key[b] = int(rng.integers(2))
        # mpe2 then draws every agent's and landmark's position, which no observation or reward reads.
        for _ in range(3 + 2):
            rng.uniform(-1, +1, 2)
        self.said[b] = 0.0

    def _one_hot(self, index: np.ndarray) -> np.ndarray:
        return _ONE_HOT[index]

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        # discrete: a one-hot of the symbol (float64); the vector pathway: the message itself (float32)
        self.said = np.stack([self.said_by(actions, i) for i in range(3)], axis=1)
        goal = self._one_hot(self.goal)
        bob, eve = self.said[:, 1], self.said[:, 0]
        eve_error = np.sum(np.square(eve - goal), axis=-1)
        bob_error = np.sum(np.square(bob - goal), axis=-1)
        # mpe2: adv_rew (0 + Eve's error) + good_rew (0 - Bob's error), each skipped while its c is zero.
        eve_silent, bob_silent = ~eve.any(-1), ~bob.any(-1)
        good = np.where(eve_silent, 0.0, 0 + eve_error) + np.where(bob_silent, 0.0, 0 - bob_error)
        adversary = np.where(eve_silent, 0.0, 0 - eve_error)
        return self._observations(), np.stack([adversary, good, good], axis=1)

    def _observations(self) -> list[np.ndarray]:
        alice_said, key, goal = self.said[:, 2], self._one_hot(self.key), self._one_hot(self.goal)
        return [
            alice_said.astype(np.float32),
            np.concatenate([key, alice_said], axis=1).astype(np.float32),
            np.concatenate([goal, key], axis=1).astype(np.float32),
        ]

    def distances(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: Bob's squared error ‖c − goal‖², and Eve's: 0 when the last symbol is the goal, 2
        when it is another (1 before anyone has spoken)."""
        goal = self._one_hot(self.goal)
        return np.sum(np.square(self.said[:, 1] - goal), -1), np.sum(np.square(self.said[:, 0] - goal), -1)

    def outcome(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world: whether Bob's last symbol is the goal, and whether Eve's is (the MADDPG paper's
        covert-communication success)."""
        return self.said[:, 1].argmax(-1) == self.goal, self.said[:, 0].argmax(-1) == self.goal
