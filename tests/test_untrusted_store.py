"""Results folders are untrusted input (docs/security.md): a folder someone hands over may hold
links to files elsewhere, files of the wrong shape, or runs of other inputs or versions; a disk
may fill up. Every case runs the real command (``locoframe.cli.main``, in this process) on a
real folder of a tiny MuJoCo sweep, search or transfer, and checks the exit status, the one
line it prints and what is on disk afterwards.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
from collections.abc import Callable
from pathlib import Path

import pandas as pd
import pytest

from locoframe import cli
from locoframe.registry import get_registry

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the default backend (MuJoCo) is not installed")

HOAP2 = Path(get_registry().robot_path("hoap2")).parent


# -- running commands ----------------------------------------------------------------------
def run(capsys, *argv: str | Path) -> tuple[int, list[str]]:
    """Exit status and stderr lines of ``locoframe ARGV`` (in this process)."""
    with pytest.raises(SystemExit) as exit_:
        cli.main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    return exit_.value.code, err.strip().splitlines()


def one_error(capsys, *argv: str | Path) -> str:
    """The one ``locoframe: error:`` line of a command that must exit with status 2."""
    status, lines = run(capsys, *argv)
    errors = [x for x in lines if x.startswith("locoframe: error:")]
    assert status == 2 and len(errors) == 1, lines
    return errors[0]


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> dict[str, Path]:
    """A copy of the HOAP-2 robot folder and of one of its gaits, to edit."""
    root = tmp_path_factory.mktemp("inputs")
    shutil.copytree(HOAP2, root / "hoap2")
    shutil.copy(HOAP2 / "gaits" / "robust-0.75hz.toml", root / "gait.toml")
    return {"robot": root / "hoap2" / "robot.toml", "model": root / "hoap2" / "hoap2.urdf",
            "network": root / "hoap2" / "cpg_network.toml", "gait": root / "gait.toml"}


def sweep_args(inputs: dict[str, Path], *extra: str) -> list[str]:
    return ["stability", "--robot", str(inputs["robot"]), "--gait", str(inputs["gait"]),
            "--forces", "0,3", "--runs", "1", "--sample-after", "0.5", "--cycles", "1",
            "--indicators", "cop", "--executor", "serial", "--json", *extra]


def option(args: list[str], name: str, value: str) -> list[str]:
    """``args`` with the value of option ``name`` replaced."""
    i = args.index(name)
    return [*args[:i + 1], value, *args[i + 2:]]


def search_args(inputs: dict[str, Path]) -> list[str]:
    return ["search", "--robot", str(inputs["robot"]), "--particles", "2", "--iterations", "1",
            "--duration", "0.2", "--executor", "serial", "--json"]


def transfer_args(inputs: dict[str, Path]) -> list[str]:
    return ["transfer", "--robot", str(inputs["robot"]), "--gaits", str(inputs["gait"]),
            "--backends", "mujoco", "--duration", "0.3", "--executor", "serial", "--json"]


def made(tmp_path_factory, args: list[str], name: str) -> Path:
    """A folder written by ``locoframe ARGS --out``."""
    out = tmp_path_factory.mktemp(name) / "out"
    with pytest.raises(SystemExit) as exit_:
        cli.main([*args, "--out", str(out)])
    assert exit_.value.code == 0
    return out


@pytest.fixture(scope="module")
def folders(tmp_path_factory, inputs) -> dict[str, Path]:
    """One finished sweep (with its report), CPG sweep, search and transfer."""
    return {"sweep": made(tmp_path_factory, sweep_args(inputs), "sweep"),
            "cpg": made(tmp_path_factory, sweep_args(inputs, "--controller", "cpg"), "cpg"),
            "search": made(tmp_path_factory, search_args(inputs), "search"),
            "transfer": made(tmp_path_factory, transfer_args(inputs), "transfer")}


def copy(folders: dict[str, Path], kind: str, tmp_path: Path) -> Path:
    out = tmp_path / kind
    shutil.copytree(folders[kind], out, symlinks=True)
    return out


def command(kind: str, inputs: dict[str, Path], out: Path) -> list[str]:
    """The command that resumes (or reports on) a folder of ``kind``."""
    return {"sweep": lambda: [*sweep_args(inputs), "--out", str(out)],
            "cpg": lambda: [*sweep_args(inputs, "--controller", "cpg"), "--out", str(out)],
            "search": lambda: [*search_args(inputs), "--out", str(out)],
            "transfer": lambda: [*transfer_args(inputs), "--out", str(out)],
            "report": lambda: ["report", str(out)],
            "pick": lambda: ["pick", str(out), "--duration", "0.2", "--top", "1"]}[kind]()


def snapshot(folder: Path) -> dict[str, str]:
    """Every path under ``folder`` (links not followed) -> its content's hash."""
    out = {}
    for p in sorted(folder.rglob("*")):
        key = str(p.relative_to(folder))
        out[key] = ("link " + str(p.readlink()) if p.is_symlink() else "dir" if p.is_dir()
                    else hashlib.sha256(p.read_bytes()).hexdigest())
    return out


