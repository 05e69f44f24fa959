"""Execution layer: runs per second of a fixed small stability batch per executor.

    python benchmarks/bench_execution.py [--runs 8] [--repeats 3]

The batch: MuJoCo, the default gait, forces 0 and 2 N, ``--runs`` runs per force, pushes from
1 s, 2 sampled cycles; each repetition writes a fresh store. Measured in one run, interleaved,
medians of wall time (the machine is shared and noisy: only the ratios mean something):

* parallel efficiency = rate(processes, 2 workers) / (2 * rate(processes, 1 worker));
* Ray overhead = rate(processes, 2) / rate(ray local, 2) - 1 (Ray's start-up excluded: the
  cluster is started once before the timing);
* the cores a thesis-size sweep (51 forces x 100 runs of 5 s + 10 cycles at 0.75 Hz) needs to
  finish in an hour, from the 1-worker rate scaled to that run length.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from locoframe.execution import make_executor
from locoframe.experiments.stability import run_stability

BATCH = {"forces": [0.0, 2.0], "start_s": 1.0, "cycles": 2, "indicators": None}
THESIS_RUN_S = 5.0 + 10 / 0.75


def batch_rate(executor, runs: int, tmp: Path, *, gait_hz: float = 1.0) -> tuple[float, float]:
    """(runs/s, simulated s per run) of one batch in a fresh folder."""
    out = Path(tempfile.mkdtemp(dir=tmp))
    t = time.perf_counter()
    s = run_stability(out, runs=runs, executor=executor, **BATCH)
    wall = time.perf_counter() - t
    run_s = 1.0 + 2 / gait_hz + 0.5
    shutil.rmtree(out)
    return s["runs"] / wall, run_s


def main() -> None:
    """Print rates, parallel efficiency, Ray overhead, cores for an hour."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    executors = {"processes-1": make_executor("processes", workers=1),
                 "processes-2": make_executor("processes", workers=2)}
    try:
        executors["ray-2"] = make_executor("ray", workers=2)
    except Exception as exc:  # Ray not installed: report without it
        print(f"(ray: {exc})")
    rates: dict[str, list[float]] = {k: [] for k in executors}
    run_s = 0.0
    for ex in executors.values():  # warm the workers (engines loaded once per worker)
        batch_rate(ex, 2, tmp)
    for _ in range(a.repeats):
        for name, ex in executors.items():
            rate, run_s = batch_rate(ex, a.runs, tmp)
            rates[name].append(rate)
    med = {k: statistics.median(v) for k, v in rates.items()}
    for k, v in med.items():
        print(f"{k:12} {v:7.2f} runs/s")
    eff = med["processes-2"] / (2 * med["processes-1"])
    print(f"parallel efficiency at 2 workers: {eff:.2f}")
    if "ray-2" in med:
        overhead = med["processes-2"] / med["ray-2"] - 1
        print(f"ray (local) overhead against processes: {overhead:+.1%}")
    thesis_core_s = 5100 * THESIS_RUN_S / run_s / med["processes-1"]
    print(f"thesis-size sweep: {thesis_core_s / 3600:.1f} core-hours at most (every run to the "
          f"end), so about {thesis_core_s / 3600 / max(eff, 1e-9):.0f} cores for one hour")
    for ex in executors.values():
        ex.close()
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
