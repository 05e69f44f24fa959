"""``robot init`` drafts that are right or refused (docs/robots.md §2): the standing posture
from an MJCF keyframe, an SRDF group state or the crouch rule, verified on the engines;
heights from the geometry when the root origin is below the soles; assumptions as notes;
bad inertias refused or repaired; COLLADA meshes converted; roles of tilted joints; the
licence copied. Small models of the test's own making, real engines, short stands."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import locoframe.robot_init as robot_init_module
from locoframe.config import load_toml
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.robot_init import draft, robot_init
from locoframe.robot_pose import CROUCH_FRACTION

sys.path.insert(0, str(Path(__file__).parent))
from lf_test_models import FOOT_DROP, LEG, biped_mjcf, biped_urdf

needs_mujoco = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                  reason="the verifying stand runs on MuJoCo")
BENT = {"l_hip_pitch": -0.3, "l_knee": 0.6, "l_ankle_pitch": -0.3,
        "r_hip_pitch": -0.3, "r_knee": 0.6, "r_ankle_pitch": -0.3}


@pytest.fixture(autouse=True)
def _short(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(robot_init_module, "VERIFY_S", 0.5)


def _qpos(angles: dict[str, float]) -> str:
    order = [f"{s}_{j}" for s in "lr" for j in ("hip_roll", "hip_pitch", "knee", "ankle_pitch",
                                                "ankle_roll")]
    return "0 0 0.3 1 0 0 0 " + " ".join(str(angles.get(j, 0.0)) for j in order)


@pytest.mark.parametrize(("keys", "picked"), [
    ([("other", {}), ("home", BENT)], "home"),
    ([("stand", BENT), ("standing", {})], "stand"),
    ([("first", BENT), ("second", {})], "first"),
    ([("", BENT)], "key 0"),
])
def test_an_mjcf_keyframe_is_the_standing_posture(tmp_path, keys, picked) -> None:
    text = "".join(f'<key name="{n}" qpos="{_qpos(a)}"/>' if n else f'<key qpos="{_qpos(a)}"/>'
                   for n, a in keys)
    d = draft(biped_mjcf(tmp_path / "b.xml", keyframes=text))
    assert d.standing_source == f"MJCF keyframe {picked!r}"
    assert d.standing == pytest.approx(BENT)


SRDF = ('<robot name="b"><group name="all"/><group_state name="{name}" group="all">'
        '<joint name="l_knee" value="0.6"/><joint name="r_knee" value="0.6"/>'
        '<joint name="l_hip_pitch" value="-0.3"/><joint name="r_hip_pitch" value="-0.3"/>'
        '<joint name="l_ankle_pitch" value="-0.3"/><joint name="r_ankle_pitch" value="-0.3"/>'
        '<joint name="no_such_joint" value="1"/><joint name="root_joint" value="0 0 1 0 0 0 1"/>'
        '</group_state></robot>')


@pytest.mark.parametrize(("place", "name", "used"), [
    ("b.srdf", "half_sitting", True),
    ("../srdf/b.srdf", "standing", True),
    ("given.srdf", "half_sitting", True),  # by --srdf
    ("b.srdf", "arms_up", False),
])
def test_an_srdf_group_state_is_the_standing_posture(tmp_path, place, name, used) -> None:
    (tmp_path / "robot").mkdir()
    model = biped_urdf(tmp_path / "robot" / "b.urdf")
    srdf = (model.parent / place).resolve()
    srdf.parent.mkdir(parents=True, exist_ok=True)
    srdf.write_text(SRDF.format(name=name))
    given = srdf if place == "given.srdf" else None
    d = draft(model, asset_roots=[tmp_path], srdf=given)
    if used:
        assert d.standing_source == f"SRDF {srdf.name} group state {name!r}"
        assert d.standing == pytest.approx(BENT)
        assert any("no_such_joint" in n for n in d.notes)
    else:
        assert d.standing_source == "the crouch rule"
        assert any("arms_up" in n for n in d.notes)


@needs_mujoco
def test_the_crouch_rule_bends_the_knees_keeps_the_soles_flat_and_stands(tmp_path) -> None:
    """No posture in the files: the hips drop CROUCH_FRACTION of the leg, the torso stays
    upright and the soles flat; the draft stands on every engine."""
    res = robot_init(biped_urdf(tmp_path / "b.urdf"), tmp_path / "pkg", name="tiny")
    assert res["standing_source"] == "the crouch rule"
    assert res["standing_height_m"] == pytest.approx(2 * LEG * (1 - CROUCH_FRACTION)
                                                     + FOOT_DROP, abs=1e-6)
    robot = load_robot(res["spec"])
    q = dict(zip(robot.joint_names, robot.standing_joints, strict=True))
    assert q["l_knee"] > 0.3
    poses = robot.urdf.link_poses(q)
    for foot in ("l_foot", "r_foot"):
        np.testing.assert_allclose(poses[foot][1], np.eye(3), atol=1e-9)  # sole flat
        np.testing.assert_allclose(poses[foot][0][0], 0.0, atol=1e-9)  # ankle under the hip
    assert set(res["stand"]) >= {"mujoco"}
    assert not any(r["fell"] for r in res["stand"].values()), res["stand"]


@needs_mujoco
@pytest.mark.parametrize("fmt", ["urdf", "mjcf"])
def test_a_root_origin_below_the_soles_gives_positive_gains_and_fall_height(tmp_path,
                                                                            fmt) -> None:
    """The torso link's origin 3 cm below the soles (the same robot): gains and the fall
    height come from the geometry, the package's model has its origin at the torso's COM,
    and it stands."""
    drop = 2 * LEG + FOOT_DROP + 0.03
    model = (biped_urdf(tmp_path / "b.urdf", root_drop=drop) if fmt == "urdf"
             else biped_mjcf(tmp_path / "b.xml", root_drop=drop))
    res = robot_init(model, tmp_path / "pkg", name="low")
    spec = load_toml(Path(res["spec"]))
    assert all(v["kp"] > 0 and v["kd"] > 0 and v["torque_limit"] > 0
               for v in spec["joints"].values())
    assert spec["fall"]["min_torso_height_m"] > 0.1
    assert any("below the soles" in n for n in res["notes"])
    assert not res["stand"]["mujoco"]["fell"], res["stand"]
    robot = load_robot(res["spec"])
    assert robot.standing_base_height() == pytest.approx(res["standing_height_m"])
    assert robot.mass == pytest.approx(draft(model).model.total_mass)


def test_a_missing_velocity_limit_is_a_note_and_a_comment(tmp_path) -> None:
    out = tmp_path / "pkg"
    res = robot_init(biped_urdf(tmp_path / "b.urdf", limit='effort="4"'), out, name="tiny",
                     verify=False)
    note = next(n for n in res["notes"] if "velocity limit" in n)
    assert "10 joint(s)" in note and "5.0 rad/s" in note
    text = Path(res["spec"]).read_text()
    assert f"# note: {note}" in text
    assert "velocity_limit = 5.0  # not in the model: assumed" in text
    assert "torque_limit = 4.0\n" in text  # the model's: no comment


BAD = "1e-4 1e-4 5e-4"  # A + B < C


@needs_mujoco
@pytest.mark.parametrize("fmt", ["urdf", "mjcf"])
def test_a_bad_inertia_is_a_load_error_or_repaired(tmp_path, capsys, fmt) -> None:
    from locoframe.cli import main

    if fmt == "urdf":
        model = biped_urdf(tmp_path / "b.urdf")
        text = model.read_text()
        i = text.index('<link name="l_knee_link">')
        model.write_text(text[:i] + text[i:].replace('ixx="0.0001" iyy="0.0001" izz="0.0001"',
                                                     'ixx="1e-4" iyy="1e-4" izz="5e-4"', 1))
        where = "link 'l_knee_link' <inertial>"
    else:
        model = biped_mjcf(tmp_path / "b.xml", inertia=BAD)
        where = "body 'torso' <inertial>"
    out = tmp_path / "pkg"
    with pytest.raises(SystemExit) as exit_:
        main(["robot", "init", str(model), "--out", str(out)])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("locoframe: error: ") and str(model) in err[0]
    assert where in err[0] and "--repair-inertia" in err[0] and "falls" not in err[0]
    assert not out.exists()
    res = robot_init(model, out, name="fixed", repair_inertia=True)
    line = next(n for n in res["notes"] if "inertia repaired" in n)
    assert "[0.0001, 0.0001, 0.0005] kg m² -> [0.0004" in line
    assert not res["stand"]["mujoco"]["fell"], res["stand"]
    from locoframe.model import read_model
    from locoframe.model.inertia import bad_inertias

    assert bad_inertias(read_model(load_robot(res["spec"]).urdf_path)) == {}


@pytest.mark.parametrize(("link", "inertia", "bad"), [
    ("l_knee_link", np.diag([1e-4, 1e-4, 2e-4]), False),  # A + B = C: a flat plate
    ("l_knee_link", np.diag([1e-4, 1e-4, 2.0000001e-4]), True),
    ("l_knee_link", np.zeros((3, 3)), True),  # moves: MuJoCo needs moments > 0
    ("imu_frame", np.zeros((3, 3)), False),  # on a fixed joint: MuJoCo takes it
    # TALOS's gripper motor (example-robot-data today): off-diagonals break A + B >= C
    ("l_knee_link", np.array([[1.15e-4, 5.2e-5, 2.5e-5], [5.2e-5, 1.53e-4, 3.4e-5],
                              [2.5e-5, 3.4e-5, 1.9e-4]]), True),
])
def test_the_inertias_mujoco_refuses_are_found_and_repaired(tmp_path, link, inertia,
                                                             bad) -> None:
    from dataclasses import replace

    from locoframe.model import read_model
    from locoframe.model.inertia import bad_inertias, repair
    from locoframe.urdf import Inertial

    model = read_model(biped_urdf(tmp_path / "b.urdf"))
    inertials = dict(model.inertials)
    inertials[link] = Inertial(0.1, np.zeros(3), inertia)
    model = replace(model, inertials=inertials)
    assert (link in bad_inertias(model)) == bad
    fixed, _, lines = repair(model)
    assert bad_inertias(fixed) == {} and len(lines) == int(bad)


def _dae_box(path: Path, size_mm: tuple[float, float, float]) -> Path:
    """A box mesh as COLLADA, in millimetres (``<unit meter="0.001">``), z up."""
    half = np.array(size_mm) / 2
    corners = [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)] * half
    faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
             [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    pos = " ".join(f"{v:g}" for v in corners.ravel())
    tri = " ".join(str(i) for f in faces for i in f)
    path.write_text(f"""<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit meter="0.001" name="millimeter"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="box"><mesh>
  <source id="p"><float_array id="pa" count="24">{pos}</float_array>
   <technique_common><accessor source="#pa" count="8" stride="3"><param name="X" type="float"/>
    <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
  </source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>{tri}</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="s"><node id="n">
  <instance_geometry url="#box"/></node></visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")
    return path


