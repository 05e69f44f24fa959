"""The model reader on small robot files of our own making, and loading them on MuJoCo as is.

URDFs with joints out of order, a ``world`` floating joint, a link without inertial, rotated
box, sphere and mesh feet, ``package://`` and ``<mujoco meshdir>`` mesh paths; an MJCF. Each
loads on MuJoCo without edits; per-body masses agree with the core's on every engine.
"""

from __future__ import annotations

import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from locoframe.errors import ModelLoadError
from locoframe.model import engine_model_path, read_model
from locoframe.robot import load_robot

sys.path.insert(0, str(Path(__file__).parent))
from lf_test_models import (
    FOOT_DROP,
    LEG,
    biped_mjcf,
    biped_urdf,
    box_stl,
    spec_for,
)

STANDING = 2 * LEG + FOOT_DROP  # straight legs: root origin above the sole, m


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))


def _installed(name: str) -> bool:
    from locoframe.registry import get_registry

    return name in get_registry().classes("backends")


def _load(backend: str, spec):
    from locoframe.testing.conformance import make_backend

    return make_backend(backend, load_robot(spec))


def test_joints_out_of_order_world_joint_and_massless_link(tmp_path) -> None:
    m = read_model(biped_urdf(tmp_path / "b.urdf"))
    assert m.root == "torso" and m.base_joint == "floating" and "world" not in m.links
    assert m.massless == ("imu_frame",)
    order = [m.root]
    for j in m.joints:  # parent-first
        assert j.parent in order
        order.append(j.child)
    assert len(m.movable_joints) == 10
    assert m.lowest_z({}) == pytest.approx(-STANDING)
    assert m.total_mass == pytest.approx(0.6 + 10 * 0.15, abs=1e-8)


@pytest.mark.parametrize("foot", ["rotated_box", "spheres", "mesh"])
def test_feet_of_any_shape_give_the_standing_height(tmp_path, foot) -> None:
    mesh = str(box_stl(tmp_path / "sole.stl")) if foot == "mesh" else None
    m = read_model(biped_urdf(tmp_path / "b.urdf", foot=foot, mesh=mesh))
    assert m.lowest_z({}) == pytest.approx(-STANDING, abs=1e-9)
    assert {g.kind for g in m.geoms["l_foot"]} == {"rotated_box": {"box"}, "spheres": {"sphere"},
                                                   "mesh": {"mesh"}}[foot]
    # a knee bend tilts the foot: the exact lowest point agrees with the surface points
    q = {"l_knee": 0.5}
    low = m.lowest_z(q, ["l_foot"])
    assert low != pytest.approx(-STANDING)
    assert m.world_points(q, "l_foot")[:, 2].min() == pytest.approx(low, abs=2e-5)


def test_mesh_paths_package_and_meshdir(tmp_path) -> None:
    pkg = tmp_path / "my_robot"
    (pkg / "urdf").mkdir(parents=True)
    (pkg / "meshes").mkdir()
    box_stl(pkg / "meshes" / "sole.stl")
    for filename, meshdir in (("package://my_robot/meshes/sole.stl", None),
                              ("sole.stl", "../meshes")):
        m = read_model(biped_urdf(pkg / "urdf" / "b.urdf", foot="mesh", mesh=filename,
                                  meshdir=meshdir))
        (g,) = m.geoms["l_foot"]
        assert g.mesh == (pkg / "meshes" / "sole.stl").resolve()
    with pytest.raises(ModelLoadError, match="not found"):
        read_model(biped_urdf(tmp_path / "c.urdf", foot="mesh", mesh="missing.stl"))


def test_engine_copy_is_normalised(tmp_path) -> None:
    m = read_model(biped_urdf(tmp_path / "b.urdf", foot="spheres"))
    text = engine_model_path(m).read_text()
    assert "world" not in text and "<visual" not in text and 'fusestatic="false"' in text
    assert read_model(engine_model_path(m)).inertials.keys() == m.inertials.keys()


def test_mjcf_reader(tmp_path) -> None:
    m = read_model(biped_mjcf(tmp_path / "b.xml"))
    assert m.format == "mjcf" and m.base_joint == "floating"
    assert "l_thigh::l_hip_roll" in m.links  # two hinges in one body: a chain
    knee = m.joint("l_knee")
    assert knee.lower == pytest.approx(-math.radians(80)) and knee.effort == 4
    foot_mass = 500 * 0.1 * 0.06 * 0.02
    assert m.inertials["l_foot"].mass == pytest.approx(foot_mass)
    assert m.lowest_z({}) == pytest.approx(-STANDING)
    assert [g.kind for g in m.geoms["l_thigh"]] == []  # the visual capsule does not collide


def _masses_match(backend, robot) -> None:
    names = backend.body_names
    mass = backend.snapshot_masses() if hasattr(backend, "snapshot_masses") else None
    got = dict(zip(names, mass if mass is not None else backend._read_masses(), strict=True))
    for name, m in got.items():
        assert m == pytest.approx(robot.urdf.inertials[name].mass, rel=1e-6, abs=1e-12), name


