"""Keep engines' C-level chatter off stdout (PyBullet, and dartpy's bundled Bullet, print
"pybullet build time: ..." through C stdio), for backend plugins to wrap such calls in."""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator

_LIBC = ctypes.CDLL(None)


def flush_c_stdio() -> None:
    """Flush every C stdio stream (engines' printf buffers) to wherever fd 1 points now."""
    _LIBC.fflush(None)


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Point file descriptor 1 at /dev/null, flushing C stdio before restoring it."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        _LIBC.fflush(None)
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


_REGISTERED = [False]


def silence_stdout_at_exit() -> None:
    """At interpreter exit, after flushing Python's stdout, point fd 1 at /dev/null, so that
    engines' C++ static destructors (which print banners) cannot write to it."""
    if _REGISTERED[0]:
        return
    _REGISTERED[0] = True

    def _silence() -> None:
        with contextlib.suppress(Exception):
            sys.stdout.flush()
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            _LIBC.fflush(None)  # C stdio buffers now drain into /dev/null

    atexit.register(_silence)
