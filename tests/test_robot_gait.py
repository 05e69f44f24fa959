"""``locoframe robot gait``: the Froude frequency, the seeds' scaling, the spec edit, a tiny real
search that writes a gait and ``default_gait``, and the refusals before any search
(docs/servo_and_gaits.md §10)."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest

from locoframe import cli
from locoframe.config import tomllib
from locoframe.controllers.gait_bounds import HOAP2_LEG_M, gait_bounds, leg_geometry
from locoframe.controllers.sine_gait import BOUNDS, DEG, SEARCH_KEYS, load_gait
from locoframe.experiments.robot_gait import (
    HOAP2_HZ,
    default_frequency,
    hoap2_seeds,
    scale_seed,
)
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.toml_text import with_top_level_pair

HOAP2 = Path(get_registry().robot_path("hoap2")).parent
TODDLERBOT = Path(get_registry().robot_path("toddlerbot")).parent
#: The smallest budget: 2 particles x 1 iteration, 1 s walks, pick of the best 2.
TINY = ["--particles", "2", "--iterations", "1", "--duration", "1", "--top", "2",
        "--workers", "1"]


def _robot(name: str) -> Robot:
    return load_robot(get_registry().robot_path(name))


def run_cli(capture, *args: str) -> tuple[int, str, str]:
    """``locoframe ARGS`` in this process: exit status, stdout, stderr (``capture``: capsys, or
    capfd for ``--json``, which writes to the file descriptor)."""
    with pytest.raises(SystemExit) as exc:
        cli.main([str(a) for a in args])
    out = capture.readouterr()
    return exc.value.code, out.out, out.err


@pytest.mark.parametrize("name", ["hoap2", "toddlerbot", "talos"])
def test_default_frequency_is_the_froude_closed_form(name) -> None:
    """f = 0.75 Hz sqrt(0.2405 m / l), rounded to 0.01 Hz; 0.75 Hz is the HOAP-2's default
    gait's frequency, so the HOAP-2 gets it back."""
    robot = _robot(name)
    leg = leg_geometry(robot)[1]
    assert default_frequency(robot) == round(0.75 * math.sqrt(0.2405 / leg), 2)
    assert HOAP2_LEG_M == 0.2405
    hoap2 = _robot("hoap2")
    assert load_gait(hoap2.gaits_dir / f"{hoap2.spec.default_gait}.toml").frequency_hz \
        == HOAP2_HZ == default_frequency(hoap2)


def test_seeds_sit_where_the_hoap2_gaits_sit_in_table_2_1() -> None:
    """Each amplitude times the robot's upper bound over Table 2.1's; phases, offsets and the
    start-up fraction kept, clipped to the robot's bounds. The HOAP-2's own seeds are its
    gaits unchanged, nearest 0.75 Hz first and without repeats."""
    bounds = {**BOUNDS, "hip_roll.amplitude": (0.0, 5 * DEG), "knee.offset": (0.0, 20 * DEG)}
    x = [10 * DEG, 30 * DEG, 0.3, 20 * DEG, -2.5, 25 * DEG, 5 * DEG, 1.9, -0.3, 0.9]
    want = dict(zip(SEARCH_KEYS, x, strict=True)) | {"hip_roll.amplitude": 2.5 * DEG,
                                                     "knee.offset": 20 * DEG}
    assert scale_seed(x, bounds) == pytest.approx([want[k] for k in SEARCH_KEYS])

    hoap2 = _robot("hoap2")
    seeds = hoap2_seeds(BOUNDS, 5)
    gaits = {n: load_gait(hoap2.gaits_dir / f"{n}.toml") for n, _ in seeds}
    assert [g.frequency_hz for g in gaits.values()][:3] == [0.75] * 3
    assert len({tuple(x) for _, x in seeds}) == 5
    for name, x in seeds:
        assert x == pytest.approx(gaits[name].to_vector())

    talos = gait_bounds(_robot("talos"))
    for (name, x), (_, y) in zip(hoap2_seeds(talos, 5), seeds, strict=True):
        for key, a, b in zip(SEARCH_KEYS, x, y, strict=False):
            ratio = talos[key][1] / BOUNDS[key][1] if key.endswith("amplitude") else 1.0
            assert a == pytest.approx(b * ratio), (name, key)


@pytest.mark.parametrize("text, want", [
    ('name = "r"\ndefault_gait = "old"\n\n[fall]\nx = 1\n',
     'name = "r"\ndefault_gait = "new"\n\n[fall]\nx = 1\n'),
    ('# head\nname = "r"\nmodel = "m"\n\n# the fall\n[fall]\nx = 1\n',
     '# head\nname = "r"\nmodel = "m"\ndefault_gait = "new"\n\n# the fall\n[fall]\nx = 1\n'),
    ('name = "r"', 'name = "r"\ndefault_gait = "new"\n'),
])
def test_default_gait_goes_into_the_root_table(text, want) -> None:
    assert with_top_level_pair(text, "default_gait", "new") == want


