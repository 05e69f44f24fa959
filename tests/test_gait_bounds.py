"""A robot's gait bounds: Table 2.1 for the HOAP-2, the hip roll scaled by sway geometry for
other robots, or the spec's own (docs/servo_and_gaits.md §9)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest

from locoframe.controllers.gait_bounds import (
    HOAP2_LEG_M,
    HOAP2_SWAY_RATIO,
    froude_frequency,
    gait_bounds,
    leg_geometry,
)
from locoframe.controllers.sine import robot_gait_defaults
from locoframe.controllers.sine_gait import BOUNDS, DEG, SineGait
from locoframe.errors import ConfigError
from locoframe.experiments.gait_search import search_bounds
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot


def _robot(name: str) -> Robot:
    return load_robot(get_registry().robot_path(name))


def _with_gait_table(tmp_path: Path, table: str) -> Robot:
    """The HOAP-2 with ``table`` appended to its spec."""
    dst = tmp_path / "robot"
    shutil.copytree(_robot("hoap2").directory, dst)
    spec = dst / "robot.toml"
    spec.write_text(spec.read_text() + "\n" + table + "\n")
    return load_robot(spec)


def test_hoap2_geometry_and_its_bounds_are_table_2_1() -> None:
    """The HOAP-2's hips sit at y = ±0.039 m above straight vertical legs (its data sheet), so
    the half spacing of its soles is 0.039 m; its bounds are Table 2.1's exactly."""
    hoap2 = _robot("hoap2")
    half_width, leg = leg_geometry(hoap2)
    assert half_width == pytest.approx(0.039, abs=1e-9)
    assert leg == pytest.approx(HOAP2_LEG_M, abs=5e-5)
    assert half_width / leg == pytest.approx(HOAP2_SWAY_RATIO, abs=5e-5)
    assert gait_bounds(hoap2) == BOUNDS
    assert froude_frequency(hoap2, 0.75) == pytest.approx(0.75, rel=1e-3)


def test_other_robots_scale_the_hip_roll_only() -> None:
    """ToddlerBot: the hip-roll bound times (w / l) / (w / l)_HOAP-2, rounded to 0.01; every
    other bound as Table 2.1; the search vector's bounds are these."""
    toddler = _robot("toddlerbot")
    half_width, leg = leg_geometry(toddler)
    scale = round(half_width / leg / HOAP2_SWAY_RATIO, 2)
    assert 0.5 < scale < 1.0  # narrower stance for its leg than the HOAP-2's
    bounds = gait_bounds(toddler)
    assert bounds["hip_roll.amplitude"] == (0.0, BOUNDS["hip_roll.amplitude"][1] * scale)
    assert {k: v for k, v in bounds.items() if k != "hip_roll.amplitude"} == {
        k: v for k, v in BOUNDS.items() if k != "hip_roll.amplitude"}
    lo, hi, _ = search_bounds(1.0, bounds)
    assert hi[0] == bounds["hip_roll.amplitude"][1] and lo[0] == 0.0
    assert froude_frequency(toddler, 1.0) == pytest.approx(math.sqrt(HOAP2_LEG_M / leg))


def test_spec_bounds_override_and_validate_gaits(tmp_path) -> None:
    """``[gait.bounds]`` sets a bound; a gait outside Table 2.1 but inside the robot's bounds
    is valid for that robot only."""
    robot = _with_gait_table(tmp_path, '[gait.bounds]\n"hip_roll.amplitude" = [0.0, 0.6]')
    assert gait_bounds(robot)["hip_roll.amplitude"] == (0.0, 0.6)
    x = [0.5, 0.3, 0.0, 0.4, 0.0, 0.2, 0.1, 0.0, 0.0, 0.5]  # hip roll 0.5 rad ≈ 29° > 20°
    gait = SineGait.from_vector(x, frequency_hz=1.0, **robot_gait_defaults(robot))
    assert gait.hip_roll.amplitude == 0.5
    with pytest.raises(ValueError, match=r"Table 2\.1"):
        SineGait.from_vector(x, frequency_hz=1.0)


def test_bounds_scale_multiplies_every_amplitude(tmp_path) -> None:
    robot = _with_gait_table(tmp_path, "[gait]\nbounds_scale = 1.5")
    bounds = gait_bounds(robot)
    for key, (lo, hi) in BOUNDS.items():
        want = hi * 1.5 if key.endswith("amplitude") else hi
        assert bounds[key] == (lo, want)
    assert bounds["knee.amplitude"][1] == pytest.approx(90 * DEG)


@pytest.mark.parametrize("table, field", [
    ('[gait.bounds]\n"hip_roll.amplitude" = [0.3, 0.1]', "gait.bounds.hip_roll.amplitude"),
    ('[gait.bounds]\n"knee.amplitude" = [-0.1, 0.5]', "gait.bounds.knee.amplitude"),
    ('[gait.bounds]\n"elbow.amplitude" = [0.0, 0.5]', "gait.bounds.elbow.amplitude"),
    ("[gait]\nbounds_scale = 0", "gait.bounds_scale"),
])
def test_bad_bounds_name_file_and_field(tmp_path, table, field) -> None:
    robot = _with_gait_table(tmp_path, table)
    with pytest.raises(ConfigError) as err:
        gait_bounds(robot)
    assert err.value.field == field and str(robot.spec_path) in str(err.value)


def test_check_sway_is_dynamically_similar_to_the_hoap2s() -> None:
    """The check's sway: the HOAP-2's own (0.5 Hz, 5°, 2 s) for the HOAP-2; for another robot
    the period and window times sqrt(h / h_HOAP-2) and the roll times the sway scale, so the
    CoM swings over the same fraction of the feet spacing at the same Froude number."""
    from locoframe.controllers.gait_bounds import sway_scale
    from locoframe.experiments.check import HOAP2_HEIGHT_M, sway_params, time_scale

    hoap2 = _robot("hoap2")
    assert time_scale(hoap2) == 1.0
    assert sway_params(hoap2) == {"frequency_hz": 0.5, "roll_rad": math.radians(5.0)}
    toddler = _robot("toddlerbot")
    k = time_scale(toddler)
    assert k == round(math.sqrt(toddler.standing_base_height() / HOAP2_HEIGHT_M), 2) > 1.0
    p = sway_params(toddler)
    assert p["frequency_hz"] == 0.5 / k
    assert p["roll_rad"] == math.radians(5.0) * sway_scale(toddler)
