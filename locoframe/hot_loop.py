"""Python's cyclic garbage collector paused while a run steps the engine (docs/timing.md §3).

A run allocates a few short-lived containers a step (freed by reference counting), which
still trips the collector's generation counters: on the development machine an 8 s walk
triggered about 90 young and one full collection, the full one scanning the process's
~130,000 tracked objects (numpy, pandas, numba, the engine bindings) in about 100 ms, 7 % of
the run, landing on whichever run happened to cross the threshold. Paused, the collector
catches up after the run; a run creates few reference cycles (an exception's traceback),
so nothing accumulates meanwhile. ``timeit`` pauses it for the same reason.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator


@contextlib.contextmanager
def gc_paused() -> Iterator[None]:
    """Disable the cyclic collector meanwhile (re-enabled after, if it was on); nests. Also a
    decorator: ``@gc_paused()``."""
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()