@pytest.mark.parametrize("foot", ["rotated_box", "spheres", "mesh"])
def test_urdf_models_stand_on_mujoco_without_edits(tmp_path, foot) -> None:
    if not _installed("mujoco"):
        pytest.skip("mujoco backend not installed")
    from locoframe.experiments.stand import run_stand

    mesh = str(box_stl(tmp_path / "sole.stl")) if foot == "mesh" else None
    spec = spec_for(biped_urdf(tmp_path / "b.urdf", foot=foot, mesh=mesh))
    backend = _load("mujoco", spec)
    robot = backend.robot
    _masses_match(backend, robot)
    res = run_stand(backend, robot, duration_s=1.0)
    assert not res["fell"] and res["normal_force_n"] == pytest.approx(res["weight_n"], rel=0.02)
    # only collision geometry collides: the 0.5 m visual box around the torso would touch
    # the floor if it did (its bottom is 0.2 m below the torso origin)
    assert res["base_height_m"] == pytest.approx(STANDING, abs=2e-3)


@pytest.mark.parametrize("backend", ["mujoco", "pybullet", "dart"])
def test_mjcf_model_on_every_engine(tmp_path, backend) -> None:
    """MuJoCo reads the MJCF, PyBullet and DART its URDF (locoframe.model.mjcf_urdf)."""
    if not _installed(backend):
        pytest.skip(f"{backend} backend not installed")
    from locoframe.experiments.stand import run_stand

    spec = spec_for(biped_mjcf(tmp_path / "b.xml"))
    b = _load(backend, spec)
    robot = b.robot
    _masses_match(b, robot)
    res = run_stand(b, robot, duration_s=1.0)
    assert not res["fell"] and res["normal_force_n"] == pytest.approx(res["weight_n"], rel=0.02)
    assert res["base_height_m"] == pytest.approx(STANDING, abs=2e-3)


@pytest.mark.parametrize("backend", ["pybullet", "dart"])
def test_same_per_body_masses_on_other_engines(tmp_path, backend) -> None:
    if not _installed(backend):
        pytest.skip(f"{backend} backend not installed")
    spec = spec_for(biped_urdf(tmp_path / "b.urdf", foot="spheres"))
    b = _load(backend, spec)
    _masses_match(b, b.robot)
    assert "imu_frame" in b.body_names
    b.close()


def test_copied_robot_folder_keeps_working(tmp_path) -> None:
    """The engine copy lives in the cache: the robot folder itself is never written."""
    src = tmp_path / "src"
    src.mkdir()
    spec = spec_for(biped_urdf(src / "b.urdf"))
    shutil.copytree(src, tmp_path / "copy")
    robot = load_robot(tmp_path / "copy" / spec.name)
    assert robot.engine_model_path.is_file()
    assert sorted(p.name for p in (tmp_path / "copy").iterdir()) == ["b.urdf", "tiny.toml"]
    assert np.isfinite(robot.standing_base_height())


def test_zero_mass_frames_zero_axis_fixed_joints_and_mirrored_meshes(tmp_path) -> None:
    """What the TALOS URDF has (example-robot-data): frame links with an all-zero <inertial>,
    a fixed joint with <axis xyz="0 0 0">, right-hand meshes mirrored with scale "1 -1 1"."""
    import warnings

    box_stl(tmp_path / "sole.stl")
    path = biped_urdf(tmp_path / "b.urdf", foot="mesh", mesh="sole.stl")
    text = path.read_text().replace(
        '<link name="imu_frame"/>',
        '<link name="imu_frame"><inertial><mass value="0"/><origin xyz="0 0 0"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>')
    text = text.replace('<child link="imu_frame"/><origin xyz="0 0 0.02"/>',
                        '<child link="imu_frame"/><origin xyz="0 0 0.02"/><axis xyz="0 0 0"/>')
    text = text.replace('<mesh filename="sole.stl"/>', '<mesh filename="sole.stl" scale="1 -1 1"/>')
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division by the zero axis
        m = read_model(path)
    assert "imu_frame" in m.massless and m.inertials["imu_frame"].mass == pytest.approx(1e-9)
    np.testing.assert_array_equal(m.joint("imu_mount").axis, [1.0, 0.0, 0.0])
    (g,) = m.geoms["l_foot"]
    np.testing.assert_array_equal(g.size, [1, -1, 1])
    assert g.volume() == pytest.approx(0.1 * 0.06 * 0.02)
    assert m.lowest_z({}) == pytest.approx(-STANDING)
    # the engines get the massless inertial, not the zero one
    engine = read_model(engine_model_path(m))
    assert engine.inertials["imu_frame"].mass == pytest.approx(1e-9)
    # a zero mass with a non-zero inertia is still an error
    path.write_text(text.replace('ixx="0" ixy="0" ixz="0" iyy="0"', 'ixx="1e-4" ixy="0" ixz="0" '
                                 'iyy="0"'))
    with pytest.raises(ModelLoadError, match="mass value"):
        read_model(path)
