"""Executors: where a batch's jobs run (docs/execution.md §1). A plugin kind (``executors``).

A job is ``fn(session, payload)`` for a (spec, payload) pair: ``fn`` a module-level function
(pickled by reference), ``payload`` plain data, ``session`` the
:class:`~locoframe.session.Session` of the :class:`WorkerSpec`, loaded once per worker process
and kept for every later job with the same spec (so several batches, e.g. searches on different
engines, share one pool). Nothing engine-side is pickled. Results come back as they complete,
with the index of their job.

* ``serial``: in this process, in order (debugging, tests).
* ``processes``: a local process pool, one worker per core, never more workers than jobs.
* ``ray``: a Ray cluster (:mod:`locoframe.execution.ray_executor`).

Batch loops iterate :meth:`Executor.run_batch`, which makes any executor safe to interrupt
(:mod:`locoframe.execution.interrupt`): a result is handled whole, and a stop ends the workers.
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

from locoframe.errors import ConfigError
from locoframe.execution.interrupt import shielded, worker_init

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

    def run_batch(self, fn: Job, jobs: Sequence[tuple[WorkerSpec, Any]]
                  ) -> Iterator[tuple[int, Any]]:
        """:meth:`map_unordered` for a batch loop: a signal arriving while the loop handles a
        result is raised when it asks for the next one, and whatever stops the batch (a
        signal, an error) ends the workers at once (:meth:`terminate`)."""
        results = self.map_unordered(fn, jobs)
        try:
            for item in results:
                with shielded():
                    yield item
        except BaseException:
            results.close()  # its own clean-up first (e.g. cancelling queued jobs)
            self.terminate()
            raise

    def describe(self) -> dict[str, Any]:
        """Executor name, workers and hosts (recorded in every manifest)."""
        return {"executor": self.name, "workers": self.workers, "hosts": 1}

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the workers."""

    def terminate(self) -> None:
        """End the workers now, jobs running or not (a stopped batch); by default
        :meth:`close`."""
        self.close()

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
            self._pool = ProcessPoolExecutor(size, initializer=worker_init,
                                             initargs=(os.getpid(),))
            self._size = size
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

    def terminate(self) -> None:
        """Cancel the queued jobs, SIGTERM the workers, SIGKILL any still alive after 5 s."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        # the pool's processes (ProcessPoolExecutor.terminate_workers is Python 3.14+)
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            p.terminate()
        for p in processes:
            p.join(5)
            if p.is_alive():
                p.kill()
                p.join()


def make_executor(name: str, workers: int | None = None, address: str | None = None
                  ) -> Executor:
    """The registered executor ``name``."""
    from locoframe.registry import get_registry

    if address is not None and name != "ray":
        raise ConfigError(f"--address is for the ray executor only (executor is {name!r})",
                          field="address")
    return get_registry().get("executors", name)(workers=workers, address=address)
