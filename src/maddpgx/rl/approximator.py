"""MADDPGX's opponent approximator (paper section 3, Algorithm 1).

Agent i keeps one network N_{e_i,j} per tracked agent j, an MLP like the actor's,
mapping an observation (agent i's own, or agent j's with ``input: tracked``) to
agent j's action. It is trained with cross-entropy against the action j took
(MSE for continuous actions). Its output, detached, is appended to i's actor input:
for discrete actions the predicted action probabilities, for continuous the
predicted action. With ``history: k`` it reads that observation's history window, the agent's
latest k observations (:mod:`maddpgx.rl.history`).

Vector actions (``env.action_input: force``): with ``explore: gumbel_soft`` the action taken is a
soft sample, a point of the simplex; the loss stays the cross-entropy against it, whose minimiser
is the expected soft sample, so the prediction softmax(output) estimates the mean vector j sends
(a soft label needs no other loss). A continuous tanh actor's action is in [-1, 1] plus unclipped
noise; the prediction is then tanh(output), trained by MSE, whose minimiser is j's mean action
(the noise averages out), where (tanh + 1) / 2 could not reach the negative half.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
import torch.nn.functional as F

from maddpgx.config import ApproximatorParams
from maddpgx.rl.history import latest
from maddpgx.rl.networks import StackedMLP, adam, by_part, consecutive, log_softmax, softmax, squash

# A padded logit: exp(MASKED - max) is exactly 0 in float32, and MASKED * 0 is 0 (where -inf would give NaN).
MASKED = -1e9


def tracked_agents(owner: int, teams: Sequence[str], track: str) -> list[int]:
    """Indices of the agents that agent ``owner`` approximates, in the fixed agent order. In a one-team
    (cooperative) game, which has no enemies, ``track: enemies`` tracks the allies, as ``all`` does."""
    if track == "all" or len(set(teams)) == 1:
        return [j for j in range(len(teams)) if j != owner]
    return [j for j in range(len(teams)) if teams[j] != teams[owner]]


class OpponentApproximator:
    """Agent i's networks N_{e_i,j}, one per tracked agent j, stacked into one ``StackedMLP``.

    Its leading dimension is (tracked agent, seed), tracked-agent-major, so one ``baddbmm``
    per layer serves all K networks and one optimizer step updates them: that matters for
    the online ("V") variant, which steps at every env step. A network whose input is
    narrower than the widest (a 14-dim prey observation beside 16-dim predator ones, with
    ``input: tracked``) reads it zero-padded; see ``StackedMLP.concat``.
    """

    def __init__(
        self,
        owner: int,
        tracked: list[int],
        params: ApproximatorParams,
        obs_dims: Sequence[int],
        act_dims: int | Sequence[int],
        hidden: int,
        lr: float,
        continuous: bool,
        generators: Sequence[torch.Generator],
        device: str = "cpu",
        signed: bool = False,
        act_parts: Sequence[tuple[int, ...]] | None = None,
    ) -> None:
        self.owner = owner
        self.tracked = tracked
        self.params = params
        self.continuous = continuous
        self.signed = signed  # continuous actions in [-1, 1] (tanh), not [0, 1]
        # Tracked agents of several action sizes (simple_world_comm's leader beside its followers) share one
        # stacked network of the widest output; a narrower one's extra logits are masked (MASKED) where read.
        self.act_dims = [act_dims if isinstance(act_dims, int) else act_dims[j] for j in tracked]
        self.act_dim = max(self.act_dims)
        self.uniform = len(set(self.act_dims)) == 1
        # A tracked agent that moves and speaks (the original pathway) has two parts, each its own softmax.
        self.parts = [tuple(act_parts[j]) if act_parts is not None else (d,) for j, d in zip(tracked, self.act_dims,
                                                                                             strict=True)]  # fmt: skip
        self.multi_part = any(len(p) > 1 for p in self.parts)
        if continuous and not self.uniform:
            raise ValueError("continuous approximators need tracked agents of one action size")
        self.num_seeds = len(generators)
        # Each network reads the history window of its input agent (maddpgx.rl.history): k observations.
        self.read = [owner if params.input == "own" else j for j in tracked]  # whose observations
        self.obs_dims = list(obs_dims)
        self.in_dims = [obs_dims[r] * params.history for r in self.read]
        # Built one after another from the same generators, as K separate networks would be.
        nets = [StackedMLP(generators, d, hidden, a) for d, a in zip(self.in_dims, self.act_dims, strict=True)]
        self.net = StackedMLP.concat(nets, max(self.in_dims), None if self.uniform else self.act_dim).to(device)
        # [K, 1, 1, act_dim]: 0 on each tracked agent's own logits, MASKED on the padding beyond them
        padded = [[0.0] * a + [MASKED] * (self.act_dim - a) for a in self.act_dims]
        self.mask = None if self.uniform else torch.tensor(padded, device=device).view(len(tracked), 1, 1, -1)
        # m_i's columns within the padded [K * act_dim] predictions, each tracked agent's own
        self._real = None if self.uniform else torch.tensor(
            [k * self.act_dim + c for k, a in enumerate(self.act_dims) for c in range(a)], device=device)
        self.rows: slice | None = None  # its rows of ``net`` when it shares one (see SharedApproximators)
        self.optimizer: torch.optim.Adam | None = adam(self.net.parameters(), lr)

    @property
    def out_dim(self) -> int:
        return sum(self.act_dims)

    def _input(self, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """``[K * S, B, in]``: each network's input, stacked along the leading dimension."""
        if self.params.input == "own":
            own = self.window(obs, self.owner)
            return own if len(self.tracked) == 1 else own.repeat(len(self.tracked), 1, 1)
        width = max(self.in_dims)
        return torch.cat([F.pad(x, (0, width - x.shape[-1])) for x in (self.window(obs, j) for j in self.tracked)])

    def window(self, obs: Sequence[torch.Tensor], agent: int) -> torch.Tensor:
        """Agent ``agent``'s latest ``history`` observations from its window in ``obs``."""
        return latest(obs[agent], self.obs_dims[agent], self.params.history)

    def raw(self, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """``[K, S, B, act_dim]``: logits (discrete) or the predicted action (continuous)."""
        return self._shaped(self.net(self._input(obs), rows=self.rows))

    def _shaped(self, out: torch.Tensor) -> torch.Tensor:
        out = out.view(len(self.tracked), self.num_seeds, *out.shape[1:])
        if self.continuous:
            return squash(out, self.signed)
        return out if self.mask is None else out + self.mask

    @torch.no_grad()
    def predict(self, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """m_i: the approximations ``[S, B, sum of the tracked agents' action sizes]`` in tracked-agent order,
        detached."""
        return self._shaped_predictions(self.net(self._input(obs), rows=self.rows), 1)

    def _by_part(self, f, out: torch.Tensor) -> torch.Tensor:
        """``f`` (softmax, log_softmax) on ``out`` ``[..., K, S, B, act_dim]`` per tracked agent and part of its
        action; beyond an agent's own width ``out`` itself (masked logits: what reads them multiplies by 0)."""
        if not self.multi_part:
            return f(out)
        per_agent = []
        for k, (width, parts) in enumerate(zip(self.act_dims, self.parts, strict=True)):
            x = out[..., k, :, :, :]
            per_agent.append(torch.cat([by_part(f, x[..., :width], parts), x[..., width:]], dim=-1))
        return torch.stack(per_agent, dim=-4)

    def _shaped_predictions(self, out: torch.Tensor, members: int) -> torch.Tensor:
        """``[G * K * S, B, act_dim]`` outputs of G such approximators -> their m_i ``[G * S, B, K * act_dim]``."""
        k, s = len(self.tracked), self.num_seeds
        out = out.view(members, k, s, *out.shape[1:])
        if self.mask is not None:
            out = out + self.mask
        if self.continuous:
            out = squash(out, self.signed)
        else:
            out = self._by_part(softmax, out)
            if self.multi_part and self.mask is not None:  # the padding's predictions are 0, as a softmax's
                out = out * (self.mask == 0)
        m = out.permute(0, 2, 3, 1, 4).reshape(members * s, out.shape[3], k * self.act_dim)
        return m if self._real is None else m.index_select(-1, self._real)

    def _taken(self, actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """``[K, S, B, act_dim]``: the tracked agents' actions, a narrower one zero-padded."""
        if self.uniform:
            return torch.stack([actions[j] for j in self.tracked])
        return torch.stack([F.pad(actions[j], (0, self.act_dim - actions[j].shape[-1])) for j in self.tracked])

    def loss(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """Per seed ``[S]``: summed over tracked agents, mean over the batch."""
        return self._loss(self.raw(obs), actions)

    def _loss(self, out: torch.Tensor, actions: Sequence[torch.Tensor]) -> torch.Tensor:
        taken = self._taken(actions)
        if self.continuous:
            return (out - taken).pow(2).mean(dim=(2, 3)).sum(0)
        # Cross-entropy against the one-hot taken action (the original pathway's: each part's against its soft
        # sample, summed).
        return -(self._by_part(log_softmax, out) * taken).sum(-1).mean(-1).sum(0)

    def update(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """One Adam step on the summed per-seed losses (so seeds stay independent); returns them ``[S]``."""
        if self.optimizer is None:
            raise RuntimeError("this approximator shares its network: step it through SharedApproximators")
        self.optimizer.zero_grad(set_to_none=True)
        loss = self.loss(obs, actions)
        loss.sum().backward()
        self.optimizer.step()
        return loss.detach()

    @torch.no_grad()
    def accuracy(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> torch.Tensor:
        """Per seed and tracked agent ``[S, K]``: share of argmax predictions equal to the taken action."""
        hits = self.raw(obs).argmax(-1) == self._taken(actions).argmax(-1)
        return hits.float().mean(-1).T

    def state_dict(self) -> dict[str, object]:
        """Its own rows of the network (and its optimizer, unless shared: that one the owner saves)."""
        rows = slice(None) if self.rows is None else self.rows
        state: dict[str, object] = {"net": {k: v[rows].clone() for k, v in self.net.state_dict().items()}}
        if self.optimizer is not None:
            state["optimizer"] = self.optimizer.state_dict()
        return state

    def load_state_dict(self, state: dict[str, object]) -> None:
        rows = slice(None) if self.rows is None else self.rows
        with torch.no_grad():
            for k, v in self.net.state_dict().items():
                v[rows] = state["net"][k]  # type: ignore[index]
        if self.optimizer is not None:
            self.optimizer.load_state_dict(state["optimizer"])  # type: ignore[arg-type]


@torch.no_grad()
def predict_stacked(
    net: StackedMLP, approximators: Sequence[OpponentApproximator], obs: Sequence[torch.Tensor]
) -> torch.Tensor:
    """Each approximator's ``predict(obs)``, one after another ``[G * S, B, K * act_dim]``, from ``net``: their
    networks stacked in that order (a SharedApproximators' own, or a copy). One forward for a team when acting."""
    out = net(_stacked_input(approximators, obs))
    return approximators[0]._shaped_predictions(out, len(approximators))


def _stacked_input(approximators: Sequence[OpponentApproximator], obs: Sequence[torch.Tensor]) -> torch.Tensor:
    """Their inputs one after another ``[G * K * S, B, in]``; with ``input: own``, one copy for all of them."""
    first = approximators[0]
    if any(a.params.input != "own" for a in approximators):
        return torch.cat([a._input(obs) for a in approximators])
    own = torch.stack([a.window(obs, a.owner) for a in approximators])  # [G, S, B, in]
    g, s, b, d = own.shape
    return own.unsqueeze(1).expand(g, len(first.tracked), s, b, d).reshape(-1, b, d)


class SharedApproximators:
    """Online approximators of several agents, stacked into one network with one optimizer.

    The online variant steps at every env step on batches of one transition per seed, where
    each torch op costs far more than its arithmetic. So the members' approximators are one
    stacked network whose parameters are views of one flat tensor, stepped by a hand-written
    forward and backward (the ops autograd would run, without its graph: ~20 ops a step) and
    one Adam step on the flat tensor. The rows are disjoint, so each member gets its own
    gradient, exactly as separate networks and optimizers would
    (``tests/test_learner.py::test_shared_online_approximators_step_as_separate_ones``).
    """

    def __init__(self, members: Sequence[OpponentApproximator]) -> None:
        first = members[0]
        shape = (first.in_dims, first.act_dims, first.parts, first.continuous, first.signed)
        if any((m.in_dims, m.act_dims, m.parts, m.continuous, m.signed) != shape for m in members):
            raise ValueError("shared approximators need the same tracked-agent shapes")
        assert first.optimizer is not None
        lr = first.optimizer.param_groups[0]["lr"]
        self.members = list(members)
        # Tracked agents that move and speak (the original pathway): each row's parts, as column slices of its
        # tracked agent's action, and which rows track it; None where every tracked agent has one part.
        self.parts: list[tuple[torch.Tensor, tuple[slice, ...]]] | None = None
        if first.multi_part:
            k, s = len(first.tracked), first.num_seeds
            tracked_of_row = (torch.arange(len(members) * k * s) // s) % k
            self.parts = [(torch.nonzero(tracked_of_row == j).squeeze(1), consecutive(first.parts[j]))
                          for j in range(k)]  # fmt: skip
        # [G, 1, act_dim]: every member's mask (see OpponentApproximator.mask), rows in the stack's order
        self.mask = None if first.mask is None else first.mask.view(len(first.tracked), 1, -1).repeat_interleave(
            first.num_seeds, 0).repeat(len(members), 1, 1)
        self.continuous = first.continuous
        self.signed = first.signed
        self.net = StackedMLP.concat([m.net for m in members], max(first.in_dims))  # the same output widths
        params = list(self.net.parameters())
        self.flat = torch.cat([p.detach().flatten() for p in params])
        self.flat.grad = torch.zeros_like(self.flat)
        grads: dict[int, torch.Tensor] = {}
        start = 0
        for p in params:  # each parameter now aliases its stretch of the flat tensor
            p.data = self.flat[start : start + p.numel()].view_as(p)
            grads[id(p)] = self.flat.grad[start : start + p.numel()].view_as(p)
            start += p.numel()
        self._grads = [grads[id(t)] for layer in self.net._layers for t in layer]  # (w1, b1, w2, b2, w3, b3)
        self.optimizer = adam([self.flat], lr)
        size = len(first.tracked) * first.num_seeds
        for g, m in enumerate(members):
            m.net, m.rows, m.optimizer = self.net, slice(g * size, (g + 1) * size), None

    def _by_part_step(self, z: torch.Tensor, taken: torch.Tensor, batch: int) -> tuple[torch.Tensor, torch.Tensor]:
        """The cross-entropy ``[G]`` and its gradient in z ``[G, B, act_dim]`` with a softmax per part of each row's
        tracked agent (autograd's log-softmax backward, part by part; the padding's gradient is 0)."""
        loss = torch.zeros(z.shape[0], dtype=z.dtype)
        dz = torch.zeros_like(z)
        for rows, slices in self.parts:  # type: ignore[union-attr]
            for cols in slices:
                log_p = torch.log_softmax(z[rows, :, cols], dim=-1)
                part = taken[rows, :, cols]
                loss[rows] += -(log_p * part).sum(-1).mean(-1)
                grad = part * (-1.0 / batch)
                dz[rows, :, cols] = grad - log_p.exp() * grad.sum(-1, keepdim=True)
        return loss, dz

    def step(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> list[torch.Tensor]:
        """One Adam step of every member on (obs, actions); returns each member's losses ``[S]``."""
        x = _stacked_input(self.members, obs)  # [G, B, in], G = members * K * S
        taken = torch.cat([m._taken(actions).flatten(0, 1) for m in self.members])  # [G, B, act_dim]
        batch = x.shape[1]
        with torch.no_grad():
            (w1, b1), (w2, b2), (w3, b3) = self.net._layers
            gw1, gb1, gw2, gb2, gw3, gb3 = self._grads
            h1 = torch.baddbmm(b1, x, w1).relu_()
            h2 = torch.baddbmm(b2, h1, w2).relu_()
            z = torch.baddbmm(b3, h2, w3)
            if self.mask is not None:  # the padding's logits out of the softmax (a constant: no gradient)
                z = z + self.mask
            if self.continuous and self.signed:  # MSE on tanh(z), mean over batch and action
                t = torch.tanh(z)
                diff = t - taken
                loss = diff.pow(2).mean(dim=(1, 2))
                dz = diff * (2.0 / (batch * z.shape[-1])) * (1.0 - t * t)
            elif self.continuous:  # MSE on (tanh(z) + 1) / 2, mean over batch and action
                t = torch.tanh(z)
                diff = (t + 1.0) * 0.5 - taken
                loss = diff.pow(2).mean(dim=(1, 2))
                dz = diff * (2.0 / (batch * z.shape[-1])) * 0.5 * (1.0 - t * t)
            elif self.parts is not None:  # a tracked agent that moves and speaks: a softmax per part
                loss, dz = self._by_part_step(z, taken, batch)
            else:  # cross-entropy against the one-hot taken action, mean over the batch
                log_p = torch.log_softmax(z.mT.contiguous(), dim=-2)  # the layout of networks.log_softmax
                loss = -(log_p.mT * taken).sum(-1).mean(-1)
                grad = (taken * (-1.0 / batch)).mT
                dz = torch._log_softmax_backward_data(grad, log_p, -2, log_p.dtype).mT
            # Backward through the three baddbmm layers and the in-place ReLUs, as autograd does. A weight's
            # gradient over a batch of one is an outer product: one product an entry, which bmm (a sum of
            # one term) and a broadcast multiply round alike, the multiply without bmm's per-matrix calls.
            outer = torch.mul if batch == 1 else torch.bmm
            outer(h2.mT, dz, out=gw3)
            torch.sum(dz, 1, keepdim=True, out=gb3)
            d2 = torch.ops.aten.threshold_backward(torch.bmm(dz, w3.mT), h2, 0)
            outer(h1.mT, d2, out=gw2)
            torch.sum(d2, 1, keepdim=True, out=gb2)
            d1 = torch.ops.aten.threshold_backward(torch.bmm(d2, w2.mT), h1, 0)
            outer(x.mT, d1, out=gw1)
            torch.sum(d1, 1, keepdim=True, out=gb1)
        self.optimizer.step()
        k = len(self.members[0].tracked)
        return list(loss.view(len(self.members), k, -1).sum(1).unbind(0))
