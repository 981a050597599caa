"""MLPs whose parameters carry a leading stack dimension (one slice per seed).

``StackedMLP`` computes S independent two-hidden-layer ReLU networks with one
``baddbmm`` per layer: input ``[S, B, in]``, output ``[S, B, out]``. Slice s is
initialised from seed s's own generator, exactly as ``nn.Linear`` would
(U(-1/sqrt(fan_in), 1/sqrt(fan_in)) for weights and biases).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Sequence

import torch
import torch.nn.functional as F
from torch import nn

from maddpgx.rng import CounterRNG, derive_seed


def init_generators(run_seeds: Sequence[int], stream_extra: int) -> list[torch.Generator]:
    """One torch Generator per run seed for initialising one network."""
    gens = []
    for s in run_seeds:
        g = torch.Generator()
        g.manual_seed(derive_seed(s, "init", stream_extra))
        gens.append(g)
    return gens


class StackedMLP(nn.Module):
    """S copies of ``in -> hidden -> hidden -> out`` with ReLU, optional dropout after fc1 and fc2.

    Dropout is applied only when a mask RNG is passed to ``forward`` (gradient
    updates); acting and target networks pass none, so dropout is off there.
    """

    def __init__(
        self,
        generators: Sequence[torch.Generator],
        in_dim: int,
        hidden: int,
        out_dim: int,
        dropout_p: float = 0.0,
    ) -> None:
        super().__init__()
        weights, biases = [], []
        for fan_in, fan_out in [(in_dim, hidden), (hidden, hidden), (hidden, out_dim)]:
            bound = fan_in**-0.5
            weights.append(torch.stack([_uniform((fan_in, fan_out), bound, g) for g in generators]))
            biases.append(torch.stack([_uniform((1, fan_out), bound, g) for g in generators]))
        self._set(weights, biases, dropout_p)

    def _set(self, weights: Sequence[torch.Tensor], biases: Sequence[torch.Tensor], dropout_p: float) -> None:
        self.weights = nn.ParameterList([nn.Parameter(w) for w in weights])
        self.biases = nn.ParameterList([nn.Parameter(b) for b in biases])
        self.dropout_p = dropout_p
        self.hidden = weights[0].shape[-1]
        # Indexing a ParameterList costs more than a small baddbmm: keep the pairs in a tuple.
        # It holds the same Parameter objects, which load_state_dict and .to() update in place.
        self._layers = tuple(zip(self.weights, self.biases, strict=True))

    @classmethod
    def concat(cls, nets: Sequence[StackedMLP], in_dim: int, out_dim: int | None = None) -> StackedMLP:
        """One network whose stack is ``nets``' stacks one after another (their leading dims joined).

        A net with a narrower input gets zero weight rows for the padding columns: they add
        nothing to its output and get zero gradient, so they stay zero under Adam. With ``out_dim``, a
        net with a narrower output gets zero output columns (an approximator of agents of several action
        sizes), which its reader masks.
        """
        net = cls.__new__(cls)
        nn.Module.__init__(net)
        with torch.no_grad():
            first = [F.pad(n.weights[0], (0, 0, 0, in_dim - n.weights[0].shape[1])) for n in nets]
            weights = [torch.cat(first), torch.cat([n.weights[1] for n in nets])]
            biases = [torch.cat([n.biases[i] for n in nets]) for i in range(2)]
            if out_dim is None:
                weights.append(torch.cat([n.weights[2] for n in nets]))
                biases.append(torch.cat([n.biases[2] for n in nets]))
            else:
                weights.append(torch.cat([F.pad(n.weights[2], (0, out_dim - n.weights[2].shape[2])) for n in nets]))
                biases.append(torch.cat([F.pad(n.biases[2], (0, out_dim - n.biases[2].shape[2])) for n in nets]))
        net._set(weights, biases, nets[0].dropout_p)
        return net

    def forward(
        self, x: torch.Tensor, dropout_rng: CounterRNG | None = None, rows: slice | None = None
    ) -> torch.Tensor:
        """``rows``: compute with only those slices of the stack (a network sharing a larger one)."""
        return self._layers_from(x, 0, dropout_rng, rows)

    def forward_through_columns(
        self, x: torch.Tensor, columns: slice, values: torch.Tensor, dropout_rng: CounterRNG | None = None
    ) -> torch.Tensor:
        """The output for input ``x`` with ``x[..., columns] = values``, differentiable in ``values`` only.

        ``x`` (which must not need a gradient) is written in place. The actor step's critic input is
        the buffer's (o, a) with agent i's fresh action: the gradient of the first layer is computed
        for i's five columns only, not for all of them: the same dot products, bit-identical on the
        AVX-512 Xeon; an AVX2 EPYC's batched matmul sums them in another order (within 1.5e-8)."""
        x[..., columns] = values.detach()
        w, b = self._layers[0]
        h = _HiddenLayerByColumns.apply(x, values, w.detach(), b.detach(), columns)
        return self._layers_from(self._dropout(h, dropout_rng), 1, dropout_rng, None, detach=True)

    def _layers_from(
        self, x: torch.Tensor, first: int, dropout_rng: CounterRNG | None, rows: slice | None, detach: bool = False
    ) -> torch.Tensor:
        last = len(self._layers) - 1
        for i, (w, b) in enumerate(self._layers[first:], start=first):
            if rows is not None:
                w, b = w[rows], b[rows]
            if detach:  # the actor step: the critic's weights get no gradient
                w, b = w.detach(), b.detach()
            x = torch.baddbmm(b, x, w)
            if i < last:
                # In place: baddbmm's backward does not need its output, and a fresh
                # [S, B, hidden] allocation costs more than the ReLU itself.
                x = self._dropout(x.relu_(), dropout_rng)
        return x

    def _dropout(self, h: torch.Tensor, dropout_rng: CounterRNG | None) -> torch.Tensor:
        if dropout_rng is not None and self.dropout_p > 0.0:
            return h * dropout_rng.dropout_scale(self.dropout_p, *h.shape[1:])
        return h

    def target_copy(self) -> StackedMLP:
        """A frozen copy for use as a target network."""
        target = copy.deepcopy(self)
        for p in target.parameters():
            p.requires_grad_(False)
        return target


