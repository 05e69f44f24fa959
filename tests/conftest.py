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


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """``LOCOFRAME_TEST_BACKENDS=mujoco,...`` (``make test-fast``): tests parametrized over
    engines run only on those named; the others are deselected."""
    import os

    wanted = os.environ.get("LOCOFRAME_TEST_BACKENDS")
    if not wanted:
        return
    keep = set(wanted.split(","))
    others = set(installed_backends()) - keep
    selected, deselected = [], []
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", {})
        hit = any(isinstance(v, str) and v in others for v in params.values())
        (deselected if hit else selected).append(item)
    if deselected:
        config.hook.pytest_deselected(items=deselected)
        items[:] = selected