def records(folder: Path) -> dict[str, dict]:
    return {p.name: json.loads(p.read_text()) for p in sorted((folder / "runs").glob("*.json"))}


# -- 4: nothing reaches outside the folder --------------------------------------------------
def _file(entry: Path, outside: Path) -> Path:
    """The entry's content moved outside; the entry a link to it."""
    target = outside / entry.name
    shutil.move(entry, target)
    entry.symlink_to(target)
    return target


def _dir_with_bait(entry: Path, outside: Path) -> Path:
    """The folder moved outside with files the store might delete; the entry a link to it."""
    target = outside / entry.name
    shutil.move(entry, target)
    for name in ("holiday.png", "notes.json", ".x.json.tmp"):
        (target / name).write_text("the user's own file")
    entry.symlink_to(target, target_is_directory=True)
    return target


def _dangling(entry: Path, outside: Path) -> Path:
    """The entry a link to a file that does not exist (yet)."""
    entry.unlink()
    entry.symlink_to(outside / "created-through-the-link")
    return outside / "created-through-the-link"


def _hard_link(entry: Path, outside: Path) -> Path:
    """The entry a second name of a file outside."""
    target = outside / "victim.txt"
    target.write_text("the user's own file")
    entry.unlink()
    entry.hardlink_to(target)
    return target


LINKS = [  # (folder kind, command, entry, how it is made to point outside)
    ("sweep", "sweep", ".lock", _file),
    ("sweep", "sweep", ".lock", _dangling),
    ("sweep", "sweep", ".lock", _hard_link),
    ("sweep", "sweep", "runs", _dir_with_bait),
    ("sweep", "sweep", "report_files", _dir_with_bait),
    ("sweep", "report", "report_files", _dir_with_bait),
    ("sweep", "sweep", "summary.json", _file),
    ("sweep", "report", "summary.json", _file),
    ("sweep", "sweep", "config.json", _file),
    ("sweep", "sweep", "index.jsonl", _file),
    ("sweep", "sweep", "runs/f000-r00000.json", _file),
    ("sweep", "report", "report_files/success.png", _file),
    ("sweep", "report", "spread.parquet", _file),
    ("search", "search", "state.json", _file),
    ("search", "search", "best.toml", _file),
    ("search", "pick", "config.json", _file),
    ("transfer", "transfer", "runs", _dir_with_bait),
]


@pytest.mark.parametrize(("kind", "cmd", "entry", "make"), LINKS,
                         ids=[f"{c}-{e}-{m.__name__[1:]}" for _, c, e, m in LINKS])
def test_a_linked_entry_is_refused_and_its_target_untouched(kind, cmd, entry, make, folders,
                                                             inputs, tmp_path, capsys) -> None:
    out = copy(folders, kind, tmp_path)
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    target = make(out / entry, outside)
    before = snapshot(outside)
    error = one_error(capsys, *command(cmd, inputs, out))
    assert snapshot(outside) == before and (target.exists() or make is _dangling)
    assert str(out / entry) in error
    assert ("hard link" if make is _hard_link else "symbolic link") in error


# -- 5: a resume must find the same inputs ---------------------------------------------------
def _edit(path: Path) -> Callable[[], None]:
    """Change the file's content (a trailing comment); returns the undo."""
    text = path.read_text()
    path.write_text(text + ("\n<!-- edited -->\n" if path.suffix == ".urdf" else "\n# edited\n"))
    return lambda: path.write_text(text)


CHANGED = [("sweep", "gait"), ("sweep", "robot"), ("sweep", "model"), ("cpg", "network"),
           ("search", "robot"), ("transfer", "gait")]


@pytest.mark.parametrize(("kind", "role"), CHANGED, ids=[f"{k}-{r}" for k, r in CHANGED])
def test_a_resume_with_a_changed_input_file_is_refused_naming_it(kind, role, folders, inputs,
                                                                  tmp_path, capsys) -> None:
    out = copy(folders, kind, tmp_path)
    before = snapshot(out / "runs")
    undo = _edit(inputs[role])
    try:
        error = one_error(capsys, *command(kind, inputs, out))
    finally:
        undo()
    assert f"file {inputs[role]}:" in error and "changed" in error
    assert snapshot(out / "runs") == before  # nothing ran