class _HiddenLayerByColumns(torch.autograd.Function):
    """relu(x @ w + b) of an input whose ``columns`` hold ``values``; the gradient goes to ``values`` only.

    Forward and backward are the ops autograd runs for ``baddbmm(b, x, w).relu_()``, but the input's
    gradient is the product with those rows of ``w`` only: the same dot products, whose order of
    summation the CPU's batched matmul may choose differently (README, "Seeds, batching and determinism")."""

    @staticmethod
    def forward(ctx, x, values, w, b, columns):  # type: ignore[override]
        out = torch.baddbmm(b, x, w).relu_()
        ctx.save_for_backward(w, out)
        ctx.columns = columns
        return out

    @staticmethod
    def backward(ctx, grad: torch.Tensor):  # type: ignore[override]
        w, out = ctx.saved_tensors
        d = torch.ops.aten.threshold_backward(grad, out, 0)
        return None, torch.bmm(d, w[:, ctx.columns].mT), None, None, None


def _uniform(shape: tuple[int, int], bound: float, g: torch.Generator) -> torch.Tensor:
    return (torch.rand(shape, generator=g) * 2.0 - 1.0) * bound


# torch's CPU softmax kernels are ~10x slower when the reduced dimension is the innermost
# and short (5 actions over [S, 1024, 5]); in the transposed layout they vectorise over
# the batch instead. Each seed's slice is laid out the same whatever S is.
def softmax(x: torch.Tensor) -> torch.Tensor:
    """Softmax over the last dimension (the actions)."""
    return torch.softmax(x.mT.contiguous(), dim=-2).mT


