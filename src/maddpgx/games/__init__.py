"""MPE's competitive games beyond simple_tag (issue #42), each as B worlds of numpy arrays.

One module per game, each a vector twin of its mpe2 1.1.1 scenario, bit-identical to it (positions,
float32 observations, float64 rewards, resets): :mod:`.adversary` (physical deception,
``simple_adversary``), :mod:`.push` (keep-away, ``simple_push``), :mod:`.crypto` (covert
communication, ``simple_crypto``). :mod:`.physics` holds what mpe2's World does for all of them.
simple_tag's own twin is :mod:`maddpgx.vector_env`. ``env.scenario`` picks the game the trainer steps
(maddpgx.backends); :mod:`.params` writes each game's params file, :mod:`.measures` reads its logs.
"""

from __future__ import annotations

from maddpgx.games.adversary import VectorAdversary
from maddpgx.games.base import VectorGame
from maddpgx.games.crypto import VectorCrypto
from maddpgx.games.push import VectorPush

GAMES: dict[str, type[VectorGame]] = {
    "simple_adversary": VectorAdversary,
    "simple_push": VectorPush,
    "simple_crypto": VectorCrypto,
}

__all__ = ["GAMES", "VectorAdversary", "VectorCrypto", "VectorGame", "VectorPush"]
