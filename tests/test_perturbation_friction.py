"""The ``friction`` perturbation (locoframe/perturbations/friction.py): the floor's μ reaches
each engine's contacts, as Coulomb's law says: on an incline of tan θ = 0.08 the standing robot
holds at μ = 0.2 and slides at μ = 0.05."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.perturbations.friction import Friction
from locoframe.run import hold, place_standing
from locoframe.session import Session
from locoframe.world import World


def test_world_has_the_floor_mu() -> None:
    assert Friction({"mu": 0.3}).world(World(), np.random.default_rng(), None).friction == 0.3
    with pytest.raises(ValueError):
        Friction({"mu": -0.1})


@pytest.mark.parametrize("engine", ["mujoco", "pybullet", "dart"])
def test_the_floor_mu_decides_sliding(engine) -> None:
    deg = math.degrees(math.atan(0.08))
    moved = {}
    with Session(engine, "hoap2") as s:
        b, robot = s.backend, s.robot
        for mu in (0.2, 0.05):
            world = Friction({"mu": mu}).world(World().incline(deg), None, robot)
            b.set_world(world)
            place_standing(b, robot)
            hold(b, robot.standing_joints, 0.2)
            x0 = b.base_pose()[0][0]
            hold(b, robot.standing_joints, 1.0)
            moved[mu] = x0 - b.base_pose()[0][0]
        b.set_world(World())
    assert abs(moved[0.2]) < 0.01, moved  # rocking only (PyBullet: 6 mm)
    assert moved[0.05] > 0.05, moved
