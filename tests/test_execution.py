"""The execution layer: executors agree bit for bit, the run store survives kills and
corruption, and one folder has one writer."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from locoframe.errors import ConfigError
from locoframe.execution import (
    ProcessExecutor,
    RunStore,
    SerialExecutor,
    StoreLockedError,
    make_executor,
    run_seed,
)
from locoframe.experiments.gait_search import run_search
from locoframe.experiments.stability import run_stability
from locoframe.registry import get_registry

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the default backend (MuJoCo) is not installed")

SWEEP = {"forces": [0.0, 3.0], "runs": 3, "start_s": 1.0, "cycles": 1,
         "indicators": ["cop", "com"]}
SEARCH = {"particles": 4, "horizon_s": 0.3, "seed": 3, "iterations": 2, "quiet": True}


def _tables(folder) -> tuple[list[dict], pd.DataFrame]:
    records = sorted((json.loads(p.read_text()) for p in (folder / "runs").glob("*.json")),
                     key=lambda r: r["run_id"])
    samples = pd.read_parquet(folder / "samples.parquet").sort_values(
        ["run", "time", "indicator", "component"]).reset_index(drop=True)
    return records, samples


def test_run_seeds_do_not_collide() -> None:
    """The old affine formula seed*1_000_003 + k*10_007 + r made (0, 0, 10007) = (0, 1, 0)."""
    ids = [(s, k, r) for s in range(3) for k in range(60) for r in range(200)]
    assert len({run_seed(*i) for i in ids}) == len(ids)


def _executors() -> list[str]:
    names = ["serial", "processes"]
    try:
        import ray  # noqa: F401
    except ImportError:
        return names
    return [*names, "ray"]


@pytest.mark.slow
def test_executors_give_identical_sweeps_and_searches(tmp_path) -> None:
    """serial = processes (1 and 2 workers) = ray (local), bit for bit."""
    results = {}
    for name in _executors():
        for workers in ((1, 2) if name == "processes" else (2,)):
            key = f"{name}-{workers}"
            run_stability(tmp_path / f"sweep-{key}", executor=name, workers=workers, **SWEEP)
            pso = run_search(tmp_path / f"search-{key}", executor=name, workers=workers,
                             **SEARCH)
            results[key] = (*_tables(tmp_path / f"sweep-{key}"), pso.g_best.tolist(), pso.g_fit)
    first, *others = results
    for key in others:
        a, b = results[first], results[key]
        assert [_strip(r) for r in a[0]] == [_strip(r) for r in b[0]], key
        pd.testing.assert_frame_equal(a[1], b[1])
        assert a[2:] == b[2:], key


def _strip(record: dict) -> dict:
    return {k: v for k, v in record.items() if k not in ("wall_time_s",)}


_SWEEP_SCRIPT = """
import sys
from pathlib import Path
from locoframe.experiments.stability import run_stability
run_stability(Path(sys.argv[1]), forces=[0.0, 3.0], runs=6, start_s=1.0, cycles=1,
              indicators=["cop", "com"], executor="processes", workers=2)
"""


def test_a_sweep_killed_then_resumed_equals_an_uninterrupted_one(tmp_path) -> None:
    """SIGKILL part-way (workers included), resume: nothing lost, nothing repeated, and the
    result equals the uninterrupted sweep's, runs that finished behind slower ones included."""
    killed = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-c", _SWEEP_SCRIPT, str(killed)],
                            start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and len(list((killed / "runs").glob("*.json"))) < 3:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = {p.name for p in (killed / "runs").glob("*.json")}
    assert 3 <= len(before) < 12, "the kill must land part-way"
    kw = {"forces": [0.0, 3.0], "runs": 6, "start_s": 1.0, "cycles": 1,
          "indicators": ["cop", "com"], "workers": 2}
    run_stability(killed, **kw)
    run_stability(tmp_path / "straight", **kw)
    a, b = _tables(killed), _tables(tmp_path / "straight")
    assert [_strip(r) for r in a[0]] == [_strip(r) for r in b[0]]
    pd.testing.assert_frame_equal(a[1], b[1])
    index = [json.loads(x)["run_id"] for x in (killed / "index.jsonl").read_text().splitlines()]
    assert sorted(index) == sorted(set(index)) and len(index) == 12


