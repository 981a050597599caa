"""The batched env behind the trainer: simple_tag on ``env.backend`` mpe2 (the reference) or vector; the
other games (``env.scenario``) on their vector twins (maddpgx.games)."""

from __future__ import annotations

from maddpgx.config import EnvParams
from maddpgx.env import BatchedTagEnv
from maddpgx.games import GAMES, VectorGame
from maddpgx.vector_env import VectorTagEnv

BatchedEnv = BatchedTagEnv | VectorTagEnv | VectorGame


def make_batched_env(params: EnvParams, batch: int) -> BatchedEnv:
    """B worlds behind one interface; a game's backends give bit-identical numbers.

    simple_tag's ``step`` also returns each world's touches; another game's ``outcome()`` says who
    succeeded (``maddpgx.train`` logs each)."""
    if params.scenario != "simple_tag":
        return GAMES[params.scenario](batch)
    if params.backend == "vector":
        return VectorTagEnv(params, batch)
    return BatchedTagEnv(params, batch)
