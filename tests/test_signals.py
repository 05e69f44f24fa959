"""Signals and Ray failures (docs/execution.md §5): a batch command stopped by SIGINT or SIGTERM
prints one line, exits 130 or 143 and leaves no process behind, and rerunning it resumes to
the records of an uninterrupted run; workers die with a SIGKILLed parent; a Ray address
without a cluster is one error line within seconds; a two-node Ray cluster that loses a node
mid-sweep still gives the serial executor's records.

Commands run as subprocesses (``python -m locoframe``) in a session of their own, so every
process they start can be found in /proc by its session (or its parent chain).
"""

from __future__ import annotations

import contextlib
import importlib.util
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest

from locoframe.registry import get_registry

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the default backend (MuJoCo) is not installed")

COMMANDS = {
    "stability": ["stability", "--forces", "0,3", "--runs", "5", "--cycles", "1",
                  "--sample-after", "1", "--indicators", "cop,com"],
    "search": ["search", "--particles", "4", "--iterations", "3", "--duration", "1",
               "--seed", "3"],
}
TOTAL = {"stability": 10, "search": 12}
LINE = re.compile(r"^locoframe: interrupted: (\d+) of (\d+) runs stored; rerun the same "
                  r"command to resume$")


def start(args: list[str], stderr: Path, **kw: object) -> subprocess.Popen:
    """``python -m locoframe ARGS`` in a session of its own, stderr into a file (a pipe would
    make waiting for the command wait for any process it left behind)."""
    with stderr.open("w") as err:
        return subprocess.Popen([sys.executable, "-m", "locoframe", *args],
                                stdout=subprocess.DEVNULL, stderr=err, start_new_session=True,
                                **kw)


