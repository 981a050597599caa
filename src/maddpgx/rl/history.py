"""An agent's latest observations as one input (issue #43): the history window.

A window of k holds, per world, the agent's observations ``(o_t, o_{t-1}, ..., o_{t-k+1})``
concatenated newest first, so its first ``obs_dim`` columns are the current observation and a
window of k' < k is its first ``k' * obs_dim`` columns: one window per agent serves every reader
of it (the actor, an approximator), each taking the length it needs (:func:`latest`). Before an
episode's k-th step the missing past repeats the episode's first observation: agents start at
rest in MPE, so a repeated observation is what a stationary past looks like (zeros would say "at
the origin"). Windows never reach into the previous episode.

The acting side keeps the windows (:class:`ObsWindows`); the replay buffer rebuilds the same
windows from the rows it stores (``ReplayBuffer.sample``), so no observation is stored twice.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch


def latest(window: torch.Tensor, obs_dim: int, k: int) -> torch.Tensor:
    """The newest ``k`` observations of ``window`` ``[..., K * obs_dim]`` (the tensor itself when k = K)."""
    width = k * obs_dim
    return window if window.shape[-1] == width else window[..., :width]


class ObsWindows:
    """Every agent's window of its latest ``lengths[i]`` observations, for S worlds (``[S, K_i * d_i]``).

    ``start`` at an episode's first observation, ``push`` at every later one; both return the
    windows. An agent whose length is 1 gets its observation itself (no copy)."""

    def __init__(self, lengths: Sequence[int], obs_dims: Sequence[int]) -> None:
        if len(lengths) != len(obs_dims) or any(k < 1 for k in lengths):
            raise ValueError(f"one window length >= 1 per agent, got {list(lengths)} for {len(obs_dims)} agents")
        self.lengths = list(lengths)
        self.obs_dims = list(obs_dims)
        self.windows: list[torch.Tensor] | None = None

    @property
    def needed(self) -> bool:
        return any(k > 1 for k in self.lengths)

    def start(self, obs: Sequence[torch.Tensor]) -> list[torch.Tensor]:
        self.windows = [o if k == 1 else torch.cat([o] * k, dim=-1) for o, k in zip(obs, self.lengths, strict=True)]
        return self.windows

    def push(self, obs: Sequence[torch.Tensor]) -> list[torch.Tensor]:
        if self.windows is None:
            raise RuntimeError("ObsWindows.push before start: call start at the episode's first observation")
        self.windows = [
            o if k == 1 else torch.cat([o, w[..., : (k - 1) * d]], dim=-1)
            for o, w, k, d in zip(obs, self.windows, self.lengths, self.obs_dims, strict=True)
        ]
        return self.windows
