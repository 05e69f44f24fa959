"""The servo laws shared by every backend, and the target filter in front of it.

Two servo models (``servo`` in a robot spec, or the backend setting of the same name;
docs/servo_and_gaits.md §11):

- ``pd``: tau = clip(kp (q* - q) - kd qd, ±tau_max), evaluated at the state at the start of
  the step (:func:`servo_torque`);
- ``velocity-limited``: the Webots position-controlled motor. The velocity command
  v* = clip(P (q* - q), ±v_max) (:func:`velocity_command`, q at the step's start) is reached by
  the engine's implicit velocity motor within ±tau_max: after the step either q̇ = v* or the
  torque is at ±tau_max, with the sign of v* - q̇ (:func:`velocity_servo_holds`).

Targets are clipped to the joint limits and rate-limited to the servo's velocity limit first
(:class:`TargetFilter`). A backend that evaluates the law itself (PyBullet, DART) applies
:class:`ServoLaw`: the target screen (:data:`MAX_TARGET`), then the pd torques or the velocity
commands, from the state at the start of the step (docs/engines.md §1).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from locoframe.robot import Robot

#: Servo targets (rad) are refused when their vector is NaN, Inf or longer than this: MuJoCo's
#: mjMAXVAL, beyond which MuJoCo itself treats a control as bad (BADCTRL). A backend whose servo
#: law runs in Python screens ``targets @ targets < MAX_TARGET2`` before each step
#: (:meth:`ServoLaw.refuses`; docs/engines.md §1).
MAX_TARGET = 1.0e10
MAX_TARGET2 = MAX_TARGET**2


def servo_torque(q_target: np.ndarray, q: np.ndarray, qd: np.ndarray, kp: np.ndarray,
                 kd: np.ndarray, tau_max: np.ndarray) -> np.ndarray:
    """Servo torques (n,) for targets, angles and velocities (n,), joint convention.

    ``np.minimum(np.maximum(...))`` is ``np.clip`` without its Python wrapper (same values).
    """
    return np.minimum(np.maximum(kp * (q_target - q) - kd * qd, -tau_max), tau_max)


SERVO_MODELS = ("pd", "velocity-limited")


def servo_model(robot: Robot, chosen: str | None = None) -> str:
    """The servo model a backend applies: ``chosen`` (its ``servo`` setting) or the spec's."""
    return chosen or robot.spec.servo


def velocity_command(q_target: np.ndarray, q: np.ndarray, gain: float,
                     v_max: np.ndarray) -> np.ndarray:
    """Velocity commands (n,) of the velocity-limited servo: clip(P (q* - q), ±v_max)."""
    return np.minimum(np.maximum(gain * (q_target - q), -v_max), v_max)


def velocity_servo_holds(v_cmd: np.ndarray, qd_after: np.ndarray, tau: np.ndarray,
                         tau_max: np.ndarray, v_atol: float, tau_atol: float) -> np.ndarray:
    """Per joint (n,) bool: the velocity-limited law held over a step. Either the velocity
    command was reached (|q̇ - v*| <= v_atol) and the torque within its limit, or the torque
    is at its limit (within tau_atol) pushing toward the command."""
    reached = np.abs(qd_after - v_cmd) <= v_atol
    within = np.abs(tau) <= tau_max + tau_atol
    at_limit = (np.abs(np.abs(tau) - tau_max) <= tau_atol) & (
        np.sign(tau) == np.sign(v_cmd - qd_after))
    return within & (reached | at_limit)


class ServoLaw:
    """One robot's servo law under one servo model, as a backend evaluates it every step."""

    def __init__(self, robot: Robot, model: str):
        if model not in SERVO_MODELS:
            raise ValueError(f"servo model {model!r}: one of {SERVO_MODELS}")
        self.model = model
        #: whether the law gives velocity commands (velocity-limited) rather than torques (pd)
        self.velocity = model == "velocity-limited"
        self._kp, self._kd, self._tau_max = robot.kp, robot.kd, robot.torque_limit
        self._gain, self._v_max = robot.spec.servo_gain, robot.velocity_limit

    @staticmethod
    def refuses(targets: np.ndarray) -> bool:
        """Whether the targets (n,) are NaN, Inf or beyond :data:`MAX_TARGET` (one dot
        product: the law would turn Inf into ±tau_max, NaN into NaN)."""
        return not targets.dot(targets) < MAX_TARGET2

    def command(self, targets: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """pd: the torques :func:`servo_torque`; velocity-limited: the velocity commands
        :func:`velocity_command` (n,), from ``q``, ``qd`` at the step's start."""
        if self.velocity:
            return velocity_command(targets, q, self._gain, self._v_max)
        return servo_torque(targets, q, qd, self._kp, self._kd, self._tau_max)


class TargetFilter:
    """Role targets -> joint targets: sign, joint limits, rate limit (velocity_limit · dt).

    q ← q + clip(clip(sign · role, lo, hi) − q, ±step), per joint, in one compiled call (it runs
    every physics step; docs/timing.md §3): minima, maxima, sums and differences are exact, so
    the values are those of the numpy formula bit for bit (tests/test_servo.py). A NaN or ±Inf
    role target is not clipped into a valid joint target (the limits would turn Inf into a joint
    limit) but makes that joint's target NaN, from then on, which the backend refuses
    (docs/engines.md §1).
    """

    def __init__(self, robot: Robot, dt: float, q_start: np.ndarray):
        self._sign = robot.sign.astype(float)
        self._lo, self._hi = robot.joint_lower.astype(float), robot.joint_upper.astype(float)
        self._step = robot.velocity_limit * dt
        self._q = np.array(q_start, dtype=float)  # joint convention
        #: (sign, lo, hi, step) as rows (4, n), and the state: what a controller that runs the
        #: filter inside its own compiled step hands to :func:`_filter`
        self.kernel_arrays = (np.ascontiguousarray([self._sign, self._lo, self._hi,
                                                    self._step * np.ones_like(self._lo)]),
                              self._q)

    def __call__(self, role_targets: np.ndarray) -> np.ndarray:
        """Joint targets (n,) for role targets (n,); the array is the filter's own state."""
        _filter(self._sign, np.asarray(role_targets, dtype=float), self._lo, self._hi,
                self._step, self._q)
        return self._q

    def block(self, role_targets: np.ndarray, out: np.ndarray) -> None:
        """Rows (m, n) of role targets filtered in order into ``out`` (m, n), as m calls."""
        _filter_rows(self._sign, np.asarray(role_targets, dtype=float), self._lo, self._hi,
                     self._step, self._q, out)


@numba.njit(cache=True, nogil=True)
def _filter_rows(sign: np.ndarray, role: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                 step: np.ndarray, q: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover
    for r in range(role.shape[0]):
        _filter(sign, role[r], lo, hi, step, q)
        out[r] = q


@numba.njit(cache=True, nogil=True)
def _filter(sign: np.ndarray, role: np.ndarray, lo: np.ndarray, hi: np.ndarray,
            step: np.ndarray, q: np.ndarray) -> None:  # pragma: no cover - compiled
    for i in range(q.shape[0]):
        d = sign[i] * role[i]
        if not abs(d) < math.inf:  # NaN or ±Inf: this joint's target is NaN from now on
            q[i] = math.nan
            continue
        want = min(max(d, lo[i]), hi[i])
        q[i] += min(max(want - q[i], -step[i]), step[i])
