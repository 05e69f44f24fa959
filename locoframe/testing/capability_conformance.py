"""The capability checks (part of :mod:`locoframe.testing.conformance`): every capability a
backend declares (:class:`~locoframe.backend.Capabilities`) works, and every one it does not
declare is refused with a :class:`~locoframe.backend.CapabilityError` (or, for the world, a
:class:`~locoframe.errors.ConfigError`) naming it, with nothing simulated.

* ``open_loop_rollout``: a pushed stretch gives the step loop's root poses, joint state and time
  bit for bit (docs/engines.md §2); a zero-step call returns empty arrays.
* ``foot_sensor_loads``: standing, the one call gives the generic path's loads
  (``foot_contacts``, ``link_frames``, the sensor kernel) bit for bit.
* ``engine_joint_torques``: finite torques (nj,) after a prepared step (the servo checks
  compare them with the law).
* ``world_changes``: each declared change is built once loaded and shows in the physics
  (gravity: the free-fall momentum rate; friction: the engine keeps stepping on it, the incline
  checks of :mod:`locoframe.testing.conformance_world` measure it; boxes: the robot stands on
  a box's top, :data:`BOX_HEIGHT_M` higher than on the floor within :data:`BOX_ATOL_M`).
* ``renderers``: each named renderer is registered by the backend's own distribution.

Keys of ``expected_failures``: ``capability_<name>`` for each name of :data:`CAPABILITY_NAMES`.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from locoframe.backend import Backend, Capabilities, CapabilityError
from locoframe.errors import ConfigError
from locoframe.registry import get_registry
from locoframe.robot import Robot
from locoframe.run import IDENTITY_QUAT, hold, place_standing
from locoframe.sensors import RobotSensors
from locoframe.testing.probes import MOMENTUM_RTOL
from locoframe.world import BOXES_CHANGE, FRICTION_CHANGE, GRAVITY_CHANGE, Box, World

CAPABILITY_NAMES = ("open_loop_rollout", "foot_sensor_loads", "engine_joint_torques",
                    "world_changes", "renderers")
ROLLOUT_STEPS = 120  # steps of the rollout check, a push of PUSH_N on the torso at PUSH_STEP
PUSH_STEP, PUSH_N = 40, np.array([15.0, -10.0, 5.0])
STAND_S = 0.3  # s of standing before the load and box checks
#: The box check: a box this high under the standing robot raises its root by as much, within
#: this (both stands settle into the same contact, so only the contact's creep differs).
BOX_HEIGHT_M, BOX_ATOL_M = 0.05, 1e-3
INCLINE_DEG = 10.0  # the gravity check's tilt


def _rollout_inputs(backend: Backend, robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """Targets swinging about the standing posture and one push, for ROLLOUT_STEPS steps."""
    n, nb = ROLLOUT_STEPS, len(backend.body_names)
    t = np.arange(n)[:, None] * backend.dt
    targets = robot.standing_joints + 0.05 * np.sin(2 * np.pi * 2.0 * t + np.arange(
        len(robot.roles)))
    targets = np.clip(targets, robot.joint_lower, robot.joint_upper)
    forces = np.zeros((n, nb, 3))
    forces[PUSH_STEP, backend.body_index(robot.spec.torso_link)] = PUSH_N
    return targets, forces


def check_open_loop_rollout(backend: Backend, robot: Robot) -> None:
    """Declared: the rollout is the step loop, bit for bit. Else refused, nothing done."""
    targets, forces = _rollout_inputs(backend, robot)
    nj, nb = targets.shape[1], forces.shape[1]
    place_standing(backend, robot)
    if not backend.capabilities.open_loop_rollout:
        assert backend.open_loop_rollout(np.empty((0, nj)), np.empty((0, nb, 3))) is None
        with pytest.raises(CapabilityError, match="open_loop_rollout"):
            backend.open_loop_rollout(targets, forces)
        assert backend.time == 0.0, "a refused rollout must not step"
        return
    empty = backend.open_loop_rollout(np.empty((0, nj)), np.empty((0, nb, 3)))
    assert empty[0].shape == (0, 3) and empty[1].shape == (0, 4) and backend.time == 0.0
    pos, quat = backend.open_loop_rollout(targets, forces)[:2]
    rolled = (backend.joint_state(), backend.time)
    place_standing(backend, robot)
    loop_pos, loop_quat = np.empty_like(pos), np.empty_like(quat)
    for i in range(len(targets)):
        backend.set_targets(targets[i])
        for b in np.flatnonzero(forces[i].any(axis=1)):
            backend.apply_force(int(b), forces[i, b])
        backend.step()
        loop_pos[i], loop_quat[i] = backend.base_pose()
    np.testing.assert_array_equal(pos, loop_pos)
    np.testing.assert_array_equal(quat, loop_quat)
    for a, b in zip(rolled[0], backend.joint_state(), strict=True):
        np.testing.assert_array_equal(a, b)
    assert rolled[1] == backend.time


def check_foot_sensor_loads(backend: Backend, robot: Robot) -> None:
    """Declared: standing, the one call gives the generic loads bit for bit. Else refused."""
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, STAND_S)
    sensors = RobotSensors(backend, robot)
    generic = sensors.contact_foot_loads()
    assert generic.sum() > 0, "standing loads the sensors"
    if not backend.capabilities.foot_sensor_loads:
        assert sensors.engine_foot_loads() is None
        with pytest.raises(CapabilityError, match="foot_sensor_loads"):
            backend.foot_sensor_loads((0, 1), np.zeros((2, 4, 2)), 1e-6, np.empty((2, 4)))
        return
    if any(any(f.sole_rpy) for f in robot.spec.feet):
        pytest.skip(f"{robot.name}: sole frames off the link frames use the generic path")
    fused = sensors.engine_foot_loads()
    assert fused is not None, "the one call must answer for a robot standing on its soles"
    np.testing.assert_array_equal(fused, generic)


def check_engine_joint_torques(backend: Backend, robot: Robot) -> None:
    """Declared: finite torques (nj,) after a prepared step. Else refused."""
    place_standing(backend, robot)
    backend.set_targets(robot.standing_joints)
    backend.prepare_snapshot()
    backend.step()
    if not backend.capabilities.engine_joint_torques:
        with pytest.raises(CapabilityError, match="engine_joint_torques"):
            backend.engine_joint_torques()
        return
    tau = backend.engine_joint_torques()
    assert tau.shape == (len(robot.roles),) and np.isfinite(tau).all()


def _changed(world: World, change: str) -> World:
    """``world`` with only ``change`` different."""
    if change == GRAVITY_CHANGE:
        return world.incline(INCLINE_DEG, "side")
    if change == FRICTION_CHANGE:
        return world.model_copy(update={"friction": 0.5 if world.friction != 0.5 else 0.7})
    box = Box(center=(0.0, 0.0, BOX_HEIGHT_M / 2), size=(1.0, 1.0, BOX_HEIGHT_M))
    return world.model_copy(update={"boxes": (*world.boxes, box)})


def _standing_height(backend: Backend, robot: Robot) -> float:
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, STAND_S)
    return float(backend.base_pose()[0][2])


def check_world_change(backend: Backend, robot: Robot, change: str) -> None:
    """Declared: ``set_world`` builds the change and the physics shows it. Else refused."""
    base = backend.base_world
    world = _changed(base, change)
    if change not in backend.capabilities.world_changes:
        with pytest.raises(ConfigError, match=change):
            backend.set_world(world)
        assert backend.world == base
        return
    flat_z = _standing_height(backend, robot) if change == BOXES_CHANGE else None
    try:
        backend.set_world(world)
        assert backend.world == world
        if change == BOXES_CHANGE:
            z = _standing_height(backend, robot)
            assert abs(z - flat_z - BOX_HEIGHT_M) <= BOX_ATOL_M, (z, flat_z)
            return
        backend.reset(robot.standing_joints, np.array([0.0, 0.0, 2.0]), IDENTITY_QUAT)
        backend.set_targets(robot.standing_joints)
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        m = snap.bodies.mass
        rate = (m[:, None] * snap.bodies.lin_acc).sum(0) / m.sum()  # in the air: gravity
        g = world.gravity_vector()
        assert np.linalg.norm(rate - g) <= MOMENTUM_RTOL * np.linalg.norm(g), (rate, g)
    finally:
        backend.set_world(base)
        place_standing(backend, robot)


def check_renderers(backend: Backend) -> None:
    """Each declared renderer is registered by the backend's own distribution."""
    reg = get_registry()
    found = reg.classes("renderers")
    for name in backend.capabilities.renderers:
        assert name in found, f"renderer {name!r} is not registered"
        assert reg.distribution(found[name])[0] == reg.distribution(type(backend))[0], name


