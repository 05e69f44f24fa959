"""Numbers measured from runs, per installed engine, that the tests do not pin.

    python benchmarks/pinned_runs.py [--backends mujoco,pybullet,dart] [--duration 20]

The tests assert what follows from the method (no fall, direction, sign of a correction, "at
least as good as open loop"); the sizes below are results of one engine, gait and seed, so they
are printed here instead of being asserted:

* walk distances, 20 s, seed 0: the sine controller and the CPG variants (phase-space Euler, the
  default; Cartesian Euler, the thesis' choice; Cartesian RK4), starter and gentle gaits, with
  the CPG's distance relative to the sine's (the encoding goal is 1 %);
* the starter gait with foot-load feedback (γl = γf = 0.01) on every engine;
* the phase kick of the CPG alone (0.5 rad on l_ankle_roll at 3 s): recovery times to 0.05 and
  0.01 rad;
* the leaning posture (a static front-left load) without, with and with reversed load feedback:
  mean |ε_l|, |ε_f| (eq. 5.8) over the windows the tests use, and the learnt offsets.
"""

from __future__ import annotations

import argparse

import numpy as np

from locoframe.analysis.load_sensors import load_errors
from locoframe.backend import GRAVITY
from locoframe.controllers.cpg import CpgController
from locoframe.controllers.sine_gait import SineGait, load_gait
from locoframe.experiments.cpg_plots import simulate_cpg
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.sensors import RobotSensors
from locoframe.session import make_controller

VARIANTS = (("sine", "sine", {}), ("cpg phase euler", "cpg", {}),
            ("cpg cartesian euler", "cpg", {"form": "cartesian"}),
            ("cpg cartesian rk4", "cpg", {"form": "cartesian", "integrator": "rk4"}))
#: The static leaning posture of tests/controllers/test_cpg_controller.py.
LEANING = SineGait(frequency_hz=1.0, startup_s=1.0, torso_pitch_rad=0.6,
                   hip_roll={"amplitude": 0.0}, hip_pitch={"amplitude": 0.0, "phase": 0.0},
                   knee={"amplitude": 0.0, "phase": 0.0, "offset": 0.3},
                   ankle_pitch={"amplitude": 0.0, "phase": 0.0, "offset": -0.2})
LEAN_TRIM = {"l_hip_roll": -0.04, "r_hip_roll": -0.04}


class LoadErrors:
    """(ε_l, ε_f) of eq. 5.8 from the robot's foot sensors every 10 steps."""

    def __init__(self, robot):
        self.robot, self.t, self.eps, self._k, self._sensors = robot, [], [], 0, None

    def before_step(self, t, backend, controller) -> None:
        """Nothing before the step."""

    def on_step(self, t, backend, controller) -> None:
        """Record ε every 10 steps."""
        self._k += 1
        if self._k % 10:
            return
        if self._sensors is None:
            self._sensors = RobotSensors(backend, self.robot)
        loads = self._sensors.foot_loads()
        self.t.append(t)
        self.eps.append(load_errors(loads[0], loads[1], self.robot.mass * GRAVITY))

    def mean_abs(self, start: float, stop: float) -> np.ndarray:
        """Mean |ε_l|, |ε_f| over [start, stop) s."""
        t, eps = np.array(self.t), np.abs(np.array(self.eps))
        return eps[(t >= start) & (t < stop)].mean(axis=0)


def walk_line(label: str, res, ref: float | None) -> str:
    rel = "" if ref is None or not ref else f"  rel. to sine {res.forward_m / ref - 1:+.2e}"
    fell = f"fell at {res.fall_time_s:.2f} s" if res.fell else "no fall"
    return f"    {label:20s} forward {res.forward_m:8.4f} m  {fell}{rel}"


def main() -> None:
    """Every block for every selected engine."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backends", default=",".join(sorted(get_registry().classes("backends"))))
    ap.add_argument("--duration", type=float, default=20.0)
    a = ap.parse_args()
    reg = get_registry()
    robot = load_robot(reg.robot_path("hoap2"))
    gaits = {name: load_gait(robot.gaits_dir / f"{name}.toml") for name in ("starter", "gentle")}

    trace = simulate_cpg(robot, gaits["starter"], duration_s=15.0,
                         kick=("l_ankle_roll", 3.0, 0.5))
    print("phase kick 0.5 rad on l_ankle_roll at 3 s (CPG alone, starter gait): recovered to "
          f"0.05 rad in {trace.recovery_time(0.05):.2f} s, to 0.01 rad in "
          f"{trace.recovery_time(0.01):.2f} s; max lock error before "
          f"{np.abs(trace.lock_error[:2900]).max():.2g} rad")

    for name in a.backends.split(","):
        backend = reg.get("backends", name)()
        backend.load(robot)
        print(f"{name} ({backend.engine_version()}):")
        for gait_name, gait in gaits.items():
            print(f"  {gait_name} gait, {a.duration:g} s, seed 0:")
            ref = None
            for label, ctrl, extra in VARIANTS:
                res = run(backend, robot, make_controller(ctrl, robot, gait, extra),
                          duration_s=a.duration, seed=0)
                print(walk_line(label, res, ref))
                ref = res.forward_m if ref is None else ref
        res = run(backend, robot,
                  make_controller("cpg", robot, gaits["starter"],
                                  {"feedback_gains": (0.01, 0.01)}),
                  duration_s=a.duration, seed=0)
        print(walk_line("starter + load feedback γ = 0.01", res, None))
        print("  leaning posture, mean |ε_l|, |ε_f|:")
        for label, gains in (("off", (0.0, 0.0)), ("on", (0.1, 0.1)),
                             ("reversed", (-0.1, -0.1))):
            ctrl = CpgController({"gait": LEANING, "offset_trim": LEAN_TRIM,
                                  "feedback_gains": gains, "feedback_td": 0.0,
                                  "feedback_filter_s": 0.5})
            rec = LoadErrors(robot)
            res = run(backend, robot, ctrl, duration_s=6.0, seed=0, observers=[rec])
            state = ctrl.state()
            print(f"    {label:8s} 1.5–2 s {np.round(rec.mean_abs(1.5, 2.0), 3)}  2–2.5 s "
                  f"{np.round(rec.mean_abs(2.0, 2.5), 3)}  5.5–6 s "
                  f"{np.round(rec.mean_abs(5.5, 6.0), 3)}  C_l {state['feedback.C_l']:+.3f} "
                  f"C_f {state['feedback.C_f']:+.3f}  {'fell' if res.fell else 'no fall'}")
        backend.close()


if __name__ == "__main__":
    main()
