"""Robot spec and URDF: the HOAP-2 against its fact sheet, and bad input named precisely."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from locoframe.errors import ConfigError
from locoframe.robot import load_robot
from locoframe.urdf import load_urdf

FACT_SHEET_TOTAL_KG = 7.15989  # hoap2_facts.yaml summary.computed.total_mass_kg


def test_hoap2_mass_and_dof(hoap2) -> None:
    assert hoap2.mass == pytest.approx(FACT_SHEET_TOTAL_KG, abs=1e-5)
    assert len(hoap2.roles) == 25
    assert len(hoap2.urdf.links) == 26  # torso + one link per joint (sole plates merged)


def test_inertias_are_physical(hoap2) -> None:
    for name, inertial in hoap2.urdf.inertials.items():
        p = np.linalg.eigvalsh(inertial.inertia)
        assert p.min() > 0, name
        assert p[0] + p[1] >= p[2] * (1 - 1e-9), name


def test_standing_height_puts_soles_on_ground(hoap2) -> None:
    # waist axis to hip 0.055 + hip to knee 0.1 + knee to ankle 0.1 + ankle to sole 0.0405
    assert hoap2.standing_base_height() == pytest.approx(0.055 + 0.1 + 0.1 + 0.0405, abs=1e-9)


def test_sole_box_matches_force_plate(hoap2) -> None:
    for foot in hoap2.spec.feet:
        (box,) = hoap2.urdf.boxes[foot.link]
        np.testing.assert_allclose(box.size[:2], [0.094, 0.062])
        np.testing.assert_allclose(box.center[:2], foot.sole_center[:2])
        assert box.center[2] - box.size[2] / 2 == pytest.approx(foot.sole_center[2])


def test_role_signs_follow_body_axes(hoap2) -> None:
    """A positive knee role moves the foot backward (flexion); positive hip roll moves it left."""
    q = dict.fromkeys(hoap2.joint_names, 0.0)
    knee = hoap2.joint_names[hoap2.role_index["l_knee"]]
    roll = hoap2.joint_names[hoap2.role_index["l_hip_roll"]]
    foot0 = hoap2.urdf.link_poses(q)["l_foot"][0]
    foot_knee = hoap2.urdf.link_poses({**q, knee: 0.3})["l_foot"][0]
    foot_roll = hoap2.urdf.link_poses({**q, roll: 0.1})["l_foot"][0]
    assert foot_knee[0] < foot0[0]
    assert foot_roll[1] > foot0[1]


def _copy_robot(tmp_path: Path, hoap2) -> Path:
    dst = tmp_path / "robot"
    shutil.copytree(hoap2.directory, dst)
    return dst / "robot.toml"


@pytest.mark.parametrize(("old", "new", "field"), [
    ('torso_link = "torso"', 'torso_link = "chest"', "torso_link"),
    ('link = "l_foot"', 'link = "l_fot"', "feet.0.link"),
    ('joint = "lleg_joint_4"', 'joint = "lleg_joint_44"', "joints.l_knee.joint"),
    ("kp = 136.2", "kp = -1", "joints.l_knee.kp"),
    ("l_shoulder_pitch = 1.5708", "l_shoulder_pitch = 3.5", "standing.l_shoulder_pitch"),
    ("max_tilt_rad = 1.0", "max_tilt_rad = 7", "fall.max_tilt_rad"),
    ('model = "hoap2.urdf"', 'model = "missing.urdf"', "model"),
])
def test_bad_spec_names_file_field_value(tmp_path, hoap2, old, new, field) -> None:
    spec = _copy_robot(tmp_path, hoap2)
    text = spec.read_text()
    assert old in text
    spec.write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError) as exc:
        load_robot(spec)
    msg = str(exc.value)
    assert str(spec) in msg and repr(field) in msg, msg


def test_malformed_urdf_is_a_config_error(tmp_path, hoap2) -> None:
    spec = _copy_robot(tmp_path, hoap2)
    (spec.parent / "hoap2.urdf").write_text("<robot><link name='a'>")
    with pytest.raises(ConfigError, match="cannot read URDF"):
        load_robot(spec)


def test_urdf_parse_error_is_model_load_error(tmp_path) -> None:
    from locoframe.errors import ModelLoadError

    bad = tmp_path / "x.urdf"
    bad.write_text("not xml")
    with pytest.raises(ModelLoadError, match=str(bad)):
        load_urdf(bad)
