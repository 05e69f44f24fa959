"""Plugin discovery: built-ins through the same hooks, duplicates and unknown names."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from locoframe.errors import DuplicateNameError, EngineNotInstalledError, UnknownNameError
from locoframe.hookspecs import hookimpl
from locoframe.registry import Registry

ROOT = Path(__file__).resolve().parents[1]


class _A:
    name = "sine"


class _Plugin:
    @hookimpl
    def locoframe_register_controllers(self):
        return [_A]


def test_duplicate_name_names_both_classes() -> None:
    reg = Registry(load_entry_points=False)
    reg.pm.register(_Plugin())
    with pytest.raises(DuplicateNameError) as exc:
        reg.classes("controllers")
    msg = str(exc.value)
    assert "SineController" in msg and "_A" in msg


def test_unknown_name_lists_known_and_closest() -> None:
    reg = Registry(load_entry_points=False)
    with pytest.raises(UnknownNameError) as exc:
        reg.get("controllers", "sinus")
    assert "sine" in exc.value.known and "Did you mean 'sine'" in str(exc.value)


def test_missing_backend_plugin_names_the_package() -> None:
    reg = Registry(load_entry_points=False)  # as if no backend distribution were installed
    with pytest.raises(EngineNotInstalledError, match="locoframe-mujoco"):
        reg.get("backends", "mujoco")


def test_builtins_registered_like_plugins() -> None:
    reg = Registry(load_entry_points=False)
    assert "sine" in reg.classes("controllers")
    assert "hoap2" in reg.robots()
    assert "pso" in reg.classes("optimizers")


def test_core_imports_no_engine() -> None:
    code = ("import sys, locoframe.cli, locoframe.session, locoframe.testing.conformance;"
            "print([m for m in ('mujoco', 'pybullet', 'dartpy') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_wheel_ships_the_bundled_robot(tmp_path) -> None:
    """A plain (non-editable) install must find robots/hoap2: check the built wheel."""
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                    "-q", "-w", str(tmp_path), str(ROOT)], check=True, capture_output=True)
    (wheel,) = tmp_path.glob("locoframe-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in ("robot.toml", "hoap2.urdf", "gaits/starter.toml", "cpg_network.toml"):
        assert f"locoframe/bundled_robots/hoap2/{f}" in names, f
