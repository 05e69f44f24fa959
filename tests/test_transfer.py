"""``transfer``: a gait x engine table whose cells are the walks themselves; resumable."""

from __future__ import annotations

import pytest

from locoframe.errors import ConfigError
from locoframe.execution import SerialExecutor
from locoframe.experiments.transfer import run_transfer
from locoframe.experiments.walk import run_walk
from locoframe.session import Session, make_controller, resolve_gait

from .conftest import installed_backends


def test_cells_are_the_walks_and_a_rerun_resumes(tmp_path) -> None:
    backends = installed_backends()
    kw = {"backends": backends, "duration_s": 0.8, "out": tmp_path}
    a = run_transfer(["starter", "gentle"], executor="processes", workers=2, **kw)
    for b in backends:
        with Session(b, "hoap2") as s:
            name, gait = resolve_gait(s.robot, "gentle")
            want = run_walk(s.backend, s.robot, make_controller("sine", s.robot, gait),
                            gait=name, duration_s=0.8, seed=0)
        cell = a["table"]["gentle"][b]
        assert cell["forward_m"] == want["forward_m"] and cell["fell"] == want["fell"]
        assert cell["speed_m_s"] == pytest.approx(want["forward_m"] / want["sim_time_s"])
    again = run_transfer(["starter", "gentle"], executor=SerialExecutor(), **kw)
    assert again["table"] == a["table"]  # read back from the store, nothing rerun


def test_gait_files_with_one_name_are_separate_cells(tmp_path) -> None:
    """Two searches' ``best.toml``: one cell each (the id is the path, not the file name)."""
    from locoframe.experiments.transfer import cell_id

    assert cell_id("a/best.toml", "mujoco") != cell_id("b/best.toml", "mujoco")
    assert cell_id("robust-0.75hz", "dart") == "robust-0.75hz--dart"  # names as before
    with pytest.raises(ConfigError, match="share one record"):
        run_transfer(["starter", "starter"], backends=["mujoco"], duration_s=0.1,
                     out=tmp_path / "t", executor="serial")
    assert not (tmp_path / "t").exists()
