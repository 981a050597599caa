"""What every game's vector twin shares: its worlds' random generators, seeded as mpe2's are."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from gymnasium.utils import seeding


class VectorGame:
    """B worlds of one game. A subclass sets ``name`` (its mpe2 scenario), ``agents``, ``teams``
    (``adversary`` / ``good``, adversaries first, as the scenario's ``agent.adversary``),
    ``obs_dims`` and ``act_dim``, and defines ``_reset_world`` (one world, from its Generator, in
    mpe2's draw order), ``_observations``, ``step``, ``outcome`` and ``distances``."""

    name: str
    agents: list[str]
    teams: list[str]
    obs_dims: list[int]
    act_dim: int

    def __init__(self, batch: int) -> None:
        self.batch = batch
        self.rngs = [seeding.np_random(None)[0] for _ in range(batch)]

    @property
    def act_dims(self) -> list[int]:
        """Each agent's action size (its Discrete(n)); ``act_dim`` is the widest."""
        return [self.act_dim] * len(self.agents)

    def reset(self, seeds: Sequence[int] | None = None) -> list[np.ndarray]:
        """Every world's first observations (``[B, d_i]`` float32 per agent); seeds as mpe2's reset(seed)."""
        if seeds is not None:
            if len(seeds) != self.batch:
                raise ValueError(f"reset needs {self.batch} seeds, got {len(seeds)}")
            self.rngs = [seeding.np_random(int(s))[0] for s in seeds]
        for b, rng in enumerate(self.rngs):
            self._reset_world(b, rng)
        return self._observations()

    def step(self, actions: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        """Observations and rewards ``[B, N]`` (float64) after every world's agents act (``[B, N]``)."""
        raise NotImplementedError

    def outcome(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world ``[B]`` bool, now: whether the good team, and whether the adversaries, succeed by the
        game's own measure (the MADDPG paper's; docs/games.md). The trainer logs it at an episode's end."""
        raise NotImplementedError

    def distances(self) -> tuple[np.ndarray, np.ndarray]:
        """Per world ``[B]`` float64, now: how far the good team, and the adversaries, are from their
        outcome (a distance to the goal; simple_crypto's squared symbol error, 0 when right). The trainer
        logs it at an episode's end, so that an outcome can be read at any threshold (docs/games.md)."""
        raise NotImplementedError

    def _reset_world(self, b: int, rng: np.random.Generator) -> None:
        raise NotImplementedError

    def _observations(self) -> list[np.ndarray]:
        raise NotImplementedError

    def rng_states(self) -> list[dict[str, object]]:
        return [rng.bit_generator.state for rng in self.rngs]

    def set_rng_states(self, states: Sequence[dict[str, object]]) -> None:
        for rng, state in zip(self.rngs, states, strict=True):
            rng.bit_generator.state = state
