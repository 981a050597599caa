"""A replay buffer with a leading seed dimension: every seed stores the same step count."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch


@dataclass
class Batch:
    """A minibatch, each field per agent in the fixed agent order, ``[S, B, dim]``."""

    obs: list[torch.Tensor]
    actions: list[torch.Tensor]
    rewards: torch.Tensor  # [S, B, N]
    next_obs: list[torch.Tensor]


class ReplayBuffer:
    """Ring buffer of (x, a, r, x') for S seeds; there is no done flag (episodes only truncate)."""

    def __init__(self, num_seeds: int, capacity: int, obs_dims: Sequence[int], act_dim: int, device: str) -> None:
        self.capacity = capacity
        self.size = 0
        self.pos = 0

        def alloc(dim: int) -> torch.Tensor:
            return torch.zeros(num_seeds, capacity, dim, dtype=torch.float32, device=device)

        self.obs = [alloc(d) for d in obs_dims]
        self.next_obs = [alloc(d) for d in obs_dims]
        self.actions = [alloc(act_dim) for _ in obs_dims]
        self.rewards = alloc(len(obs_dims))

    def add(
        self,
        obs: Sequence[torch.Tensor],
        actions: Sequence[torch.Tensor],
        rewards: torch.Tensor,
        next_obs: Sequence[torch.Tensor],
    ) -> None:
        """One transition per seed: obs[i] ``[S, obs_dim_i]``, actions[i] ``[S, act_dim]``, rewards ``[S, N]``."""
        p = self.pos
        for i in range(len(self.obs)):
            self.obs[i][:, p] = obs[i]
            self.next_obs[i][:, p] = next_obs[i]
            self.actions[i][:, p] = actions[i]
        self.rewards[:, p] = rewards
        self.pos = (p + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def state_dict(self) -> dict[str, object]:
        """The stored part only (a checkpoint need not hold the empty tail)."""
        n = self.size
        return {
            "size": n,
            "pos": self.pos,
            "obs": [t[:, :n].clone() for t in self.obs],
            "next_obs": [t[:, :n].clone() for t in self.next_obs],
            "actions": [t[:, :n].clone() for t in self.actions],
            "rewards": self.rewards[:, :n].clone(),
        }

    def load_state_dict(self, state: dict[str, object]) -> None:
        n = int(state["size"])  # type: ignore[call-overload]
        if n > self.capacity:
            raise ValueError(f"the saved buffer holds {n} transitions, more than the capacity {self.capacity}")
        self.size, self.pos = n, int(state["pos"])  # type: ignore[call-overload]
        for name in ("obs", "next_obs", "actions"):
            for dst, src in zip(getattr(self, name), state[name], strict=True):  # type: ignore[call-overload]
                dst[:, :n] = src
        self.rewards[:, :n] = state["rewards"]

    def sample(self, idx: torch.Tensor) -> Batch:
        """Gather rows ``idx`` ``[S, B]`` (each seed its own indices)."""

        def take(t: torch.Tensor) -> torch.Tensor:
            return torch.gather(t, 1, idx.unsqueeze(-1).expand(-1, -1, t.shape[-1]))

        return Batch(
            obs=[take(t) for t in self.obs],
            actions=[take(t) for t in self.actions],
            rewards=take(self.rewards),
            next_obs=[take(t) for t in self.next_obs],
        )
