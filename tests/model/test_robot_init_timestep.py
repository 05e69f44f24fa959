"""``robot init`` on robots of our own making: the physics step from the stance's ankle damping
ratio (docs/robots.md §2): a tall top-heavy biped gets 0.5 ms on every engine, its kd sized
at that step and its kp at 1 ms; the small biped keeps the engines' 1 ms."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from locoframe import robot_init
from locoframe.backend import GRAVITY
from locoframe.robot import load_robot
from locoframe.robot_init import ANKLE_ZETA_MIN, draft, write_package

sys.path.insert(0, str(Path(__file__).parent))
from lf_test_models import biped_urdf


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))


def top_heavy(path: Path) -> Path:
    """The small biped with a 2 kg torso whose COM stands 0.6 m above the hips."""
    biped_urdf(path)
    text = path.read_text()
    old = '<origin xyz="0 0 0.0"/><mass value="0.6"/>'
    assert old in text
    path.write_text(text.replace(old, '<origin xyz="0 0 0.6"/><mass value="2"/>', 1))
    return path


def _zeta(d) -> float:
    """The stance's ankle damping ratio in closed form, from the draft's written gains: the
    body a point mass at the COM height above the ankle axes on both ankle servos."""
    q = {v["joint"]: v["sign"] * d.standing.get(r, 0.0) for r, v in d.roles.items()}
    ankle = d.model.joint(d.roles["l_ankle_pitch"]["joint"])
    h = float(d.model.com(q)[2] - d.model.link_poses(q)[ankle.child][0][2])
    m = d.model.total_mass
    kp = d.roles["l_ankle_pitch"]["kp"] + d.roles["r_ankle_pitch"]["kp"]
    kd = d.roles["l_ankle_pitch"]["kd"] + d.roles["r_ankle_pitch"]["kd"]
    return kd / (2 * math.sqrt((kp - m * GRAVITY * h) * m * h * h))


def test_top_heavy_biped_gets_half_a_millisecond(tmp_path, monkeypatch) -> None:
    model = top_heavy(tmp_path / "t.urdf")
    d = draft(model, name="tall")
    assert {b: s["timestep"] for b, s in d.engines.items()} == {
        "dart": 5e-4, "mujoco": 5e-4, "pybullet": 5e-4}
    assert d.engines["dart"]["contact_cfm"] == 1e-4
    assert d.engines["dart"]["contact_error_allowance"] == 1e-4
    assert any("physics step 0.5 ms" in n for n in d.notes)
    monkeypatch.setattr(robot_init, "TIMESTEPS", (1e-3,))
    d1 = draft(model, name="tall")
    assert "timestep" not in d1.engines["dart"] and "mujoco" not in d1.engines
    assert _zeta(d1) < ANKLE_ZETA_MIN <= _zeta(d)
    # kp sized at 1 ms (at 1 ms also scaled by <= 1 % for the coupled bound), kd at the step
    for role in ("l_ankle_pitch", "r_knee"):
        assert d1.roles[role]["kp"] <= d.roles[role]["kp"] <= 1.01 * d1.roles[role]["kp"]
        assert d.roles[role]["kd"] > 1.5 * d1.roles[role]["kd"]
    spec = write_package(d, tmp_path / "pkg")
    robot = load_robot(str(spec))
    assert robot.engine_settings("mujoco")["timestep"] == 5e-4
    from locoframe.session import Session

    with Session("mujoco", str(spec)) as s:
        assert s.backend.dt == 5e-4


def test_small_biped_keeps_one_millisecond(tmp_path) -> None:
    d = draft(biped_urdf(tmp_path / "b.urdf"))
    assert _zeta(d) >= ANKLE_ZETA_MIN
    assert d.engines == {"dart": {"contact_cfm": 1e-3}}
    assert not any("physics step" in n for n in d.notes)


def test_fine_step_dart_leaves_a_shallow_dig_alone(tmp_path) -> None:
    """At the draft's 0.5 ms and CFM 1e-4 a robot dug in 60 µm (as a landing digs a foot in)
    is pushed out by DART at up to 1 mm/s (on the H1-2 that lifts the other foot out of
    contact); with the draft's 0.1 mm error allowance it stays where it is. Recovered: how much
    less deep than the dig it ends, against the same robot placed without the dig."""
    from locoframe.run import IDENTITY_QUAT, hold
    from locoframe.session import load_backend

    spec = write_package(draft(top_heavy(tmp_path / "t.urdf"), name="tall"), tmp_path / "pkg")
    robot = load_robot(str(spec))
    dig, hold_s = 60e-6, 0.02
    recovered = {}
    for allowance in (0.0, None):  # DART's own 0, the draft's
        settings = {} if allowance is None else {"contact_error_allowance": allowance}
        backend = load_backend("dart", robot, settings)
        assert backend.settings.contact_error_allowance == (
            robot_init.ENGINES_FINE_STEP["dart"]["contact_error_allowance"]
            if allowance is None else 0.0)
        end = []
        for d in (0.0, dig):
            z0 = robot.standing_base_height() - d
            backend.reset(robot.standing_joints, np.array([0.0, 0.0, z0]), IDENTITY_QUAT)
            hold(backend, robot.standing_joints, hold_s)
            end.append(backend.base_pose()[0][2])
        recovered[allowance] = dig + end[1] - end[0]
        backend.close()
    assert recovered[0.0] > 0.5 * 1e-3 * hold_s  # pushed out at about DART's 1 mm/s cap
    assert abs(recovered[None]) < 0.2 * recovered[0.0]  # measured: 2.5 µm against 20.9 µm
