"""Per-run seeds: ``SeedSequence([seed, *run_id])`` (docs/execution.md §3).

Independent streams for every (seed, run id), whatever the executor, worker count or order in
which runs finish; unlike an affine formula (``seed * a + k * b + r``) no two ids collide.
"""

from __future__ import annotations

import numpy as np


def run_seed(seed: int, *run_id: int) -> int:
    """A 64-bit seed for the run ``run_id`` (a tuple of non-negative ints) of a batch."""
    ss = np.random.SeedSequence([seed, *run_id])
    return int(ss.generate_state(1, dtype=np.uint64)[0])