def finish(proc: subprocess.Popen, stderr: Path, timeout: float = 300
           ) -> subprocess.CompletedProcess:
    """Wait for the command (its session is killed after ``timeout``); status and stderr."""
    try:
        proc.wait(timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise
    return subprocess.CompletedProcess(proc.args, proc.returncode, "", stderr.read_text())


def run(args: list[str], stderr: Path, timeout: float = 300, **kw: object
        ) -> subprocess.CompletedProcess:
    return finish(start(args, stderr, **kw), stderr, timeout)


def _stat(pid: int) -> list[str] | None:
    """Fields after the command name of /proc/PID/stat (state, ppid, pgrp, session, ...)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None


def family(root: int) -> set[tuple[int, str]]:
    """Live processes of ``root``'s session or below it: (pid, start time)."""
    table = {int(p): s for p in os.listdir("/proc") if p.isdigit() and (s := _stat(int(p)))}
    found, grew = {root}, True
    while grew:
        new = {p for p, s in table.items() if p not in found
               and (int(s[1]) in found or int(s[3]) == root)}
        found |= new
        grew = bool(new)
    return {(p, table[p][19]) for p in found if p in table and table[p][0] != "Z"}


def survivors(seen: set[tuple[int, str]], root: int) -> list[int]:
    """Processes of ``seen`` still alive (the same start time, not a zombie), and any other
    live process in ``root``'s session or below it."""
    alive = {(p, t) for p, t in seen if (s := _stat(p)) and s[19] == t and s[0] != "Z"}
    return sorted(p for p, _ in alive | family(root) if p != root)


def stored(folder: Path) -> int:
    return len(list((folder / "runs").glob("*.json")))


def results(folder: Path) -> tuple[list[dict], object]:
    """Every run record, and the table the command summarises them in."""
    records = sorted((json.loads(p.read_text()) for p in (folder / "runs").glob("*.json")),
                     key=lambda r: r["run_id"])
    if (folder / "samples.parquet").exists():
        table = pd.read_parquet(folder / "samples.parquet").sort_values(
            ["run", "time", "indicator", "component"]).reset_index(drop=True)
        return records, table
    return records, (json.loads((folder / "state.json").read_text()),
                     (folder / "best.toml").read_text())


def same_results(a: Path, b: Path) -> None:
    (ra, ta), (rb, tb) = results(a), results(b)
    assert ra == rb
    if isinstance(ta, pd.DataFrame):
        pd.testing.assert_frame_equal(ta, tb)
    else:
        assert ta == tb


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict[str, Path]:
    """Each command run through, on the serial executor."""
    base = tmp_path_factory.mktemp("reference")
    for name, args in COMMANDS.items():
        done = run([*args, "--out", str(base / name), "--executor", "serial"],
                   base / f"{name}.err")
        assert done.returncode == 0, done.stderr
    return {name: base / name for name in COMMANDS}


@pytest.fixture
def reap() -> Iterator[list[tuple[set[tuple[int, str]], int]]]:
    """Processes to SIGKILL after the test if they are still alive (a failed test's)."""
    started: list[tuple[set[tuple[int, str]], int]] = []
    yield started
    for seen, pid in started:
        for p in survivors(seen, pid):
            with contextlib.suppress(OSError):
                os.kill(p, signal.SIGKILL)


def two_stored(args: list[str], out: Path, reap: list, **kw: object
               ) -> tuple[subprocess.Popen, set[tuple[int, str]]]:
    """Start the command on ``out`` and return once two runs are stored: the process, and
    every process it had started by then."""
    proc = start([*args, "--out", str(out)], out.with_name(f"{out.name}.err"), **kw)
    seen: set[tuple[int, str]] = set()
    reap.append((seen, proc.pid))
    deadline = time.time() + 120
    while stored(out) < 2 and proc.poll() is None and time.time() < deadline:
        seen |= family(proc.pid)
        time.sleep(0.02)
    seen |= family(proc.pid)
    return proc, seen


def interrupt(args: list[str], out: Path, sig: int, *, group: bool, reap: list
              ) -> tuple[subprocess.CompletedProcess, set[tuple[int, str]], int]:
    """Send ``sig`` to the command once two runs are stored (to its process group, as a
    terminal's Ctrl-C does, or to the command alone, as ``kill`` does); its result, every
    process it had started, and its pid."""
    proc, seen = two_stored([*args, "--workers", "2"], out, reap)
    (os.killpg if group else os.kill)(proc.pid, sig)
    return finish(proc, out.with_name(f"{out.name}.err"), timeout=60), seen, proc.pid


@pytest.mark.slow
@pytest.mark.parametrize(("command", "sig", "group", "status"), [
    ("stability", signal.SIGINT, True, 130),  # Ctrl-C: the whole foreground group
    ("stability", signal.SIGTERM, False, 143),
    ("search", signal.SIGINT, True, 130),
    ("search", signal.SIGTERM, False, 143),
])
def test_a_signal_stops_the_command_in_one_line_and_it_resumes(
        command, sig, group, status, reference, reap, tmp_path) -> None:
    out = tmp_path / command
    done, seen, pid = interrupt(COMMANDS[command], out, sig, group=group, reap=reap)
    assert done.returncode == status, done.stderr
    assert "Traceback" not in done.stderr, done.stderr
    lines = [line for line in done.stderr.splitlines() if "interrupted" in line]
    assert len(lines) == 1, done.stderr
    match = LINE.match(lines[0])
    assert match, lines[0]
    assert int(match[1]) == stored(out) < int(match[2]) == TOTAL[command], lines[0]
    assert len(seen) >= 3, "the command and its two workers were seen"
    assert not survivors(seen, pid), "a process of the command outlived it"
    resumed = run([*COMMANDS[command], "--out", str(out), "--workers", "2"],
                  tmp_path / "resumed.err")
    assert resumed.returncode == 0, resumed.stderr
    same_results(out, reference[command])


@pytest.mark.slow
def test_workers_die_with_a_sigkilled_parent(reap, tmp_path) -> None:
    """SIGKILL to the command alone (no handler runs): the kernel ends its workers."""
    done, seen, pid = interrupt(COMMANDS["stability"], tmp_path / "s", signal.SIGKILL,
                                group=False, reap=reap)
    assert done.returncode == -signal.SIGKILL
    assert len(seen) >= 3
    deadline = time.time() + 5  # the kernel's SIGKILL to each worker, and their exit
    while survivors(seen, pid) and time.time() < deadline:
        time.sleep(0.05)
    assert not survivors(seen, pid)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _silent_server() -> int:
    """A port that accepts connections and never answers (not a Ray head)."""
    server = socket.create_server(("127.0.0.1", 0))

    def accept() -> None:
        held = []  # open, unanswered
        while True:
            held.append(server.accept()[0])

    threading.Thread(target=accept, daemon=True).start()
    return server.getsockname()[1]


needs_ray = pytest.mark.skipif(importlib.util.find_spec("ray") is None,
                               reason="Ray is not installed")


#: --address without a Ray cluster behind it: the address, and what the error line says.
NO_CLUSTER = {
    "nothing listening": (lambda: f"127.0.0.1:{_free_port()}", "nothing is listening"),
    "not a Ray head": (lambda: f"127.0.0.1:{_silent_server()}", "no answer within 3 s"),
    "auto, no cluster": (lambda: "auto", "no Ray cluster on this machine"),
}


@needs_ray
@pytest.mark.parametrize("case", NO_CLUSTER)
def test_a_ray_address_without_a_cluster_is_one_line_within_seconds(case, tmp_path) -> None:
    address, names = NO_CLUSTER[case]
    env = {k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"}
    env["RAY_TMPDIR"] = str(tmp_path)  # no cluster recorded by `ray start` here
    given = address()
    start = time.time()
    done = run([*COMMANDS["stability"], "--out", str(tmp_path / "s"), "--executor", "ray",
                "--address", given], tmp_path / "err", timeout=15, env=env)
    assert time.time() - start < 15
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("locoframe: error: "), done.stderr
    assert given in lines[0] and names in lines[0] and "ray start --head" in lines[0]
    assert not (tmp_path / "s").exists()


CLUSTER = """
import sys
from ray.cluster_utils import Cluster
cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False})
worker = cluster.add_node(num_cpus=1)
cluster.wait_for_nodes()
print(cluster.address, flush=True)
for line in sys.stdin:
    if line.strip() == "remove-worker":
        cluster.remove_node(worker)
    elif line.strip() == "kill-head":
        cluster.remove_node(cluster.head_node, allow_graceful=False)
    print("done", flush=True)
cluster.shutdown()
"""
#: Ray's own log lines (its C++ core sends errors to the driver's stderr), not locoframe's.
RAY_LOG = re.compile(r"^\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3} [DIWEF] \d+ \d+\] \S+:\d+: ")
LOST = re.compile(r"^locoframe: interrupted: lost the Ray cluster at (\S+) \(its head stopped "
                  r"answering\); (\d+) of 10 runs stored; rerun the same command to resume "
                  r"once the cluster is back, or with another --executor$")


@needs_ray
@pytest.mark.slow
def test_a_ray_cluster_losing_a_node_then_its_head_keeps_the_serial_records(
        reference, reap) -> None:
    """Two nodes on this machine (``ray.cluster_utils.Cluster``, as Ray's own tests do).
    A sweep loses the node without the driver after two runs: its tasks are retried on the
    head (or the sweep stops in one line and a rerun resumes). A second sweep loses the head:
    it stops in one line of locoframe's (exit 1; Ray may log its own before it) with its
    finished runs, nothing left running, and resumes on the processes executor. Both end
    with the serial executor's records."""
    tmp = Path(tempfile.mkdtemp(prefix="lf-ray-", dir="/tmp"))  # short: Ray's socket paths
    env = {**os.environ, "RAY_TMPDIR": str(tmp)}  # the cluster is recorded here, not in /tmp
    env.pop("RAY_ADDRESS", None)
    helper = subprocess.Popen([sys.executable, "-c", CLUSTER], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True, env=env,
                              start_new_session=True)

    def cluster(command: str) -> None:
        helper.stdin.write(f"{command}\n")
        helper.stdin.flush()
        assert helper.stdout.readline().strip() == "done"

    try:
        address = helper.stdout.readline().strip()
        assert address, "the cluster did not start"
        ray = [*COMMANDS["stability"], "--executor", "ray", "--address", address,
               "--workers", "2"]
        for out, loss in ((tmp / "node", "remove-worker"), (tmp / "head", "kill-head")):
            proc, seen = two_stored(ray, out, reap, env=env)
            cluster(loss)
            done = finish(proc, out.with_name(f"{out.name}.err"), timeout=120)
            if loss == "kill-head":
                lines = [x for x in done.stderr.strip().splitlines() if not RAY_LOG.match(x)]
                assert done.returncode == 1 and len(lines) == 1, done.stderr
                match = LOST.match(lines[0])
                assert match and match[1] == address, lines[0]
                assert int(match[2]) == stored(out)
                assert not survivors(seen, proc.pid)
                again = [*COMMANDS["stability"], "--out", str(out), "--workers", "2"]
            else:  # retried on the head; had it stopped instead, it would resume on the head
                assert done.returncode in (0, 1), done.stderr
                again = [*ray, "--out", str(out)]
            if done.returncode:
                assert run(again, tmp / "again.err", env=env).returncode == 0
            same_results(out, reference["stability"])
    finally:
        helper.stdin.close()
        helper.wait(60)
        shutil.rmtree(tmp, ignore_errors=True)
