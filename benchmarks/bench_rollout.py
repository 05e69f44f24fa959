"""Open-loop runs through ``Backend.open_loop_rollout`` versus the step loop, on MuJoCo.

    python benchmarks/bench_rollout.py [--duration 10] [--repeats 5] [--chunk 1.0]

The same 10 s walk (sine controller, the robot's default gait, seed 0) through
:func:`run_episode` and :func:`run_open_loop`; steps/s are those the results report (the
stepping loop, settle excluded: for the open loop including the target computation). Bare
``mujoco.mj_step`` on the same model is printed for reference. Runs are interleaved and
repeated and the ratio is taken of medians from this one run, because the machine is shared and
noisy; the two results are checked to be identical.
"""

from __future__ import annotations

import argparse
import statistics
import time

from locoframe.experiments.episode import hold, place_standing, run_episode
from locoframe.experiments.open_loop import run_open_loop
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.session import make_controller, resolve_gait

FIELDS = ("sim_time_s", "fell", "fall_time_s", "forward_m", "lateral_m", "steps", "diverged",
          "perturbation_log")


def mj_step_rate(backend, robot, steps: int) -> float:
    """Steps per second of bare ``mujoco.mj_step`` standing, on the backend's model."""
    import mujoco

    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.2)
    m, d = backend.model, backend.data
    t = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return steps / (time.perf_counter() - t)


def main() -> None:
    """Print the medians and the ratio."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--chunk", type=float, default=1.0)
    a = ap.parse_args()
    reg = get_registry()
    robot = load_robot(reg.robot_path("hoap2"))
    backend = reg.get("backends", "mujoco")()
    backend.load(robot)
    _, gait = resolve_gait(robot, None)
    rates: dict[str, list[float]] = {"loop": [], "open": [], "mj_step": []}
    identical = True
    for _ in range(a.repeats):
        ref = run_episode(backend, robot, make_controller("sine", robot, gait),
                          duration_s=a.duration, seed=0)
        res = run_open_loop(backend, robot, make_controller("sine", robot, gait),
                            duration_s=a.duration, seed=0, chunk_s=a.chunk)
        if res is None:
            raise SystemExit("run_open_loop is not applicable here")
        identical &= all(getattr(ref, f) == getattr(res, f) for f in FIELDS)
        rates["loop"].append(ref.steps_per_second)
        rates["open"].append(res.steps_per_second)
        rates["mj_step"].append(mj_step_rate(backend, robot, ref.steps))
    loop, open_, bare = (statistics.median(rates[k]) for k in ("loop", "open", "mj_step"))
    print(f"MuJoCo {backend.engine_version()}, {a.duration:g} s walk ({ref.steps} steps, "
          f"fell: {ref.fell}), {a.repeats} interleaved repeats, medians")
    print(f"{'run_episode':14} {loop:9.0f} steps/s")
    print(f"{'run_open_loop':14} {open_:9.0f} steps/s   x{open_ / loop:.2f} vs run_episode")
    print(f"{'bare mj_step':14} {bare:9.0f} steps/s   open loop at {open_ / bare:.0%} of it")
    print(f"results identical: {identical}")
    backend.close()


if __name__ == "__main__":
    main()
