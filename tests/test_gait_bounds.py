"""A robot's gait bounds: Table 2.1 for the HOAP-2, derived from sway geometry, torque to
weight and joint ranges for other robots, or the spec's own (docs/servo_and_gaits.md §9);
the hip-pitch offset that makes a robot lean as the HOAP-2 (§10)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest

from locoframe.backend import GRAVITY
from locoframe.controllers.gait_bounds import (
    DRIVES,
    HOAP2_LEG_M,
    HOAP2_SWAY_RATIO,
    HOAP2_TORQUE_RATIO,
    derived_bounds,
    froude_frequency,
    gait_bounds,
    leg_geometry,
    torque_scale,
)
from locoframe.controllers.gait_posture import HOAP2_LEAN, lean, lean_offset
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
    the half spacing of its soles is 0.039 m; its torque-to-weight ratio is 9 N m / (M g l);
    every derived scale is 1 and its bounds are Table 2.1's exactly."""
    hoap2 = _robot("hoap2")
    half_width, leg = leg_geometry(hoap2)
    assert half_width == pytest.approx(0.039, abs=1e-9)
    assert leg == pytest.approx(HOAP2_LEG_M, abs=5e-5)
    assert half_width / leg == pytest.approx(HOAP2_SWAY_RATIO, abs=5e-5)
    assert 9.0 / (hoap2.mass * GRAVITY * leg) == pytest.approx(HOAP2_TORQUE_RATIO, abs=5e-5)
    assert {j: torque_scale(hoap2, j) for j in DRIVES} == dict.fromkeys(DRIVES, 1.0)
    assert derived_bounds(hoap2) == gait_bounds(hoap2) == BOUNDS
    assert froude_frequency(hoap2, 0.75) == pytest.approx(0.75, rel=1e-3)


def test_toddlerbot_bounds_follow_the_closed_form() -> None:
    """ToddlerBot: the hip-roll bound times its sway scale (w / l) / (w / l)_HOAP-2, every
    amplitude times its torque scale (its 1 N m limits are below a quarter of the HOAP-2's
    ratio: 0.25), offsets and phases as Table 2.1 (its ranges are wider); the search vector's
    bounds are these."""
    toddler = _robot("toddlerbot")
    half_width, leg = leg_geometry(toddler)
    sway = round(half_width / leg / HOAP2_SWAY_RATIO, 2)
    assert 0.5 < sway < 1.0  # narrower stance for its leg than the HOAP-2's
    ratio = 1.0 / (toddler.mass * GRAVITY * leg)
    assert ratio / HOAP2_TORQUE_RATIO < 0.25
    bounds = gait_bounds(toddler)
    for key, (lo, hi) in BOUNDS.items():
        want = hi * 0.25 * (sway if key == "hip_roll.amplitude" else 1.0)
        assert bounds[key] == (lo, want if key.endswith("amplitude") else hi)
    lo, hi, _ = search_bounds(1.0, bounds)
    assert hi[0] == bounds["hip_roll.amplitude"][1] and lo[0] == 0.0
    assert froude_frequency(toddler, 1.0) == pytest.approx(math.sqrt(HOAP2_LEG_M / leg))


def _hoap2_variant(tmp_path: Path, spec: dict[str, str], urdf: list[tuple[str, str]]) -> Robot:
    """The HOAP-2 with a line added to some ``[joints.<side>_<joint>]`` tables of both legs
    (``spec``: joint -> line) and text replaced in its URDF (every occurrence)."""
    dst = tmp_path / "robot"
    shutil.copytree(_robot("hoap2").directory, dst)
    text = (dst / "robot.toml").read_text()
    for joint, line in spec.items():
        for side in "lr":
            head = f"[joints.{side}_{joint}]\n"
            assert head in text
            text = text.replace(head, f"{head}{line}\n")
    (dst / "robot.toml").write_text(text)
    model = (dst / "hoap2.urdf").read_text()
    for old, new in urdf:
        assert old in model
        model = model.replace(old, new)
    (dst / "hoap2.urdf").write_text(model)
    return load_robot(dst / "robot.toml")