@needs_mujoco
def test_collada_collision_meshes_are_converted(tmp_path) -> None:
    """MuJoCo reads no COLLADA: the package's copy has the feet as STL, in metres."""
    _dae_box(tmp_path / "sole.dae", (100, 60, 20))
    model = biped_urdf(tmp_path / "b.urdf", foot="mesh", mesh="sole.dae")
    res = robot_init(model, tmp_path / "pkg", name="dae")
    meshes = Path(res["spec"]).parent / "model" / "meshes"
    assert [p.name for p in meshes.iterdir()] == ["sole.stl"]
    spec = load_toml(Path(res["spec"]))
    np.testing.assert_allclose(spec["feet"][0]["sole_size"], [0.1, 0.06], atol=1e-6)
    assert not res["stand"]["mujoco"]["fell"], res["stand"]


HIP_CASES = {
    # hip roll 30° off x (no name hint): the axis decides (a note)
    "tilted_30": ((("hip_a", f"{math.cos(0.5236)} 0 {math.sin(0.5236)}"),),
                  {"l_hip_roll": "l_hip_a"}, None),
    # hip yaw on z, then a joint 45° between x and z: the chain decides roll
    "chain": ((("hip_a", "0 0 1"), ("hip_b", "0.7071068 0 0.7071068")),
              {"l_hip_yaw": "l_hip_a", "l_hip_roll": "l_hip_b"}, None),
    # two joints 45° between x and z, no hint in the names: not decided, own names
    "undecided": ((("hip_a", "0.7071068 0 0.7071068"), ("hip_b", "0.7071068 0 -0.7071068")),
                  {"l_hip_a": "l_hip_a", "l_hip_b": "l_hip_b"}, "map it by hand"),
    # the same with names that say roll and yaw: taken from them, reported
    "named": ((("hip_roll", "0.7071068 0 0.7071068"), ("hip_yaw", "0.7071068 0 -0.7071068")),
              {"l_hip_roll": "l_hip_roll", "l_hip_yaw": "l_hip_yaw"}, "from its name"),
}


