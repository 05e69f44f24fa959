"""CPU time of a stability sweep's runs, open-loop runner against the step loop, per backend.

    python benchmarks/bench_sweep.py [--backends mujoco,pybullet,dart] [--runs 4]

A batch of pushed walks (the default gait, forces 0, 1, ..., 5 N, ``--runs`` seeds each, start-up
5 s then 10 cycles, every indicator sampled at the six sections, as ``locoframe stability``
runs them) is timed in CPU seconds of this process, each run once through ``pushed_walk`` as the
sweep calls it and once forced through the step loop; both give the same record (checked here).
The thesis-size sweep (51 force levels 0:5:0.1 x 100 runs) is extrapolated from the batch's
mean CPU time per pushed run (50 levels) and per 0 N run (one level: its runs are all the same
walk, computed once and then reused, docs/timing.md §3), on this machine's cores (the execution
layer's parallel efficiency, 0.91 on 2 cores in the README, is not applied: the figure is a
lower bound on wall time). As in a sweep, every run after the first reuses the push-free start
(settle and the 5 s before the pushes) that the first computed.
"""

from __future__ import annotations

import argparse
import os
import time

from locoframe.experiments.stability import pushed_walk
from locoframe.registry import get_registry
from locoframe.session import Session

THESIS_LEVELS, THESIS_RUNS_PER_LEVEL = 51, 100  # forces 0:5:0.1, 100 runs each


def main() -> None:
    """Print CPU s per run both ways, their ratio and the extrapolated sweep."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    reg = get_registry()
    ap.add_argument("--backends", default=",".join(sorted(reg.classes("backends"))))
    ap.add_argument("--runs", type=int, default=4)
    a = ap.parse_args()
    cores = os.cpu_count() or 1
    forces = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    print(f"{'backend':9} {'runs':>4} {'loop s/run':>10} {'sweep s/run':>11} {'speed-up':>8} "
          f"{'falls':>5} {f'thesis sweep min ({cores} cores)':>28}")
    for name in a.backends.split(","):
        session = Session(name, "hoap2")
        from locoframe.spec import run_spec

        spec = {"backend": name, "robot": "hoap2", "controller": "sine", "gait": None,
                "controller_params": {}, "settings": {}, "indicators": None, "start_s": 5.0,
                "cycles": 10, "seed": 0}
        run = run_spec(backend=name, robot="hoap2", gait=None, controller="sine")
        spec["duration_s"] = 5.0 + 10 / run.gait.frequency_hz + 0.5
        cpu = {"loop": 0.0, "sweep": 0.0}
        unpushed = 0.0  # the sweep's CPU s of the 0 N runs
        falls = 0
        for k, f in enumerate(forces):
            for r in range(a.runs):
                job = {"spec": spec, "run": run, "k": k, "r": r, "force": f}
                out = {}
                for mode in ("loop", "sweep"):  # interleaved: the same machine moment
                    t = time.process_time()
                    stepping = "step" if mode == "loop" else None
                    out[mode] = pushed_walk(session, {**job, "stepping": stepping})
                    cpu[mode] += time.process_time() - t
                    if mode == "sweep" and f == 0.0:
                        unpushed += time.process_time() - t
                if out["loop"][0] != out["sweep"][0] or not out["loop"][1].equals(
                        out["sweep"][1]):
                    raise SystemExit(f"{name}: the two paths differ at force {f}, run {r}")
                falls += bool(out["loop"][0]["fell"])
        n = len(forces) * a.runs
        per = {m: c / n for m, c in cpu.items()}
        # 0 N runs are cheap (all one walk: the memo); the thesis sweep has 1 such level of 51
        pushed = (cpu["sweep"] - unpushed) / (n - a.runs)
        thesis = (THESIS_LEVELS - 1) * THESIS_RUNS_PER_LEVEL * pushed + (
            THESIS_RUNS_PER_LEVEL * unpushed / a.runs)
        print(f"{name:9} {n:4d} {per['loop']:10.3f} {per['sweep']:11.3f} "
              f"{per['loop'] / per['sweep']:8.2f} {falls:5d} {thesis / cores / 60:28.1f}")
        session.close()


if __name__ == "__main__":
    main()
