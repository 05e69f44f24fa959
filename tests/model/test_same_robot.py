"""The same robot on every engine: mesh feet and MJCF models stand at the same height with the
same normal force on every installed engine, within the tolerances of ``robot check``
(docs/engines.md §6); MJCF models reach PyBullet and DART as their URDF
(locoframe.model.mjcf_urdf)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from locoframe.experiments.robot_check import HEIGHT_ATOL_M, standing_disagreements
from locoframe.experiments.stand import run_stand
from locoframe.model import MASSLESS_KG, read_model
from locoframe.model.engine_file import engine_urdf
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.robot_init import robot_init
from locoframe.testing.conformance import make_backend

sys.path.insert(0, str(Path(__file__).parent))
from lf_test_models import biped_mjcf, biped_urdf, box_stl, spec_for

BACKENDS = sorted(get_registry().classes("backends"))
needs_engines = pytest.mark.skipif(len(BACKENDS) < 2, reason="needs two backends")

#: name -> the model file written into a folder: mesh feet (a box STL), an MJCF with box
#: soles, an MJCF with capsule soles whose knees turn about a point off the shank's origin, an
#: MJCF with rotated mesh soles.
MODELS = {
    "urdf_mesh_feet": lambda d: biped_urdf(d / "b.urdf", foot="mesh",
                                          mesh=str(box_stl(d / "sole.stl"))),
    "mjcf": lambda d: biped_mjcf(d / "m.xml"),
    "mjcf_capsule_soles_off_axis_knees": lambda d: biped_mjcf(
        d / "m.xml", sole="capsules", knee_pos="0.02 0 0.01"),
    "mjcf_mesh_soles": lambda d: biped_mjcf(
        (box_stl(d / "sole.stl", (0.1, 0.02, 0.06)), d / "m.xml")[1], sole="mesh"),
}


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))


@needs_engines
@pytest.mark.parametrize("model", list(MODELS))
def test_robot_init_stands_the_draft_alike_on_every_engine(tmp_path, model) -> None:
    """robot init's verifying stand runs on every installed engine, and the engines agree."""
    res = robot_init(MODELS[model](tmp_path), tmp_path / "pkg")
    assert sorted(res["stand"]) == BACKENDS
    assert standing_disagreements(res["stand"]) == []
    assert not any(s["fell"] for s in res["stand"].values())
    for s in res["stand"].values():  # where the draft's geometry puts it (a box feet's too)
        assert s["base_height_m"] == pytest.approx(res["standing_height_m"], abs=HEIGHT_ATOL_M)
    assert not [u for u in res["undecided"] if "disagree" in u]
    boxed = [n for n in res["notes"] if "is a box in the package's model" in n]
    assert len(boxed) == (2 if "mesh" in model else 0)


def test_a_draft_stands_on_darts_stiffer_contact(tmp_path) -> None:
    """DART's contact CFM in the spec (robot_init.ENGINES: heavier robots creep on 5e-3), and
    the engine runs with it."""
    res = robot_init(MODELS["mjcf"](tmp_path), tmp_path / "pkg", verify=False)
    robot = load_robot(res["spec"])
    assert robot.engine_settings("dart") == {"contact_cfm": 1e-3}
    if "dart" in BACKENDS:
        assert make_backend("dart", robot).describe()["contact_constraint"]["cfm"] == 1e-3


@needs_engines
@pytest.mark.parametrize("model", list(MODELS))
def test_a_hand_written_spec_stands_alike_on_every_engine(tmp_path, model) -> None:
    """No robot init: a spec on the model file as it is (DART collides mesh feet with FCL)."""
    robot = load_robot(spec_for(MODELS[model](tmp_path)))
    stands = {}
    for name in BACKENDS:
        backend = make_backend(name, robot)
        stands[name] = run_stand(backend, robot, duration_s=1.0)
        backend.close()
    assert standing_disagreements(stands) == []
    for s in stands.values():
        assert s["normal_force_n"] == pytest.approx(s["weight_n"], rel=0.01)


