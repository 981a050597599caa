"""Crash-safe checkpoints of a training run, loaded as data only.

A checkpoint holds everything needed to continue bit-exactly (networks, targets,
optimizers, replay buffer, every RNG state, the episode and step counters, the log so
far), together with a fingerprint of the params that shaped the run. It is written
atomically (temporary file, then rename), so the last good one survives a crash,
and read with ``torch.load(weights_only=True)``: a checkpoint is data, never code.

The replay buffer is most of a checkpoint (~3 GB at the paper's scale) and, until it
wraps, only appends. So ``state.pt`` holds everything but the buffer's rows, and the rows
go to append-only segment files beside it, one per checkpoint with the rows added since
the last: a checkpoint writes what changed, not the whole buffer. A segment is written
before the ``state.pt`` that lists it, and files no ``state.pt`` lists are removed after,
so a crash at any point leaves the last good checkpoint whole.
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
from maddpgx.rl.replay import ReplayBuffer

FORMAT = 2  # 2: buffer rows in segment files; one flat optimizer per online approximator stack
SEGMENT_GLOB = "buffer-*.pt"


def run_fingerprint(params: Params, config: str) -> str:
    """A hash of exactly what determines the run's numbers (not checkpoint_every)."""
    shaping = {
        "format": FORMAT,
        "env": params.env.model_dump(),
        "train": params.train.model_dump(exclude={"checkpoint_every"}),
        "config": params.config(config).model_dump(exclude_none=True),  # only the sides it names
    }
    return hashlib.sha256(json.dumps(shaping, sort_keys=True).encode()).hexdigest()


def save(path: Path, state: dict[str, Any]) -> None:
    with atomic_path(path) as tmp:
        torch.save(state, tmp)


class Checkpointer:
    """Checkpoints of one run in one directory: ``state.pt`` and the buffer's segment files."""

    def __init__(self, path: Path, fingerprint: str, notify: Callable[[str], None]) -> None:
        self.path = path
        self.fingerprint = fingerprint
        self.notify = notify
        self.segments: list[list[Any]] = []  # [file name, first row, end row], in row order

    def load(self) -> dict[str, Any] | None:
        """The last good checkpoint, its buffer's rows read back from its segments (or None)."""
        state = load(self.path, self.fingerprint, self.notify)
        if state is not None:
            self.segments = [list(s) for s in state["buffer"]["segments"]]
        return state

    def save(self, state: dict[str, Any], buffer: ReplayBuffer, episode: int) -> None:
        """Write the rows added since the last checkpoint, then ``state`` (without rows) listing them."""
        stored = self.segments[-1][2] if self.segments else 0
        if buffer.added > buffer.capacity:  # the ring wrapped: old rows were overwritten, write them all
            self.segments, stored = [], 0
        if buffer.size > stored:
            name = f"buffer-e{episode:07d}.pt"
            with atomic_path(self.path.parent / name) as tmp:
                torch.save({"fingerprint": self.fingerprint, "start": stored, "stop": buffer.size,
                            "rows": buffer.rows[:, stored : buffer.size].clone()}, tmp)  # fmt: skip
            self.segments.append([name, stored, buffer.size])
        meta = {"size": buffer.size, "pos": buffer.pos, "added": buffer.added, "segments": self.segments}
        save(self.path, {**state, "buffer": meta})
        listed = {s[0] for s in self.segments}
        for stale in self.path.parent.glob(SEGMENT_GLOB):  # superseded or orphaned by a crash
            if stale.name not in listed:
                stale.unlink(missing_ok=True)


def _read_segments(directory: Path, meta: dict[str, Any], fingerprint: str) -> list[torch.Tensor]:
    """The rows of each listed segment, checked to be this run's and to cover rows 0 to size in order."""
    parts, expected = [], 0
    for name, start, stop in meta["segments"]:
        if not isinstance(name, str) or "/" in name or not (directory / name).is_file():
            raise ValueError(f"buffer segment {name} is missing")
        segment = torch.load(directory / name, weights_only=True, mmap=True)
        rows = segment.get("rows") if isinstance(segment, dict) else None
        if (
            segment.get("fingerprint") != fingerprint
            or (segment.get("start"), segment.get("stop")) != (start, stop)
            or start != expected
            or not isinstance(rows, torch.Tensor)
            or rows.ndim != 3
            or rows.shape[1] != stop - start
        ):
            raise ValueError(f"buffer segment {name} does not belong to this checkpoint")
        parts.append(rows)
        expected = stop
    if expected != meta["size"]:
        raise ValueError(f"the buffer segments hold {expected} rows, the checkpoint {meta['size']}")
    return parts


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
            if isinstance(state, dict) and state.get("fingerprint") == fingerprint:
                state["buffer"]["parts"] = _read_segments(path.parent, state["buffer"], fingerprint)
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
