"""The target filter (compiled) against its formula in numpy, bit for bit."""

from __future__ import annotations

import numpy as np

from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.servo import (
    MAX_TARGET,
    ServoLaw,
    TargetFilter,
    servo_model,
    velocity_command,
    velocity_servo_holds,
)


def _reference(sign, lo, hi, step, q, role):
    """q + clip(clip(sign role, lo, hi) - q, ±step); a non-finite target: NaN from then on."""
    d = sign * role
    q = np.where(np.isfinite(d), q, np.nan)
    return q + np.clip(np.clip(d, lo, hi) - q, -step, step)


def test_filter_is_the_clip_formula_bit_for_bit() -> None:
    robot = load_robot(get_registry().robot_path("hoap2"))
    dt = 1e-3
    rng = np.random.default_rng(5)
    n = len(robot.roles)
    q0 = robot.standing_joints
    f = TargetFilter(robot, dt, q0)
    sign, lo, hi = robot.sign.astype(float), robot.joint_lower, robot.joint_upper
    step = robot.velocity_limit * dt
    ref = q0.astype(float).copy()
    for k in range(400):
        role = robot.standing_roles + rng.normal(0, 0.5 if k % 7 else 5.0, n)  # jumps, limits
        if k == 300:
            role[3], role[5] = np.nan, np.inf
        ref = _reference(sign, lo, hi, step, ref, role)
        got = f(role)
        np.testing.assert_array_equal(got, ref)
    assert np.isnan(got[3]) and np.isnan(got[5]) and np.isfinite(np.delete(got, [3, 5])).all()
    fresh = TargetFilter(robot, dt, q0)
    moved = fresh(robot.standing_roles + 10.0) - q0  # far away: one rate step, no more
    np.testing.assert_allclose(np.abs(moved), step, rtol=1e-12)


def test_velocity_command_is_the_clamped_proportional_law() -> None:
    v_max = np.array([5.0, 5.0, 5.0, 2.0])
    q, target = np.array([0.0, 0.3, -1.0, 0.0]), np.array([0.1, 0.0, 1.0, -1.0])
    # P = 10: 1 rad/s, -3 rad/s, 20 -> 5 (clamped), -10 -> -2 (its own limit)
    np.testing.assert_array_equal(velocity_command(target, q, 10.0, v_max), [1.0, -3.0, 5.0, -2.0])


def test_velocity_law_holds_when_reached_or_pushing_at_the_limit() -> None:
    tau_max = np.full(4, 9.0)
    v_cmd = np.array([5.0, 5.0, 5.0, 5.0])
    qd = np.array([5.0, 3.0, 3.0, 3.0])  # reached; short of v*, three torques
    tau = np.array([2.0, 9.0, -9.0, 4.0])  # any; +limit toward v*; away from it; below limit
    np.testing.assert_array_equal(velocity_servo_holds(v_cmd, qd, tau, tau_max, 1e-3, 1e-9),
                                  [True, True, False, False])
    assert not velocity_servo_holds(v_cmd[:1], qd[:1], np.array([9.5]), tau_max[:1], 1e-3,
                                    1e-9)[0]  # reached, but beyond the limit


def test_servo_model_is_the_specs_unless_chosen() -> None:
    robot = load_robot(get_registry().robot_path("hoap2"))
    assert robot.spec.servo == "pd" and robot.spec.servo_gain == 10.0
    assert servo_model(robot) == "pd"
    assert servo_model(robot, "velocity-limited") == "velocity-limited"


def test_servo_law_is_the_written_out_law_and_screens_the_targets() -> None:
    """``ServoLaw`` (what PyBullet and DART apply): pd torques clip(kp (q* − q) − kd q̇,
    ±tau_max), velocity commands clip(P (q* − q), ±v_max); NaN, Inf and targets beyond
    MAX_TARGET refused, finite absurd ones within it not."""
    robot = load_robot(get_registry().robot_path("hoap2"))
    rng = np.random.default_rng(9)
    n = len(robot.roles)
    target, q, qd = (rng.normal(0, 2.0, n) for _ in range(3))
    pd = ServoLaw(robot, "pd")
    want = np.clip(robot.kp * (target - q) - robot.kd * qd, -robot.torque_limit,
                   robot.torque_limit)
    assert not pd.velocity and np.array_equal(pd.command(target, q, qd), want)
    assert (np.abs(want) == robot.torque_limit).any(), "some torques clipped"
    vel = ServoLaw(robot, "velocity-limited")
    v_want = np.clip(robot.spec.servo_gain * (target - q), -robot.velocity_limit,
                     robot.velocity_limit)
    assert vel.velocity and np.array_equal(vel.command(target, q, qd), v_want)
    for bad in (np.nan, np.inf, -np.inf, 2 * MAX_TARGET):
        t = target.copy()
        t[3] = bad
        assert pd.refuses(t) and vel.refuses(t), bad
    t = target.copy()
    t[3] = 0.5 * MAX_TARGET
    assert not pd.refuses(t) and not pd.refuses(target)
