"""No silent or raw failures: a result that cannot be trusted is reported
as failed (exit status 1), and a folder or file a command cannot use is one line
``locoframe: error: ...`` naming it (exit status 2), never a traceback.

Bad flags and files that the preflight checks catch are rows of ``tests/test_bad_input.py``;
here are the commands that read a folder (``pick``, ``report``, ``render``) and results that
need a real run (``stand``, ``stability``). Real engines, tiny runs.
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from locoframe import cli
from locoframe.experiments.stand import run_stand
from locoframe.registry import get_registry
from locoframe.render import PoseRecorder
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import Session, make_controller, resolve_gait

HOAP2 = Path(get_registry().robot_path("hoap2")).parent
#: MuJoCo settings with which standing diverges at once (tests/test_divergence.py).
DIVERGING = '[backend_settings]\ntimestep = 0.02\nsolref_timeconst = 0.04\n'


def run_cli(argv: list[str], capsys) -> tuple[int, str, str]:
    """``locoframe ARGV`` in this process: exit status, stdout, stderr."""
    with pytest.raises(SystemExit) as exit_:
        cli.main(argv)
    out, err = capsys.readouterr()
    return exit_.value.code, out, err


def assert_one_error_line(status: int, err: str, *needles: str) -> None:
    lines = err.splitlines()
    assert status == 2, err
    assert len(lines) == 1 and lines[0].startswith("locoframe: error: "), err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


@pytest.fixture(scope="module")
def failed_sweep(tmp_path_factory) -> tuple[Path, int, str]:
    """A stability sweep in which every run diverged: its folder, exit status and output."""
    root = tmp_path_factory.mktemp("sweep")
    (root / "diverging.toml").write_text(DIVERGING)
    argv = ["stability", "--out", str(root / "sweep"), "--forces", "0", "--runs", "2",
            "--cycles", "1", "--sample-after", "0.5", "--executor", "serial", "--config",
            str(root / "diverging.toml")]
    out = io.StringIO()
    with pytest.raises(SystemExit) as exit_, redirect_stdout(out), redirect_stderr(io.StringIO()):
        cli.main(argv)
    return root / "sweep", exit_.value.code, out.getvalue()


def test_a_sweep_whose_every_run_failed_exits_1_and_says_so(failed_sweep) -> None:
    folder, status, out = failed_sweep
    assert status == 1, out
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["runs"] == summary["failed"] == 2
    assert summary["notes"][0].startswith("every run failed (2 of 2")
    assert "every run failed" in out and "success levels" not in out


def test_a_gain_grid_whose_every_run_failed_exits_1(tmp_path) -> None:
    (tmp_path / "diverging.toml").write_text(DIVERGING)
    argv = ["stability", "--out", str(tmp_path / "grid"), "--forces", "0", "--runs", "1",
            "--cycles", "1", "--sample-after", "0.5", "--executor", "serial", "--controller",
            "cpg", "--feedback-grid", "0,0.01", "--config", str(tmp_path / "diverging.toml")]
    out = io.StringIO()
    with pytest.raises(SystemExit) as exit_, redirect_stdout(out), redirect_stderr(io.StringIO()):
        cli.main(argv)
    assert exit_.value.code == 1, out.getvalue()
    assert "every run of every sweep failed (2 of 2)" in out.getvalue()


def test_stand_reports_the_mass_when_the_robot_falls_at_once(tmp_path) -> None:
    """A robot that falls before the averaged half second still reports the engine's mass
    (not 0 kg); the averages are absent."""
    folder = tmp_path / "robot"
    shutil.copytree(HOAP2, folder)
    spec = folder / "robot.toml"
    text = spec.read_text()
    assert "min_torso_height_m = 0.15" in text
    spec.write_text(text.replace("min_torso_height_m = 0.15", "min_torso_height_m = 0.5"))
    with Session("mujoco", str(spec)) as s:
        result = run_stand(s.backend, s.robot, duration_s=1.0)
    assert result["fell"] and result["normal_force_n"] is None
    assert result["mass_kg"] == pytest.approx(load_robot(spec).mass, rel=1e-6)


def test_gait_bound_error_names_the_value_not_the_whole_file(tmp_path, capsys) -> None:
    """A bound checked across a gait's fields is one short line: the field and value, the
    range, not a dump of the file's table."""
    head, knee = (HOAP2 / "gaits" / "starter.toml").read_text().split("[knee]")
    knee = re.sub(r"^phase = .*$", "phase = 9.0", knee, count=1, flags=re.M)
    (tmp_path / "g.toml").write_text(f"{head}[knee]{knee}")
    status, _, err = run_cli(["walk", "--gait", str(tmp_path / "g.toml")], capsys)
    assert_one_error_line(status, err, f"file {tmp_path / 'g.toml'}", "knee.phase = 9.0")
    assert "got {" not in err