LEG = ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
KNEE_RANGE = 'lower="-0.017453" upper="2.26893"'
ANKLE_ROLL_RANGE = 'lower="-0.43633" upper="0.43633"'


@pytest.mark.parametrize("spec, urdf, changed", [
    # half the HOAP-2's torque: every amplitude bound halves
    (dict.fromkeys(LEG, "torque_limit = 4.5"), [],
     {"hip_roll.amplitude": (0.0, 10 * DEG), "hip_pitch.amplitude": (0.0, 30 * DEG),
      "knee.amplitude": (0.0, 30 * DEG), "ankle_pitch.amplitude": (0.0, 15 * DEG)}),
    # only the knees' torque halved: only the knee amplitude
    ({"knee": "torque_limit = 4.5"}, [], {"knee.amplitude": (0.0, 30 * DEG)}),
    # a placeholder limit far below: the scale stops at 0.25
    (dict.fromkeys(LEG, "torque_limit = 0.5"), [],
     {"hip_roll.amplitude": (0.0, 5 * DEG), "hip_pitch.amplitude": (0.0, 15 * DEG),
      "knee.amplitude": (0.0, 15 * DEG), "ankle_pitch.amplitude": (0.0, 7.5 * DEG)}),
    # ankle roll ±5°: the hip roll it follows swings at most half that range
    ({}, [(ANKLE_ROLL_RANGE, 'lower="-0.0872665" upper="0.0872665"')],
     {"hip_roll.amplitude": (0.0, 5 * DEG)}),
    # a knee bending 0–20°: amplitude at most 10°, offset within the range
    ({}, [(KNEE_RANGE, 'lower="0" upper="0.349066"')],
     {"knee.amplitude": (0.0, 10 * DEG), "knee.offset": (0.0, 20 * DEG)}),
])
def test_bounds_derive_from_torque_and_joint_ranges(tmp_path, spec, urdf, changed) -> None:
    bounds = gait_bounds(_hoap2_variant(tmp_path, spec, urdf))
    want = {**BOUNDS, **changed}
    assert set(bounds) == set(want)
    for key, pair in want.items():
        assert bounds[key] == pytest.approx(pair, abs=1e-6), key


def test_a_knee_range_without_room_for_the_crouch_is_an_error(tmp_path) -> None:
    """A knee that cannot bend the way the role convention says (range [-130°, 0]): no knee
    offset of Table 2.1 fits; the error names the spec and the role."""
    robot = _hoap2_variant(tmp_path, {}, [(KNEE_RANGE, 'lower="-2.26893" upper="0"')])
    with pytest.raises(ConfigError) as err:
        gait_bounds(robot)
    assert err.value.field == "joints.l_knee" and "knee.offset" in str(err.value)


def test_the_hip_pitch_offset_makes_the_robot_lean_as_the_hoap2() -> None:
    """In the HOAP-2's crouch with its torso 20° forward, its centre of mass lies HOAP2_LEAN of
    the sole length ahead of the soles' centre, and its derived hip-pitch offset is 0. TALOS
    (no torso pitch role, no offset in its spec) gets the offset at which it leans the same;
    a spec's own offset (ToddlerBot's) is kept."""
    hoap2, talos, toddler = _robot("hoap2"), _robot("talos"), _robot("toddlerbot")
    torso = 20 * DEG
    assert lean(hoap2, 0.0, torso) == pytest.approx(HOAP2_LEAN, abs=5e-5)
    assert lean_offset(hoap2, torso) == robot_gait_defaults(hoap2)["hip_pitch_offset_rad"] == 0
    offset = lean_offset(talos, torso)
    assert offset != 0.0 and robot_gait_defaults(talos)["hip_pitch_offset_rad"] == offset
    step = 0.005  # half the 0.01 rad rounding
    assert lean(talos, offset - step, torso) > HOAP2_LEAN > lean(talos, offset + step, torso)
    assert robot_gait_defaults(toddler)["hip_pitch_offset_rad"] == -0.145689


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
