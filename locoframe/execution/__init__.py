"""The execution layer: every batch of runs goes through one executor and one run store.

The run store (:mod:`locoframe.execution.store`, which needs pandas) is imported on first use
of ``RunStore`` or ``StoreLockedError``: a command that stores nothing starts without pandas
(docs/timing.md §6).
"""

from typing import Any

from locoframe.execution.executors import (
    Executor,
    JobError,
    ProcessExecutor,
    SerialExecutor,
    WorkerSpec,
    make_executor,
)
from locoframe.execution.interrupt import Interrupted, counted
from locoframe.execution.progress import BatchProgress
from locoframe.execution.ray_executor import RayExecutor
from locoframe.execution.seeds import run_seed

__all__ = ["BatchProgress", "Executor", "Interrupted", "JobError", "ProcessExecutor",
           "RayExecutor", "RunStore", "SerialExecutor", "StoreLockedError", "WorkerSpec",
           "counted", "make_executor", "run_seed"]


def __getattr__(name: str) -> Any:
    """``RunStore`` and ``StoreLockedError``, from :mod:`locoframe.execution.store`."""
    if name in ("RunStore", "StoreLockedError"):
        from locoframe.execution import store

        return getattr(store, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