def test_fewer_runs_keep_the_stored_ones_and_more_extend(folders, inputs, tmp_path,
                                                        capsys) -> None:
    """Summary counts, labels, config.json and report agree after --runs 2, 1, then 3."""
    out = tmp_path / "s"
    assert run(capsys, *option(sweep_args(inputs), "--runs", "2"), "--out", out)[0] == 0
    status, lines = run(capsys, *sweep_args(inputs), "--out", out)  # --runs 1
    assert status == 0
    assert any(x.startswith("locoframe: warning:") and "--runs 1" in x for x in lines), lines
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs_per_level"] == 2 and summary["runs"] == 4
    assert [r["runs"] for r in summary["success"]] == [2, 2]
    assert any("--runs 1" in n for n in summary["notes"])
    assert json.loads((out / "config.json").read_text())["runs"] == 2
    assert "| runs per level | 2 |" in (out / "report.md").read_text()
    assert run(capsys, *option(sweep_args(inputs), "--runs", "3"), "--out", out)[0] == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs_per_level"] == 3 and summary["runs"] == 6 and not any(
        "--runs" in n for n in summary["notes"])
    assert json.loads((out / "config.json").read_text())["runs"] == 3


def test_fewer_iterations_keep_the_stored_search(folders, inputs, tmp_path, capsys) -> None:
    out = tmp_path / "search"
    assert run(capsys, *option(search_args(inputs), "--iterations", "2"), "--out", out)[0] == 0
    status, lines = run(capsys, *search_args(inputs), "--out", out)
    assert status == 0 and any("--iterations 1" in x for x in lines), lines
    assert json.loads((out / "config.json").read_text())["iterations"] == 2


def test_a_resume_across_versions_keeps_the_old_provenance_and_warns(folders, inputs, tmp_path,
                                                                    capsys) -> None:
    out = copy(folders, "sweep", tmp_path)
    manifest = json.loads((out / "manifest.json").read_text())
    old = {**manifest["provenance"][-1], "locoframe_version": "0.0.1"}
    old["engines"], old["engine"]["engine_version"] = {"mujoco": "2.0.0"}, "2.0.0"
    (out / "manifest.json").write_text(json.dumps({**manifest, "provenance": [old]}))
    status, lines = run(capsys, *command("sweep", inputs, out))
    assert status == 0
    warning = [x for x in lines if x.startswith("locoframe: warning:")]
    assert len(warning) == 1 and "0.0.1 ->" in warning[0] and "mujoco 2.0.0 ->" in warning[0]
    entries = json.loads((out / "manifest.json").read_text())["provenance"]
    assert len(entries) == 2 and entries[0] == old and entries[1]["locoframe_version"] != "0.0.1"
    assert entries[1]["command"][:2] == ["locoframe", "stability"]


def test_a_folder_without_input_hashes_resumes_and_records_them(folders, inputs, tmp_path,
                                                                capsys) -> None:
    """A folder that records no input hashes: resumed with a warning, hashed from then on."""
    out = copy(folders, "sweep", tmp_path)
    config = json.loads((out / "config.json").read_text())
    hashes = config.pop("inputs")
    (out / "config.json").write_text(json.dumps(config))
    status, lines = run(capsys, *command("sweep", inputs, out))
    assert status == 0 and any("records no hash" in x for x in lines), lines
    assert json.loads((out / "config.json").read_text())["inputs"] == hashes


# -- 6: a stored file of the wrong shape is a redo or one error -----------------------------
def _truncated(path: Path) -> None:
    path.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2])


def _text(text: str) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(text)
    write.__name__ = text[:24]
    return write


def _json_change(**changes: object) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(json.dumps({**json.loads(path.read_text()), **changes}))
    write.__name__ = ",".join(f"{k}={v}" for k, v in changes.items())[:40]
    return write


def _other_table(path: Path) -> None:
    pd.DataFrame({"a": [1.0]}).to_parquet(path)


RUN = "runs/f000-r00000.json"
REDONE = [  # (file, damage): the run is done again, with a warning naming the file
    (RUN, _text("{}")), (RUN, _text("[1, 2, 3]")),
    (RUN, _text('{"run_id": "f000-r00000", "has_samples": false}')),
    (RUN, _json_change(run_id="f001-r00000")), (RUN, _json_change(force_n=9.0)),
    (RUN, _json_change(force_index="0")), (RUN, _json_change(fell=None)),
    (RUN, _json_change(steps_walked=-1)),
    ("runs/f000-r00000.parquet", _truncated), ("runs/f000-r00000.parquet", _text("")),
    ("runs/f000-r00000.parquet", _other_table),
]


@pytest.mark.parametrize(("file", "damage"), REDONE,
                         ids=[f"{f.split('.')[-1]}-{d.__name__}" for f, d in REDONE])
