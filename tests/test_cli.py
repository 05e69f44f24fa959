"""The command line: JSON contract keys, figures, bad input; on the defaults (MuJoCo, HOAP-2:
skipped without the MuJoCo backend) and, where the engine is a choice, on every installed one."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pytest

from locoframe.registry import get_registry
from locoframe.robot import load_robot

FACT_SHEET_TOTAL_KG = 7.15989
BACKENDS = sorted(get_registry().classes("backends"))
#: The CLI's default backend: the tests of the defaults need it.
needs_default = pytest.mark.skipif("mujoco" not in BACKENDS,
                                   reason="the default backend (MuJoCo) is not installed")

STAND_KEYS = {"backend", "robot", "mass_kg", "weight_n", "normal_force_n", "cop_m", "gcom_m",
              "zmp_m", "base_height_m", "fell"}
WALK_KEYS = {"backend", "robot", "controller", "gait", "sim_time_s", "fell", "fall_time_s",
             "distance_m", "forward_m", "lateral_m", "steps", "wall_time_s", "steps_per_second"}
PLUGIN_KINDS = {"backends", "controllers", "indicators", "perturbations", "robots", "optimizers"}


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "locoframe", *args], capture_output=True,
                          text=True, timeout=600)


def cli_json(*args: str) -> dict:
    out = cli(*args, "--json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_plugins_json() -> None:
    data = cli_json("plugins")
    assert set(data) >= PLUGIN_KINDS
    listed = {b["name"]: b for b in data["backends"]}
    for name, cls in get_registry().classes("backends").items():
        assert listed[name]["distribution"] == cls.distribution and listed[name]["engine_version"]
    assert any(r["name"] == "hoap2" for r in data["robots"])
    assert {"name", "distribution", "version"} <= set(data["controllers"][0])


@pytest.mark.parametrize("backend", BACKENDS)
def test_stand_done_when(backend, hoap2) -> None:
    s = cli_json("stand", "--backend", backend, "--robot", "hoap2", "--duration", "3")
    assert set(s) >= STAND_KEYS
    assert s["mass_kg"] == pytest.approx(hoap2.mass, rel=1e-9)  # the URDF's links
    assert s["mass_kg"] == pytest.approx(FACT_SHEET_TOTAL_KG, abs=5e-6)  # its 5 decimals
    assert abs(s["normal_force_n"] - s["weight_n"]) < 0.01 * s["weight_n"]
    assert abs(s["cop_m"][0] - s["gcom_m"][0]) < 2e-3 and abs(s["cop_m"][1] - s["gcom_m"][1]) < 2e-3
    assert not s["fell"]


@needs_default
def test_walk_defaults_done_when() -> None:
    """The default 20 s walk does not fall and goes forward (how far:
    ``benchmarks/pinned_runs.py``, MuJoCo, the default gait)."""
    w = cli_json("walk")
    assert set(w) >= WALK_KEYS
    default = load_robot(get_registry().robot_path("hoap2")).spec.default_gait
    assert w["backend"] == "mujoco" and w["robot"] == "hoap2" and w["gait"] == default
    assert not w["fell"] and w["sim_time_s"] == pytest.approx(20.0)
    assert w["forward_m"] > 0


@needs_default
def test_walk_is_reproducible() -> None:
    a = cli_json("walk", "--duration", "3", "--seed", "4")
    b = cli_json("walk", "--duration", "3", "--seed", "4")
    for k in ("forward_m", "lateral_m", "steps"):
        assert a[k] == b[k]


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
def test_check_passes(backend) -> None:
    c = cli_json("check", "--backend", backend)
    assert c["passed"] and all(v["passed"] for v in c["checks"].values())


@needs_default
def test_config_file_and_flag_override(tmp_path) -> None:
    cfg = tmp_path / "walk.toml"
    cfg.write_text('duration = 1.0\nseed = 3\n[backend_settings]\nfriction = 0.9\n')
    w = cli_json("walk", "--config", str(cfg), "--duration", "0.5")
    assert w["sim_time_s"] == pytest.approx(0.5)
    assert w["engine"]["settings"]["friction"] == 0.9


@pytest.mark.parametrize(("args", "needle"), [
    (("walk", "--backend", "pybulet"), "unknown backend 'pybulet'"),
    (("walk", "--robot", "hoap3"), "unknown robot 'hoap3'"),
    pytest.param(("walk", "--controller", "sin"), "Did you mean 'sine'", marks=needs_default),
    pytest.param(("walk", "--gait", "strter"), "Did you mean 'starter'", marks=needs_default),
    (("walk", "--duration", "-2"), "field 'duration'"),
])
def test_bad_names_exit_2_without_traceback(args, needle) -> None:
    out = cli(*args)
    assert out.returncode == 2
    assert needle in out.stderr and "Traceback" not in out.stderr


@needs_default
def test_bad_config_file_names_file_and_field(tmp_path) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text("durration = 3\n")
    out = cli("walk", "--config", str(cfg))
    assert out.returncode == 2 and str(cfg) in out.stderr and "durration" in out.stderr
    cfg.write_text("duration = [\n")
    out = cli("walk", "--config", str(cfg))
    assert out.returncode == 2 and "not valid TOML" in out.stderr
    cfg.write_text("[backend_settings]\nfriction = -1\n")
    out = cli("walk", "--config", str(cfg))
    assert out.returncode == 2 and "friction" in out.stderr and "Traceback" not in out.stderr


@needs_default
def test_bad_gait_file(tmp_path) -> None:
    g = tmp_path / "g.toml"
    g.write_text('frequency_hz = 1.0\nstartup_s = 0.5\n[hip_roll]\namplitude = 0.1\n'
                 '[hip_pitch]\namplitude = 0.1\nphase = 0.0\n'
                 '[knee]\namplitude = 5.0\nphase = 0.0\noffset = 0.1\n'
                 '[ankle_pitch]\namplitude = 0.0\nphase = 0.0\noffset = 0.0\n')
    out = cli("walk", "--gait", str(g))
    assert out.returncode == 2 and str(g) in out.stderr and "knee.amplitude" in out.stderr


def test_help_lists_every_command_once_in_a_group() -> None:
    """``locoframe --help``: each command the parser has, once, under one of the groups."""
    from locoframe.cli import COMMAND_GROUPS, _parser

    parser = _parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    grouped = [n for names in COMMAND_GROUPS.values() for n in names]
    assert sorted(grouped) == sorted(sub.choices)
    text = parser.format_help()
    for group, names in COMMAND_GROUPS.items():
        assert f"  {group}:\n" in text
        for name in names:
            assert sum(line.split()[:1] == [name] for line in text.splitlines()) == 1, name
