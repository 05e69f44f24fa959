"""``stability --force-unit weight`` (forces as fractions of the robot's weight, pushed in
newtons, both stated) and a sweep whose gait falls before it is sampled (the report says so at
its top and ranks nothing). Tiny MuJoCo sweeps, one process."""

from __future__ import annotations

import json

import pytest

from locoframe.backend import GRAVITY
from locoframe.cli import main
from locoframe.cli import run as cli_run
from locoframe.registry import get_registry
from locoframe.robot import load_robot

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="MuJoCo is not installed")

SMALL = ["--runs", "1", "--cycles", "1", "--executor", "serial", "--indicators", "cop,com",
         "--json"]
#: A HOAP-2 gait far outside its bounds: it falls at 0.544 s on MuJoCo.
TOPPLE = """name = "topple"
description = "falls at once"
frequency_hz = 1.0
startup_s = 0.2
torso_pitch_rad = 0.8
[hip_roll]
amplitude = 0.3
phase = 0.0
offset = 0.0
[hip_pitch]
amplitude = 0.6
phase = 0.1
offset = 0.0
[knee]
amplitude = 0.6
phase = -2.6
offset = 0.4
[ankle_pitch]
amplitude = 0.4
phase = 1.7
offset = -0.3
"""


def test_forces_as_fractions_of_the_weight(tmp_path) -> None:
    out = tmp_path / "sweep"
    assert cli_run(["stability", "--out", str(out), "--forces", "0,0.02", "--force-unit",
                    "weight", "--sample-after", "1", *SMALL]) == 0
    weight = load_robot(get_registry().robot_path("hoap2")).mass * GRAVITY
    s = json.loads((out / "summary.json").read_text())
    assert s["force_unit"] == "weight" and s["force_fractions"] == [0.0, 0.02]
    assert s["weight_n"] == pytest.approx(weight, rel=1e-12)
    assert s["forces"] == pytest.approx([0.0, 0.02 * weight], rel=1e-12)
    assert [r["force_fraction"] for r in s["success"]] == [0.0, 0.02]
    pushed = json.loads((out / "runs" / "f001-r00000.json").read_text())
    assert pushed["force_n"] == pytest.approx(0.02 * weight, rel=1e-12)
    md = (out / "report.md").read_text()
    assert "| forces, × M g | 0, 0.02 |" in md and f"| forces, N | 0, {0.02 * weight:.3g} |" in md
    assert f"| weight M g, N | {weight:.4g} |" in md and "| force (× M g) | force (N) |" in md


def test_newtons_stay_the_default(tmp_path) -> None:
    """A sweep in newtons records no unit of its own (stored folders keep their meaning) and
    its summary says newton, with the weight for reference."""
    out = tmp_path / "sweep"
    assert cli_run(["stability", "--out", str(out), "--forces", "1", "--sample-after", "1",
                    *SMALL]) == 0
    assert "force_unit" not in json.loads((out / "config.json").read_text())
    s = json.loads((out / "summary.json").read_text())
    assert s["force_unit"] == "newton" and s["forces"] == [1.0] and "force_fractions" not in s
    assert s["weight_n"] == pytest.approx(7.15989 * GRAVITY, rel=1e-4)


def test_a_fraction_above_the_weight_is_bad_input(tmp_path, capsys) -> None:
    out = tmp_path / "sweep"
    with pytest.raises(SystemExit) as exc:
        main(["stability", "--out", str(out), "--forces", "0,2", "--force-unit", "weight"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "field 'forces'" in err[0] and "[2.0]" in err[0]
    assert "0 to 1" in err[0] and not out.exists()


@pytest.mark.parametrize(("sample_after", "says"), [
    ("3", "no Poincaré samples: every run fell or failed before sampling began"),
    ("0.2", "every run fell before its first step after the start-up"),  # samples, no spread
])
def test_a_gait_that_falls_before_sampling(tmp_path, sample_after, says) -> None:
    gait = tmp_path / "topple.toml"
    gait.write_text(TOPPLE)
    out = tmp_path / "sweep"
    assert cli_run(["stability", "--out", str(out), "--forces", "0,1", "--gait", str(gait),
                    "--sample-after", sample_after, *SMALL]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert says in s["warning"] and "the runs fell at 0.544–0.544 s" in s["warning"]
    assert s["indicator_quality"] == []
    md = (out / "report.md").read_text()
    first = md.split("\n## ")[1]
    assert first.startswith("Warning") and says in first
    ranking = md.split("## Indicator ranking")[1].split("\n## ")[0]
    assert "No indicator is ranked" in ranking and "| rank |" not in ranking