class CapabilityChecks:
    """The capability checks, mixed into ``BackendConformance`` (its ``backend`` and
    ``robot`` fixtures and ``_maybe_xfail``)."""

    def test_capabilities_are_declared_and_described(self, backend: Backend) -> None:
        """The class declares them, the loaded backend's are within them, ``describe()``
        lists the instance's (as JSON)."""
        declared = type(backend).capabilities
        assert isinstance(declared, Capabilities)
        assert backend.capabilities.within(declared), (backend.capabilities, declared)
        described = json.loads(json.dumps(backend.describe()))["capabilities"]
        assert described == backend.capabilities.as_dict()

    @pytest.mark.parametrize("capability", ["open_loop_rollout", "foot_sensor_loads",
                                            "engine_joint_torques"])
    def test_capability_works_or_is_refused(self, request, backend: Backend, robot: Robot,
                                            capability: str) -> None:
        self._maybe_xfail(request, f"capability_{capability}")
        {"open_loop_rollout": check_open_loop_rollout,
         "foot_sensor_loads": check_foot_sensor_loads,
         "engine_joint_torques": check_engine_joint_torques}[capability](backend, robot)

    @pytest.mark.parametrize("change", [GRAVITY_CHANGE, FRICTION_CHANGE, BOXES_CHANGE])
    def test_world_change_works_or_is_refused(self, request, backend: Backend, robot: Robot,
                                              change: str) -> None:
        self._maybe_xfail(request, "capability_world_changes")
        check_world_change(backend, robot, change)

    def test_renderers_come_with_the_engine(self, request, backend: Backend) -> None:
        self._maybe_xfail(request, "capability_renderers")
        check_renderers(backend)