def _toddlerbot_without_gaits(tmp_path: Path) -> Path:
    """A copy of the ToddlerBot without gait files and without default_gait; its spec."""
    folder = tmp_path / "toddlerbot"
    shutil.copytree(TODDLERBOT, folder)
    for gait in (folder / "gaits").glob("*.toml"):
        gait.unlink()
    spec = folder / "robot.toml"
    text = spec.read_text()
    spec.write_text("".join(line for line in text.splitlines(keepends=True)
                            if not line.startswith("default_gait")))
    return spec


def test_robot_gait_writes_the_gait_and_default_gait_and_never_overwrites(tmp_path,
                                                                          capsys) -> None:
    """A tiny real search on MuJoCo: the picked gait goes into gaits/<backend>-<f>hz.toml and
    its name into robot.toml (nothing else of the spec changes); a second run refuses before
    searching and changes nothing; --force replaces both."""
    spec = _toddlerbot_without_gaits(tmp_path)
    before = tomllib.loads(spec.read_text())
    status, out, err = run_cli(capsys, "robot", "gait", spec, *TINY)
    assert status == 0, err
    name = f"mujoco-{default_frequency(load_robot(spec)):g}hz"
    gait_file = spec.parent / "gaits" / f"{name}.toml"
    assert tomllib.loads(spec.read_text()) == {**before, "default_gait": name}
    robot = load_robot(spec)
    gait = load_gait(gait_file, gait_bounds(robot))
    assert gait.name == name and gait.frequency_hz == default_frequency(robot)
    assert gait.hip_pitch.offset == -0.145689  # the spec's own
    assert "robot gait: frequency" in gait_file.read_text() and "m in 1 s without a fall" in out

    texts = (spec.read_text(), gait_file.read_text())
    status, out, err = run_cli(capsys, "robot", "gait", spec, *TINY)
    assert status == 2 and err.startswith("locoframe: error: ") and err.count("\n") == 1
    assert "exists" in err and "--force" in err
    assert (spec.read_text(), gait_file.read_text()) == texts

    status, _, err = run_cli(capsys, "robot", "gait", spec, *TINY, "--force", "--seed", "1")
    assert status == 0, err
    assert "seed 1" in gait_file.read_text() and load_robot(spec).spec.default_gait == name


def _hoap2_copy(tmp_path: Path, old: str = "", new: str = "") -> Path:
    folder = tmp_path / "hoap2"
    shutil.copytree(HOAP2, folder)
    spec = folder / "robot.toml"
    spec.write_text(spec.read_text().replace(old, new))
    return spec


NO_DEFAULT = ('default_gait = "robust-0.75hz"\n', "")


@pytest.mark.parametrize("edit, args, message", [
    # a hip roll joint under another role name: the sine gait cannot drive the robot
    (("[joints.l_hip_roll]", "[joints.l_hip_x]"), [],
     "lacks roles the sine gait drives: l_hip_roll;"),
    (NO_DEFAULT, ["--name", "starter"], "starter.toml exists; robot gait does not overwrite"),
    (("", ""), ["--name", "new"], "default_gait is 'robust-0.75hz'; robot gait replaces it "
                                  "only with --force"),
    (NO_DEFAULT, ["--name", "../up"], "gait name '../up'"),
    (NO_DEFAULT, ["--name", "g", "--backend", "nosuch"], "unknown backend 'nosuch'"),
    (NO_DEFAULT, ["--name", "g", "--particles", "1"], "particles"),
])
def test_robot_gait_refuses_before_any_search(tmp_path, capsys, edit, args, message) -> None:
    """One line, exit 2, nothing written, before anything is simulated."""
    spec = _hoap2_copy(tmp_path, *edit)
    files = {p: p.read_bytes() for p in spec.parent.rglob("*") if p.is_file()}
    status, _, err = run_cli(capsys, "robot", "gait", spec, *args)
    assert status == 2 and err.startswith("locoframe: error: ") and err.count("\n") == 1, err
    assert message in err
    assert {p: p.read_bytes() for p in spec.parent.rglob("*") if p.is_file()} == files


def test_robot_init_gait_writes_a_default_gait_into_the_new_package(tmp_path, capfd) -> None:
    """``robot init --gait``: the draft, then robot gait on its spec (the budget from
    ``--config``); the JSON result holds both."""
    config = tmp_path / "tiny.toml"
    config.write_text("particles = 2\niterations = 1\nduration = 1.0\ntop = 2\nworkers = 1\n")
    model = TODDLERBOT / "model" / "toddlerbot_active.urdf"
    status, out, err = run_cli(capfd, "robot", "init", model, "--out", tmp_path / "pkg",
                               "--name", "tb", "--no-verify", "--gait", "--config", config,
                               "--json")
    assert status == 0, err
    result = json.loads(out)
    spec = tmp_path / "pkg" / "locoframe_robot_tb" / "robot.toml"
    assert result["spec"] == str(spec) and result["gait"]["picked"]["fell"] is False
    name = result["gait"]["gait"]
    leg = leg_geometry(load_robot(spec))[1]
    assert load_robot(spec).spec.default_gait == name \
        == f"mujoco-{round(0.75 * math.sqrt(0.2405 / leg), 2):g}hz"
    assert (spec.parent / "gaits" / f"{name}.toml").is_file()
