"""Fixtures of the MuJoCo plugin's own tests (the conformance suite brings its own)."""

from __future__ import annotations

import pytest
from locoframe_mujoco.backend import MujocoBackend

from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot


@pytest.fixture(scope="module")
def robot() -> Robot:
    """The bundled HOAP-2."""
    return load_robot(get_registry().robot_path("hoap2"))


@pytest.fixture(scope="module")
def backend(robot: Robot) -> MujocoBackend:
    """One MuJoCo backend with the HOAP-2 loaded, shared by a module's tests."""
    be = MujocoBackend()
    be.load(robot)
    return be