# -- pick, report: folders that are not what the command reads -------------------------------
def test_pick_on_a_stability_folder(failed_sweep, capsys) -> None:
    status, _, err = run_cli(["pick", str(failed_sweep[0]), "--duration", "1"], capsys)
    assert_one_error_line(status, err, f"file {failed_sweep[0] / 'config.json'}",
                          "the folder of a stability sweep", "locoframe search --out")


def test_pick_on_a_startup_search(tmp_path, capsys) -> None:
    config = {"backend": "mujoco", "robot": "hoap2", "frequency_hz": 1.0, "particles": 4,
              "horizon_s": 1.0, "task": "startup", "gait": None}
    (tmp_path / "config.json").write_text(json.dumps(config))
    status, _, err = run_cli(["pick", str(tmp_path)], capsys)
    assert_one_error_line(status, err, "a start-up search's", "--task gait")


def test_report_on_a_summary_that_is_a_list(failed_sweep, tmp_path, capsys) -> None:
    folder = tmp_path / "copy"
    shutil.copytree(failed_sweep[0], folder)
    (folder / "summary.json").write_text("[1, 2, 3]\n")
    status, _, err = run_cli(["report", str(folder)], capsys)
    assert_one_error_line(status, err, f"file {folder / 'summary.json'}", "JSON list",
                          "holds a JSON list, not an object")
    status, _, err = run_cli(["report", str(folder), str(failed_sweep[0]), "--out",
                              str(tmp_path / "cmp")], capsys)
    assert_one_error_line(status, err, "JSON list")


