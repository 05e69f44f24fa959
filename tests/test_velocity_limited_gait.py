"""The HOAP-2 gait found with the velocity-limited servo (robots/hoap2/gaits/velocity_limited):
a valid gait file, inside Table 2.1, that names its servo; it walks where pd falls (DART)."""

from __future__ import annotations

import pytest

from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import load_gait
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import load_backend

PATH = "gaits/velocity_limited/dart-0.75hz.toml"


def _hoap2():
    return load_robot(get_registry().robot_path("hoap2"))


def test_the_gait_file_loads_and_names_its_servo() -> None:
    robot = _hoap2()
    path = robot.directory / PATH
    gait = load_gait(path)
    assert gait.frequency_hz == 0.75
    assert "servo velocity-limited" in path.read_text()


@pytest.mark.skipif("dart" not in get_registry().classes("backends"), reason="no DART")
def test_it_stands_with_velocity_limited_servos_and_falls_with_pd() -> None:
    """5 s on DART: with the velocity-limited servo it is walking, with pd it falls (at 2.5 s
    in the 60 s re-check)."""
    robot = _hoap2()
    gait = load_gait(robot.directory / PATH)
    out = {}
    for servo in ("velocity-limited", "pd"):
        b = load_backend("dart", robot, {"servo": servo})
        out[servo] = run(b, robot, SineController({"gait": gait}), duration_s=5.0,
                         seed=0)
        b.close()
    assert not out["velocity-limited"].fell and out["velocity-limited"].forward_m > 0
    assert out["pd"].fell
