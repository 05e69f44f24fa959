"""The robot's own sensors (the controller's observation) on every installed backend."""

from __future__ import annotations

import numpy as np
import pytest

from locoframe.controller import Observation
from locoframe.registry import get_registry
from locoframe.run import hold, place_standing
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


@pytest.mark.parametrize("backend_name", installed_backends())
def test_cheap_foot_contacts_equal_the_full_decode_during_a_walk(backend_name, hoap2) -> None:
    """At every step of a pushed walk: ``foot_contacts`` = the feet's rows of ``contacts()``
    (same points, normal force = force · normal), and the per-step sensor loads = the reference
    :func:`sensor_loads` on the full decode."""
    from locoframe.analysis.load_sensors import sensor_loads
    from locoframe.perturbations.push import RandomPush
    from locoframe.run import run
    from locoframe.session import make_controller, resolve_gait

    backend = get_registry().get("backends", backend_name)()
    backend.load(hoap2)
    feet = [hoap2.foot(s) for s in ("left", "right")]
    bodies = tuple(backend.body_index(f.link) for f in feet)
    seen = {"steps": 0, "contacts": 0}

    class Compare:
        def before_step(self, t, b, c):
            pass

        def on_step(self, t, b, c):
            body, pos, fn = b.foot_contacts(bodies)
            full = b.contacts()
            keep = np.isin(full.body, bodies)
            order = np.lexsort((pos[:, 1], pos[:, 0], body))
            want = np.lexsort((full.position[keep][:, 1], full.position[keep][:, 0],
                               full.body[keep]))
            np.testing.assert_array_equal(body[order], full.body[keep][want])
            np.testing.assert_allclose(pos[order], full.position[keep][want], atol=1e-12)
            fn_full = (full.force[keep] * full.normal[keep]).sum(axis=1)
            np.testing.assert_allclose(fn[order], fn_full[want], rtol=1e-9, atol=1e-9)
            loads = RobotSensors(b, hoap2).foot_loads()
            for k, (foot, body_k) in enumerate(zip(feet, bodies, strict=True)):
                sel = full.body == body_k
                p, r = b.link_pose(body_k)
                xy = ((full.position[sel] - p) @ r)[:, :2] - np.asarray(foot.sole_center)[:2]
                f = np.maximum((full.force[sel] * full.normal[sel]).sum(axis=1), 0.0)
                ref = sensor_loads(xy, f, np.asarray(foot.sensors))
                np.testing.assert_allclose(loads[k], ref, rtol=1e-9, atol=1e-9)
            seen["steps"] += 1
            seen["contacts"] += len(body)

    _, gait = resolve_gait(hoap2, None)
    push = RandomPush({"force_n": 3.0, "start_s": 0.2, "pause_s": (0.0, 0.3)})
    run(backend, hoap2, make_controller("sine", hoap2, gait), duration_s=1.5, seed=3,
        perturbations=[push], observers=[Compare()])
    backend.close()
    assert seen["steps"] == 1500 and seen["contacts"] > 1500  # the feet did touch the ground
