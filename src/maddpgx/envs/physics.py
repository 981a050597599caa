"""mpe2 1.1.1's World physics on arrays ``[B, N, 2]``, in mpe2's order of float operations.

What the games share: a discrete move's force (``SimpleEnv._set_action``: u = ±1 on one axis times
the sensitivity, 5.0 where an agent has no ``accel``), the contact force of two colliding bodies
(``World.get_collision_force``) and the integration (``World.integrate_state``: position with the
old velocity, ``v *= 1 - damping``, ``v += f / m * dt``; these games have no maximum speed).
"""

from __future__ import annotations

import numpy as np

DT, DAMPING, CONTACT_FORCE, CONTACT_MARGIN = 0.1, 0.25, 1e2, 1e-3
SENSITIVITY = 5.0  # SimpleEnv's for an agent whose accel is None
# Discrete action index -> u: no-op, -x, +x, -y, +y.
MOVES = np.array([[0.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])


def move_force(actions: np.ndarray, sensitivity: float = SENSITIVITY) -> np.ndarray:
    """``[B, N, 2]`` action forces of discrete moves ``[B, N]`` (mpe2 adds its zero noise, ``+ 0.0``)."""
    return MOVES[np.asarray(actions, dtype=np.int64)] * sensitivity + 0.0


def contact(pos_a: np.ndarray, pos_b: np.ndarray, dist_min: float) -> np.ndarray:
    """The force on body a from body b ``[B, 2]`` (b gets its negative), as mpe2 computes it."""
    delta = pos_a - pos_b
    dist = np.sqrt(np.sum(np.square(delta), axis=-1, keepdims=True))
    penetration = np.logaddexp(0, -(dist - dist_min) / CONTACT_MARGIN) * CONTACT_MARGIN
    return CONTACT_FORCE * delta / dist * penetration


def integrate(pos: np.ndarray, vel: np.ndarray, force: np.ndarray) -> None:
    """One step of the movable bodies ``[B, N, 2]`` in place (mass 1)."""
    pos += vel * DT
    vel *= 1 - DAMPING
    vel += (force / 1.0) * DT


def distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """mpe2's ``np.sqrt(np.sum(np.square(a - b)))`` over the last axis."""
    return np.sqrt(np.sum(np.square(a - b), axis=-1))
