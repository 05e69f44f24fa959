"""The World (locoframe/world.py, docs/physics.md §5): closed forms of the incline, the
generalised indicators against the flat ones, the declared changes, and the base world
restored between runs on every engine."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from locoframe.errors import ConfigError
from locoframe.perturbations.push import RandomPush
from locoframe.perturbations.slope import Slope
from locoframe.physics import fri, ground_com, residuals, zmp
from locoframe.run import hold, place_standing, run
from locoframe.session import Session, make_controller, resolve_gait
from locoframe.world import GRAVITY, Box, World

ENGINES = ["mujoco", "pybullet", "dart"]


def test_incline_gravity_is_the_closed_form() -> None:
    a = math.radians(12.0)
    up, down, side = (World().incline(12.0, d).gravity_vector() for d in ("up", "down", "side"))
    assert np.allclose(up, GRAVITY * np.array([-math.sin(a), 0, -math.cos(a)]), atol=1e-15)
    assert np.allclose(down, GRAVITY * np.array([math.sin(a), 0, -math.cos(a)]), atol=1e-15)
    assert np.allclose(side, GRAVITY * np.array([0, -math.sin(a), -math.cos(a)]), atol=1e-15)
    assert World().incline(12.0).slope_rad() == pytest.approx(a, abs=1e-12)
    assert World().flat and not World().incline(1.0).flat
    assert World().incline(0.0).flat  # sin 0 = 0, cos 0 = 1: the same gravity


def test_world_rejects_gravity_off_the_floor_and_flat_boxes() -> None:
    with pytest.raises(ValueError, match="z component"):
        World(gravity=(0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="edge"):
        Box(center=(0, 0, 0), size=(0.1, 0.0, 0.1))


def test_changes_and_ground_height() -> None:
    box = Box(center=(0.2, 0.0, 0.01), size=(0.04, 0.04, 0.02))
    w = World(friction=0.3, boxes=(box,))
    assert w.changes(World()) == {"friction", "boxes"}
    assert World().incline(5).changes(World()) == {"gravity"}
    assert w.ground_height(0.2, 0.01) == pytest.approx(0.02)
    assert w.ground_height(0.3, 0.0) == 0.0


@pytest.fixture(scope="module")
def mujoco_session():
    with Session("mujoco", "hoap2") as s:
        yield s


def _walk_snapshots(session: Session, n: int = 400) -> list:
    """Snapshots of a short sine walk (real engine, flat ground)."""
    b, robot = session.backend, session.robot
    _, gait = resolve_gait(robot, None)
    ctrl = make_controller("sine", robot, gait, {})
    place_standing(b, robot)
    hold(b, robot.standing_joints, 0.3)
    from locoframe.controller import Observation
    from locoframe.sensors import RobotSensors

    ctrl.reset(robot, np.random.default_rng(0), dt=b.dt, q0=robot.sign * b.joint_state()[0])
    obs, snaps = Observation(RobotSensors(b, robot)), []
    for k in range(n):
        obs.advance(k * b.dt)
        b.set_targets(robot.sign * ctrl.step(k * b.dt, obs))
        b.apply_force(b.body_index(robot.spec.torso_link), np.array([3.0, -2.0, 0.0]))
        b.prepare_snapshot()
        b.step()
        if k % 40 == 0:
            snaps.append(b.snapshot())
    return snaps


def test_generalised_formulas_equal_the_flat_ones_for_vertical_gravity(mujoco_session) -> None:
    """With gravity given as the vector (0, 0, −g), the incline forms of FRI, ZMP and the
    ground CoM equal the flat-ground formulas (to rounding)."""
    snaps = _walk_snapshots(mujoco_session)
    g = np.array([0.0, 0.0, -GRAVITY])
    for s in snaps:
        v = dataclasses.replace(s, gravity=g)
        for foot in (3, 9):
            assert np.allclose(fri(v, foot), fri(s, foot), atol=1e-12, rtol=0)
        assert np.allclose(zmp(v), zmp(s), atol=1e-12, rtol=0)
        assert np.array_equal(ground_com(s), ground_com(v)[:2]) or np.allclose(
            ground_com(v), ground_com(s), atol=1e-15)


def test_ground_com_lies_on_the_gravity_line(mujoco_session) -> None:
    s = _walk_snapshots(mujoco_session, 41)[-1]
    g = World().incline(20.0, "side").gravity_vector()
    p = ground_com(dataclasses.replace(s, gravity=g))
    from locoframe.physics import com

    c = com(s)
    t = -c[2] / g[2]  # G + t g reaches z = 0
    assert np.allclose(p, (c + t * g)[:2], atol=1e-15)


def test_set_world_refuses_what_the_engine_did_not_declare(mujoco_session) -> None:
    b = mujoco_session.backend
    declared = b.capabilities
    try:
        b.capabilities = dataclasses.replace(declared, world_changes=frozenset({"friction"}))
        with pytest.raises(ConfigError, match="gravity"):
            b.set_world(World().incline(3.0))
    finally:
        b.capabilities = declared


@pytest.mark.parametrize("engine", ENGINES)
def test_a_perturbed_world_is_undone_for_the_next_run(engine) -> None:
    """A pushed walk, a run on a 10° incline with 0.3 friction and boxes, the same pushed walk
    again: the two pushed walks are the same bits (the base world is rebuilt), and the middle
    run did walk on another world (its snapshot's gravity, a different result)."""
    from locoframe.perturbations.friction import Friction
    from locoframe.perturbations.terrain import Terrain

    with Session(engine, "hoap2") as s:
        _, gait = resolve_gait(s.robot, None)

        def walk(perts):
            ctrl = make_controller("sine", s.robot, gait, {})
            return run(s.backend, s.robot, ctrl, duration_s=1.5, seed=4,
                       perturbations=perts)

        push = {"force_n": 5.0, "start_s": 0.2}
        a = walk([RandomPush(push)])
        odd = walk([RandomPush(push), Slope({"angle_deg": 10.0}), Friction({"mu": 0.3}),
                    Terrain({"height_m": 0.01, "start_m": 0.05})])
        assert s.backend.world.boxes and not s.backend.world.flat
        b = walk([RandomPush(push)])
    assert s.backend.world == World()
    assert (a.forward_m, a.lateral_m, a.fall_time_s) == (b.forward_m, b.lateral_m, b.fall_time_s)
    assert a.perturbation_log == b.perturbation_log
    assert odd.forward_m != a.forward_m


@pytest.mark.parametrize("engine", ENGINES)
def test_static_residuals_hold_standing_on_an_incline(engine) -> None:
    """Standing on a 4° incline for 2 s (not yet still: the shared sway bounds): force balance
    and CoP = ZMP with the tilted gravity; with the flat-ground gravity instead the force
    balance is off by M g sin θ (the engine did tilt gravity)."""
    with Session(engine, "hoap2") as s:
        b, robot = s.backend, s.robot
        b.set_world(Slope({"angle_deg": 4.0}).world(World(), np.random.default_rng(), robot))
        place_standing(b, robot)
        hold(b, robot.standing_joints, 2.0)
        b.prepare_snapshot()
        b.step()
        snap = b.snapshot()
        r = residuals(snap)
        flat = residuals(dataclasses.replace(snap, gravity=None))
        b.set_world(World())
    assert snap.gravity is not None
    assert r.force_balance < 1e-3 and r.cop_zmp < 1e-3
    assert flat.force_balance == pytest.approx(2 * math.sin(math.radians(2.0)), rel=0.02)
