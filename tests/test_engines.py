"""Across engines: the same robot has the same mass properties everywhere; compare; failures."""

from __future__ import annotations

import itertools
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from locoframe.errors import ConfigError
from locoframe.experiments.walk import walk
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import IDENTITY_QUAT
from locoframe.session import Session

from .conftest import installed_backends

BACKENDS = installed_backends()


def snapshot_at_posture(name: str, robot):
    backend = get_registry().get("backends", name)()
    backend.load(robot)
    q = np.clip(np.linspace(-0.3, 0.3, len(robot.roles)), robot.joint_lower, robot.joint_upper)
    backend.reset(q, np.array([0.0, 0.0, 1.0]), IDENTITY_QUAT)
    backend.set_targets(q)
    backend.prepare_snapshot()
    backend.step()
    snap = backend.snapshot()
    backend.close()
    return snap


@pytest.mark.skipif(len(BACKENDS) < 2, reason="needs two backends")
def test_mass_com_inertia_agree_across_engines(hoap2) -> None:
    snaps = {b: snapshot_at_posture(b, hoap2) for b in BACKENDS}
    for a, b in itertools.combinations(BACKENDS, 2):
        sa, sb = snaps[a], snaps[b]
        order = [sb.body_names.index(n) for n in sa.body_names]
        np.testing.assert_allclose(sa.bodies.mass, sb.bodies.mass[order], rtol=1e-12)
        np.testing.assert_allclose(sa.bodies.com, sb.bodies.com[order], atol=1e-9)
        np.testing.assert_allclose(sa.bodies.inertia, sb.bodies.inertia[order], atol=1e-12)


@pytest.mark.slow
def test_compare_json_lists_every_installed_backend() -> None:
    out = subprocess.run([sys.executable, "-m", "locoframe", "compare", "--duration", "1",
                          "--json"], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {"robot", "gait", "backends"} <= set(data)
    assert [b["backend"] for b in data["backends"]] == BACKENDS
    masses = [b["stand"]["mass_kg"] for b in data["backends"]]
    assert max(masses) - min(masses) < 1e-9
    for b in data["backends"]:
        assert {"stand", "check", "walk"} <= set(b)
        assert b["check"]["passed"], b["backend"]
        assert abs(b["stand"]["normal_force_n"] / b["stand"]["weight_n"] - 1) < 0.01


def test_diverging_engine_is_a_failed_run_not_a_number() -> None:
    """MuJoCo with a 20 ms step and soft contacts diverges within 2 s (its settings)."""
    if "mujoco" not in BACKENDS:
        pytest.skip("the MuJoCo backend is not installed")
    s = Session("mujoco", "hoap2", {"timestep": 0.02, "solref_timeconst": 0.04})
    w = walk(s, controller="sine", gait=None, duration_s=2.0, seed=0)
    assert w["failed"] and "the run is void" in w["error"]
    assert w["forward_m"] is None and w["distance_m"] is None


def test_a_missing_mesh_is_one_error_naming_files_before_any_engine(tmp_path, hoap2) -> None:
    """A URDF whose collision mesh is missing: locoframe's own model reader refuses it when the
    robot is loaded, naming the spec, the URDF and the mesh, before any engine sees it."""
    dst = tmp_path / "robot"
    shutil.copytree(hoap2.directory, dst)
    urdf = dst / "hoap2.urdf"
    text = urdf.read_text().replace(
        '<link name="head">',
        '<link name="head">\n    <collision><geometry><mesh filename="missing_head.stl"/>'
        "</geometry></collision>", 1)
    urdf.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_robot(dst / "robot.toml")
    msg = str(err.value)
    assert str(dst / "robot.toml") in msg and str(urdf) in msg and "missing_head.stl" in msg


@pytest.mark.parametrize("backend", BACKENDS)
def test_load_feedback_keeps_the_starter_walking_on_every_engine(backend) -> None:
    """The MuJoCo-evolved starter gait falls on PyBullet after 4.1 s open loop; with the
    ankle-offset learning from the foot sensors (γl = γf = 0.01) it walks 20 s on every engine,
    forward (the distances per engine: ``benchmarks/pinned_runs.py``)."""
    s = Session(backend, "hoap2")
    w = walk(s, controller="cpg", gait="starter", duration_s=20.0, seed=0,
               controller_params={"feedback_gains": (0.01, 0.01)})
    assert not w["fell"] and w["forward_m"] > 0
