"""The servo law shared by every backend, and the target filter in front of it.

tau = clip(kp (q* - q) - kd qd, ±tau_max), evaluated at the state at the start of the step.
Targets are clipped to the joint limits and rate-limited to the servo's velocity limit first.
"""

from __future__ import annotations

import numpy as np

from locoframe.robot import Robot


def servo_torque(q_target: np.ndarray, q: np.ndarray, qd: np.ndarray, kp: np.ndarray,
                 kd: np.ndarray, tau_max: np.ndarray) -> np.ndarray:
    """Servo torques (n,) for targets, angles and velocities (n,), joint convention."""
    return np.clip(kp * (q_target - q) - kd * qd, -tau_max, tau_max)


class TargetFilter:
    """Role targets -> joint targets: sign, joint limits, rate limit (velocity_limit · dt)."""

    def __init__(self, robot: Robot, dt: float, q_start: np.ndarray):
        self._sign = robot.sign
        self._lo, self._hi = robot.joint_lower, robot.joint_upper
        self._step = robot.velocity_limit * dt
        self._q = np.array(q_start, dtype=float)  # joint convention

    def __call__(self, role_targets: np.ndarray) -> np.ndarray:
        """Joint targets (n,) for role targets (n,)."""
        want = np.clip(self._sign * role_targets, self._lo, self._hi)
        self._q += np.clip(want - self._q, -self._step, self._step)
        return self._q
