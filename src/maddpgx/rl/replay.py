"""A replay buffer with a leading seed dimension: every seed stores the same step count.

A transition is stored as one packed row ``(o_1..o_N, a_1..a_N, r_1..r_N, o'_1..o'_N)``:
writing a step is one copy, sampling a minibatch is one ``index_select`` (per-field
``gather`` calls cost ~18 % of an update round), and the first columns are already
the centralised critic's input ``x = (o_1..o_N, a_1..a_N)``.

History windows (:mod:`maddpgx.rl.history`) are not stored: every episode has the same length and
rows are added in step order, so the rows of a sampled row's past are found by index
(:meth:`ReplayBuffer.sample` with ``windows``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch

from maddpgx.rl.networks import consecutive


@dataclass
class Batch:
    """A minibatch, each field per agent in the fixed agent order, ``[S, B, dim]`` (views of one tensor)."""

    obs: list[torch.Tensor]
    actions: list[torch.Tensor]
    rewards: torch.Tensor  # [S, B, N]
    next_obs: list[torch.Tensor]
    critic_input: torch.Tensor  # [S, B, sum(obs_dims) + sum(act_dims)]: (o_1..o_N, a_1..a_N)
    next_obs_all: torch.Tensor  # [S, B, sum(obs_dims)]: (o'_1..o'_N)


@dataclass(frozen=True)
class RowLayout:
    """Where each field sits in a packed row ``(o_1..o_N, a_1..a_N, r_1..r_N, o'_1..o'_N)``, per agent
    in the fixed agent order; its columns before the rewards are the centralised critic's x."""

    obs: tuple[slice, ...]
    actions: tuple[slice, ...]
    rewards: slice
    next_obs: tuple[slice, ...]

    @classmethod
    def of(cls, obs_dims: Sequence[int], act_dims: int | Sequence[int]) -> RowLayout:
        """``act_dims``: each agent's action width, or one for all."""
        n, obs_total = len(obs_dims), sum(obs_dims)
        widths = [act_dims] * n if isinstance(act_dims, int) else list(act_dims)
        rewards = slice(obs_total + sum(widths), obs_total + sum(widths) + n)
        return cls(
            obs=consecutive(obs_dims),
            actions=consecutive(widths, obs_total),
            rewards=rewards,
            next_obs=consecutive(obs_dims, rewards.stop),
        )

    @property
    def obs_all(self) -> slice:
        """(o_1..o_N), the critic's first columns."""
        return slice(0, self.actions[0].start)

    @property
    def width(self) -> int:
        return self.next_obs[-1].stop


class ReplayBuffer:
    """Ring buffer of (x, a, r, x') for S seeds; there is no done flag (episodes only truncate)."""

    def __init__(
        self,
        num_seeds: int,
        capacity: int,
        obs_dims: Sequence[int],
        act_dims: int | Sequence[int],
        device: str,
        episode_length: int | None = None,
    ) -> None:
        self.capacity = capacity
        self.episode_length = episode_length  # needed only to rebuild history windows
        self.size = 0
        self.pos = 0
        self.added = 0  # rows ever added; beyond capacity the ring has overwritten old rows
        self.layout = RowLayout.of(obs_dims, act_dims)
        self.row_dim = self.layout.width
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
        """One transition per seed: obs[i] ``[S, obs_dim_i]``, actions[i] ``[S, act_dim_i]``, rewards ``[S, N]``."""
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
        layout = self.layout
        return Batch(
            obs=[rows[..., s] for s in layout.obs],
            actions=[rows[..., s] for s in layout.actions],
            rewards=rows[..., layout.rewards],
            next_obs=[rows[..., s] for s in layout.next_obs],
            critic_input=rows[..., : layout.rewards.start],
            next_obs_all=rows[..., layout.next_obs[0].start :],  # the last columns
        )

    def sample(self, idx: torch.Tensor, windows: Sequence[int] | None = None) -> Batch:
        """Gather rows ``idx`` ``[S, B]`` (each seed its own indices).

        With ``windows`` (a length per agent), agent j's ``obs`` and ``next_obs`` are its history
        windows of that length (``[S, B, K_j * d_j]``, newest first; its length 1 leaves them as they
        are); ``critic_input`` and ``next_obs_all`` keep the current observations."""
        flat = self.rows.view(-1, self.row_dim).index_select(0, (idx + self._seed_offsets).view(-1))
        batch = self.fields(flat.view(*idx.shape, self.row_dim))
        if windows is None or all(k == 1 for k in windows):
            return batch
        longest = max(windows)
        past = self._past(idx, longest - 1)  # [L, S, B] positions of lags 1..L, clamped
        past_obs = self.rows.view(-1, self.row_dim).index_select(0, (past + self._seed_offsets).view(-1))
        past_obs = past_obs.view(*past.shape, self.row_dim)
        for j, k in enumerate(windows):
            if k == 1:
                continue
            cols = self.layout.obs[j]
            older = [past_obs[lag, ..., cols] for lag in range(k - 1)]  # o_{t-1}, ..., o_{t-k+1}
            current, following = batch.obs[j], batch.next_obs[j]
            batch.obs[j] = torch.cat([current, *older], dim=-1)
            batch.next_obs[j] = torch.cat([following, current, *older[: k - 2]], dim=-1)
        return batch

    def _past(self, idx: torch.Tensor, lags: int) -> torch.Tensor:
        """Positions of rows 1..``lags`` steps before ``idx``, each clamped to its episode's first row and
        to the oldest row still stored: ``[lags, S, B]``."""
        if self.episode_length is None:
            raise ValueError("history windows need the buffer's episode_length")
        newest = self.added - 1  # the global index (rows ever added) of the row at pos - 1
        global_idx = newest - torch.remainder(self.pos - 1 - idx, self.capacity)
        step = torch.remainder(global_idx, self.episode_length)  # the row's step within its episode
        reach = torch.minimum(step, global_idx - (self.added - self.size))
        lag = torch.arange(1, lags + 1, device=idx.device).view(-1, 1, 1)
        return torch.remainder(idx - torch.minimum(lag, reach), self.capacity)

    def stored(self) -> Batch:
        """Views of everything stored so far ``[S, size, dim]``."""
        return self.fields(self.rows[:, : self.size])

