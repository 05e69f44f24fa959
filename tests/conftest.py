"""Shared fixtures."""

from __future__ import annotations

import pytest

from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot


@pytest.fixture(scope="session")
def hoap2() -> Robot:
    """The bundled HOAP-2."""
    return load_robot(get_registry().robot_path("hoap2"))


def installed_backends() -> list[str]:
    """Names of the backends whose plugins are installed."""
    return sorted(get_registry().classes("backends"))
