"""CPU microseconds a physics step of three step loops, to compare two versions of the code.

    python benchmarks/bench_loop_cost.py [--backend mujoco] [--steps 3000] [--repeats 3]
    PYTHONPATH=/tmp/old:/tmp/old/plugins/mujoco_backend python benchmarks/bench_loop_cost.py

Per kind, the step loop (:func:`locoframe.run.run` on the ``blocks`` plan for the sine, else
``step``) from the standing posture (no settle) with the robot's default
gait, ``--steps`` steps, in CPU seconds of this process: ``sine`` (the sine controller),
``feedback`` (the CPG with load feedback, gains 0.01), ``sampled`` (the sine loop sampling every
indicator at the six sections). The kinds are interleaved, a warm-up round is dropped, and the
medians are printed. ``bench_step_rate.py`` gives ratios within one version; this gives
absolute costs, so compare versions only in alternating runs at the same moment (e.g. a
``git worktree`` of the old commit on ``PYTHONPATH``, run old, new, old, new).
"""

from __future__ import annotations

import argparse
import statistics

from locoframe.analysis.sampler import PoincareSampler
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import make_controller, make_indicators, resolve_gait


def main() -> None:
    """Print the median CPU µs a step of each kind."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backend", default="mujoco")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    reg = get_registry()
    robot = load_robot(reg.robot_path("hoap2"))
    backend = reg.get("backends", a.backend)()
    backend.load(robot)
    _, gait = resolve_gait(robot, None)
    kinds = {
        "sine": lambda: (make_controller("sine", robot, gait), []),
        "feedback": lambda: (make_controller("cpg", robot, gait,
                                             {"feedback_gains": (0.01, 0.01)}), []),
        "sampled": lambda: (make_controller("sine", robot, gait),
                            [PoincareSampler(robot, backend, make_indicators(None), start_s=0.0)]),
    }
    us: dict[str, list[float]] = {k: [] for k in kinds}
    for _ in range(1 + a.repeats):  # the first round warms caches and first calls: dropped
        for name, make in kinds.items():
            ctrl, observers = make()
            res = run(backend, robot, ctrl, duration_s=a.steps * backend.dt, seed=0,
                      settle_s=0.0, observers=observers,
                      stepping="blocks" if ctrl.block_targets else "step")
            us[name].append(res.cpu_time_s / res.steps * 1e6)
    print(f"{a.backend}: CPU µs a step, median of {a.repeats}: " + ", ".join(
        f"{k} {statistics.median(v[1:]):.1f}" for k, v in us.items()))
    backend.close()


if __name__ == "__main__":
    main()
