"""The example plugin: its equation, and that installing it is all it takes to use it."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from locoframe.backend import GRAVITY, Bodies, Contacts, ExternalForces, Snapshot
from locoframe.registry import get_registry

HERE = Path(__file__).resolve().parents[1]


def test_closed_form() -> None:
    """One point mass at height z moving at v: ξ = x + v / √(g / z)."""
    from locoframe_capture_point.indicator import CapturePoint

    z, v = 0.25, np.array([0.3, -0.1, 0.0])
    bodies = Bodies(mass=np.array([2.0]), com=np.array([[0.1, 0.2, z]]), lin_vel=v[None],
                    ang_vel=np.zeros((1, 3)), inertia=np.zeros((1, 3, 3)),
                    lin_acc=np.zeros((1, 3)), ang_acc=np.zeros((1, 3)))
    snap = Snapshot(0.0, 0.001, np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(3),
                    np.array([1.0, 0, 0, 0]), np.zeros(3), np.zeros(3), ("b",), bodies,
                    Contacts.empty(), ExternalForces.empty())
    w0 = math.sqrt(GRAVITY / z)
    np.testing.assert_allclose(CapturePoint().measure(snap, None, {}),
                               [0.1 + 0.3 / w0, 0.2 - 0.1 / w0])


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict[str, str]:
    """Install the example into a private folder; the environment to run locoframe with it."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target",
                    str(target), str(HERE)], check=True, capture_output=True)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(target), env.get("PYTHONPATH")]))
    return env


def test_found_by_locoframe_plugins(installed) -> None:
    out = subprocess.run([sys.executable, "-m", "locoframe", "plugins", "--json"],
                         capture_output=True, text=True, check=True, env=installed)
    rows = {r["name"]: r for r in json.loads(out.stdout)["indicators"]}
    assert rows["capture_point"]["distribution"] == "locoframe-capture-point"


@pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                    reason="the CLI's default backend (MuJoCo) is not installed")
def test_in_a_walks_output(installed, tmp_path) -> None:
    out = subprocess.run([sys.executable, "-m", "locoframe", "walk", "--duration", "4",
                          "--sample-after", "1", "--indicators", "cop,capture_point",
                          "--out", str(tmp_path), "--json"],
                         capture_output=True, text=True, env=installed)
    assert out.returncode == 0, out.stderr
    df = pd.read_parquet(tmp_path / "samples.parquet")
    cp = df[df["indicator"] == "capture_point"]
    assert len(cp) > 10 and cp["world_value"].notna().all()
    assert (tmp_path / "plots" / "capture_point.png").is_file()
