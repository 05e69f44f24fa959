"""MuJoCo's one-call foot load sensors (``foot_sensor_loads``) equal the generic path
(``foot_contacts``, ``link_frames``, the sensor kernel) bit for bit at every step of a pushed
walk, and the feedback controller's run is unchanged by it (real MuJoCo)."""

from __future__ import annotations

import numpy as np
from locoframe_mujoco.backend import MujocoBackend

from locoframe.perturbations.push import RandomPush
from locoframe.robot import Robot
from locoframe.run import hold, place_standing
from locoframe.sensors import RobotSensors
from locoframe.session import make_controller, resolve_gait
from locoframe.testing.plans import run_episode
from locoframe.world import Box, World


class _Compare:
    """After every step: the sensors through the engine's one call (the reader bound once)
    and through the generic path (``foot_contacts``, ``link_frames``, the kernel)."""

    def __init__(self, backend: MujocoBackend, robot: Robot):
        self.sensors = RobotSensors(backend, robot)
        self.steps = self.loaded = 0

    def before_step(self, *a) -> None: ...

    def on_step(self, t, backend, controller) -> None:
        a, b = self.sensors.engine_foot_loads(), self.sensors.contact_foot_loads()
        assert a is not None  # the one call is taken
        assert np.array_equal(a, b), (t, a, b)
        assert np.array_equal(self.sensors.foot_loads(), a)
        self.steps += 1
        self.loaded += bool(a.any())


def test_one_call_loads_are_the_generic_path_at_every_step(backend, robot) -> None:
    cmp = _Compare(backend, robot)
    ctrl = make_controller("cpg", robot, resolve_gait(robot, None)[1],
                           {"feedback_gains": (0.01, 0.01)})
    run_episode(backend, robot, ctrl, duration_s=4.0, seed=1, observers=[cmp],
                perturbations=(RandomPush({"force_n": 5.0, "start_s": 2.0}),))
    assert cmp.steps == 4000 and cmp.loaded > 3000  # compared, with the feet loaded
    assert backend.foot_sensor_loads(cmp.sensors._foot_bodies, cmp.sensors._sensors_link,
                                     1e-6, np.empty((2, 4)))  # the one call is taken here


def test_a_reader_bound_before_a_new_world_reads_the_new_model(backend, robot) -> None:
    """``set_world`` with other boxes compiles a new model: a reader bound before reads that
    one (through ``foot_sensor_loads``), not the data it was bound to."""
    sensors = RobotSensors(backend, robot)
    backend.set_world(World(boxes=(Box(center=(3.0, 3.0, 0.05), size=(0.1, 0.1, 0.1)),)))
    try:
        place_standing(backend, robot)
        hold(backend, robot.standing_joints, 0.3)
        a, b = sensors.engine_foot_loads(), sensors.contact_foot_loads()
        assert a is not None and np.array_equal(a, b)
        assert a.sum() > 0.5 * robot.mass * 9.81  # standing on the new model's floor
        fresh = RobotSensors(backend, robot).engine_foot_loads()
        assert fresh is not None and np.array_equal(a, fresh)
    finally:
        backend.set_world(backend.base_world)


def test_no_contacts_give_zero_loads(backend, robot) -> None:
    backend.reset(robot.standing_joints, np.array([0.0, 0.0, 1.0]),
                  np.array([1.0, 0.0, 0.0, 0.0]))  # a metre up: nothing touches
    out = np.full((2, 4), 7.0)
    sensors = RobotSensors(backend, robot)
    assert backend.foot_sensor_loads(sensors._foot_bodies, sensors._sensors_link, 1e-6, out)
    assert np.array_equal(out, np.zeros((2, 4)))
