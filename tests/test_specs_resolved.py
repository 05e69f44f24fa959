"""A sweep's settings are resolved once (docs/execution.md §2): the engine settings its runs
use (the robot's ``[engines.<backend>]`` table, the command's settings over it) are the ones
``manifest.json`` and the report record, and the gait file is parsed once per sweep, not once
per run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from locoframe.registry import get_registry
from locoframe.robot import load_robot

pytestmark = pytest.mark.skipif("pybullet" not in get_registry().classes("backends"),
                                reason="PyBullet is not installed")

SMALL = ["--forces", "0", "--runs", "1", "--cycles", "1", "--sample-after", "0.5",
         "--workers", "1", "--executor", "serial", "--json"]


def test_a_toddlerbot_sweep_records_the_contact_settings_its_runs_used(tmp_path: Path) -> None:
    """ToddlerBot's spec sets PyBullet's contact stiffness and damping; the sweep's manifest
    and report give those values, not PyBullet's defaults, and they are the settings the
    run's engine had (its ``describe()``)."""
    from locoframe.cli import run
    from locoframe.session import Session

    robot = load_robot(get_registry().robot_path("toddlerbot"))
    table = robot.engine_settings("pybullet")
    assert table["contact_stiffness"] == 1e5 and table["contact_damping"] == 2000.0
    out = tmp_path / "sweep"
    assert run(["stability", "--backend", "pybullet", "--robot", "toddlerbot",
                "--out", str(out), *SMALL]) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    recorded = manifest["engine"]["settings"]
    defaults = get_registry().get("backends", "pybullet").Settings().model_dump()
    assert defaults["contact_stiffness"] != 1e5  # else this test could not fail
    assert recorded["contact_stiffness"] == 1e5 and recorded["contact_damping"] == 2000.0
    with Session("pybullet", "toddlerbot") as s:  # what the runs' engines were given
        used = s.backend.describe()["settings"]
    assert {k: recorded[k] for k in used} == used
    assert "100000" in (out / "report.md").read_text().replace("1e+05", "100000")


def test_the_gait_file_is_parsed_once_per_sweep(tmp_path: Path, monkeypatch) -> None:
    """Counted: the gait file is read and validated once for a sweep of one run and once for
    a sweep of six (3 forces x 2 runs), in one process (the serial executor); once for the
    ``stability`` command, its check and its run together."""
    import locoframe.controllers.sine_gait as sine_gait
    from locoframe.experiments.stability import run_stability

    calls: list[Path] = []
    real = sine_gait.load_gait

    def counted(path, bounds=None):
        calls.append(Path(path))
        return real(path, bounds)

    import locoframe.session

    for module in (sine_gait, locoframe.session):  # wherever the name is looked up
        monkeypatch.setattr(module, "load_gait", counted)
    counts = []
    for name, forces, runs in (("one", [0.0], 1), ("six", [0.0, 1.0, 2.0], 2)):
        calls.clear()
        res = run_stability(tmp_path / name, forces=forces, runs=runs, backend="pybullet",
                            robot="hoap2", start_s=0.5, cycles=1, executor="serial")
        assert res["runs"] == len(forces) * runs
        counts.append(len(calls))
    assert counts == [1, 1], counts
    calls.clear()  # the command: its check builds the sweep's spec, its run uses it
    from locoframe.cli import run

    assert run(["stability", "--backend", "pybullet", "--out", str(tmp_path / "cli"),
                *SMALL]) == 0
    assert len(calls) == 1, calls


def test_a_folder_whose_manifest_has_the_default_settings_resumes(tmp_path: Path) -> None:
    """A sweep folder whose ``manifest.json`` records PyBullet's default contact settings (as
    written before the settings were resolved with the robot's table) resumes: its
    ``config.json`` is compared as it always was, its old entry stays in the provenance, and
    the top level then records the settings the runs use."""
    from locoframe.cli import run

    out = tmp_path / "sweep"
    args = ["stability", "--backend", "pybullet", "--robot", "toddlerbot", "--out", str(out)]
    assert run([*args, *SMALL]) == 0
    path = out / "manifest.json"
    manifest = json.loads(path.read_text())
    defaults = get_registry().get("backends", "pybullet").Settings().model_dump()
    for entry in (manifest, *manifest["provenance"]):
        entry["engine"]["settings"] = defaults
    path.write_text(json.dumps(manifest))
    more = [*SMALL]
    more[more.index("--runs") + 1] = "2"
    assert run([*args, *more]) == 0
    manifest = json.loads(path.read_text())
    assert manifest["runs_finished"] == 2
    assert [e["engine"]["settings"]["contact_stiffness"] for e in manifest["provenance"]] == [
        defaults["contact_stiffness"], 1e5]
    assert manifest["engine"]["settings"]["contact_stiffness"] == 1e5


def test_a_transfer_records_each_engines_settings(tmp_path: Path) -> None:
    """A transfer runs every engine at the robot's own settings; its manifest gives them."""
    from locoframe.experiments.transfer import run_transfer

    robot = load_robot(get_registry().robot_path("toddlerbot"))
    run_transfer([robot.spec.default_gait], backends=["pybullet"], robot="toddlerbot",
                 duration_s=0.2, out=tmp_path / "t", executor="serial")
    manifest = json.loads((tmp_path / "t" / "manifest.json").read_text())
    recorded = manifest["engine_settings"]["pybullet"]
    assert recorded["contact_stiffness"] == 1e5 and recorded["contact_damping"] == 2000.0
