"""``robot init`` on the small biped: roles and signs, feet and soles, gains, an installable
package whose spec loads; the sine gait without a torso pitch role."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from locoframe.config import load_toml
from locoframe.robot import load_robot
from locoframe.robot_init import KD_SPECTRAL, draft, write_package
from locoframe.robot_pose import CROUCH_FRACTION

sys.path.insert(0, str(Path(__file__).parent))
from lf_test_models import FOOT_DROP, LEG, MJCF_SOLES, biped_mjcf, biped_urdf

#: The biped's standing height: the crouch rule drops its hips CROUCH_FRACTION of 2 LEG.
STANDING = 2 * LEG * (1 - CROUCH_FRACTION) + FOOT_DROP


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))


@pytest.mark.parametrize("foot", ["box", "rotated_box", "spheres"])
def test_draft_finds_feet_roles_signs_and_sole(tmp_path, foot) -> None:
    d = draft(biped_urdf(tmp_path / "b.urdf", foot=foot))
    assert d.torso == "torso"
    assert {s: f["link"] for s, f in d.feet.items()} == {"left": "l_foot", "right": "r_foot"}
    for side in "lr":
        for role in ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"):
            assert d.roles[f"{side}_{role}"]["joint"] == f"{side}_{role}"
            assert d.roles[f"{side}_{role}"]["sign"] == 1  # every axis is +x or +y
    sole = d.feet["left"]
    expected = [0.1, 0.05] if foot == "spheres" else [0.1, 0.06]  # sphere bottoms' rectangle
    np.testing.assert_allclose(sole["sole_size"], expected, atol=6e-3)
    assert d.standing_height == pytest.approx(STANDING)
    assert d.fall["min_torso_height_m"] == pytest.approx(d.standing_height / 2, rel=1e-3)
    assert all(v["kp"] > 0 and v["kd"] > 0 for v in d.roles.values())
    assert all(v["torque_limit"] == 4 for v in d.roles.values())  # the URDF's effort


def test_flipped_axis_gives_negative_sign(tmp_path) -> None:
    path = biped_urdf(tmp_path / "b.urdf")
    path.write_text(path.read_text().replace(
        '<joint name="l_knee" type="revolute"><parent link="l_hip_pitch_link"/>'
        '<child link="l_knee_link"/><origin xyz="0 0 -0.12"/><axis xyz="0 1 0"/>',
        '<joint name="l_knee" type="revolute"><parent link="l_hip_pitch_link"/>'
        '<child link="l_knee_link"/><origin xyz="0 0 -0.12"/><axis xyz="0 -1 0"/>'))
    assert draft(path).roles["l_knee"]["sign"] == -1


def test_package_is_installable_and_its_spec_loads(tmp_path) -> None:
    d = draft(biped_urdf(tmp_path / "b.urdf", foot="rotated_box"), name="tiny")
    spec = write_package(d, tmp_path / "pkg")
    py = load_toml(tmp_path / "pkg" / "pyproject.toml")
    assert py["project"]["entry-points"]["locoframe"] == {"tiny": "locoframe_robot_tiny.plugin"}
    robot = load_robot(spec)
    assert robot.standing_base_height() == pytest.approx(STANDING)
    foot = robot.foot("left")
    # the rotated sole box: the sole frame is not the link frame, the sole still 0.1 x 0.06 m
    np.testing.assert_allclose(foot.sole_size, [0.1, 0.06], atol=1e-6)
    q = dict(zip(robot.joint_names, robot.standing_joints, strict=True))
    p, r = robot.urdf.link_poses(q)["l_foot"]
    np.testing.assert_allclose(r @ foot.sole_rot, np.eye(3), atol=1e-6)  # world axes standing
    assert (p + r @ np.asarray(foot.sole_center))[2] == pytest.approx(-robot.standing_base_height())


def test_gains_respect_the_coupled_stability_bound(tmp_path) -> None:
    from locoframe.model.dynamics import mass_matrix

    d = draft(biped_urdf(tmp_path / "b.urdf"))
    names = [v["joint"] for v in d.roles.values()]
    q = {v["joint"]: v["sign"] * d.standing.get(r, 0.0) for r, v in d.roles.items()}
    a = np.linalg.inv(mass_matrix(d.model, names, q))[6:, 6:]
    kd = np.array([v["kd"] for v in d.roles.values()])
    assert np.max(np.linalg.eigvals(a @ np.diag(kd)).real) * 1e-3 <= KD_SPECTRAL * 1.001


def test_mjcf_draft(tmp_path) -> None:
    d = draft(biped_mjcf(tmp_path / "b.xml"))
    assert d.roles["l_knee"]["joint"] == "l_knee" and d.roles["l_hip_roll"]["sign"] == 1


def test_sine_gait_without_torso_pitch(tmp_path) -> None:
    from locoframe.controllers.sine import role_arrays
    from locoframe.controllers.sine_gait import SineGait

    spec = write_package(draft(biped_urdf(tmp_path / "b.urdf"), name="tiny"), tmp_path / "pkg")
    robot = load_robot(spec)
    gait = SineGait(frequency_hz=1.0, startup_s=0.5, hip_roll={"amplitude": 0.05},
                    hip_pitch={"amplitude": 0.1, "phase": 0.2, "offset": -0.1},
                    knee={"amplitude": 0.1, "phase": 0.3, "offset": 0.2},
                    ankle_pitch={"amplitude": 0.05, "phase": 0.1, "offset": -0.1})
    amp, _, offset = role_arrays(robot, gait, robot.standing_roles)
    assert offset[robot.role_index["l_hip_pitch"]] == pytest.approx(-0.1)  # a gait parameter
    assert amp[robot.role_index["l_knee"]] == pytest.approx(0.1)


def test_meshes_with_the_same_name_in_different_folders_stay_apart(tmp_path) -> None:
    """TALOS has meshes/torso/base_link_collision.STL and meshes/gripper/base_link_collision.STL:
    the flat model/meshes/ copy must keep both."""
    from lf_test_models import box_stl

    from locoframe.model import read_model

    for folder, size in (("left", (0.1, 0.06, 0.02)), ("right", (0.12, 0.07, 0.02))):
        (tmp_path / "meshes" / folder).mkdir(parents=True)
        box_stl(tmp_path / "meshes" / folder / "sole.stl", size)
    path = biped_urdf(tmp_path / "b.urdf", foot="mesh", mesh="meshes/left/sole.stl")
    text = path.read_text()
    i = text.index('<link name="r_foot">')
    path.write_text(text[:i] + text[i:].replace("meshes/left/", "meshes/right/", 1))
    d = draft(path, name="twins")
    d.foot_boxes.clear()  # the meshes stay the feet's collision geometry (foot_boxes aside)
    spec = write_package(d, tmp_path / "pkg", visual_meshes=False)
    names = sorted(p.name for p in (spec.parent / "model" / "meshes").iterdir())
    assert names == ["right_sole.stl", "sole.stl"]
    copied = read_model(spec.parent / "model" / "b.urdf")
    original = read_model(path)
    for foot in ("l_foot", "r_foot"):
        np.testing.assert_allclose(copied.world_points({}, foot), original.world_points({}, foot))


def test_an_mjcf_with_included_meshes_is_copied_whole(tmp_path) -> None:
    """An MJCF whose meshes sit under ``<compiler meshdir>`` and whose assets come from an
    ``<include>``: the package's copy is one file with its meshes beside it, and it compiles
    on MuJoCo to the same masses once the original folder is gone (an unnamed mesh that had to
    be renamed keeps the name MuJoCo gave it)."""
    import shutil

    from lf_test_models import box_stl

    from locoframe.model import read_model

    mujoco = pytest.importorskip("mujoco")
    src = tmp_path / "src"
    (src / "assets" / "other").mkdir(parents=True)
    box_stl(src / "assets" / "sole.stl", (0.1, 0.06, 0.02))
    box_stl(src / "assets" / "other" / "sole.stl", (0.11, 0.06, 0.02))
    (src / "assets.xml").write_text('<mujoco><asset><mesh name="rsole" file="other/sole.stl"/>'
                                    '<mesh file="sole.stl"/></asset></mujoco>')
    path = biped_mjcf(src / "b.xml")
    text = path.read_text().replace('<compiler angle="degree"/>',
                                    '<compiler angle="degree" meshdir="assets"/>\n'
                                    '  <include file="assets.xml"/>')
    for side, mesh in (("l", "sole"), ("r", "rsole")):
        box = MJCF_SOLES["box"].format(side=side)
        assert box in text
        text = text.replace(box, '<inertial pos="0.01 0 -0.02" mass="0.06" diaginertia='
                                 f'"1e-4 1e-4 1e-4"/><geom name="{side}_sole" type="mesh" '
                                 f'mesh="{mesh}" pos="0.01 0 -0.02"/>')
    path.write_text(text)
    want = mujoco.MjModel.from_xml_path(str(path)).body_mass
    spec = write_package(draft(path, name="meshy"), tmp_path / "pkg")
    shutil.rmtree(src)
    copy = spec.parent / "model" / "b.xml"
    assert sorted(p.name for p in (spec.parent / "model" / "meshes").iterdir()) == [
        "assets_sole.stl", "sole.stl"]
    np.testing.assert_allclose(mujoco.MjModel.from_xml_path(str(copy)).body_mass, want,
                               rtol=1e-12)
    assert read_model(copy).format == "mjcf"
