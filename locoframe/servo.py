"""The servo law shared by every backend, and the target filter in front of it.

tau = clip(kp (q* - q) - kd qd, ±tau_max), evaluated at the state at the start of the step.
Targets are clipped to the joint limits and rate-limited to the servo's velocity limit first.
"""

from __future__ import annotations

import math

import numpy as np

from locoframe.robot import Robot


def servo_torque(q_target: np.ndarray, q: np.ndarray, qd: np.ndarray, kp: np.ndarray,
                 kd: np.ndarray, tau_max: np.ndarray) -> np.ndarray:
    """Servo torques (n,) for targets, angles and velocities (n,), joint convention.

    ``np.minimum(np.maximum(...))`` is ``np.clip`` without its Python wrapper (same values).
    """
    return np.minimum(np.maximum(kp * (q_target - q) - kd * qd, -tau_max), tau_max)


class TargetFilter:
    """Role targets -> joint targets: sign, joint limits, rate limit (velocity_limit · dt).

    Per step it is seven in-place ufunc calls on preallocated arrays (the same values as the
    two ``np.clip`` of the formula, without their wrapper or any allocation) and one dot
    product: a NaN or ±Inf role target is not clipped into a valid joint target (the limits
    would turn Inf into a joint limit) but makes that joint's target NaN, from then on, which
    the backend refuses (docs/engines.md §1).
    """

    def __init__(self, robot: Robot, dt: float, q_start: np.ndarray):
        self._sign = robot.sign.astype(float)
        self._lo, self._hi = robot.joint_lower.astype(float), robot.joint_upper.astype(float)
        self._step = robot.velocity_limit * dt
        self._neg_step = -self._step
        self._q = np.array(q_start, dtype=float)  # joint convention
        self._d = np.empty_like(self._q)

    def __call__(self, role_targets: np.ndarray) -> np.ndarray:
        """Joint targets (n,) for role targets (n,); the array is the filter's own state."""
        d, q = self._d, self._q
        np.multiply(self._sign, role_targets, out=d)
        if not d.dot(d) < math.inf:  # NaN or ±Inf (or beyond 1e154): those joints go NaN
            np.copyto(q, math.nan, where=~np.isfinite(d))
        np.maximum(d, self._lo, out=d)
        np.minimum(d, self._hi, out=d)  # want = clip(sign * role, lo, hi)
        np.subtract(d, q, out=d)
        np.maximum(d, self._neg_step, out=d)
        np.minimum(d, self._step, out=d)  # clip(want - q, ±step)
        np.add(q, d, out=q)
        return q