def test_torn_index_line_and_truncated_run_file_are_recovered(tmp_path) -> None:
    run_stability(tmp_path / "s", **SWEEP)
    want = _tables(tmp_path / "s")
    index = tmp_path / "s" / "index.jsonl"
    index.write_text(index.read_text() + '{"run_id": "f001-r0')  # killed mid-append
    victim = tmp_path / "s" / "runs" / "f001-r00002.json"
    victim.write_text(victim.read_text()[:20])  # a run file cut short
    with pytest.warns(UserWarning) as caught:
        run_stability(tmp_path / "s", **SWEEP)
    messages = " ".join(str(w.message) for w in caught)
    assert "torn" in messages and "f001-r00002" in messages
    got = _tables(tmp_path / "s")
    assert [_strip(r) for r in got[0]] == [_strip(r) for r in want[0]]  # the run was redone
    pd.testing.assert_frame_equal(got[1], want[1])
    lines = index.read_text().splitlines()
    assert len(lines) == 6 and all(json.loads(x) for x in lines)


def test_a_corrupt_config_is_one_clear_error(tmp_path) -> None:
    run_stability(tmp_path, **SWEEP)
    (tmp_path / "config.json").write_text("{not json")
    with pytest.raises(ConfigError, match=r"config\.json"):
        run_stability(tmp_path, **SWEEP)


_FORKING_WRITER = """
import os, sys, time
from locoframe.execution import RunStore
with RunStore(sys.argv[1], {"a": 1}):
    r, w = os.pipe()
    child = os.fork()
    if child == 0:  # a worker that outlives its parent
        os.write(w, b"x")  # running: fork() has returned, its at-fork handlers have run
        time.sleep(60)
        os._exit(0)
    os.read(r, 1)
    print(child, flush=True)
    time.sleep(60)
"""


def test_a_killed_writers_lock_is_free_while_its_forked_worker_lives(tmp_path) -> None:
    """Only the writing process holds the lock: once it is killed the folder can be resumed,
    even while a worker it forked is still alive (the processes executor forks)."""
    proc = subprocess.Popen([sys.executable, "-c", _FORKING_WRITER, str(tmp_path)],
                            stdout=subprocess.PIPE, text=True)
    child = int(proc.stdout.readline())
    try:
        with pytest.raises(StoreLockedError):
            RunStore(tmp_path, {"a": 1}).__enter__()
        proc.kill()
        proc.wait()
        os.kill(child, 0)  # the worker is still alive
        with RunStore(tmp_path, {"a": 1}):
            pass
    finally:
        os.kill(child, signal.SIGKILL)


def test_a_second_writer_is_refused_naming_the_holder(tmp_path) -> None:
    with RunStore(tmp_path, {"a": 1}):
        other = subprocess.run(
            [sys.executable, "-c", "import sys; from locoframe.execution import RunStore\n"
             "try:\n    RunStore(sys.argv[1], {'a': 1}).__enter__()\n"
             "except Exception as e:\n    print(type(e).__name__, e)", str(tmp_path)],
            capture_output=True, text=True, check=True)
        assert "StoreLockedError" in other.stdout and f"pid {os.getpid()}" in other.stdout
        with pytest.raises(StoreLockedError):  # the same process, a second handle: refused too
            RunStore(tmp_path, {"a": 1}).__enter__()
    with RunStore(tmp_path, {"a": 1}):  # released: a stale lock is no obstacle
        pass


