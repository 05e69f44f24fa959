"""A MuJoCo backend narrows its declared capabilities for its settings, and refuses what it
then does not offer (real MuJoCo): no rollout with the velocity-limited servo, no one-call
load sensors with the elliptic cone."""

from __future__ import annotations

import numpy as np
import pytest
from locoframe_mujoco.backend import MujocoBackend

from locoframe.backend import CapabilityError
from locoframe.robot import Robot
from locoframe.testing.capability_conformance import (
    check_foot_sensor_loads,
    check_open_loop_rollout,
)


def _loaded(robot: Robot, settings: dict) -> MujocoBackend:
    be = MujocoBackend(settings)
    be.load(robot)
    return be


def test_the_default_settings_offer_what_the_class_declares(backend) -> None:
    assert backend.capabilities == MujocoBackend.capabilities
    assert backend.capabilities.open_loop_rollout and backend.capabilities.foot_sensor_loads


def test_velocity_limited_servo_has_no_rollout_and_refuses_one(robot) -> None:
    be = _loaded(robot, {"servo": "velocity-limited"})
    assert not be.capabilities.open_loop_rollout
    assert be.capabilities.within(MujocoBackend.capabilities)
    assert be.describe()["capabilities"]["open_loop_rollout"] is False
    check_open_loop_rollout(be, robot)  # the refusing side: None at n = 0, else the error
    nj, nb = len(robot.roles), len(be.body_names)
    with pytest.raises(CapabilityError, match=r"capabilities\.open_loop_rollout is False"):
        be.open_loop_rollout(np.zeros((2, nj)), np.zeros((2, nb, 3)))


def test_elliptic_cone_has_no_one_call_loads_and_the_generic_path_serves(robot) -> None:
    be = _loaded(robot, {"cone": "elliptic"})
    assert not be.capabilities.foot_sensor_loads and be.capabilities.open_loop_rollout
    check_foot_sensor_loads(be, robot)  # refused; RobotSensors reads the contacts instead
