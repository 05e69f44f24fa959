"""The check scaled to the robot (docs/robots.md §4) on robots of our own making: the push rule
against its closed form, a 43 kg HOAP-2 the HOAP-2's push fraction toppled, every scenario
reported through a fall (text and --json), a robot without ankle roll (checked and searched
over the roles it has), and ``search`` refusing one without hip roll before anything runs.
MuJoCo."""

from __future__ import annotations

import json
import math
import re
import shutil
import sys
from pathlib import Path

import pytest

from locoframe import cli
from locoframe.backend import GRAVITY
from locoframe.experiments import check
from locoframe.experiments.check_scale import PUSH_MARGIN_FRACTION, push_force, push_geometry
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.session import Session

sys.path.insert(0, str(Path(__file__).parent / "model"))
from lf_test_models import FOOT_DROP, LEG, biped_urdf, spec_for

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="MuJoCo is not installed")

HOAP2 = Path(get_registry().robot_path("hoap2")).parent
#: The push of the check before it was scaled to the support polygon: the HOAP-2's 5 N along x
#: as a fraction of its weight, for every robot.
OLD_PUSH_FRACTION = 5.0 / (7.15989 * GRAVITY)
MASS_SCALE = 6.0


def hoap2_variant(root: Path, name: str, urdf: list[tuple[str, str]],
                  spec: list[tuple[str, str]]) -> Path:
    """A copy of the HOAP-2 folder named ``name`` with regex substitutions (pattern, repl) in
    its URDF and robot.toml; its robot.toml."""
    folder = root / name
    shutil.copytree(HOAP2, folder)
    for file, subs in (("hoap2.urdf", urdf), ("robot.toml", [('name = "hoap2"',
                                                              f'name = "{name}"'), *spec])):
        text = (folder / file).read_text()
        for pattern, repl in subs:
            text, n = re.subn(pattern, repl, text, flags=re.M)
            assert n, (file, pattern)
        (folder / file).write_text(text)
    return folder / "robot.toml"


def _times(k: float):
    return lambda m: f'{m[1]}="{float(m[2]) * k:.9g}"'


def heavy_robot(root: Path) -> Path:
    """The HOAP-2 six times as heavy (43 kg: masses, inertias, servo gains and torque limits
    times 6, so it stands as the HOAP-2 does) on soles 60 mm long centred 5 mm behind the
    ankle: 25 mm from its ground CoM to the soles' front edge along the push, 64 mm on the
    HOAP-2. The HOAP-2's push fraction moves its static CoP 1.18 times that far."""
    scale = _times(MASS_SCALE)
    sole = ('<origin xyz="0.0112 0 -0.033" rpy="0 0 0"/>\n      <geometry><box size="0.094 ',
            '<origin xyz="-0.005 0 -0.033" rpy="0 0 0"/>\n      <geometry><box size="0.06 ')
    return hoap2_variant(root, "heavy", urdf=[
        (r'(value)="([^"]+)"', scale),
        (r'\b(i[xyz]{2})="([^"]+)"', scale),
        (r'(effort)="([^"]+)"', scale),
        (re.escape(sole[0]), sole[1]),
    ], spec=[
        (r"^(kp) = ([0-9.]+)$", lambda m: f"kp = {float(m[2]) * MASS_SCALE:.6g}"),
        (r"^(kd) = ([0-9.]+)$", lambda m: f"kd = {float(m[2]) * MASS_SCALE:.6g}\n"
                                          f"torque_limit = {9 * MASS_SCALE:g}"),
        (r"^sole_center = \[0.0112,", "sole_center = [-0.005,"),
        (r"^sole_size = \[0.094,", "sole_size = [0.06,"),
        (r"^sensors = .*$", "sensors = [[0.025, 0.021], [0.025, -0.021], [-0.025, 0.021], "
                            "[-0.025, -0.021]]"),
    ])


def no_ankle_roll_robot(root: Path) -> Path:
    """The HOAP-2 with its ankle roll joints fixed and their roles gone."""
    return hoap2_variant(root, "noroll", urdf=[
        (r'<joint name="([lr]leg_joint_6)" type="revolute">', r'<joint name="\1" type="fixed">'),
    ], spec=[
        (r"^\[joints\.[lr]_ankle_roll\]\n(.+\n)+?\n", ""),
        (r"^[lr]_ankle_roll = .*\n", ""),
        (r'^cpg_network = .*\n', ""),
    ])


@pytest.fixture(scope="module")
def heavy(tmp_path_factory) -> Path:
    return heavy_robot(tmp_path_factory.mktemp("robots"))


def old_push_force(robot) -> tuple[float, float, float]:
    """The check's push before it was scaled: OLD_PUSH_FRACTION of M g along (1, 0.6, 0)."""
    fx = OLD_PUSH_FRACTION * robot.mass * GRAVITY
    return (fx, 0.6 * fx, 0.0)


@pytest.fixture
def old_push(monkeypatch):
    """The check with its old push."""
    monkeypatch.setattr(check, "push_force", old_push_force)


