"""Crash-safe checkpoints of a training run, loaded as data only.

A checkpoint holds everything needed to continue bit-exactly (networks, targets,
optimizers, replay buffer, every RNG state, the episode and step counters, the log so
far), together with a fingerprint of the params that shaped the run. It is written
atomically (temporary file, then rename), so the last good one survives a crash,
and read with ``torch.load(weights_only=True)``: a checkpoint is data, never code.
"""

from __future__ import annotations

import hashlib
import json
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch

from maddpgx.atomic import atomic_path
from maddpgx.config import Params

FORMAT = 1


def run_fingerprint(params: Params, config: str) -> str:
    """A hash of exactly what determines the run's numbers (not checkpoint_every)."""
    shaping = {
        "format": FORMAT,
        "env": params.env.model_dump(),
        "train": params.train.model_dump(exclude={"checkpoint_every"}),
        "config": params.config(config).model_dump(),
    }
    return hashlib.sha256(json.dumps(shaping, sort_keys=True).encode()).hexdigest()


def save(path: Path, state: dict[str, Any]) -> None:
    with atomic_path(path) as tmp:
        torch.save(state, tmp)


def _stderr(message: str) -> None:
    print(message, file=sys.stderr)


def load(path: Path, fingerprint: str, notify: Callable[[str], None] = _stderr) -> dict[str, Any] | None:
    """The checkpoint at ``path`` if it can be resumed from; otherwise None and one line saying why."""
    if not path.is_file():
        return None
    try:
        with warnings.catch_warnings():  # torch warns about the odd pickle protocols of garbage bytes
            warnings.simplefilter("ignore", UserWarning)
            state = torch.load(path, weights_only=True)
    except Exception as exc:  # the file is data: whatever fails to decode it (IndexError, KeyError, ...)
        first_line = str(exc).splitlines()[0][:200] if str(exc) else ""
        reason = f"{type(exc).__name__}: {first_line}" if first_line else type(exc).__name__
        notify(f"warning: {path}: not a usable checkpoint ({reason}); starting fresh")
        return None
    if not isinstance(state, dict) or state.get("fingerprint") != fingerprint:
        notify(f"warning: {path}: written for different params (the configuration changed); starting fresh")
        return None
    notify(f"resuming from {path} at episode {state['episode']}")
    return state
