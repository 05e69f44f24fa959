"""The ``terrain`` perturbation (locoframe/perturbations/terrain.py): boxes drawn from the
run's seed, and every engine's ground includes them (the robot stands on a box's top)."""

from __future__ import annotations

import numpy as np
import pytest

from locoframe.perturbations.terrain import Terrain
from locoframe.run import place_standing
from locoframe.session import Session
from locoframe.world import Box, World


def test_boxes_come_from_the_seed_and_the_layout() -> None:
    t = Terrain({"height_m": 0.02, "spacing_m": 0.1, "length_m": 1.0, "start_m": 0.2})
    a = t.world(World(), np.random.default_rng(5), None)
    b = t.world(World(), np.random.default_rng(5), None)
    c = t.world(World(), np.random.default_rng(6), None)
    assert a == b and a != c
    assert len(a.boxes) == 10
    xs = np.array([box.center[0] for box in a.boxes])
    assert np.all(np.abs(xs - (0.2 + 0.1 * np.arange(10))) <= 0.025 + 1e-12)
    assert all(box.size[2] == 0.02 and box.center[2] == 0.01 for box in a.boxes)
    assert all(abs(box.center[1]) <= 0.15 for box in a.boxes)
    assert Terrain({"height_m": 0.0}).world(World(), np.random.default_rng(5), None) == World()


@pytest.mark.parametrize("engine", ["mujoco", "pybullet", "dart"])
def test_the_robot_stands_on_a_box(engine) -> None:
    """Dropped 2 cm above a 3 cm box under both feet, the robot comes to rest on its top:
    root 3 cm above its standing height, its ground contacts at z = 0.03."""
    h = 0.03
    world = World(boxes=(Box(center=(0.0, 0.0, h / 2), size=(0.4, 0.4, h)),))
    with Session(engine, "hoap2") as s:
        b, robot = s.backend, s.robot
        b.set_world(world)
        z0 = robot.standing_base_height()
        b.reset(robot.standing_joints, np.array([0.0, 0.0, z0 + h + 0.02]),
                np.array([1.0, 0.0, 0.0, 0.0]))
        b.set_targets(robot.standing_joints)
        for _ in range(round(1.5 / b.dt)):
            b.step()
        z = b.base_pose()[0][2]
        contacts = b.contacts()
        place_standing(b, robot)  # placed on the box's top
        placed = b.base_pose()[0][2]
        b.set_world(World())
    assert z == pytest.approx(z0 + h, abs=2e-3)
    assert len(contacts.body) and np.allclose(contacts.position[:, 2], h, atol=2e-3)
    assert placed == pytest.approx(z0 + h, abs=1e-12)
