"""The faster HOAP-2 gaits of ``robots/hoap2/gaits/fast`` (docs/servo_and_gaits.md §16): valid
gait files inside Table 2.1 that record their search, and each walks 60 s on MuJoCo without a
fall, further than the shipped gait of its frequency it continued from."""

from __future__ import annotations

import pytest

from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import load_gait
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import load_backend, resolve_gait

ROBOT = load_robot(get_registry().robot_path("hoap2"))
FAST = sorted((ROBOT.gaits_dir / "fast").glob("mujoco-*hz.toml"))


def test_there_are_fast_gaits() -> None:
    assert FAST, "no robots/hoap2/gaits/fast/mujoco-<f>hz.toml"


@pytest.mark.parametrize("path", FAST, ids=[p.stem for p in FAST])
def test_the_file_records_its_search(path) -> None:
    gait = load_gait(path)  # inside Table 2.1 (load_gait checks the bounds)
    text = path.read_text()
    assert f"--frequency {gait.frequency_hz:g}" in text and "protocol continuation" in text
    assert "re-checked: 60 s, seed 0, no fall" in text


@pytest.mark.slow
@pytest.mark.skipif("mujoco" not in get_registry().classes("backends"), reason="no MuJoCo")
@pytest.mark.parametrize("path", FAST, ids=[p.stem for p in FAST])
def test_it_walks_60_s_further_than_the_gait_it_continued(path) -> None:
    gait = load_gait(path)
    shipped = resolve_gait(ROBOT, path.stem)[1]  # the same name, one folder up
    b = load_backend("mujoco", ROBOT)
    walks = {name: run(b, ROBOT, SineController({"gait": g}), duration_s=60.0,
                       seed=0) for name, g in (("fast", gait), ("shipped", shipped))}
    b.close()
    assert not walks["fast"].fell
    assert walks["fast"].forward_m > walks["shipped"].forward_m > 0
