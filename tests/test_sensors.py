"""The robot's own sensors (the controller's observation) on every installed backend."""

from __future__ import annotations

import numpy as np
import pytest

from locoframe.controller import Observation
from locoframe.experiments.episode import hold, place_standing
from locoframe.registry import get_registry
from locoframe.sensors import RobotSensors

from .conftest import installed_backends


@pytest.fixture(scope="module", params=installed_backends())
def standing(request, hoap2):
    backend = get_registry().get("backends", request.param)()
    backend.load(hoap2)
    place_standing(backend, hoap2)
    hold(backend, hoap2.standing_joints, 2.0)
    yield backend
    backend.close()


def test_foot_loads_conserve_the_contact_load(standing, hoap2) -> None:
    """I6: the eight sensors carry the total normal contact force, split about evenly."""
    obs = Observation(RobotSensors(standing, hoap2))
    loads = obs.foot_loads
    total = standing.contacts().force[:, 2].sum()
    assert loads.sum() == pytest.approx(total, rel=1e-9)
    assert total == pytest.approx(hoap2.mass * 9.81, rel=0.01)
    assert loads[0].sum() == pytest.approx(loads[1].sum(), rel=0.05)  # symmetric stance


def test_imu_standing_reads_gravity_and_no_rotation(standing, hoap2) -> None:
    sensors = RobotSensors(standing, hoap2)
    sensors.imu()
    standing.step()
    imu = sensors.imu()
    np.testing.assert_allclose(imu["accel"], [0.0, 0.0, 9.81], atol=0.05)
    # the robot still rocks on its ankle servos (about 2 Hz, ±1 mm): ~0.01 rad/s of pitch rate
    np.testing.assert_allclose(imu["gyro"], 0.0, atol=0.05)
    np.testing.assert_allclose(np.abs(imu["orientation"][0]), 1.0, atol=1e-3)


def test_joint_encoders_in_role_convention(standing, hoap2) -> None:
    obs = Observation(RobotSensors(standing, hoap2))
    np.testing.assert_allclose(obs.q, hoap2.standing_roles, atol=0.02)


def test_inlined_sensor_loads_equal_the_reference(standing, hoap2) -> None:
    """The per-step sensor code matches analysis.load_sensors.sensor_loads."""
    from locoframe.analysis.load_sensors import sensor_loads

    sensors = RobotSensors(standing, hoap2)
    c = standing.contacts()
    for k, side in enumerate(("left", "right")):
        foot = hoap2.foot(side)
        body = standing.body_index(foot.link)
        sel = c.body == body
        pos, rot = standing.link_pose(body)
        xy = ((c.position[sel] - pos) @ rot)[:, :2] - np.asarray(foot.sole_center)[:2]
        fn = np.maximum((c.force[sel] * c.normal[sel]).sum(axis=1), 0.0)
        want = sensor_loads(xy, fn, np.asarray(foot.sensors))
        np.testing.assert_allclose(sensors.foot_loads()[k], want, rtol=1e-12, atol=1e-12)
