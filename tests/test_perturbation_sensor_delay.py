"""The ``sensor-delay`` perturbation (locoframe/perturbations/sensor_delay.py): a reading taken
every step is exactly the one of d steps before; an open-loop run is unchanged; load feedback
is not."""

from __future__ import annotations

import numpy as np

from locoframe.perturbations.sensor_delay import SensorDelay
from locoframe.run import place_standing, run
from locoframe.sensors import RobotSensors
from locoframe.session import Session, make_controller, resolve_gait


def test_readings_are_d_steps_old() -> None:
    d = 7
    with Session("mujoco", "hoap2") as s:
        b, robot = s.backend, s.robot
        place_standing(b, robot)
        delay = SensorDelay({"steps": d})
        delay.reset(np.random.default_rng(), b, robot)
        late, now = delay.sensors(RobotSensors(b, robot)), RobotSensors(b, robot)
        truth, seen = [], []
        b.set_targets(robot.standing_joints + 0.05)  # something moves
        for _ in range(60):
            truth.append((now.q(), now.foot_loads()))
            seen.append((late.q(), late.foot_loads()))
            b.step()
    for k in range(60):
        j = max(0, k - d)
        assert np.array_equal(seen[k][0], truth[j][0])
        assert np.array_equal(seen[k][1], truth[j][1])
    assert not np.array_equal(truth[0][0], truth[-1][0])


def test_open_loop_unchanged_feedback_changed() -> None:
    with Session("mujoco", "hoap2") as s:
        out = {}
        for name, gait_name, params in (("sine", None, {}),
                                        ("cpg", "starter", {"feedback_gains": (0.01, 0.01)})):
            _, gait = resolve_gait(s.robot, gait_name)
            for steps in (0, 20):
                ctrl = make_controller(name, s.robot, gait, params)
                r = run(s.backend, s.robot, ctrl, duration_s=3.0, seed=2,
                        perturbations=[SensorDelay({"steps": steps})])
                out[name, steps] = (r.forward_m, r.lateral_m, r.fall_time_s)
    assert out["sine", 0] == out["sine", 20]
    assert out["cpg", 0] != out["cpg", 20]
