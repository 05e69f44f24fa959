"""The ``ray`` executor: every job a Ray task, on a cluster or on a Ray started here
(``pip install "locoframe[ray]"``; docs/execution.md §1).

Cluster: ``ray start --head`` on one machine, ``ray start --address HEAD:6379`` on the others,
then ``--executor ray --address auto`` (or ``HEAD:6379``). Without ``--address`` Ray runs on this
machine only.

Connecting fails fast: ``--address`` is resolved (``auto``: ``RAY_ADDRESS``, else the address
``ray start --head`` recorded on this machine; never any other Ray found running here) and
probed, a TCP connection and an HTTP/2 greeting (a Ray head's port speaks gRPC) of
:data:`PROBE_S` each, before ``ray.init``, which would retry for many minutes. Each failure is
one :class:`~locoframe.errors.ConfigError` naming the address and how to start a cluster.

Jobs are tasks of one CPU, at most ``workers`` in flight; Ray reuses its worker processes, so
each keeps its loaded sessions. A task whose worker or node died is run again elsewhere (up
to :data:`RETRIES` times). During a batch the head is probed every :data:`WAIT_S` (tasks
may still finish on other nodes without it, and Ray ends the process a minute after losing
it); when it stops answering, or a job cannot be run at all, the batch stops like an
interrupted one (:class:`ClusterLost`): the finished runs are stored and rerunning resumes.
"""

from __future__ import annotations

import contextlib
import importlib.util
import itertools
import os
import signal
import socket
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from locoframe.errors import ConfigError, LocoframeError
from locoframe.execution.executors import Executor, Job, WorkerSpec, call_job
from locoframe.execution.interrupt import Interrupted, retake_signals

PROBE_S = 3.0  # each probe of the head's port, s
WAIT_S = 2.0  # the head is probed this often during a batch, s
RETRIES = 3  # runs of a task whose worker or node died
HINT = ("start a cluster with `ray start --head` (then --address HOST:6379, or auto on its "
        "machines), or leave out --address to run Ray on this machine only")

# HTTP/2 client preface and an empty SETTINGS frame; a gRPC server answers with SETTINGS
_H2_HELLO = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\x00\x00\x00\x04\x00\x00\x00\x00\x00"
_H2_SETTINGS = 4


class ClusterLost(Interrupted):
    """The cluster stopped answering, or could not run a job: the batch stops, the finished
    runs are kept (exit status 1)."""

    resume = "rerun the same command to resume once the cluster is back, or with another --executor"

    def __init__(self, reason: str):
        super().__init__(None, reason)


def recorded_address() -> tuple[str | None, Path]:
    """The address ``ray start --head`` recorded on this machine, and the file it is in
    (Ray's temporary folder: ``RAY_TMPDIR``, else ``TMPDIR``, else ``/tmp``)."""
    tmp = os.environ.get("RAY_TMPDIR") or os.environ.get("TMPDIR") or "/tmp"
    path = Path(tmp) / "ray" / "ray_current_cluster"
    try:
        return path.read_text().strip() or None, path
    except OSError:
        return None, path


def resolve_address(address: str) -> tuple[str, str, int, str]:
    """``--address`` as (address for ``ray.init``, host, port, how to name it)."""
    shown = address
    if address == "auto":
        address = os.environ.get("RAY_ADDRESS", "")
        shown = f"auto (RAY_ADDRESS={address})"
        if not address:
            address, path = recorded_address()
            if address is None:
                raise ConfigError(f"--address auto: no Ray cluster on this machine (RAY_ADDRESS "
                                  f"is not set and {path} does not exist); {HINT}",
                                  field="address")
            shown = f"auto ({address}, recorded in {path})"
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not host or not port.isdigit():
        raise ConfigError(f"{shown!r} is not HOST:PORT or auto; {HINT}", field="address")
    return address, host.strip("[]"), int(port), shown


def probe(host: str, port: int, shown: str, timeout: float = PROBE_S) -> None:
    """Raise a :class:`ConfigError` unless a gRPC server answers at ``host:port``."""
    try:
        with socket.create_connection((host, port), timeout=timeout) as conn:
            conn.sendall(_H2_HELLO)
            reply = b""
            while len(reply) < 9:
                chunk = conn.recv(9 - len(reply))
                if not chunk:
                    break
                reply += chunk
    except TimeoutError:
        why = f"no answer within {timeout:g} s"
    except socket.gaierror as exc:
        why = f"unknown host ({exc.strerror})"
    except ConnectionRefusedError:
        why = "connection refused: nothing is listening there"
    except OSError as exc:
        why = exc.strerror or str(exc)
    else:
        if len(reply) == 9 and reply[3] == _H2_SETTINGS:
            return
        why = "something answers there, but not a Ray head (no gRPC)"
    raise ConfigError(f"no Ray cluster at {shown}: {why}; {HINT}", field="address")


