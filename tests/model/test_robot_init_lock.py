"""``robot init`` on robots of our own making: light joints off the legs fixed at their
standing angle (the child link where it stood), heavy ones kept; the coupled-gain rule scales
only the joints of the modes above the bound (docs/robots.md §2)."""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from locoframe.model import read_model
from locoframe.model.lock import LOCK_MASS_FRACTION, lock_urdf, subtree_mass
from locoframe.robot import load_robot
from locoframe.robot_init import KD_SPECTRAL, _mode_scaling, draft, write_package

sys.path.insert(0, str(Path(__file__).parent))
from lf_test_models import biped_urdf


@pytest.fixture(autouse=True)
def _cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOCOFRAME_CACHE", str(tmp_path / "cache"))


def _limb(name: str, parent: str, xyz: str, axis: str, mass: float) -> tuple[str, str]:
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{name}_link"/><origin xyz="{xyz}" rpy="0.1 0 0.2"/>'
            f'<axis xyz="{axis}"/><limit lower="-1" upper="1" effort="2" velocity="5"/></joint>',
            f'<link name="{name}_link"><inertial><origin xyz="0.01 0 0"/><mass value="{mass}"/>'
            '<inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>'
            "</link>")


def biped_with_arm(path: Path) -> Path:
    """The small biped (1.5 kg) with an arm of 0.2 kg on its torso and, on the arm, a finger
    of 1 g (0.07 % of the mass) with a fingertip of 1 g."""
    biped_urdf(path)
    text = path.read_text()
    parts = [_limb("arm", "torso", "0 0.08 0.08", "0 1 0", 0.2),
             _limb("finger", "arm_link", "0.05 0 0", "0 0 1", 0.001),
             _limb("tip", "finger_link", "0.01 0 0", "0 1 0", 0.001)]
    extra = "".join(j + link for j, link in parts)
    path.write_text(text.replace("</robot>", extra + "</robot>"))
    return path


def test_light_joints_off_the_legs_are_fixed_heavy_ones_kept(tmp_path) -> None:
    model_path = biped_with_arm(tmp_path / "b.urdf")
    model = read_model(model_path)
    limit = LOCK_MASS_FRACTION * model.total_mass
    assert subtree_mass(model, "finger_link") == pytest.approx(0.002)
    assert limit > 0.002
    assert subtree_mass(model, "arm_link") > limit
    d = draft(model_path, name="arm")
    joints = {v["joint"] for v in d.roles.values()}
    assert "arm" in joints and not {"finger", "tip"} & joints
    assert {"l_ankle_roll", "r_knee"} <= joints  # the legs keep every joint, light or not
    assert d.locked == {"finger": 0.0, "tip": 0.0}
    assert any("2 joint(s) off the legs" in n and "finger, tip" in n for n in d.notes)
    spec = write_package(d, tmp_path / "pkg")
    robot = load_robot(spec)
    types = {j.name: j.type for j in robot.urdf.joints}
    assert types["finger"] == types["tip"] == "fixed" and types["arm"] == "revolute"
    assert robot.mass == pytest.approx(model.total_mass, rel=1e-12)


def test_a_fixed_joint_keeps_its_child_where_it_stood(tmp_path) -> None:
    """lock_urdf at 0.4 rad: read back, every link is where the original model puts it with
    that joint at 0.4 rad (and the others at their angles)."""
    model_path = biped_with_arm(tmp_path / "b.urdf")
    model = read_model(model_path)
    tree = ET.parse(model_path)
    lock_urdf(tree, model, {"finger": 0.4})
    out = tmp_path / "locked.urdf"
    tree.write(out)
    locked = read_model(out)
    q = {"arm": -0.3, "tip": 0.2, "l_knee": 0.5}
    want = model.link_poses({**q, "finger": 0.4})
    got = locked.link_poses(q)
    for link, (p, r) in want.items():
        np.testing.assert_allclose(got[link][0], p, atol=1e-12)
        np.testing.assert_allclose(got[link][1], r, atol=1e-12)


def test_mode_scaling_scales_only_the_modes_above_the_bound() -> None:
    """Two uncoupled blocks: a 1 x 1 one above the bound (scaled by bound / (a g dt), the
    closed form) and a coupled 2 x 2 one below it (kept); the result is within the bound."""
    a = np.zeros((3, 3))
    a[0, 0] = 2000.0
    a[1:, 1:] = [[300.0, 100.0], [100.0, 300.0]]
    gains = np.array([1.0, 1.0, 1.0])
    rho, scale = _mode_scaling(a, gains, KD_SPECTRAL, 1e-3)
    assert rho == pytest.approx(2.0)
    np.testing.assert_allclose(scale, [KD_SPECTRAL / 2.0, 1.0, 1.0])
    lam = np.max(np.linalg.eigvals(a @ np.diag(gains * scale)).real) * 1e-3
    assert lam <= KD_SPECTRAL * (1 + 1e-9)
