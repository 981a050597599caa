"""Stacked networks: per-seed independence, dropout only when asked, per-seed clipping."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from maddpgx.rl.networks import StackedMLP, adam, clip_grad_norm_per_seed, init_generators
from maddpgx.rng import CounterRNG, open_unit


def test_slice_depends_only_on_its_seed():
    a = StackedMLP(init_generators([5, 9], 0), 6, 8, 3)
    b = StackedMLP(init_generators([9], 0), 6, 8, 3)
    for pa, pb in zip(a.parameters(), b.parameters(), strict=True):
        assert torch.equal(pa[1], pb[0])
    x = torch.randn(2, 4, 6)
    assert torch.equal(a(x)[1], b(x[1:])[0])


def test_dropout_active_only_with_a_mask_rng():
    net = StackedMLP(init_generators([0, 1], 0), 6, 32, 3, dropout_p=0.5)
    rng = CounterRNG([0, 1], "dropout")
    x = torch.randn(2, 10, 6)
    assert not torch.equal(net(x, rng), net(x, rng)), "two training forwards should differ"
    assert torch.equal(net(x), net(x)), "two acting forwards should agree"
    no_dropout = StackedMLP(init_generators([0, 1], 0), 6, 32, 3, dropout_p=0.0)
    assert torch.equal(no_dropout(x, rng), no_dropout(x))


def test_dropout_scale_drops_p_and_rescales():
    both = CounterRNG([3, 4], "dropout").dropout_scale(0.5, 64, 1001)
    alone = CounterRNG([4], "dropout").dropout_scale(0.5, 64, 1001)
    assert torch.equal(both[1], alone[0])
    assert set(torch.unique(both).tolist()) == {0.0, 2.0}
    assert abs(float((both == 0).float().mean()) - 0.5) < 0.005
    scale = CounterRNG([5], "dropout").dropout_scale(0.2, 200_000)
    assert abs(float((scale == 0).float().mean()) - 0.2) < 0.005
    assert abs(float(scale.mean()) - 1.0) < 0.01  # inverted dropout keeps the expectation


def test_uniform_draws_stay_strictly_inside_the_unit_interval():
    """Even the extreme hashes: a uniform of exactly 0 or 1 makes a Gumbel draw infinite."""
    u = open_unit(np.array([0, 1, 2**31, 2**32 - 2, 2**32 - 1], dtype=np.uint32))
    assert u.dtype == np.float32 and (u > 0).all() and (u < 1).all()
    assert np.isfinite(-np.log(-np.log(u))).all()


def test_counter_rng_is_per_seed_and_uniform():
    both = CounterRNG([3, 4], "explore").uniform(1000)
    alone = CounterRNG([4], "explore").uniform(1000)
    assert torch.equal(both[1], alone[0])
    assert not torch.equal(both[0], both[1])
    u = CounterRNG([7], "explore").uniform(200_000)
    assert 0.0 < float(u.min()) and float(u.max()) < 1.0
    assert abs(float(u.mean()) - 0.5) < 0.005
    counts = torch.bincount(CounterRNG([7], "replay").integers(5, 100_000)[0], minlength=5)
    assert int(counts.min()) > 19_000


def test_normal_draws_two_calls_in_one_pass():
    """normal_np hashes its Box-Muller pair at once: the numbers of two consecutive uniform calls."""
    at_once, one_by_one = (CounterRNG([3, 4], "explore", per_agent=4) for _ in range(2))
    for _ in range(3):
        u1, u2 = one_by_one.uniform_np(5), one_by_one.uniform_np(5)
        expected = np.sqrt(np.float32(-2.0) * np.log(u1)) * np.cos(np.float32(2.0 * np.pi) * u2)
        assert np.array_equal(at_once.normal_np(5), expected)
    assert at_once.counter == one_by_one.counter == 6


def test_grad_clip_is_per_seed():
    w = torch.nn.Parameter(torch.zeros(2, 3))
    w.grad = torch.tensor([[3.0, 4.0, 0.0], [0.03, 0.04, 0.0]])
    norms = clip_grad_norm_per_seed([w], 0.5)
    assert torch.allclose(norms, torch.tensor([5.0, 0.05]))
    assert torch.allclose(w.grad[0].norm(), torch.tensor(0.5), atol=1e-6)
    assert torch.allclose(w.grad[1], torch.tensor([0.03, 0.04, 0.0]))  # under the limit: untouched


@pytest.mark.parametrize("shapes", [[(3, 7, 5), (3, 1, 5), (11,)], [(4001,)]], ids=["foreach", "one tensor"])
@pytest.mark.parametrize("flush_denormal", [False, True])
def test_adam_matches_torch_adam_bit_for_bit(flush_denormal, shapes):
    """networks.Adam takes sqrt of max(v, smallest normal) for speed, and steps one tensor (the online
    approximators' flat one) op by op into a kept buffer; its steps stay torch's exactly, with gradients
    that are exactly zero for some weights (never moved) or tiny (denormal moments)."""
    gen = torch.Generator().manual_seed(0)
    ours = [torch.randn(s, generator=gen) for s in shapes]
    theirs = [p.clone() for p in ours]
    opt_ours = adam(ours, 0.01)
    opt_theirs = torch.optim.Adam(theirs, lr=0.01, foreach=True)
    torch.set_flush_denormal(flush_denormal)
    try:
        for step in range(60):
            for a, b in zip(ours, theirs, strict=True):
                g = torch.randn(a.shape, generator=gen) * (1e-21 if step % 3 else 1.0)
                g[..., :2] = 0.0  # never a gradient: v stays exactly 0
                a.grad, b.grad = g.clone(), g.clone()
            opt_ours.step()
            opt_theirs.step()
            assert all(torch.equal(a, b) for a, b in zip(ours, theirs, strict=True))
    finally:
        torch.set_flush_denormal(False)  # torch's default
    # The state is torch's: each optimizer loads the other's.
    torch.optim.Adam(theirs, lr=0.01, foreach=True).load_state_dict(opt_ours.state_dict())
    adam(ours, 0.01).load_state_dict(opt_theirs.state_dict())


@pytest.mark.parametrize("dropout_p", [0.0, 0.5])
def test_forward_through_columns_is_autograd_on_the_written_input(dropout_p):
    """The actor step's critic pass: the output is, bit for bit, that of writing the columns into a copy;
    the gradient for the written columns is that of differentiating the ordinary forward, to within the
    rounding of the first layer's 16-term dot products.

    Bit for bit only where the BLAS kernel sums the 5-column product as it sums the full one: so on the
    AVX-512 Xeon the grid was trained on, not on the AVX2 EPYC (MKL's sgemm_batch, whatever
    ATEN_CPU_CAPABILITY or MKL_CBWR says), where 371 of these 640 entries differ by at most 1.5e-8."""
    net = StackedMLP(init_generators([0, 1], 3), 20, 16, 1, dropout_p)
    gen = torch.Generator().manual_seed(1)
    x = torch.randn(2, 64, 20, generator=gen)
    values = torch.rand(2, 64, 5, generator=gen, requires_grad=True)
    rngs = [CounterRNG([0, 1], "dropout", 7) for _ in range(2)]
    written = x.clone()
    written[..., 10:15] = values
    expected = net(written, rngs[0] if dropout_p else None)
    (expected_grad,) = torch.autograd.grad(expected.sum(), values)
    out = net.forward_through_columns(x.clone(), slice(10, 15), values, rngs[1] if dropout_p else None)
    grad, *weights = torch.autograd.grad(out.sum(), [values, *net.parameters()], allow_unused=True)
    assert torch.equal(out, expected)
    rounding = net.hidden * torch.finfo(torch.float32).eps * expected_grad.abs().max().item()
    torch.testing.assert_close(grad, expected_grad, rtol=0.0, atol=rounding)
    assert all(g is None for g in weights)  # the critic's weights are not in the graph