@pytest.mark.parametrize("case", list(HIP_CASES))
def test_roles_of_tilted_hip_joints(tmp_path, case) -> None:
    hip, roles, undecided = HIP_CASES[case]
    d = draft(biped_urdf(tmp_path / "b.urdf", hip=hip))
    for role, joint in roles.items():
        assert d.roles[role]["joint"] == joint
    said = [u for u in d.undecided if "l leg" in u and "axes do not decide" in u]
    if undecided is None:
        assert said == [] and not any("hip" in u for u in d.undecided), d.undecided
        assert "l_hip_roll" in d.roles
    else:
        assert len(said) == 2 and all(undecided in u for u in said), d.undecided
    if case == "undecided":
        assert "l_hip_roll" not in d.roles and "l_hip_yaw" not in d.roles


@pytest.mark.parametrize(("where", "name", "roots"), [
    ("", "LICENSE", ()),
    ("", "COPYING.txt", ()),
    ("..", "LICENCE", ("..",)),  # above the model, up to --asset-root
    ("..", "LICENSE", ()),  # above the model, no root there: not the model's
])
def test_the_upstream_licence_is_copied(tmp_path, where, name, roots) -> None:
    folder = tmp_path / "repo" / "urdf"
    folder.mkdir(parents=True)
    model = biped_urdf(folder / "b.urdf")
    (folder / where / name).write_text("the licence")
    res = robot_init(model, tmp_path / "pkg", name="lic", verify=False,
                     asset_roots=[folder / r for r in roots])
    copied = Path(res["spec"]).parent / name
    if where == "" or roots:
        assert copied.read_text() == "the licence" and res["license"]
    else:
        assert not copied.exists() and res["license"] is None
        assert any("no LICENSE" in n for n in res["notes"])


