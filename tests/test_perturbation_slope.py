"""The ``slope`` perturbation (locoframe/perturbations/slope.py): the incline is the world's
gravity, the robot stands on it, walking uphill is harder than on the flat."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.perturbations.slope import Slope
from locoframe.run import run
from locoframe.session import Session, make_controller, resolve_gait
from locoframe.world import GRAVITY, World


def test_world_is_the_incline_and_zero_changes_nothing() -> None:
    rng = np.random.default_rng(0)
    w = Slope({"angle_deg": 8.0, "direction": "down"}).world(World(), rng, None)
    a = math.radians(8.0)
    assert w.gravity == pytest.approx((GRAVITY * math.sin(a), 0.0, -GRAVITY * math.cos(a)))
    assert Slope({"angle_deg": 0.0}).world(World(), rng, None) == World()
    with pytest.raises(ValueError):
        Slope({"angle_deg": 60.0})


def test_the_imu_reads_the_incline_standing_on_it() -> None:
    """Standing (nearly still) on a 3° uphill incline, the accelerometer reads −g of the
    incline's world in the torso's axes, R^T (−g), not the flat world's R^T (0, 0, g): they
    differ by 2 g sin(1.5°) = 0.51 m/s²."""
    from locoframe.rotations import quat_to_matrix
    from locoframe.run import hold, place_standing
    from locoframe.sensors import RobotSensors

    with Session("mujoco", "hoap2") as s:
        b, robot = s.backend, s.robot
        b.set_world(Slope({"angle_deg": 3.0}).world(World(), None, robot))
        place_standing(b, robot)
        hold(b, robot.standing_joints, 2.0)
        sensors = RobotSensors(b, robot)
        sensors.imu()
        hold(b, robot.standing_joints, 1.0)  # the mean acceleration over 1 s: small
        accel = sensors.imu()["accel"]
        rot = quat_to_matrix(b.base_pose()[1])
        g = b.gravity
        b.set_world(World())
    assert np.allclose(accel, rot.T @ -g, atol=0.05)
    assert np.linalg.norm(accel - rot.T @ np.array([0, 0, GRAVITY])) > 0.4


def test_uphill_is_harder_than_flat() -> None:
    """The default gait walks less far up a 3° incline than on the flat in the same 6 s."""
    with Session("mujoco", "hoap2") as s:
        _, gait = resolve_gait(s.robot, None)
        out = []
        for deg in (0.0, 3.0):
            ctrl = make_controller("sine", s.robot, gait, {})
            out.append(run(s.backend, s.robot, ctrl, duration_s=6.0, seed=1,
                           perturbations=[Slope({"angle_deg": deg})]))
    assert out[1].fell or out[1].forward_m < out[0].forward_m
