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
    """Point file descriptors 1 and 2 at /dev/null meanwhile, flushing C stdio before restoring
    them (Bullet prints its banner to either, depending on the build)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        _LIBC.fflush(None)
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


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
