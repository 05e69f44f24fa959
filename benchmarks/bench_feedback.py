"""The CPG with load feedback on MuJoCo against bare ``mj_step`` of the same model, in one run.

    python benchmarks/bench_feedback.py [--seconds 6] [--repeats 5] [--gains 0.01,0.01] [--parts]

HOAP-2, the robot's default gait, dt = 1 ms, CPU seconds of this process, interleaved and
repeated (medians of the per-repeat ratios: the machine is shared, only rates measured side
by side mean anything):

* ``feedback``: :func:`locoframe.run.run` with the CPG controller and load feedback (no
  settle), over the steps after the start-up ramp: a run of ``--seconds`` minus a run that
  ends with the ramp, so that only closed-loop steps count (the ramp reads no sensor);
* ``mj_step walking``: bare ``mujoco.mj_step`` replaying the same run's servo targets over the
  same steps (the engine's own cost of this motion: the same contacts come and go);
* ``mj_step standing``: bare ``mj_step`` standing with fixed targets (``bench_step_rate.py``'s
  ``engine``);
* ``sine``: the sine gait in the step loop (its ``blocks`` plan) over the same steps.

``--parts`` also times the per-step calls of the loop one by one (a copy of its per-step
body with a clock between the calls; the clock adds its own cost): the sensor reading, the
controller step with the target filter (``step_filtered``, one compiled call), ``set_targets``,
``step()``, the root pose (views) and fall check.

``--sweep-runs R`` also times a feedback sweep's runs as ``locoframe stability`` runs them
(``pushed_walk``: pushes of 0, 1, ..., 5 N, R seeds each, 5 s then 10 cycles, every indicator
at the six sections) in CPU s a run, and extrapolates the thesis-size sweep (51 x 100 runs) on
2 workers from it (no parallel loss counted: with two processes each runs about 20 % slower,
docs/timing.md §6).
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco
import numpy as np

from locoframe.controller import Observation
from locoframe.observer import Needs, Observer
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.run import FallCheck, hold, place_standing, run
from locoframe.sensors import RobotSensors
from locoframe.servo import TargetFilter
from locoframe.session import make_controller, resolve_gait


class _Targets(Observer):
    """Records the servo targets of a run (``on_targets``)."""

    needs = Needs(targets=True)

    def __init__(self) -> None:
        self.rows: list[np.ndarray] = []

    def on_targets(self, t: float, q: np.ndarray) -> None:
        self.rows.append(q.copy())


def loop_cpu(backend, robot: Robot, controller: str, params: dict, steps: int) -> float:
    """CPU seconds of one run of ``steps`` steps from standing (no settle), in the step loop
    (the sine gait's ``blocks`` plan, not the rollout)."""
    _, gait = resolve_gait(robot, None)
    res = run(backend, robot, make_controller(controller, robot, gait, params),
              duration_s=steps * backend.dt, seed=0, settle_s=0.0,
              stepping="blocks" if controller == "sine" else "step")
    if res.steps < steps:
        raise SystemExit(f"the {controller} run fell after {res.steps} steps: pick other gains")
    return res.cpu_time_s


def replay_cpu(backend, robot: Robot, rows: list[np.ndarray], first: int) -> float:
    """CPU seconds of bare ``mj_step`` over ``rows[first:]``, replaying every row from the
    run's start (the same states as the run)."""
    place_standing(backend, robot)
    m, d, ctrl = backend.model, backend.data, backend.data.ctrl
    for row in rows[:first]:
        ctrl[:] = row
        mujoco.mj_step(m, d)
    t = time.process_time()
    for row in rows[first:]:
        ctrl[:] = row
        mujoco.mj_step(m, d)
    return time.process_time() - t


def standing_cpu(backend, robot: Robot, steps: int) -> float:
    """CPU seconds of ``steps`` bare ``mj_step`` standing with fixed targets."""
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.2)
    m, d = backend.model, backend.data
    t = time.process_time()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return time.process_time() - t


def parts_us(backend, robot: Robot, params: dict, steps: int, first: int) -> dict[str, float]:
    """µs a step of each per-step call of the feedback loop, over steps ``first..steps-1``."""
    _, gait = resolve_gait(robot, None)
    ctrl = make_controller("cpg", robot, gait, params)
    place_standing(backend, robot)
    ctrl.reset(robot, np.random.default_rng(0), dt=backend.dt,
               q0=robot.sign * backend.joint_state()[0])
    obs = Observation(RobotSensors(backend, robot))
    filt = TargetFilter(robot, backend.dt, backend.joint_state()[0])
    fallen, clock = FallCheck(robot), time.perf_counter
    total = dict.fromkeys(("sensors", "controller+filter", "set_targets", "step",
                           "pose+fall"), 0.0)
    for k in range(steps):
        t = k * backend.dt
        a = clock()
        obs.advance(t)
        if k >= first:
            obs.foot_loads  # noqa: B018 - the reading, cached for the controller
        b = clock()
        qt = ctrl.step_filtered(t, obs, filt)
        d = clock()
        backend.set_targets(qt)
        e = clock()
        backend.step()
        f = clock()
        fallen(*backend.base_pose_view())
        g = clock()
        if k >= first:
            for key, dt in zip(total, (b - a, d - b, e - d, f - e, g - f), strict=True):
                total[key] += dt
    return {k: v / (steps - first) * 1e6 for k, v in total.items()}