def test_a_run_file_that_does_not_validate_is_done_again(file, damage, folders, inputs,
                                                         tmp_path, capsys) -> None:
    out = copy(folders, "sweep", tmp_path)
    damage(out / file)
    status, lines = run(capsys, *command("sweep", inputs, out))
    assert status == 0
    assert any(x.startswith("locoframe: warning:") and str(out / file) in x for x in lines)
    assert records(out) == records(folders["sweep"])  # the run redone, as it was
    assert (pd.read_parquet(out / "samples.parquet")
            .equals(pd.read_parquet(folders["sweep"] / "samples.parquet")))


def test_a_corrupt_index_line_is_rebuilt_from_the_runs(folders, inputs, tmp_path,
                                                       capsys) -> None:
    out = copy(folders, "sweep", tmp_path)
    index = out / "index.jsonl"
    index.write_text('[1, 2]\n{"no": "id"}\n' + index.read_text())
    status, lines = run(capsys, *command("sweep", inputs, out))
    assert status == 0 and any(str(index) in x for x in lines), lines
    assert index.read_text() == (folders["sweep"] / "index.jsonl").read_text()


REFUSED = [  # (folder kind, command, file, damage): one error naming the file, exit 2
    ("sweep", "sweep", "config.json", _text("[1, 2, 3]")),
    ("sweep", "sweep", "config.json", _json_change(inputs=5)),
    ("sweep", "sweep", "config.json", _json_change(inputs={"gait": {"file": 1}})),
    ("sweep", "sweep", "manifest.json", _text("[1, 2, 3]")),
    ("sweep", "sweep", "manifest.json", _json_change(provenance=5)),
    ("sweep", "sweep", "manifest.json", _json_change(provenance=[1])),
    ("sweep", "sweep", "manifest.json", _json_change(runs_finished="many")),
    ("sweep", "report", "summary.json", _text("[1, 2, 3]")),
    ("sweep", "report", "summary.json", _text("{}")),
    ("sweep", "report", "summary.json", _json_change(success=[{"force_n": 0}])),
    ("sweep", "report", "manifest.json", _json_change(engine=[1])),
    ("sweep", "report", "spread.parquet", _truncated),
    ("sweep", "report", "spread.parquet", _other_table),
    ("search", "search", "state.json", _text("{}")),
    ("search", "search", "state.json", _text("[1, 2, 3]")),
    ("search", "search", "state.json", _json_change(iteration=-1)),
    ("search", "search", "state.json", _json_change(x=[[0.5]])),
    ("search", "search", "state.json", _json_change(x="x")),
    ("search", "search", "state.json", _json_change(rng={})),
    ("search", "pick", "config.json", _text('{"backend": "mujoco"}')),
    ("search", "pick", "config.json", _json_change(frequency_hz="1")),
    ("search", "pick", "manifest.json", _text("[1, 2, 3]")),
]


@pytest.mark.parametrize(("kind", "cmd", "file", "damage"), REFUSED,
                         ids=[f"{c}-{f}-{d.__name__}" for _, c, f, d in REFUSED])
def test_a_folder_file_that_does_not_validate_is_one_error(kind, cmd, file, damage, folders,
                                                           inputs, tmp_path, capsys) -> None:
    out = copy(folders, kind, tmp_path)
    damage(out / file)
    before = snapshot(out / "runs")
    error = one_error(capsys, *command(cmd, inputs, out))
    assert str(out / file) in error
    assert snapshot(out / "runs") == before  # nothing ran


# -- 6: a full disk is one error, leaves no debris, and the rerun resumes --------------------
@pytest.fixture
def small_disk(tmp_path):
    """A tmpfs mounted at ``tmp_path / "disk"``; yields a function that sets its size."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4k", "tmpfs", str(disk)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here (needs root)")

    def resize(size: str) -> Path:
        subprocess.run(["mount", "-o", f"remount,size={size}", str(disk)], check=True)
        return disk

    yield resize
    subprocess.run(["umount", "--lazy", str(disk)], check=True)  # lazy: even if a file is open


@pytest.mark.parametrize("size", ["4k", "16k", "40k", "64k", "96k", "160k"])
def test_a_full_disk_is_one_error_and_the_rerun_resumes(size, small_disk, folders, inputs,
                                                        capsys) -> None:
    out = small_disk(size) / "s"
    args = [*sweep_args(inputs), "--out", str(out)]
    error = one_error(capsys, *args)
    assert "No space left on device" in error and "rerun the same command" in error
    left = [p for p in out.rglob("*") if p.is_file()] if out.exists() else []
    assert not [p for p in left if p.name.endswith(".tmp")], left
    assert not [p for p in left if p.stat().st_size == 0 and p.name != ".lock"], left
    small_disk("8m")
    assert run(capsys, *args)[0] == 0
    assert records(out) == records(folders["sweep"])
    for table in ("success.csv", "indicator_quality.csv"):
        assert (out / table).read_text() == (folders["sweep"] / table).read_text()
