"""Stopping a command cleanly: SIGINT, SIGTERM and a lost cluster (docs/execution.md §5).

The command line turns SIGINT and SIGTERM into :class:`Interrupted` (:func:`handling_signals`).
A batch loop that receives one stops submitting, its executor ends the workers, and the
command prints one line (:meth:`Interrupted.message`) and exits with 128 + the signal's number.
Every finished run is already in the run store, so rerunning the same command resumes.

While a batch loop handles a result (writes it to the store, tells the optimiser) a signal is
held back (:func:`shielded`) and raised when the loop asks for the next result: a run is
stored whole or not at all. A second signal while the first is being handled is ignored, so
the workers are always ended.

Workers call :func:`worker_init` first: they ignore SIGINT (Ctrl-C reaches the whole process
group; the parent stops them) and, on Linux, are killed by the kernel when their parent dies,
SIGKILL included (``prctl(PR_SET_PDEATHSIG)``).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from types import FrameType

#: The signals a command stops on.
SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """The command was stopped (a signal, or a lost cluster): nothing more is run, what was
    stored is kept. A ``KeyboardInterrupt`` so that ``except Exception`` never swallows it."""

    resume = "rerun the same command to resume"  # how to go on, in the message

    def __init__(self, signum: int | None = None, reason: str | None = None):
        super().__init__(reason or (signal.Signals(signum).name if signum else "interrupted"))
        self.signum, self.reason = signum, reason
        self.stored: int | None = None  # runs in the store (set by the batch, :func:`counted`)
        self.total: int | None = None

    @property
    def exit_status(self) -> int:
        """128 + the signal's number (130 SIGINT, 143 SIGTERM); 1 for a lost cluster."""
        return 128 + self.signum if self.signum else 1

    def message(self) -> str:
        """The one line the command prints."""
        what = f": {self.reason}" if self.reason else ""
        if self.total is None:
            return f"interrupted{what}"
        return (f"interrupted{what}{';' if what else ':'} {self.stored} of {self.total} runs "
                f"stored; {self.resume}")


@dataclass
class _State:
    owner: int = 0  # the pid that installed the handlers (a forked child is not it)
    active: bool = False  # inside handling_signals()
    stopping: bool = False  # an Interrupted was raised: later signals are ignored
    shield: int = 0  # depth of shielded() sections
    pending: int | None = None  # a signal held back by a shielded section


_STATE = _State()


def _handler(signum: int, frame: FrameType | None) -> None:
    if os.getpid() != _STATE.owner:  # a forked worker before worker_init ran
        if signum == signal.SIGTERM:
            os._exit(128 + signum)
        return
    if _STATE.stopping:
        return
    if _STATE.shield:
        _STATE.pending = signum
        return
    _STATE.stopping = True
    raise Interrupted(signum)


@contextlib.contextmanager
def handling_signals() -> Iterator[None]:
    """SIGINT and SIGTERM raise :class:`Interrupted` inside the block; the previous handlers
    are restored after it. Outside the main thread (where Python cannot handle signals) the
    block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    _STATE.owner, _STATE.stopping, _STATE.shield, _STATE.pending = os.getpid(), False, 0, None
    _STATE.active = True
    retake_signals()
    try:
        yield
    finally:
        _STATE.active = False
        for s, h in previous.items():
            signal.signal(s, h)


def retake_signals() -> None:
    """Install the handlers again inside :func:`handling_signals` after a library replaced
    them (``ray.init`` sets a SIGTERM handler of its own)."""
    if (_STATE.active and os.getpid() == _STATE.owner
            and threading.current_thread() is threading.main_thread()):
        for s in SIGNALS:
            signal.signal(s, _handler)


@contextlib.contextmanager
def shielded() -> Iterator[None]:
    """Hold a signal back until the block ends, then raise it (not if the block raised)."""
    _STATE.shield += 1
    try:
        yield
    finally:
        _STATE.shield -= 1
    if not _STATE.shield and _STATE.pending is not None and not _STATE.stopping:
        signum, _STATE.pending, _STATE.stopping = _STATE.pending, None, True
        raise Interrupted(signum)


@contextlib.contextmanager
def counted(stored: Callable[[], int], total: int) -> Iterator[None]:
    """An :class:`Interrupted` leaving the block says ``stored()`` of ``total`` runs are
    stored (an enclosing block, e.g. a grid of sweeps, overrides an inner one's count)."""
    try:
        yield
    except Interrupted as exc:
        exc.stored, exc.total = stored(), total
        raise


PR_SET_PDEATHSIG = 1


def worker_init(parent: int) -> None:
    """First thing in a worker process: ignore SIGINT, die on SIGTERM, and die with
    ``parent`` (the command), even when it is SIGKILLed (Linux)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)
