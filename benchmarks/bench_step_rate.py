"""Step rate: the engine's own stepping versus locoframe's walk loop, per installed backend.

    python benchmarks/bench_step_rate.py [--backends mujoco,pybullet,dart] [--steps 5000]

"raw" is the backend's plain ``step()`` with fixed servo targets (for MuJoCo additionally the
bare ``mujoco.mj_step`` on the same model); "walk" is :func:`run_episode` with the sine
controller and the robot's ``gentle`` gait (target filter, fall check, lazy observation);
"+indicators" is the same loop sampling every registered indicator at the six sections. Runs are
interleaved and repeated, and the ratio is taken of medians measured in this one run, because
the machine is shared and noisy.
"""

from __future__ import annotations

import argparse
import statistics
import time

from locoframe.analysis.sampler import PoincareSampler
from locoframe.experiments.episode import hold, place_standing, run_episode
from locoframe.registry import get_registry
from locoframe.session import make_controller, make_indicators, resolve_gait


def raw_rate(backend, robot, steps: int) -> float:
    """Steps per second of ``backend.step()`` standing with fixed targets."""
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.2)
    t = time.perf_counter()
    for _ in range(steps):
        backend.step()
    return steps / (time.perf_counter() - t)


def mj_step_rate(backend, robot, steps: int) -> float:
    """Steps per second of bare ``mujoco.mj_step`` on the backend's compiled model."""
    import mujoco

    place_standing(backend, robot)
    m, d = backend.model, backend.data
    t = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return steps / (time.perf_counter() - t)


def walk_rate(backend, robot, steps: int, *, sample: bool = False) -> float:
    """Steps per second of the walk loop (sine controller, gentle gait: walks on every engine);
    with ``sample``, every registered indicator sampled at the Poincaré sections from t = 0."""
    _, gait = resolve_gait(robot, "gentle")
    ctrl = make_controller("sine", robot, gait)
    observers = ([PoincareSampler(robot, backend, make_indicators(None), start_s=0.0)]
                 if sample else [])
    res = run_episode(backend, robot, ctrl, duration_s=steps * backend.dt, seed=0,
                      settle_s=0.2, observers=observers)
    return res.steps_per_second


def main() -> None:
    """Print raw, walk and their ratio per backend."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    reg = get_registry()
    ap.add_argument("--backends", default=",".join(sorted(reg.classes("backends"))))
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args()
    from locoframe.robot import load_robot

    robot = load_robot(reg.robot_path("hoap2"))
    print(f"{'backend':10} {'engine':>10} {'raw steps/s':>12} {'walk steps/s':>13} "
          f"{'walk/raw':>9} {'+indicators':>12} {'ind/walk':>9}")
    for name in a.backends.split(","):
        backend = reg.get("backends", name)()
        backend.load(robot)
        rates: dict[str, list[float]] = {"raw": [], "walk": [], "mj_step": [], "ind": []}
        for _ in range(a.repeats):
            rates["raw"].append(raw_rate(backend, robot, a.steps))
            rates["walk"].append(walk_rate(backend, robot, a.steps))
            rates["ind"].append(walk_rate(backend, robot, a.steps, sample=True))
            if name == "mujoco":
                rates["mj_step"].append(mj_step_rate(backend, robot, a.steps))
        raw, walk = statistics.median(rates["raw"]), statistics.median(rates["walk"])
        ind = statistics.median(rates["ind"])
        print(f"{name:10} {backend.engine_version():>10} {raw:12.0f} {walk:13.0f} "
              f"{walk / raw:9.2f} {ind:12.0f} {ind / walk:9.2f}")
        if rates["mj_step"]:
            bare = statistics.median(rates["mj_step"])
            print(f"{'  mj_step':10} {'':>10} {bare:12.0f} {'':>13} {walk / bare:9.2f}")
        backend.close()


if __name__ == "__main__":
    main()
