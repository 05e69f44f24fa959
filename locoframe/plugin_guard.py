"""Running a plugin's code (its import, its hooks) so that nothing it raises takes locoframe down.

Whatever the code raises is returned as the plugin's fault, :class:`BaseException` included: a
``sys.exit()`` at import (SystemExit), a KeyboardInterrupt the plugin raises itself. The user's
own Ctrl-C is not a fault: while the code runs, the SIGINT handler (and SIGTERM's, where a Python
handler is installed) is wrapped so that a signal's arrival is noted, and whatever is raised
after one is re-raised: the command stops as the user asked. Python handles signals in the main
thread only, so code run in another thread is not watched: a KeyboardInterrupt there is the
plugin's own.

Code that blocks (a plugin that sleeps or waits at import) blocks its caller: that cannot be
stopped from inside the process. The registry imports an engine plugin only when its backend is
used (locoframe/registry.py), so only the commands that need that plugin wait; Ctrl-C ends them.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from typing import TypeVar

T = TypeVar("T")

_WATCHED = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def _signals_noted() -> Iterator[list[int]]:
    """The signals (of :data:`_WATCHED` with a Python handler) that arrive inside the block;
    each is still handled by its own handler."""
    noted: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield noted
        return
    saved = {s: h for s in _WATCHED if callable(h := signal.getsignal(s))}

    def note(signum: int, frame: object) -> None:
        noted.append(signum)
        saved[signum](signum, frame)

    for signum in saved:
        signal.signal(signum, note)
    try:
        yield noted
    finally:
        for signum, handler in saved.items():
            signal.signal(signum, handler)


def run_plugin_code(call: Callable[[], T]) -> tuple[T | None, BaseException | None]:
    """``(call(), None)``, or ``(None, exc)`` with whatever ``call`` raised; re-raised instead
    if a SIGINT (or watched SIGTERM) arrived meanwhile (module doc)."""
    with _signals_noted() as noted:
        try:
            return call(), None
        except BaseException as exc:
            if noted:
                raise
            return None, exc


def describe(exc: BaseException) -> str:
    """``Type: message``, saying what a SystemExit or a KeyboardInterrupt of a plugin means."""
    if isinstance(exc, SystemExit):
        return f"SystemExit({exc.code!r}): the plugin called sys.exit()"
    if isinstance(exc, KeyboardInterrupt):
        return "KeyboardInterrupt raised by the plugin itself (no Ctrl-C arrived)"
    return f"{type(exc).__name__}: {exc}"
