"""A replay buffer with a leading seed dimension: every seed stores the same step count.

A transition is stored as one packed row ``(o_1..o_N, a_1..a_N, r_1..r_N, o'_1..o'_N)``:
writing a step is one copy, sampling a minibatch is one ``index_select`` (per-field
``gather`` calls cost ~18 % of an update round), and the first columns are already
the centralised critic's input ``x = (o_1..o_N, a_1..a_N)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch


@dataclass
class Batch:
    """A minibatch, each field per agent in the fixed agent order, ``[S, B, dim]`` (views of one tensor)."""

    obs: list[torch.Tensor]
    actions: list[torch.Tensor]
    rewards: torch.Tensor  # [S, B, N]
    next_obs: list[torch.Tensor]
    critic_input: torch.Tensor  # [S, B, sum(obs_dims) + N * act_dim]: (o_1..o_N, a_1..a_N)
    next_obs_all: torch.Tensor  # [S, B, sum(obs_dims)]: (o'_1..o'_N)


class ReplayBuffer:
    """Ring buffer of (x, a, r, x') for S seeds; there is no done flag (episodes only truncate)."""

    def __init__(self, num_seeds: int, capacity: int, obs_dims: Sequence[int], act_dim: int, device: str) -> None:
        self.capacity = capacity
        self.size = 0
        self.pos = 0
        self.added = 0  # rows ever added; beyond capacity the ring has overwritten old rows
        n = len(obs_dims)
        obs_total = sum(obs_dims)
        self._obs_slices = _consecutive(0, obs_dims)
        self._action_slices = _consecutive(obs_total, [act_dim] * n)
        self._reward_slice = slice(obs_total + n * act_dim, obs_total + n * act_dim + n)
        self._next_slices = _consecutive(self._reward_slice.stop, obs_dims)
        self.row_dim = self._next_slices[-1].stop
        self.rows = torch.zeros(num_seeds, capacity, self.row_dim, dtype=torch.float32, device=device)
        # Row offsets of each seed in the flattened storage, for one index_select over all seeds.
        self._seed_offsets = torch.arange(num_seeds, device=device).unsqueeze(1) * capacity

    def add(
        self,
        obs: Sequence[torch.Tensor],
        actions: Sequence[torch.Tensor],
        rewards: torch.Tensor,
        next_obs: Sequence[torch.Tensor],
    ) -> None:
        """One transition per seed: obs[i] ``[S, obs_dim_i]``, actions[i] ``[S, act_dim]``, rewards ``[S, N]``."""
        self.add_row(torch.cat([*obs, *actions, rewards, *next_obs], dim=-1))

    def add_row(self, row: torch.Tensor) -> None:
        """One packed transition per seed ``[S, row_dim]``."""
        self.rows[:, self.pos] = row
        self.pos = (self.pos + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)
        self.added += 1

    def load_state_dict(self, state: dict[str, object]) -> None:
        """``size``, ``pos``, ``added`` and ``parts``: the stored rows in consecutive pieces ``[S, n_k, row_dim]``."""
        n = int(state["size"])  # type: ignore[call-overload]
        if n > self.capacity:
            raise ValueError(f"the saved buffer holds {n} transitions, more than the capacity {self.capacity}")
        start = 0
        for rows in state["parts"]:  # type: ignore[attr-defined]
            if not isinstance(rows, torch.Tensor) or rows.shape[::2] != self.rows.shape[::2]:
                raise ValueError("the saved buffer's rows do not match this configuration's layout")
            self.rows[:, start : start + rows.shape[1]] = rows
            start += rows.shape[1]
        self.size, self.pos, self.added = n, int(state["pos"]), int(state["added"])  # type: ignore[call-overload]

    def fields(self, rows: torch.Tensor) -> Batch:
        """Per-agent views of packed rows ``[..., row_dim]``."""
        return Batch(
            obs=[rows[..., s] for s in self._obs_slices],
            actions=[rows[..., s] for s in self._action_slices],
            rewards=rows[..., self._reward_slice],
            next_obs=[rows[..., s] for s in self._next_slices],
            critic_input=rows[..., : self._reward_slice.start],
            next_obs_all=rows[..., self._next_slices[0].start :],  # the last columns
        )

    def sample(self, idx: torch.Tensor) -> Batch:
        """Gather rows ``idx`` ``[S, B]`` (each seed its own indices)."""
        flat = self.rows.view(-1, self.row_dim).index_select(0, (idx + self._seed_offsets).view(-1))
        return self.fields(flat.view(*idx.shape, self.row_dim))

    def stored(self) -> Batch:
        """Views of everything stored so far ``[S, size, dim]``."""
        return self.fields(self.rows[:, : self.size])


def _consecutive(start: int, widths: Sequence[int]) -> list[slice]:
    slices = []
    for w in widths:
        slices.append(slice(start, start + w))
        start += w
    return slices
