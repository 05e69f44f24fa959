"""Open-loop runs through ``Backend.open_loop_rollout`` versus the step loop, on MuJoCo.

    python benchmarks/bench_rollout.py [--duration 10] [--repeats 5] [--chunk 1.0]

The same 10 s walk (sine controller, the robot's default gait, seed 0) on the step loop's
``blocks`` plan and the ``rollout-blocks`` plan (:func:`locoframe.run.run`); steps/s are those
the results report (the stepping loop, settle excluded: for the rollout including the target
computation), by wall clock and by CPU time of this process (less sensitive to other load on a
shared machine).
Bare ``mujoco.mj_step`` on the same model is printed for reference. Runs are interleaved and
repeated and the ratio is taken of medians from this one run, because the machine is shared and
noisy; the two results are checked to be identical.
"""

from __future__ import annotations

import argparse
import statistics
import time

from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import hold, place_standing, run
from locoframe.session import make_controller, resolve_gait

FIELDS = ("sim_time_s", "fell", "fall_time_s", "forward_m", "lateral_m", "steps", "diverged",
          "perturbation_log")


def mj_step_rate(backend, robot, steps: int) -> tuple[float, float]:
    """Steps per wall and per CPU second of bare ``mujoco.mj_step`` standing."""
    import mujoco

    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.2)
    m, d = backend.model, backend.data
    t, c = time.perf_counter(), time.process_time()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return steps / (time.perf_counter() - t), steps / (time.process_time() - c)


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
    rates: dict[str, list[tuple[float, float]]] = {"loop": [], "open": [], "mj_step": []}
    identical = True
    for _ in range(a.repeats):
        ref = run(backend, robot, make_controller("sine", robot, gait),
                  duration_s=a.duration, seed=0, stepping="blocks")
        backend.forget_rollouts()  # timed as computed, not reused (rollout_memo)
        res = run(backend, robot, make_controller("sine", robot, gait),
                  duration_s=a.duration, seed=0, chunk_s=a.chunk, stepping="rollout-blocks")
        identical &= all(getattr(ref, f) == getattr(res, f) for f in FIELDS)
        for key, r in (("loop", ref), ("open", res)):
            rates[key].append((r.steps / r.wall_time_s, r.steps / r.cpu_time_s))
        rates["mj_step"].append(mj_step_rate(backend, robot, ref.steps))
    print(f"MuJoCo {backend.engine_version()}, {a.duration:g} s walk ({ref.steps} steps, "
          f"fell: {ref.fell}), {a.repeats} interleaved repeats, medians, steps/s")
    print(f"{'':14} {'wall':>9} {'CPU':>9}")
    med = {k: [statistics.median(r[i] for r in v) for i in (0, 1)] for k, v in rates.items()}
    for name, key in (("step loop", "loop"), ("rollout", "open"),
                      ("bare mj_step", "mj_step")):
        print(f"{name:14} {med[key][0]:9.0f} {med[key][1]:9.0f}")
    for i, clock in enumerate(("wall", "CPU")):
        print(f"{clock}: rollout x{med['open'][i] / med['loop'][i]:.2f} vs the step loop, "
              f"at {med['open'][i] / med['mj_step'][i]:.0%} of bare mj_step")
    print(f"results identical: {identical}")
    backend.close()


if __name__ == "__main__":
    main()
