"""The batched env behind the trainer: ``env.backend`` picks mpe2 (the reference) or vector."""

from __future__ import annotations

from maddpgx.config import EnvParams
from maddpgx.env import BatchedTagEnv
from maddpgx.vector_env import VectorTagEnv

BatchedEnv = BatchedTagEnv | VectorTagEnv


def make_batched_env(params: EnvParams, batch: int) -> BatchedEnv:
    """B worlds behind one interface; both backends give bit-identical numbers."""
    if params.backend == "vector":
        return VectorTagEnv(params, batch)
    return BatchedTagEnv(params, batch)