def test_the_drafted_cpg_network_of_the_hoap2_is_the_thesis_network(tmp_path) -> None:
    """Fig. 4.1: drafting the HOAP-2's URDF gives robots/hoap2/cpg_network.toml."""
    from locoframe.controllers.cpg_network import CpgNetwork

    root = Path(__file__).resolve().parents[2] / "robots" / "hoap2"
    (tmp_path / "net.toml").write_text(draft(root / "hoap2.urdf").cpg_network)
    assert CpgNetwork.from_toml(tmp_path / "net.toml") == CpgNetwork.from_toml(
        root / "cpg_network.toml")


@pytest.mark.parametrize(("roles", "edges"), [
    # no ankle roll: the hip roll hangs on the hip pitch only
    ({"l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "r_hip_roll", "r_hip_pitch",
      "r_knee", "r_ankle_pitch"},
     [("l_hip_pitch", "l_knee"), ("l_knee", "l_ankle_pitch"), ("l_hip_pitch", "l_hip_roll"),
      ("r_hip_pitch", "r_knee"), ("r_knee", "r_ankle_pitch"), ("r_hip_pitch", "r_hip_roll"),
      ("l_hip_pitch", "r_hip_pitch")]),
    # no hip pitch nor hip roll: the knee is the hub, the ankle roll hangs on it
    ({"l_knee", "l_ankle_pitch", "l_ankle_roll", "r_knee", "r_ankle_pitch", "r_ankle_roll"},
     [("l_knee", "l_ankle_pitch"), ("l_knee", "l_ankle_roll"), ("r_knee", "r_ankle_pitch"),
      ("r_knee", "r_ankle_roll"), ("l_knee", "r_knee")]),
])
def test_the_cpg_network_covers_the_roles_a_robot_has(roles, edges) -> None:
    from locoframe.robot_cpg import network_edges

    nodes, got = network_edges(roles)
    assert set(nodes) == roles and got == edges


@needs_mujoco
def test_a_drafted_robot_walks_with_the_cpg_controller(tmp_path, capsys) -> None:
    """``walk --controller cpg`` runs on a robot just drafted; on a spec without a network the
    error names the options that give one."""
    from locoframe.cli import main

    res = robot_init(biped_urdf(tmp_path / "b.urdf"), tmp_path / "pkg", name="tiny",
                     verify=False)
    gait = Path(__file__).resolve().parents[2] / "robots" / "hoap2" / "gaits" / "gentle.toml"
    args = ["walk", "--robot", res["spec"], "--gait", str(gait), "--controller", "cpg",
            "--duration", "0.3", "--json"]
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 0, capsys.readouterr().err
    spec = Path(res["spec"])
    spec.write_text(spec.read_text().replace('cpg_network = "cpg_network.toml"\n', ""))
    capsys.readouterr()
    with pytest.raises(SystemExit) as exit_:
        main(args)
    err = capsys.readouterr().err.strip().splitlines()
    assert exit_.value.code == 2 and len(err) == 1 and "--network FILE" in err[0], err


@needs_mujoco
def test_an_engine_that_cannot_load_the_draft_is_a_load_error(tmp_path, capsys) -> None:
    """A PLY torso: the model reader reads it, MuJoCo has no decoder for it. One error line
    naming the model, the engine and the mesh; nothing written."""
    import trimesh

    from locoframe.cli import main

    trimesh.creation.box(extents=(0.08, 0.12, 0.1)).export(tmp_path / "torso.ply")
    model = biped_urdf(tmp_path / "b.urdf")
    text = model.read_text()
    assert text.count('<box size="0.08 0.12 0.1"/>') == 1
    model.write_text(text.replace('<box size="0.08 0.12 0.1"/>', '<mesh filename="torso.ply"/>'))
    out = tmp_path / "pkg"
    with pytest.raises(SystemExit) as exit_:
        main(["robot", "init", str(model), "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert exit_.value.code == 2 and len(err) == 1, err
    assert str(model) in err[0] and "mujoco cannot load" in err[0] and "torso.ply" in err[0]
    assert "falls" not in err[0] and not out.exists()
