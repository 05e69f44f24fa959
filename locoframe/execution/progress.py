"""A progress bar for batches (rich, on stderr): runs done / total, failures, ETA.

Off under ``--json`` and whenever stderr is not a terminal.
"""

from __future__ import annotations

import sys

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn


class BatchProgress:
    """``with BatchProgress(total, done, enabled) as p: p.advance(failed=...)``."""

    def __init__(self, total: int, done: int = 0, *, enabled: bool = True,
                 label: str = "runs"):
        self.enabled = enabled and sys.stderr.isatty()
        self.failed = 0
        self._label = label
        self._total, self._done = total, done
        self._progress: Progress | None = None

    def __enter__(self) -> BatchProgress:
        if self.enabled:
            self._progress = Progress(
                TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                TextColumn("{task.fields[failed]} failed"), TimeRemainingColumn(),
                console=Console(stderr=True), transient=False)
            self._progress.start()
            self._task = self._progress.add_task(self._label, total=self._total,
                                                 completed=self._done, failed=0)
        return self

    def advance(self, *, failed: bool = False) -> None:
        """One more run finished."""
        self.failed += int(failed)
        if self._progress is not None:
            self._progress.update(self._task, advance=1, failed=self.failed)

    def __exit__(self, *exc: object) -> None:
        if self._progress is not None:
            self._progress.stop()
