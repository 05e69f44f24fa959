"""Step rate of locoframe's loops against the engine's own stepping, per installed backend.

    python benchmarks/bench_step_rate.py [--backends mujoco,pybullet,dart] [--steps 5000]

Per backend, in one run, interleaved and repeated (medians; the machine is shared and noisy, so
only ratios measured side by side mean anything), in CPU seconds of this process:

* ``engine``: bare ``mujoco.mj_step`` on the backend's model standing with native servos
  (MuJoCo), or the backend's plain ``step()`` with fixed targets (PyBullet, DART: the servo law
  runs in Python there, docs/engines.md §1);
* ``sine``: :func:`locoframe.run.run` on the step loop (the ``blocks`` plan) with the sine
  controller and the robot's default gait;
* ``walk cmd``: the same walk as ``locoframe walk`` runs it without ``--out`` (the plan
  :func:`~locoframe.run.plan_run` chooses: on MuJoCo ``mujoco.rollout``, elsewhere the step
  loop);
* ``feedback``: the CPG controller with load feedback (reads the foot sensors every step);
* ``+indicators``: the sine loop sampling every registered indicator at the six sections;
* ``walk engine`` (MuJoCo): bare ``mj_step`` replaying the sine walk's own servo targets, the
  engine's cost of *walking* (contacts come and go: about twice standing's on this model), so
  ``sine/walk`` is the share of the loop that is the engine.

Ratios are the median over the repeats of the ratio within each repeat (the two rates measured
side by side), which is steadier on a shared machine than the ratio of medians.

Targets: sine/engine >= 0.8 (MuJoCo) or 0.9 (PyBullet, DART); feedback/sine >= 0.7;
sampling <= 10 % of the loop. A sweep's runs do not go through this loop on MuJoCo (the
open-loop runner): ``bench_sweep.py`` and ``bench_thesis_batch.py`` time those.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

from locoframe.analysis.sampler import PoincareSampler
from locoframe.observer import Needs, Observer
from locoframe.registry import get_registry
from locoframe.run import hold, place_standing
from locoframe.run import run as run_episode
from locoframe.session import make_controller, make_indicators, resolve_gait


def _cpu_rate(steps: int, fn) -> float:
    t = time.process_time()
    fn()
    return steps / (time.process_time() - t)


def engine_rate(backend, robot, steps: int) -> float:
    """Steps per CPU second of the engine's stepping, standing with fixed targets."""
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.2)
    if backend.name == "mujoco":
        import mujoco

        m, d = backend.model, backend.data

        def run() -> None:
            for _ in range(steps):
                mujoco.mj_step(m, d)
    else:
        def run() -> None:
            for _ in range(steps):
                backend.step()
    return _cpu_rate(steps, run)


def walk_engine_rate(backend, robot, steps: int) -> float:
    """MuJoCo: steps per CPU second of bare ``mj_step`` replaying the sine walk's targets."""
    import mujoco
    import numpy as np

    class Targets(Observer):
        needs = Needs(targets=True)

        def __init__(self) -> None:
            self.rows: list[np.ndarray] = []

        def on_targets(self, t: float, q: np.ndarray) -> None:
            self.rows.append(q.copy())

    rec = Targets()
    _, gait = resolve_gait(robot, None)
    run_episode(backend, robot, make_controller("sine", robot, gait), duration_s=steps
                * backend.dt, seed=0, settle_s=0.0, observers=[rec])
    place_standing(backend, robot)  # the episode's start again (settle 0)
    m, d, ctrl = backend.model, backend.data, backend.data.ctrl
    rows = rec.rows

    def run() -> None:
        for row in rows:
            ctrl[:] = row
            mujoco.mj_step(m, d)
    return _cpu_rate(len(rows), run)


def loop_rate(backend, robot, steps: int, *, controller: str = "sine",
              params: dict | None = None, sample: bool = False) -> float:
    """Steps per CPU second of the step loop (settling excluded) with one controller: the
    ``blocks`` plan where the controller declares block targets, else ``step``."""
    _, gait = resolve_gait(robot, None)
    ctrl = make_controller(controller, robot, gait, params)
    observers = ([PoincareSampler(robot, backend, make_indicators(None), start_s=0.0)]
                 if sample else [])
    res = run_episode(backend, robot, ctrl, duration_s=steps * backend.dt, seed=0,
                      settle_s=0.0, observers=observers,
                      stepping="blocks" if ctrl.block_targets else "step")
    cpu = res.cpu_time_s
    if res.steps < steps:
        print(f"  ({backend.name} {controller}: fell after {res.steps} steps)")
    return res.steps / cpu


def walk_cmd_rate(backend, robot, steps: int) -> float:
    """Steps per CPU second of the walk as ``locoframe walk`` runs it (settling excluded)."""
    _, gait = resolve_gait(robot, None)
    backend.forget_rollouts()  # computed, as by one walk command
    res = run_episode(backend, robot, make_controller("sine", robot, gait),
                      duration_s=steps * backend.dt, seed=0)
    return res.steps / res.cpu_time_s


def main() -> None:
    """Print the rates and their ratios per backend."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    reg = get_registry()
    ap.add_argument("--backends", default=",".join(sorted(reg.classes("backends"))))
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--verbose", action="store_true", help="print every repeat")
    a = ap.parse_args()
    from locoframe.robot import load_robot

    robot = load_robot(reg.robot_path("hoap2"))
    print(f"{'backend':9} {'engine/s':>9} {'sine/s':>8} {'sine/eng':>8} {'walk/s':>7} "
          f"{'sine/walk':>9} {'cmd/s':>7} {'cmd/eng':>7} {'fb/s':>7} {'fb/sine':>7} "
          f"{'ind/s':>7} {'ind/sine':>8}")
    for name in a.backends.split(","):
        backend = reg.get("backends", name)()
        backend.load(robot)
        rates: dict[str, list[float]] = {"engine": [], "walk": [], "sine": [], "fb": [],
                                         "ind": [], "cmd": []}
        for _ in range(a.repeats):
            rates["engine"].append(engine_rate(backend, robot, a.steps))
            rates["walk"].append(walk_engine_rate(backend, robot, a.steps)
                                 if name == "mujoco" else math.nan)
            rates["sine"].append(loop_rate(backend, robot, a.steps))
            rates["cmd"].append(walk_cmd_rate(backend, robot, a.steps))
            rates["fb"].append(loop_rate(backend, robot, a.steps, controller="cpg",
                                         params={"feedback_gains": (0.01, 0.01)}))
            rates["ind"].append(loop_rate(backend, robot, a.steps, sample=True))
        med = {k: statistics.median(v) for k, v in rates.items()}
        if a.verbose:
            print({k: [x if math.isnan(x) else round(x) for x in v] for k, v in rates.items()})
        ratio = {f"{k}/{ref}": statistics.median(
            x / y for x, y in zip(rates[k], rates[ref], strict=True))
            for k, ref in (("sine", "engine"), ("sine", "walk"), ("cmd", "engine"),
                           ("fb", "sine"), ("ind", "sine"))}
        print(f"{name:9} {med['engine']:9.0f} {med['sine']:8.0f} {ratio['sine/engine']:8.2f} "
              f"{med['walk']:7.0f} {ratio['sine/walk']:9.2f} {med['cmd']:7.0f} "
              f"{ratio['cmd/engine']:7.2f} {med['fb']:7.0f} "
              f"{ratio['fb/sine']:7.2f} {med['ind']:7.0f} {ratio['ind/sine']:8.2f}")
        backend.close()


if __name__ == "__main__":
    main()