def log_softmax(x: torch.Tensor) -> torch.Tensor:
    """Log-softmax over the last dimension (the actions)."""
    return torch.log_softmax(x.mT.contiguous(), dim=-2).mT


def squash(x: torch.Tensor, signed: bool) -> torch.Tensor:
    """A continuous actor's (or approximator's) output as an action: (tanh + 1) / 2 in mpe2's
    [0, 1]; tanh in [-1, 1] (section 3's actor) when the env takes the vector as the force."""
    return torch.tanh(x) if signed else (torch.tanh(x) + 1.0) * 0.5


def one_hot_argmax(x: torch.Tensor) -> torch.Tensor:
    """The one-hot of the argmax over the last dimension, as float (cheaper than ``F.one_hot``)."""
    return torch.zeros_like(x).scatter_(-1, x.argmax(-1, keepdim=True), 1.0)


def consecutive(widths: Sequence[int], start: int = 0) -> tuple[slice, ...]:
    """The slices of fields of these widths laid side by side from ``start`` (a replay row's fields, an
    action's parts)."""
    slices = []
    for w in widths:
        slices.append(slice(start, start + w))
        start += w
    return tuple(slices)


def by_part(f, x: torch.Tensor, parts: Sequence[int]) -> torch.Tensor:
    """``f`` (softmax, log_softmax, one_hot_argmax) on each part of the last dimension on its own: an agent that
    moves and speaks in the original pathway has a move part and a speech part, each its own softmax
    (openai/maddpg's SoftMultiCategoricalPdType); one part is ``f`` itself."""
    if len(parts) == 1:
        return f(x)
    return torch.cat([f(x[..., cols]) for cols in consecutive(parts)], dim=-1)


# The smallest normal float32. Adam's second moments are 0 or at least this (denormals flush
# to zero in training processes; see train.configure_process).
_SMALLEST_NORMAL = float(torch.finfo(torch.float32).tiny)


