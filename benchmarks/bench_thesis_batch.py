"""Wall time of a thesis-shaped batch of the real sweep, extrapolated to the thesis-size sweep.

    python benchmarks/bench_thesis_batch.py [--backend mujoco] [--runs 4] [--workers 2]

Runs ``locoframe stability``'s own function (:func:`run_stability`, the processes executor,
the run store, the summary; no HTML report) on every force level of the thesis sweep (0:5:0.1 N,
51 levels) with ``--runs`` runs each, in a temporary folder, and times it on the wall clock.
The thesis sweep has 100 runs a level, so its time is extrapolated as the batch's wall time
x 100 / runs (the summary, a few seconds, is counted in the batch and so scaled with it: the
figure is an upper bound). Unlike ``bench_sweep.py`` (CPU seconds of one process), this
includes the workers' start-up, their contention for the machine's cores, the store's writes
and the parent process.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from locoframe.experiments.stability import run_stability

THESIS_RUNS_PER_LEVEL = 100
FORCES = [round(0.1 * i, 1) for i in range(51)]  # 0:5:0.1 N


def main() -> None:
    """Print the batch's wall time and the extrapolated thesis-size sweep."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backend", default="mujoco")
    ap.add_argument("--runs", type=int, default=4, help="runs per force level")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        wall = time.perf_counter()
        summary = run_stability(Path(tmp) / "batch", forces=FORCES, runs=a.runs,
                                backend=a.backend, workers=a.workers)
        wall = time.perf_counter() - wall
    n = len(FORCES) * a.runs
    failed = summary["failed"]
    print(f"{'backend':9} {'runs':>5} {'workers':>7} {'batch wall s':>12} {'s/run':>6} "
          f"{'failed':>6} {'thesis sweep min':>16}")
    print(f"{a.backend:9} {n:5d} {a.workers:7d} {wall:12.1f} {wall / n:6.3f} {failed:6d} "
          f"{wall * THESIS_RUNS_PER_LEVEL / a.runs / 60:16.1f}")


if __name__ == "__main__":
    main()
