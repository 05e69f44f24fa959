"""MuJoCo's one-call foot load sensors (``foot_sensor_loads``) equal the generic path
(``foot_contacts``, ``link_frames``, the sensor kernel) bit for bit at every step of a pushed
walk, and the feedback controller's run is unchanged by it (real MuJoCo)."""

from __future__ import annotations

import numpy as np
from locoframe_mujoco.backend import MujocoBackend

from locoframe.perturbations.push import RandomPush
from locoframe.robot import Robot
from locoframe.sensors import RobotSensors
from locoframe.session import make_controller, resolve_gait
from locoframe.testing.plans import run_episode


class _Compare:
    """After every step: the sensors through the one call and through the generic path."""

    def __init__(self, backend: MujocoBackend, robot: Robot):
        self.fused = RobotSensors(backend, robot)
        self.generic = RobotSensors(backend, robot)
        self.generic.backend = _Generic(backend)
        self.steps = self.loaded = 0

    def before_step(self, *a) -> None: ...

    def on_step(self, t, backend, controller) -> None:
        a, b = self.fused.foot_loads(), self.generic.foot_loads()
        assert np.array_equal(a, b), (t, a, b)
        self.steps += 1
        self.loaded += bool(a.any())


class _Generic:
    """The backend without its one-call path."""

    def __init__(self, backend: MujocoBackend):
        self._backend = backend

    def foot_sensor_loads(self, *a) -> bool:
        return False

    def __getattr__(self, name: str):
        return getattr(self._backend, name)


def test_one_call_loads_are_the_generic_path_at_every_step(backend, robot) -> None:
    cmp = _Compare(backend, robot)
    ctrl = make_controller("cpg", robot, resolve_gait(robot, None)[1],
                           {"feedback_gains": (0.01, 0.01)})
    run_episode(backend, robot, ctrl, duration_s=4.0, seed=1, observers=[cmp],
                perturbations=(RandomPush({"force_n": 5.0, "start_s": 2.0}),))
    assert cmp.steps == 4000 and cmp.loaded > 3000  # compared, with the feet loaded
    assert backend.foot_sensor_loads(cmp.fused._foot_bodies, cmp.fused._sensors_link, 1e-6,
                                     np.empty((2, 4)))  # the one call is taken here


def test_no_contacts_give_zero_loads(backend, robot) -> None:
    backend.reset(robot.standing_joints, np.array([0.0, 0.0, 1.0]),
                  np.array([1.0, 0.0, 0.0, 0.0]))  # a metre up: nothing touches
    out = np.full((2, 4), 7.0)
    sensors = RobotSensors(backend, robot)
    assert backend.foot_sensor_loads(sensors._foot_bodies, sensors._sensors_link, 1e-6, out)
    assert np.array_equal(out, np.zeros((2, 4)))