class Adam(torch.optim.Adam):
    """``torch.optim.Adam`` (foreach, no weight decay, no amsgrad), bit for bit, with one change of
    speed: the square root of the second moments is taken of ``max(v, 1.2e-38)``.

    ``sqrt`` of an exact zero runs ~10x slower than of any other value on this CPU (1.1 ms against
    0.11 ms for 392 k floats), and weights that have never had a gradient (dead ReLUs, one-sample
    online steps) keep v = 0. Raising 0 (or a denormal) to the smallest normal leaves the step
    unchanged: sqrt(1.2e-38) / sqrt(1 - beta2) is below half an ulp of eps, so the denominator
    sqrt(v) / sqrt(1 - beta2^t) + eps rounds to eps exactly as before; every other v is untouched.
    The state (step, exp_avg, exp_avg_sq) is torch's, so checkpoints load either way.
    """

    def __init__(self, params: Iterable[torch.Tensor], lr: float) -> None:
        super().__init__(params, lr=lr, foreach=True)
        beta2, eps = self.defaults["betas"][1], self.defaults["eps"]
        if _SMALLEST_NORMAL**0.5 / (1.0 - beta2) ** 0.5 >= eps * 2.0**-25:  # half an ulp of eps, at least
            raise ValueError("Adam: eps too small for the zero-moment shortcut to be exact")
        self._denom: torch.Tensor | None = None  # the one-tensor step's denominator, kept between steps

    @torch.no_grad()
    def step(self, closure: None = None) -> None:  # type: ignore[override]
        for group in self.param_groups:
            params = [p for p in group["params"] if p.grad is not None]
            if not params:
                continue
            for p in params:
                if not self.state[p]:  # torch's lazy initialisation
                    self.state[p]["step"] = torch.tensor(0.0, dtype=torch.float32)
                    self.state[p]["exp_avg"] = torch.zeros_like(p, memory_format=torch.preserve_format)
                    self.state[p]["exp_avg_sq"] = torch.zeros_like(p, memory_format=torch.preserve_format)
            grads = [p.grad for p in params]
            states = [self.state[p] for p in params]
            exp_avgs = [st["exp_avg"] for st in states]
            exp_avg_sqs = [st["exp_avg_sq"] for st in states]
            steps = [st["step"] for st in states]
            (beta1, beta2), lr, eps = group["betas"], group["lr"], group["eps"]
            if len(self.param_groups) == 1 and len(params) == 1:
                self._step_one(params[0], states[0], beta1, beta2, lr, eps)
                continue
            # The ops and their order are torch's _multi_tensor_adam (capturable=False).
            torch._foreach_add_(steps, torch.tensor(1.0), alpha=1.0)
            torch._foreach_lerp_(exp_avgs, grads, 1 - beta1)
            torch._foreach_mul_(exp_avg_sqs, beta2)
            torch._foreach_addcmul_(exp_avg_sqs, grads, grads, 1 - beta2)
            step_size = [(lr / (1 - beta1 ** s.item())) * -1 for s in steps]
            bias_correction2_sqrt = [(1 - beta2 ** s.item()) ** 0.5 for s in steps]
            denom = torch._foreach_clamp_min(exp_avg_sqs, _SMALLEST_NORMAL)  # the one change
            torch._foreach_sqrt_(denom)
            torch._foreach_div_(denom, bias_correction2_sqrt)
            torch._foreach_add_(denom, eps)
            torch._foreach_addcdiv_(params, exp_avgs, denom, step_size)

    def _step_one(self, p: torch.Tensor, state: dict, beta1: float, beta2: float, lr: float, eps: float) -> None:
        """The same ops on one tensor (the online approximators' flat one, stepped at every env step),
        each the kernel its ``_foreach_`` form runs on a CPU, with the denominator written into a buffer
        kept between steps instead of a fresh one: a fresh 1.6 MB tensor a step is a page fault a page."""
        if self._denom is None or self._denom.shape != p.shape:
            self._denom = torch.empty_like(p)
        grad, exp_avg, exp_avg_sq, step = p.grad, state["exp_avg"], state["exp_avg_sq"], state["step"]
        step.add_(torch.tensor(1.0), alpha=1.0)
        exp_avg.lerp_(grad, 1 - beta1)
        exp_avg_sq.mul_(beta2).addcmul_(grad, grad, value=1 - beta2)
        t = step.item()
        denom = torch.clamp_min(exp_avg_sq, _SMALLEST_NORMAL, out=self._denom).sqrt_()
        denom.div_((1 - beta2**t) ** 0.5).add_(eps)
        p.addcdiv_(exp_avg, denom, value=(lr / (1 - beta1**t)) * -1)


def adam(params: Iterable[torch.Tensor], lr: float) -> Adam:
    """Adam with multi-tensor ("foreach") kernels: ~10 ops per step instead of ~10 per tensor.

    Not ``fused=True``: its SIMD tails round differently with the tensor's size, so a
    seed's numbers would depend on how many seeds share the batch.
    """
    return Adam(params, lr)


@torch.no_grad()
def soft_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """Polyak averaging: target <- tau * source + (1 - tau) * target."""
    for t, s in zip(target.parameters(), source.parameters(), strict=True):
        t.lerp_(s, tau)


@torch.no_grad()
def clip_grad_norm_per_seed(params: Sequence[torch.Tensor], max_norm: float) -> torch.Tensor:
    """Clip each seed's gradient (over all of a network's parameters) to ``max_norm``.

    ``torch.nn.utils.clip_grad_norm_`` would take one norm over all seeds and so
    couple them. Returns the per-seed norms before clipping.
    """
    grads = [p.grad for p in params if p.grad is not None]
    sq = torch.stack([g.pow(2).flatten(1).sum(1) for g in grads]).sum(0)
    norms = sq.sqrt()
    coef = (max_norm / (norms + 1e-6)).clamp(max=1.0)
    for g in grads:
        g.mul_(coef.view(-1, *([1] * (g.ndim - 1))))
    return norms
