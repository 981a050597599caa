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


def add_contact_forces(
    force: np.ndarray, pos: np.ndarray, bodies: np.ndarray, dist_min: np.ndarray, is_self: np.ndarray
) -> None:
    """mpe2's pair loop, vectorised, into ``force`` ``[B, N, 2]`` of the movable bodies ``pos`` ``[B, N, 2]``
    from every colliding body ``bodies`` ``[B, E, 2]`` (the movable ones first, then fixed obstacles);
    ``dist_min`` ``[N, E]`` the sums of radii, ``is_self`` ``[N, E]`` each body's own column. For pair a < b
    mpe2 adds +f(p_a - p_b) to a and -f to b; -f(d) equals f(-d) bit for bit, so body j receives
    f(p_j - p_e) from every other body e, and mpe2's loop order hands them to j in increasing e. Only that
    summation stays a loop."""
    delta = pos[:, :, None, :] - bodies[:, None, :, :]
    dist = np.sqrt(np.sum(np.square(delta), axis=-1))
    penetration = np.logaddexp(0, -(dist - dist_min) / CONTACT_MARGIN) * CONTACT_MARGIN
    # A body's pair with itself has delta 0: dividing by 1 there gives a force of exactly +0.0,
    # and adding +0.0 leaves the running sum unchanged (the sum is never -0.0).
    f = CONTACT_FORCE * delta / np.where(is_self, 1.0, dist)[..., None] * penetration[..., None]
    for e in range(f.shape[2]):
        force += f[:, :, e]


def integrate_capped(pos: np.ndarray, vel: np.ndarray, force: np.ndarray, max_speed: np.ndarray) -> np.ndarray:
    """One step of the movable bodies with a maximum speed each (``max_speed`` ``[N]``): ``pos`` in place, the
    new velocities returned (mpe2's integrate_state, its speed cap included)."""
    pos += vel * DT
    vel = vel * (1 - DAMPING)
    vel += (force / 1.0) * DT
    speed = np.sqrt(np.square(vel[..., 0]) + np.square(vel[..., 1]))
    over = (speed > max_speed[None, :])[..., None]
    capped = vel / np.where(over, speed[..., None], 1.0) * max_speed[None, :, None]
    return np.where(over, capped, vel)


def boundary_penalty(x: np.ndarray) -> np.ndarray:
    """mpe2's boundary penalty of |coordinate| ``x``: 0 below 0.9, then linear to 1, then min(exp(2x - 2), 10).

    The exponent is capped at 3 (exp(3) > 10) so that exp never overflows: same values, no warning."""
    far = np.minimum(np.exp(np.minimum(2 * x - 2, 3.0)), 10)
    return np.where(x < 0.9, 0.0, np.where(x < 1.0, (x - 0.9) * 10, far))