def test_a_folder_of_records_without_a_plan_resumes_keeping_them(tmp_path, recwarn) -> None:
    """Run records with no ``plan`` field (the field is optional: records written without
    one) are finished runs: a resume keeps them as they are, runs only the missing ones, and
    ends with the tables of an uninterrupted sweep (docs/execution.md §2)."""
    kw = {**SWEEP, "runs": 1, "executor": "serial"}
    old = tmp_path / "old"
    run_stability(old, **kw)
    for p in (old / "runs").glob("*.json"):
        record = json.loads(p.read_text())
        assert record.pop("plan")  # the sweep records its plan; the old records have none
        p.write_text(json.dumps(record))
    lines = [json.loads(x) for x in (old / "index.jsonl").read_text().splitlines()]
    (old / "index.jsonl").write_text("".join(
        json.dumps({k: v for k, v in x.items() if k != "plan"}) + "\n" for x in lines))
    kept = {p.name: p.read_text() for p in (old / "runs").glob("*.json")}
    run_stability(old, **{**kw, "runs": 2})
    run_stability(tmp_path / "straight", **{**kw, "runs": 2})
    assert not [w for w in recwarn if "left out" in str(w.message)]
    assert all((old / "runs" / name).read_text() == text for name, text in kept.items())
    a, b = _tables(old), _tables(tmp_path / "straight")
    assert len(a[0]) == 4 and [_strip(r) | {"plan": None} for r in a[0]] == [
        _strip(r) | {"plan": None} for r in b[0]]
    pd.testing.assert_frame_equal(a[1], b[1])


def test_a_tuple_setting_resumes_against_its_stored_list(tmp_path) -> None:
    """config.json stores a tuple as a JSON list: the same settings given again (a gain
    grid's feedback_gains pair) resume; a changed value is still refused naming the key."""
    config = {"controller_params": {"feedback_gains": (0.0, 0.01)}}
    with RunStore(tmp_path, config):
        pass
    stored = json.loads((tmp_path / "config.json").read_text())
    assert stored["controller_params"]["feedback_gains"] == [0.0, 0.01]  # a list on disk
    with RunStore(tmp_path, config):  # the same tuple again: resumes
        pass
    with pytest.raises(ConfigError, match="controller_params"):
        RunStore(tmp_path, {"controller_params": {"feedback_gains": (0.0, 0.02)}}).__enter__()


def test_a_job_that_raises_is_a_failed_run_and_the_batch_goes_on(tmp_path) -> None:
    s = run_stability(tmp_path, **{**SWEEP, "runs": 1, "indicators": ["no-such-indicator"]})
    assert s["failed"] == 2 and all(r["runs"] == 0 for r in s["success"])
    assert any("no-such-indicator" in n or "failed" in n for n in s["notes"])


def test_executor_choices() -> None:
    assert make_executor("serial").name == "serial"
    with make_executor("processes", workers=3) as ex:
        assert isinstance(ex, ProcessExecutor) and ex.describe()["workers"] == 3
    with pytest.raises(ConfigError, match="address"):
        make_executor("processes", address="auto")
    assert isinstance(make_executor("serial"), SerialExecutor)


def test_run_ids_with_dots_are_separate_runs(tmp_path) -> None:
    """Ids named after gaits hold dots (``mujoco-0.5hz--dart``): each its own files, read back."""
    ids = ["mujoco-0.5hz--dart", "mujoco-0.75hz--dart", "robust-0.75hz--dart", "plain"]
    with RunStore(tmp_path / "s", {"a": 1}) as store:
        for i, rid in enumerate(ids):
            store.add(rid, {"value": i}, pd.DataFrame({"x": [float(i)]}))
    files = sorted(p.name for p in (tmp_path / "s" / "runs").iterdir())
    assert files == sorted([f"{r}.json" for r in ids] + [f"{r}.parquet" for r in ids])
    with RunStore(tmp_path / "s", {"a": 1}) as store:
        assert store.finished() == set(ids)
        for i, rid in enumerate(ids):
            assert store.record(rid)["value"] == i
            assert store.samples(rid)["x"].tolist() == [float(i)]
