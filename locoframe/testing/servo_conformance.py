"""The velocity-limited servo's conformance checks (part of :mod:`locoframe.testing.conformance`).

The law (:mod:`locoframe.servo`, docs/servo_and_gaits.md §11): the velocity command
v* = clip(P (q* - q), ±v_max), q at the step's start, is reached within ±tau_max. Over each
step, per joint, either the torque is at ±tau_max pushing toward v*, or the velocity reached
v*: exactly for an engine whose motor is a constraint (PyBullet, DART: |q̇ - v*| within
:data:`VELOCITY_SERVO_ATOL`), and as tau = kv (v* - q̇) for an engine whose motor is a stiff
implicit damper of gain kv (MuJoCo; the backend's ``velocity_servo_kv``), to rounding.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.backend import Backend
from locoframe.robot import Robot
from locoframe.run import IDENTITY_QUAT
from locoframe.servo import velocity_command

#: rad/s: a constraint motor's velocity against its command after a step, 0.5 % of the
#: HOAP-2's 5 rad/s (Bullet's iterative solver leaves up to 0.013 rad/s on the step that starts
#: a 5 rad/s jump and about 1e-3 rad/s after; DART's is exact).
VELOCITY_SERVO_ATOL = 0.025
TORQUE_ATOL = 1e-9  # N m: a saturated motor's torque against ±tau_max, and kv (v* - q̇)
#: The check: steps in the air (free fall), from the servo check's start posture toward each
#: joint's far limit less this margin (rad); by then the joints with room have reached v_max.
VELOCITY_STEPS = 80
VELOCITY_MARGIN = 0.05


def velocity_servo_check(backend: Backend, robot: Robot, start: np.ndarray) -> dict:
    """Run the check on a backend loaded with the velocity-limited servo; asserts per step,
    returns what it saw (joints saturated, joints at v_max at the end)."""
    lo, hi = robot.joint_lower, robot.joint_upper
    target = np.where(hi - start >= start - lo, hi - VELOCITY_MARGIN, lo + VELOCITY_MARGIN)
    backend.reset(start, np.array([0.0, 0.0, 2.0]), IDENTITY_QUAT)
    backend.set_targets(target)
    kv = backend.velocity_servo_kv
    tau_max, v_max, gain = robot.torque_limit, robot.velocity_limit, robot.spec.servo_gain
    saturated = np.zeros(len(start), dtype=bool)
    for k in range(VELOCITY_STEPS):
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        v_cmd = velocity_command(target, snap.q, gain, v_max)  # at the step's start
        q, qd = backend.joint_state()  # at its end
        tau = backend.engine_joint_torques()
        # a joint at its limit also takes the limit's impulse: checked off the limits only
        off = np.minimum(np.minimum(snap.q, q) - lo, hi - np.maximum(snap.q, q)) > (
            VELOCITY_MARGIN / 2)
        at_limit = (np.abs(np.abs(tau) - tau_max) <= TORQUE_ATOL) & (
            np.sign(tau) == np.sign(v_cmd - qd))
        assert np.all(np.abs(tau[off]) <= tau_max[off] + TORQUE_ATOL), (
            f"step {k}: beyond ±tau_max")
        if math.isinf(kv):
            reached = np.abs(qd - v_cmd) <= VELOCITY_SERVO_ATOL
        else:
            reached = np.abs(tau - kv * (v_cmd - qd)) <= TORQUE_ATOL * max(1.0, kv)
        np.testing.assert_allclose(snap.tau[off], tau[off], rtol=0, atol=TORQUE_ATOL,
                                   err_msg=f"step {k}: snapshot tau against the engine's")
        bad = off & ~(reached | at_limit)
        assert not bad.any(), (f"step {k}: joints {np.flatnonzero(bad).tolist()} neither at "
                               f"v* {v_cmd[bad]} (q̇ {qd[bad]}) nor at ±tau_max ({tau[bad]})")
        saturated |= at_limit & off
    q_end = backend.joint_state()[0]
    at_vmax = (np.abs(np.abs(qd) - v_max) <= VELOCITY_SERVO_ATOL + tau_max / kv) & (
        np.abs(target - q_end) * gain > v_max)
    return {"saturated": saturated, "at_vmax": at_vmax}


class VelocityServoChecks:
    """The velocity-limited servo's checks, mixed into ``BackendConformance``."""

    def test_velocity_limited_servo(self, request, robot: Robot) -> None:
        """Commanded toward their far limits in the air, the joints push at ±tau_max, then
        move at v_max; every step meets the law (module docstring)."""
        from locoframe.testing.probes import make_backend_with, servo_check_posture

        self._maybe_xfail(request, "velocity_servo")
        backend = make_backend_with(self.backend_name, robot, {"servo": "velocity-limited"})
        try:
            seen = velocity_servo_check(backend, robot, servo_check_posture(robot)[0])
        finally:
            backend.close()
        assert seen["saturated"].any(), "the torque limit must be reached"
        # the HOAP-2's joints have the room and torque for it within the check; other robots'
        # ranges, masses and limits vary, and they are held to the law of every step only
        want = len(robot.roles) // 2 if robot.name == "hoap2" else 0
        assert seen["at_vmax"].sum() >= want, (
            f"only joints {np.flatnonzero(seen['at_vmax']).tolist()} move at v_max")

    def test_pd_servo_is_the_default(self, robot: Robot) -> None:
        """Without a choice, a robot spec's servo is pd, and a backend says which it applies."""
        if robot.spec.servo != "pd":
            pytest.skip(f"{robot.name} chooses {robot.spec.servo}")
        from locoframe.testing.probes import make_backend_with

        backend = make_backend_with(self.backend_name, robot, {})
        try:
            assert backend.describe()["servo"].startswith("pd")
        finally:
            backend.close()
