"""MADDPGX's opponent approximator (paper section 3, Algorithm 1).

Agent i keeps one network N_{e_i,j} per tracked agent j, an MLP like the actor's,
mapping an observation (agent i's own, or agent j's with ``input: tracked``) to
agent j's action. It is trained with cross-entropy against the action j took
(MSE for continuous actions). Its output, detached, is appended to i's actor input:
for discrete actions the predicted action probabilities, for continuous the
predicted action.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch

from maddpgx.config import ApproximatorParams
from maddpgx.networks import StackedMLP, adam, log_softmax, softmax


def tracked_agents(owner: int, teams: Sequence[str], track: str) -> list[int]:
    """Indices of the agents that agent ``owner`` approximates, in the fixed agent order."""
    if track == "all":
        return [j for j in range(len(teams)) if j != owner]
    return [j for j in range(len(teams)) if teams[j] != teams[owner]]


class OpponentApproximator:
    def __init__(
        self,
        owner: int,
        tracked: list[int],
        params: ApproximatorParams,
        obs_dims: Sequence[int],
        act_dim: int,
        hidden: int,
        lr: float,
        continuous: bool,
        generators: Sequence[torch.Generator],
        device: str = "cpu",
    ) -> None:
        self.owner = owner
        self.tracked = tracked
        self.params = params
        self.continuous = continuous
        self.act_dim = act_dim
        self.nets = [StackedMLP(generators, self._in_dim(j, obs_dims), hidden, act_dim).to(device) for j in tracked]
        self.optimizer = adam([p for n in self.nets for p in n.parameters()], lr)

    @property
    def out_dim(self) -> int:
        return len(self.tracked) * self.act_dim

    def _in_dim(self, j: int, obs_dims: Sequence[int]) -> int:
        return obs_dims[self.owner] if self.params.input == "own" else obs_dims[j]

    def _input(self, j: int, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        return obs[self.owner] if self.params.input == "own" else obs[j]

    def raw(self, obs: Sequence[torch.Tensor]) -> list[torch.Tensor]:
        """Per tracked agent: logits (discrete) or predicted action in [0, 1] (continuous)."""
        outs = [net(self._input(j, obs)) for j, net in zip(self.tracked, self.nets, strict=True)]
        if self.continuous:
            outs = [(torch.tanh(o) + 1.0) * 0.5 for o in outs]
        return outs

    @torch.no_grad()
    def predict(self, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """m_i: the concatenated approximations ``[S, B, K * act_dim]``, detached."""
        outs = self.raw(obs)
        if not self.continuous:
            outs = [softmax(o) for o in outs]
        return torch.cat(outs, dim=-1)

    def loss(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """Per seed ``[S]``: summed over tracked agents, mean over the batch."""
        total = torch.zeros(obs[0].shape[0], device=obs[0].device)
        for j, out in zip(self.tracked, self.raw(obs), strict=True):
            taken = actions[j]
            if self.continuous:
                per_seed = (out - taken).pow(2).mean(dim=(1, 2))
            else:  # cross-entropy against the one-hot taken action
                per_seed = -(log_softmax(out) * taken).sum(-1).mean(1)
            total = total + per_seed
        return total

    def update(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """One Adam step on the summed per-seed losses (so seeds stay independent); returns them ``[S]``."""
        return step_together([self], obs, actions)[0]

    @torch.no_grad()
    def accuracy(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """Per seed and tracked agent ``[S, K]``: share of argmax predictions equal to the taken action."""
        accs = [
            (out.argmax(-1) == actions[j].argmax(-1)).float().mean(1)
            for j, out in zip(self.tracked, self.raw(obs), strict=True)
        ]
        return torch.stack(accs, dim=1)

    def state_dict(self) -> dict[str, object]:
        return {"nets": [n.state_dict() for n in self.nets], "optimizer": self.optimizer.state_dict()}

    def load_state_dict(self, state: dict[str, object]) -> None:
        for net, net_state in zip(self.nets, state["nets"], strict=True):  # type: ignore[call-overload]
            net.load_state_dict(net_state)
        self.optimizer.load_state_dict(state["optimizer"])  # type: ignore[arg-type]


def step_together(
    approximators: Sequence[OpponentApproximator], obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]
) -> list[torch.Tensor]:
    """One Adam step of each approximator on the same (obs, actions), with a single backward pass.

    Their parameters are disjoint, so the summed loss gives each one its own gradient;
    one backward costs far less than one per agent at every env step. Returns the losses ``[S]``.
    """
    losses = [ap.loss(obs, actions) for ap in approximators]
    for ap in approximators:
        ap.optimizer.zero_grad(set_to_none=True)
    torch.stack(losses).sum().backward()
    for ap in approximators:
        ap.optimizer.step()
    return [loss.detach() for loss in losses]
