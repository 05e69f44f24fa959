"""The execution layer: every batch of runs goes through one executor and one run store."""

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
from locoframe.execution.store import RunStore, StoreLockedError

__all__ = ["BatchProgress", "Executor", "Interrupted", "JobError", "ProcessExecutor",
           "RayExecutor", "RunStore", "SerialExecutor", "StoreLockedError", "WorkerSpec",
           "counted", "make_executor", "run_seed"]
