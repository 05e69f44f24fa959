"""The target filter (compiled) against its formula in numpy, bit for bit."""

from __future__ import annotations

import numpy as np

from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.servo import TargetFilter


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