def test_an_mjcf_urdf_has_the_mjcf_models_kinematics_masses_and_geometry(tmp_path) -> None:
    """Read back, the URDF of an MJCF (capsules, off-axis knees, a two-hinge hip) has every
    link where the MJCF model has it, at bent postures, and the same masses and soles."""
    m = read_model(MODELS["mjcf_capsule_soles_off_axis_knees"](tmp_path))
    u = read_model(engine_urdf(m))
    pivots = sorted(set(u.links) - set(m.links))  # the knees' axis points, massless
    assert pivots == ["l_shank@l_knee", "r_shank@r_knee"]
    assert u.total_mass == pytest.approx(m.total_mass + 2 * MASSLESS_KG, rel=1e-12)
    rng = np.random.default_rng(0)
    for _ in range(3):
        q = {j.name: float(rng.uniform(-0.6, 0.6)) for j in m.movable_joints}
        pm, pu = m.link_poses(q), u.link_poses(q)
        for link in m.links:
            np.testing.assert_allclose(pu[link][0], pm[link][0], atol=1e-12)
            np.testing.assert_allclose(pu[link][1], pm[link][1], atol=1e-12)
            assert u.inertials[link].mass == m.inertials[link].mass
        assert u.lowest_z(q) == pytest.approx(m.lowest_z(q), abs=1e-4)  # round shapes: 0.2 %
        np.testing.assert_allclose(u.com(q), m.com(q), atol=1e-12)


#: name -> (stands: backend -> height m, normal force N, weight N; fell), the lines expected.
STANDS = {
    "agree": ({"a": (0.5, 100.0, 100.0, False), "b": (0.5 + HEIGHT_ATOL_M / 2, 100.5, 100.0,
                                                    False)}, []),
    "one engine lower": ({"a": (0.84, 397.6, 397.6, False), "b": (0.805, 397.6, 397.6, False),
                          "c": (0.841, 397.6, 397.6, False)},
                         ["engines disagree: the torso stands at 0.8400 m on a, 0.8050 m on b, "
                          "0.8410 m on c (more than 0.002 m apart)"]),
    "normal force": ({"a": (0.5, 98.0, 100.0, False), "b": (0.5, 100.0, 100.0, False)},
                     ["engines disagree: the normal force is 98.0000 N on a, 100.0000 N on b "
                      "(more than 1 N apart)"]),
    "a fall is left out": ({"a": (0.5, 100.0, 100.0, False), "b": (0.1, 40.0, 100.0, True)},
                           []),
}


@pytest.mark.parametrize("case", list(STANDS))
def test_standing_disagreements(case) -> None:
    given, expected = STANDS[case]
    stands = {b: {"base_height_m": h, "normal_force_n": f, "weight_n": w, "fell": fell}
              for b, (h, f, w, fell) in given.items()}
    assert standing_disagreements(stands) == expected


#: case -> (robot: a key of MODELS or the bundled hoap2, DART settings, the detector its world
#: uses or the error it gets).
DETECTORS = {
    "mesh feet, auto": ("urdf_mesh_feet", {"collision_detector": "auto"}, "fcl"),
    "mesh feet, default": ("urdf_mesh_feet", {}, "fcl"),
    "mesh feet, dart": ("urdf_mesh_feet", {"collision_detector": "dart"},
                        r"collision_detector 'dart' with collision meshes on the feet "
                        r"\(l_foot, r_foot\): DART's own detector lets meshes sink"),
    "box feet, auto": ("hoap2", {"collision_detector": "auto"}, "dart"),
    "box feet, auto, a plane ground": ("hoap2", {"collision_detector": "auto",
                                                 "ground_shape": "plane"}, "fcl"),
}


@pytest.mark.skipif("dart" not in BACKENDS, reason="needs the DART backend")
@pytest.mark.parametrize("case", list(DETECTORS))
def test_dart_collides_mesh_feet_with_fcl(tmp_path, case) -> None:
    """DART's own detector would let mesh feet sink (docs/engines.md §4): ``auto`` (the
    default) picks FCL for them and records it, an explicit ``dart`` is refused before anything
    runs; primitive feet keep DART's own detector."""
    from locoframe.errors import ModelLoadError
    from locoframe.testing.conformance import hoap2

    model, settings, expected = DETECTORS[case]
    robot = hoap2() if model == "hoap2" else load_robot(spec_for(MODELS[model](tmp_path)))
    backend = get_registry().get("backends", "dart")(settings)
    if expected in ("fcl", "dart"):
        backend.load(robot)
        assert backend.describe()["settings"]["collision_detector"] == expected
        assert backend.dart_world.getCollisionDetector().getType() == expected
        return
    with pytest.raises(ModelLoadError, match=expected):
        backend.load(robot)
