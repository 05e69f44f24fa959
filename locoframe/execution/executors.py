"""Executors: where a batch's jobs run (docs/execution.md §1). A plugin kind (``executors``).

A job is ``fn(session, payload)`` for a (spec, payload) pair: ``fn`` a module-level function
(pickled by reference), ``payload`` plain data, ``session`` the
:class:`~locoframe.session.Session` of the :class:`WorkerSpec`, loaded once per worker process
and kept for every later job with the same spec (so several batches, e.g. searches on different
engines, share one pool). Nothing engine-side is pickled. Results come back as they complete,
with the index of their job.

* ``serial``: in this process, in order (debugging, tests).
* ``processes``: a local process pool, one worker per core, never more workers than jobs.
* ``ray``: a Ray cluster (``pip install "locoframe[ray]"``): local without an address, else
  ``ray start --head`` on one machine, ``ray start --address ...`` on the others, and
  ``--executor ray --address auto``.
"""

from __future__ import annotations

import json
import os
import traceback
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any, ClassVar

from locoframe.errors import ConfigError, LocoframeError

Job = Callable[[Any, Any], Any]


@dataclass(frozen=True)
class WorkerSpec:
    """What a worker loads once: a backend with its settings and a robot."""

    backend: str
    robot: str
    settings: dict[str, Any] = field(default_factory=dict)

    def key(self) -> str:
        """A stable identity (the worker's cache key)."""
        return json.dumps([self.backend, self.robot, self.settings], sort_keys=True)


@dataclass(frozen=True)
class JobError:
    """A job that raised: the batch goes on and the caller records the run as failed."""

    error: str
    traceback: str


_SESSIONS: dict[str, Any] = {}  # per worker process: spec key -> loaded Session


def worker_session(spec: WorkerSpec) -> Any:
    """The session of ``spec`` in this process, loaded on first use."""
    key = spec.key()
    if key not in _SESSIONS:
        from locoframe.session import Session

        _SESSIONS[key] = Session(spec.backend, spec.robot, spec.settings)
    return _SESSIONS[key]


def call_job(task: tuple[int, Job, WorkerSpec, Any]) -> tuple[int, Any]:
    """Run one job in a worker: (index, result or :class:`JobError`)."""
    index, fn, spec, payload = task
    try:
        return index, fn(worker_session(spec), payload)
    except Exception as exc:  # a broken job must not end the batch
        return index, JobError(f"{type(exc).__name__}: {exc}", traceback.format_exc(limit=8))


class Executor(ABC):
    """Runs jobs; ``map_unordered`` yields (payload index, result) as jobs complete."""

    name: ClassVar[str]

    def __init__(self, workers: int | None = None, address: str | None = None):
        if workers is not None and workers < 1:
            raise ConfigError(f"workers must be >= 1, got {workers}", field="workers")
        self.workers = workers
        self.address = address

    @abstractmethod
    def map_unordered(self, fn: Job, jobs: Sequence[tuple[WorkerSpec, Any]]
                      ) -> Iterator[tuple[int, Any]]:
        """Run ``fn(session, payload)`` for every (spec, payload); yield (index, result) as
        jobs complete (a job that raised gives a :class:`JobError`)."""

    def describe(self) -> dict[str, Any]:
        """Executor name, workers and hosts (recorded in every manifest)."""
        return {"executor": self.name, "workers": self.workers, "hosts": 1}

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the workers."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class SerialExecutor(Executor):
    """Every job in this process, in order."""

    name = "serial"

    def map_unordered(self, fn: Job, jobs: Sequence[tuple[WorkerSpec, Any]]
                      ) -> Iterator[tuple[int, Any]]:
        """Run in order, here."""
        for i, (spec, payload) in enumerate(jobs):
            yield call_job((i, fn, spec, payload))

    def describe(self) -> dict[str, Any]:
        """One worker, this process."""
        return {"executor": self.name, "workers": 1, "hosts": 1}


class ProcessExecutor(Executor):
    """A local process pool, kept across batches; at most one worker per job of a batch."""

    name = "processes"

    def __init__(self, workers: int | None = None, address: str | None = None):
        if address is not None:
            raise ConfigError("--address is for the ray executor only", field="address")
        super().__init__(workers or os.cpu_count() or 1)
        self._pool: ProcessPoolExecutor | None = None
        self._size = 0

    def _pool_for(self, jobs: int) -> ProcessPoolExecutor:
        size = max(1, min(self.workers or 1, jobs))
        if self._pool is None or size > self._size:
            if self._pool is not None:
                self._pool.shutdown()
            self._pool, self._size = ProcessPoolExecutor(size), size
        return self._pool

    def map_unordered(self, fn: Job, jobs: Sequence[tuple[WorkerSpec, Any]]
                      ) -> Iterator[tuple[int, Any]]:
        """Submit every job, yield each result when it is done."""
        if not jobs:
            return
        pool = self._pool_for(len(jobs))
        pending = {pool.submit(call_job, (i, fn, spec, p)) for i, (spec, p) in enumerate(jobs)}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        finally:
            for future in pending:
                future.cancel()

    def describe(self) -> dict[str, Any]:
        """Local processes."""
        return {"executor": self.name, "workers": self.workers, "hosts": 1}

    def close(self) -> None:
        """Stop the pool."""
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None


class RayExecutor(Executor):
    """Ray actors (``ray.util.multiprocessing.Pool``), on a cluster or started locally."""

    name = "ray"

    def __init__(self, workers: int | None = None, address: str | None = None):
        super().__init__(workers, address)
        try:
            import ray
        except ImportError:
            raise LocoframeError('the ray executor needs Ray: pip install "locoframe[ray]"'
                                 ) from None
        self._ray = ray
        if not ray.is_initialized():
            ray.init(address=address, include_dashboard=False, log_to_driver=False,
                     configure_logging=False)
        if self.workers is None:
            self.workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        self._pool: Any = None
        self._size = 0

    def map_unordered(self, fn: Job, jobs: Sequence[tuple[WorkerSpec, Any]]
                      ) -> Iterator[tuple[int, Any]]:
        """Ray's pool ``imap_unordered``; each actor keeps its loaded sessions."""
        if not jobs:
            return
        from ray.util.multiprocessing import Pool

        size = max(1, min(self.workers or 1, len(jobs)))
        if self._pool is None or size > self._size:
            if self._pool is not None:
                self._pool.terminate()
            self._pool, self._size = Pool(processes=size), size
        tasks = [(i, fn, spec, p) for i, (spec, p) in enumerate(jobs)]
        yield from self._pool.imap_unordered(call_job, tasks)

    def describe(self) -> dict[str, Any]:
        """Workers and the number of live hosts in the cluster."""
        hosts = sum(1 for n in self._ray.nodes() if n.get("Alive"))
        return {"executor": self.name, "workers": self.workers, "hosts": hosts,
                "address": self.address or "local"}

    def close(self) -> None:
        """Stop the actors (the cluster stays)."""
        if self._pool is not None:
            self._pool.terminate()
            self._pool = None


def make_executor(name: str, workers: int | None = None, address: str | None = None
                  ) -> Executor:
    """The registered executor ``name``."""
    from locoframe.registry import get_registry

    if address is not None and name != "ray":
        raise ConfigError(f"--address is for the ray executor only (executor is {name!r})",
                          field="address")
    return get_registry().get("executors", name)(workers=workers, address=address)