@contextmanager
def read_only(folder: Path, tmp: Path) -> Iterator[Path]:
    """``folder`` made read-only: by its permissions, or for root (whom they do not stop)
    through a read-only bind mount; skips where neither is possible."""
    if os.geteuid() != 0:
        mode = folder.stat().st_mode
        folder.chmod(0o555)
        try:
            yield folder
        finally:
            folder.chmod(mode)
        return
    view = tmp / "read-only"
    view.mkdir()
    mounted = subprocess.run(["mount", "--bind", "-o", "ro", str(folder), str(view)],
                             capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot make a read-only folder here: {mounted.stderr.decode().strip()}")
    try:
        yield view
    finally:
        subprocess.run(["umount", str(view)], check=True)


def test_report_on_a_read_only_folder(failed_sweep, tmp_path, capsys) -> None:
    folder = tmp_path / "copy"
    shutil.copytree(failed_sweep[0], folder)
    before = sorted(p.name for p in (folder / "report_files").iterdir())
    with read_only(folder, tmp_path) as ro:
        status, _, err = run_cli(["report", str(ro)], capsys)
    assert_one_error_line(status, err, f"cannot write the report into '{ro}'", "read-only")
    assert sorted(p.name for p in (folder / "report_files").iterdir()) == before


# -- render: crafted recordings ---------------------------------------------------------------
@pytest.fixture(scope="module")
def recording(tmp_path_factory) -> dict[str, np.ndarray]:
    """The arrays of a real recording (a 0.2 s walk, saved as ``walk --out`` saves it)."""
    path = tmp_path_factory.mktemp("walk") / "poses.npz"
    with Session("mujoco", "hoap2") as s:
        _, sine = resolve_gait(s.robot, None)
        recorder = PoseRecorder(s.robot, s.backend, fps=30)
        run(s.backend, s.robot, make_controller("sine", s.robot, sine),
            duration_s=0.2, seed=0, settle_s=0.1, observers=[recorder])
        recorder.recording().save(path)
    with np.load(path) as data:
        return dict(data)


def _meta(rec: dict[str, np.ndarray], **changes: object) -> np.ndarray:
    meta = json.loads(str(rec["meta"]))
    return np.array(json.dumps({**meta, **changes}))


#: (id, change to the arrays: key -> new value, None to drop it, or a function of the arrays;
#: substrings of the message).
CRAFTED = [
    ("object array", {"t": lambda r: np.array([object()] * len(r["t"]), dtype=object)},
     ["field 't'", "Object arrays cannot be loaded"]),
    ("array missing", {"q": None}, ["field 'q'", "missing from the recording"]),
    ("meta missing", {"meta": None}, ["field 'meta'", "missing"]),
    ("wrong shape", {"q": lambda r: r["q"][:, :3]},
     ["field 'q'", "float array of shape (f, nj)", ", 25), got float64 (", ", 3)"]),
    ("strings", {"t": lambda r: np.array(["a"] * len(r["t"]))},
     ["field 't'", "expected a float array", "<U1"]),
    ("complex", {"com": lambda r: r["com"].astype(complex)}, ["field 'com'", "complex128"]),
    ("non-finite pose", {"base_pos": lambda r: np.full_like(r["base_pos"], np.nan)},
     ["field 'base_pos'", "NaN or Inf"]),
    ("support offsets", {"support_start": lambda r: r["support_start"] + 5},
     ["field 'support_start'", "ascending offsets"]),
    ("frames out of order", {"t": lambda r: r["t"][::-1].copy()},
     ["field 't'", "in time order"]),
    ("meta not JSON", {"meta": np.array("{")}, ["field 'meta'", "not JSON"]),
    ("meta a list", {"meta": np.array("[1, 2]")}, ["field 'meta'", "JSON object, got a list"]),
    ("meta numbers", {"meta": np.arange(3)}, ["field 'meta'", "expected one JSON text"]),
    ("meta fps nan", {"meta": lambda r: _meta(r, fps=float("nan"))},
     ["field 'meta.fps'", "finite"]),
    ("meta format", {"meta": lambda r: _meta(r, format=7)}, ["field 'meta.format'"]),
    ("meta joints", {"meta": lambda r: _meta(r, joint_names=["a", "b"])},
     ["field 'q'", "shape (f, nj)", ", 2), got"]),
    ("joints of another robot",
     {"meta": lambda r: _meta(r, joint_names=json.loads(str(r["meta"]))["joint_names"][::-1])},
     ["field 'meta.joint_names'", "not robot 'hoap2''s"]),
]


@pytest.mark.parametrize(("name", "changes", "needles"), CRAFTED, ids=[c[0] for c in CRAFTED])
def test_render_refuses_a_crafted_recording(name, changes, needles, recording, tmp_path,
                                            capsys) -> None:
    arrays = dict(recording)
    for key, value in changes.items():
        if value is None:
            del arrays[key]
        else:
            arrays[key] = value(recording) if callable(value) else value
    path = tmp_path / "poses.npz"
    np.savez(path, **arrays)
    status, _, err = run_cli(["render", str(path), "--video", str(tmp_path / "v.gif")], capsys)
    file = [] if name == "joints of another robot" else [f"file {path}"]
    assert_one_error_line(status, err, *file, *needles)
    assert not (tmp_path / "v.gif").exists()


@pytest.mark.parametrize(("name", "content"), [
    ("not an archive", b"hello, not numpy"), ("truncated", None), ("one array", "npy")])
def test_render_refuses_a_file_that_is_not_a_recording(name, content, recording, tmp_path,
                                                       capsys) -> None:
    path = tmp_path / "poses.npz"
    if content is None:
        np.savez(path, **recording)
        path.write_bytes(path.read_bytes()[:1000])
    elif content == "npy":
        with path.open("wb") as fh:
            np.save(fh, np.zeros(3))
    else:
        path.write_bytes(content)
    status, _, err = run_cli(["render", str(path), "--video", str(tmp_path / "v.gif")], capsys)
    assert_one_error_line(status, err, f"file {path}", "not a recording")
    assert "pickle" not in err


def test_render_does_not_follow_the_spec_path_a_recording_names(recording, tmp_path,
                                                                capsys) -> None:
    """A recording names its robot and the spec file it was made with; render uses only an
    installed robot of that name, never a spec path out of the (untrusted) recording."""
    outside = tmp_path / "elsewhere"
    shutil.copytree(Path(get_registry().robots()["hoap2"]).parent, outside)
    arrays = {**recording, "meta": _meta(recording, robot="not-installed",
                                         robot_spec=str(outside / "robot.toml"))}
    path = tmp_path / "run" / "poses.npz"
    path.parent.mkdir()
    np.savez(path, **arrays)
    status, _, err = run_cli(["render", str(path), "--video", str(tmp_path / "v.gif")], capsys)
    assert_one_error_line(status, err, "'not-installed' is not installed")
    assert not (tmp_path / "v.gif").exists()