def sweep_cpu(robot_name: str, gains: tuple[float, float], runs: int) -> tuple[float, int]:
    """Mean CPU s of a feedback sweep's run (``pushed_walk``, forces 0..5 N x ``runs``), and
    how many of the runs fell."""
    from locoframe.experiments.stability import pushed_walk
    from locoframe.session import Session
    from locoframe.spec import run_spec

    params = {"feedback_gains": gains}
    run = run_spec(backend="mujoco", robot=robot_name, gait=None, controller="cpg",
                   controller_params=params)
    spec = {"backend": "mujoco", "robot": robot_name, "controller": "cpg", "gait": None,
            "controller_params": params, "settings": {}, "indicators": None, "start_s": 5.0,
            "cycles": 10, "seed": 0, "duration_s": 5.0 + 10 / run.gait.frequency_hz + 0.5}
    forces = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    with Session("mujoco", robot_name) as session:
        pushed_walk(session, {"spec": spec, "run": run, "k": 0, "r": 0, "force": 0.0})  # warm
        t, falls = time.process_time(), 0
        for k, f in enumerate(forces):
            for r in range(runs):
                record, _ = pushed_walk(session, {"spec": spec, "run": run, "k": k, "r": r,
                                                  "force": f})
                falls += bool(record["fell"])
        return (time.process_time() - t) / (len(forces) * runs), falls


def main() -> None:
    """Print the rates and ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=6.0, help="run length, s")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--gains", default="0.01,0.01", help="γ_l,γ_f of the load feedback")
    ap.add_argument("--parts", action="store_true", help="time the per-step calls too")
    ap.add_argument("--sweep-runs", type=int, default=0, help="time a feedback sweep's runs")
    a = ap.parse_args()
    reg = get_registry()
    robot = load_robot(reg.robot_path("hoap2"))
    backend = reg.get("backends", "mujoco")()
    backend.load(robot)
    _, gait = resolve_gait(robot, None)
    params = {"feedback_gains": tuple(float(g) for g in a.gains.split(","))}
    steps = round(a.seconds / backend.dt)
    first = round(gait.startup_s / backend.dt) + 1  # the first step with the CPG running
    if first >= steps:
        raise SystemExit(f"--seconds must exceed the ramp ({gait.startup_s:.2f} s)")
    rec = _Targets()
    run(backend, robot, make_controller("cpg", robot, gait, params),
        duration_s=steps * backend.dt, seed=0, settle_s=0.0, observers=[rec])
    n = steps - first
    loop_cpu(backend, robot, "cpg", params, steps)  # first calls (caches, compiled kernels)
    rates: dict[str, list[float]] = {k: [] for k in ("fb", "walk", "stand", "sine")}
    for _ in range(a.repeats):
        fb = loop_cpu(backend, robot, "cpg", params, steps) - loop_cpu(
            backend, robot, "cpg", params, first)
        rates["fb"].append(n / fb)
        rates["walk"].append(n / replay_cpu(backend, robot, rec.rows, first))
        rates["stand"].append(n / standing_cpu(backend, robot, n))
        sine = loop_cpu(backend, robot, "sine", {}, steps) - loop_cpu(
            backend, robot, "sine", {}, first)
        rates["sine"].append(n / sine)
    med = {k: statistics.median(v) for k, v in rates.items()}
    ratio = {k: statistics.median(x / y for x, y in zip(rates["fb"], rates[k], strict=True))
             for k in ("walk", "stand", "sine")}
    print(f"MuJoCo {mujoco.__version__}, HOAP-2 {gait.frequency_hz:g} Hz gait, feedback "
          f"gains {a.gains}, {n} closed-loop steps x {a.repeats}, CPU steps/s (median):")
    print(f"  feedback loop     {med['fb']:8.0f}   ({1e6 / med['fb']:.1f} µs a step)")
    print(f"  mj_step walking   {med['walk']:8.0f}   ({1e6 / med['walk']:.1f} µs)  "
          f"feedback / mj_step walking  {ratio['walk']:.2f}")
    print(f"  mj_step standing  {med['stand']:8.0f}   ({1e6 / med['stand']:.1f} µs)  "
          f"feedback / mj_step standing {ratio['stand']:.2f}")
    print(f"  sine loop         {med['sine']:8.0f}   ({1e6 / med['sine']:.1f} µs)  "
          f"feedback / sine loop        {ratio['sine']:.2f}")
    if a.parts:
        us = parts_us(backend, robot, params, steps, first)
        print("  per-step calls, µs: " + ", ".join(f"{k} {v:.1f}" for k, v in us.items()))
    backend.close()
    if a.sweep_runs:
        per, falls = sweep_cpu("hoap2", params["feedback_gains"], a.sweep_runs)
        print(f"  feedback sweep run (pushed_walk, 6 x {a.sweep_runs} runs, {falls} fell): "
              f"{per:.2f} CPU s; "
              f"thesis-size sweep (51 x 100) on 2 workers: {51 * 100 * per / 2 / 60:.0f} min")


if __name__ == "__main__":
    main()
