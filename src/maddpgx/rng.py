"""Per-seed random streams, with no global state.

Every random number a run draws comes from its own run seed, so seed s's run does
not depend on which other seeds share the batch:

* numpy / torch seeds for set-up (network init, env worlds) come from
  :func:`derive_seed`, a ``SeedSequence`` of ``(run_seed, stream id)``;
* random numbers in the hot path (exploration, dropout masks, replay sampling,
  random agents) come from :class:`CounterRNG`: a stateless counter-based hash
  ``u = hash(key_s, counter, element index)``. One call draws for all seeds at
  once, with no Python loop over seeds, and its whole state is one integer.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

# Stream ids: appending is safe, renumbering changes every run's numbers.
STREAMS = {
    "env": 1,
    "init": 2,
    "explore": 3,
    "dropout": 4,
    "replay": 5,
    "random_agent": 6,
    "policy_noise": 7,
    "target_noise": 8,
}


def derive_seed(run_seed: int, stream: str, *extra: int) -> int:
    """A 32-bit seed for ``stream`` of run ``run_seed`` (extra ints: e.g. agent index)."""
    seq = np.random.SeedSequence([run_seed, STREAMS[stream], *extra])
    return int(seq.generate_state(1, dtype=np.uint32)[0])


_S15, _S16 = np.uint32(15), np.uint32(16)
_C1, _C2 = np.uint32(0x7FEB352D), np.uint32(0x846CA68B)
_GOLDEN = 0x9E3779B9


def _mix32(x: np.ndarray) -> np.ndarray:
    # "lowbias32" (C. Wellons): a 32-bit avalanche mixer; uint32 array products wrap modulo 2**32.
    x = x ^ (x >> _S16)
    x = x * _C1
    x = x ^ (x >> _S15)
    x = x * _C2
    return x ^ (x >> _S16)


def _mix32_int(x: int) -> int:
    """The same mixer on one Python int (for the call counter, which all seeds share)."""
    x &= 0xFFFFFFFF
    x ^= x >> 16
    x = (x * 0x7FEB352D) & 0xFFFFFFFF
    x ^= x >> 15
    x = (x * 0x846CA68B) & 0xFFFFFFFF
    return x ^ (x >> 16)


def open_unit(bits: np.ndarray) -> np.ndarray:
    """float32 strictly inside (0, 1) from uint32 hashes: 23 bits, offset by half a step.

    Not 24 bits: (2^24 - 1 + 0.5) / 2^24 rounds to exactly 1.0 in float32, and a uniform of 1
    makes a Gumbel draw infinite (then NaN through a softmax): at the paper's scale about once
    in 400 actor steps.
    """
    return ((bits >> np.uint32(9)).astype(np.float32) + np.float32(0.5)) * np.float32(2.0**-23)


class CounterRNG:
    """Uniform numbers for S seeds at once: ``uniform(*shape)`` returns ``[S, *shape]``.

    With ``per_agent=N`` every (seed, agent) pair has its own key and draws are
    ``[S, N, *shape]``: one call serves all agents of a step.

    Seed s's numbers depend only on its key, the call counter and the element's
    index within its own slice, never on the other seeds in the batch. The hash
    runs in numpy (cheap on small arrays); results are torch tensors on ``device``.
    """

    def __init__(
        self, run_seeds: Sequence[int], stream: str, *extra: int, device: str = "cpu", per_agent: int | None = None
    ):
        if per_agent is None:
            keys = [derive_seed(s, stream, *extra) for s in run_seeds]
            self.lead: tuple[int, ...] = (len(run_seeds),)
        else:
            keys = [derive_seed(s, stream, *extra, a) for s in run_seeds for a in range(per_agent)]
            self.lead = (len(run_seeds), per_agent)
        self.keys = np.array(keys, dtype=np.uint32)
        self.device = device
        self.counter = 0
        self._index_hash: dict[int, np.ndarray] = {}

    def _call_hash(self) -> int:
        """The next call's hash, which all seeds share (the counter moves on)."""
        step = self.counter
        self.counter += 1
        return _mix32_int(_mix32_int(step) ^ ((step >> 32) * _GOLDEN))

    def _index_hashes(self, n: int) -> np.ndarray:
        idx = self._index_hash.get(n)
        if idx is None:
            idx = self._index_hash[n] = _mix32(np.arange(n, dtype=np.uint32) * np.uint32(_GOLDEN))
        return idx

    def _bits(self, shape: Sequence[int]) -> np.ndarray:
        n = int(np.prod(shape)) if len(shape) else 1
        base = _mix32(self.keys ^ np.uint32(self._call_hash()))  # [S]: one value per seed and call
        bits = _mix32(self._index_hashes(n)[None, :] ^ base[:, None])
        return bits.reshape(*self.lead, *shape)

    def _bits_pair(self, shape: Sequence[int]) -> np.ndarray:
        """``[2, *lead, *shape]``: the next two calls' ``_bits``, the same numbers in half the numpy ops."""
        n = int(np.prod(shape)) if len(shape) else 1
        calls = np.array([self._call_hash(), self._call_hash()], dtype=np.uint32)
        base = _mix32(self.keys[None, :] ^ calls[:, None])  # [2, S]
        bits = _mix32(self._index_hashes(n)[None, None, :] ^ base[:, :, None])
        return bits.reshape(2, *self.lead, *shape)

    def _uniform(self, shape: Sequence[int]) -> np.ndarray:
        return open_unit(self._bits(shape))

    def _tensor(self, values: np.ndarray) -> torch.Tensor:
        return torch.from_numpy(values).to(self.device)

    # The transforms run in numpy too: on tensors this small, each torch op costs more than the
    # arithmetic, and the numbers are then the same on every device.
    def uniform(self, *shape: int) -> torch.Tensor:
        return self._tensor(self._uniform(shape))

    def gumbel(self, *shape: int) -> torch.Tensor:
        return self._tensor(self.gumbel_np(*shape))

    def gumbel_np(self, *shape: int) -> np.ndarray:
        return -np.log(-np.log(self._uniform(shape)))

    def normal(self, *shape: int) -> torch.Tensor:
        return self._tensor(self.normal_np(*shape))

    def normal_np(self, *shape: int) -> np.ndarray:
        # Box-Muller on two independent draws (two consecutive calls' uniforms).
        u1, u2 = open_unit(self._bits_pair(shape))
        return np.sqrt(np.float32(-2.0) * np.log(u1)) * np.cos(np.float32(2.0 * np.pi) * u2)

    def uniform_np(self, *shape: int) -> np.ndarray:
        return self._uniform(shape)

    def dropout_scale(self, p: float, *shape: int) -> torch.Tensor:
        """Inverted-dropout multipliers: 0 with probability ``p``, else ``1 / (1 - p)``.

        Masks are the largest draws (``[S, B, hidden]`` per layer and step), so each 32-bit hash
        gives two 16-bit draws and the comparison is on integers: P(drop) = round(p * 2^16) / 2^16
        (exactly p for p = 0.5).
        """
        n = int(np.prod(shape))
        bits16 = self._bits(((n + 1) // 2,)).view(np.uint16).reshape(len(self.keys), -1)[:, :n]
        threshold = np.uint16(min(round(p * 2**16), 2**16 - 1))
        scale = (bits16 >= threshold).astype(np.float32) * np.float32(1.0 / (1.0 - p))  # np.where is 10x slower
        return self._tensor(scale.reshape(*self.lead, *shape))

    def integers(self, high: int, *shape: int) -> torch.Tensor:
        """Integers in [0, high) for every seed, int64."""
        u = self._uniform(shape).astype(np.float64)
        return self._tensor(np.minimum((u * high).astype(np.int64), high - 1))