def test_push_rule_against_its_closed_form(tmp_path) -> None:
    """The small biped (tests/model): 2.1 kg, ground CoM at the origin, the push at the torso
    COM 2 LEG + FOOT_DROP = 0.27 m high, soles x in [-0.04, 0.06] m, y to ±0.07 m: along
    (1, 0.6) the front edge is 0.06 √1.36 m away (it leaves at y = 0.036), so the push is
    |F| = M g d / (3 z)."""
    robot = load_robot(spec_for(biped_urdf(tmp_path / "b.urdf")))
    z, d, mass = 2 * LEG + FOOT_DROP, 0.06 * math.sqrt(1.36), 0.6 + 10 * 0.15
    geometry = push_geometry(robot)
    assert geometry["height_m"] == pytest.approx(z, abs=1e-12)
    assert geometry["margin_m"] == pytest.approx(d, abs=1e-12)
    assert geometry["mass_kg"] == pytest.approx(mass, rel=1e-8)  # + the massless link's 1e-9
    f = mass * GRAVITY * d / (3 * z)
    assert pytest.approx(1 / 3) == PUSH_MARGIN_FRACTION
    assert push_force(robot) == pytest.approx((f / math.sqrt(1.36), 0.6 * f / math.sqrt(1.36),
                                               0.0), rel=1e-8)


def test_the_scaled_check_holds_the_heavy_robot_the_old_push_toppled(heavy, monkeypatch) -> None:
    """The old push (the HOAP-2's fraction of the weight, 35 N here) topples the 43 kg robot;
    the scaled push (9.9 N) moves its CoP by the stated third of the way to the edge (the
    closed form, measured as the push's share of the ZMP) and the whole check passes."""
    with Session("mujoco", str(heavy)) as s:
        new = check.run_check(s.backend, s.robot)
        with monkeypatch.context() as m:
            m.setattr(check, "push_force", old_push_force)
            run = check.run_scenario(s.backend, s.robot, "push")
        assert run.fell and run.fall_time_s < 1.0
    assert new["passed"], new
    assert new["push"]["force_n"] == pytest.approx(9.87, abs=0.01)
    shift = new["push"]["fraction"] * new["push"]["margin_m"]
    assert new["checks"]["I2_push_terms_matter"]["value"] == pytest.approx(shift, rel=0.02)


def test_every_scenario_is_reported_when_one_falls(heavy, old_push, capfd) -> None:
    """Under the old push the heavy robot falls in the push scenario only: --json has every
    scenario and every check's value, text mode prints them all (no KeyError)."""
    assert cli.run(["check", "--robot", str(heavy), "--json"]) == 1
    result = json.loads(capfd.readouterr().out)
    assert result["fell"] == ["push"]
    scenarios = result["scenarios"]
    assert not scenarios["static"]["fell"] and not scenarios["sway"]["fell"]
    assert scenarios["push"]["fell"] and 0 < scenarios["push"]["fall_time_s"] < 1.0
    assert 0 < scenarios["push"]["samples"] < 2000
    checks = result["checks"]
    assert checks["I1_static"]["passed"] and checks["I1_sway"]["samples"] == 2000
    assert not checks["I1_push"]["passed"] and checks["I1_push"]["value"] is not None
    assert cli.run(["check", "--robot", str(heavy)]) == 1
    text = capfd.readouterr().out
    fall = f"{scenarios['push']['fall_time_s']:.3f}"
    assert re.search(rf"push\s*│\s*2\s*│\s*{fall}", text), text
    for name in ("static", "sway", *checks):
        assert name in text
    assert "FAILED" in text


def test_robot_check_and_search_without_ankle_roll(tmp_path, capfd) -> None:
    """No ankle roll: ``robot check`` runs (the sway without its roll, said in a note) and
    passes on MuJoCo; ``search`` runs the sine gait over the roles the robot has (the ankle
    roll term dropped, docs/robots.md §4) and writes a best gait; a robot without a hip roll
    is refused before anything runs (exit 2, the missing roles named, no folder)."""
    robot = no_ankle_roll_robot(tmp_path)
    assert cli.run(["robot", "check", str(robot), "--backends", "mujoco", "--json"]) == 0
    row = json.loads(capfd.readouterr().out)["engines"]["mujoco"]
    assert row["passed"], row["failures"]
    assert row["notes"] == ["no l_ankle_roll, r_ankle_roll role: the sway scenario leaves out "
                            "the lateral roll"]
    out = tmp_path / "search"
    tiny = ["--particles", "2", "--iterations", "1", "--duration", "1", "--executor", "serial"]
    assert cli.run(["search", "--robot", str(robot), "--out", str(out), *tiny]) == 0
    capfd.readouterr()
    assert (out / "best.toml").is_file()
    spec = robot.read_text()
    no_hip_roll = robot.parent / "robot_nohiproll.toml"
    no_hip_roll.write_text(spec.replace("[joints.l_hip_roll]", "[joints.l_hip_x]")
                           .replace("[joints.r_hip_roll]", "[joints.r_hip_x]"))
    out = tmp_path / "search2"
    with pytest.raises(SystemExit) as exc:
        cli.main(["search", "--robot", str(no_hip_roll), "--out", str(out), *tiny])
    assert exc.value.code == 2
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "l_hip_roll, r_hip_roll" in err[0] and "robot_nohiproll" in err[0]
    assert not out.exists()