class RayExecutor(Executor):
    """Ray tasks, on a cluster or on a Ray started here."""

    name = "ray"

    def __init__(self, workers: int | None = None, address: str | None = None):
        super().__init__(workers, address)
        if importlib.util.find_spec("ray") is None:
            raise LocoframeError('the ray executor needs Ray: pip install "locoframe[ray]"')
        self._head: tuple[str, int, str] | None = None  # (host, port, name), probed in batches
        target = None
        if address is not None:
            target, host, port, shown = resolve_address(address)
            self._head = (host, port, shown)
        loaded = sys.modules.get("ray")
        connected = loaded is not None and loaded.is_initialized()
        if self._head is not None and not connected:
            probe(*self._head)  # before importing Ray (seconds)
        import ray

        self._ray = ray
        if not connected:
            self._init(target)
        if self._head is None:  # a Ray started here: its head's address, probed all the same
            gcs = ray.get_runtime_context().gcs_address or ""
            host, _, port = gcs.rpartition(":")
            self._head = (host, int(port), gcs) if port.isdigit() else None
        if self.workers is None:
            self.workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._task = ray.remote(num_cpus=1, max_retries=RETRIES)(call_job)

    def _init(self, target: str | None) -> None:
        """``ray.init``: connect to ``target``, or start Ray here (None: ``"local"``, never a
        cluster that ``ray start`` recorded)."""
        try:
            self._ray.init(address=target or "local", include_dashboard=False,
                           log_to_driver=False, configure_logging=False)
        except SystemExit as exc:  # Ray's own SIGTERM handler, while it starts
            if exc.code == signal.SIGTERM:
                raise Interrupted(signal.SIGTERM) from None
            raise
        except Exception as exc:  # Ray's many ways of not connecting: one line each
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            if self._head is None:
                raise LocoframeError(f"cannot start Ray on this machine: {first}") from None
            raise LocoframeError(f"cannot connect to the Ray cluster at {self._head[2]}: "
                                 f"{first}; {HINT}") from None
        retake_signals()  # ray.init installs a SIGTERM handler of its own

    def map_unordered(self, fn: Job, jobs: Sequence[tuple[WorkerSpec, Any]]
                      ) -> Iterator[tuple[int, Any]]:
        """At most ``workers`` tasks in flight; results as they complete."""
        ray, queue = self._ray, iter(enumerate(jobs))
        running: dict[Any, int] = {}

        def submit() -> None:
            for i, (spec, payload) in itertools.islice(queue, self.workers - len(running)):
                running[self._task.remote((i, fn, spec, payload))] = i

        submit()
        silent, probed = 0, time.monotonic()  # probes of the head without an answer, in a row
        try:
            while running:
                done, _ = ray.wait(list(running), num_returns=1, timeout=WAIT_S)
                if time.monotonic() - probed >= WAIT_S:  # results may come without a head
                    silent, probed = self._check_head(silent), time.monotonic()
                if not done:
                    continue
                results = [self._result(ref, running.pop(ref)) for ref in done]
                submit()
                yield from results
        finally:
            for ref in running:
                with contextlib.suppress(Exception):  # e.g. a cluster that is gone
                    ray.cancel(ref, force=True)

    def _result(self, ref: Any, index: int) -> tuple[int, Any]:
        try:
            return self._ray.get(ref)
        except self._ray.exceptions.RayError as exc:
            first = (str(exc).strip().splitlines() or [""])[0]
            raise ClusterLost(f"Ray could not run job {index} ({type(exc).__name__}: "
                              f"{first})") from None

    def _check_head(self, silent: int, *, allowed: int = 2) -> int:
        """Probe the head; ``allowed`` failures in a row: :class:`ClusterLost` (Ray itself ends
        the process a minute after it loses the head)."""
        if self._head is None:
            return 0
        try:
            probe(*self._head, timeout=WAIT_S)
        except ConfigError:
            if silent + 1 >= allowed:
                raise ClusterLost(f"lost the Ray cluster at {self._head[2]} (its head stopped "
                                  "answering)") from None
            return silent + 1
        return 0

    def describe(self) -> dict[str, Any]:
        """Workers and the number of live hosts in the cluster (:class:`ClusterLost` if its
        head does not answer: Ray's query would wait for it)."""
        self._check_head(0, allowed=1)
        hosts = sum(1 for n in self._ray.nodes() if n.get("Alive"))
        return {"executor": self.name, "workers": self.workers, "hosts": hosts,
                "address": self.address or "local"}
