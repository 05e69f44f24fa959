"""The ``sensor-noise`` perturbation (locoframe/perturbations/sensor_noise.py): the noise has
the stated sd, an open-loop run is the same bits with or without it, a run with load feedback
is not."""

from __future__ import annotations

import numpy as np
import pandas as pd

from locoframe.experiments.stability import pushed_walk
from locoframe.perturbations.sensor_noise import SensorNoise
from locoframe.run import hold, place_standing, run
from locoframe.sensors import RobotSensors
from locoframe.session import Session, make_controller, resolve_gait
from locoframe.world import GRAVITY

SPEC = {"gait": None, "controller": "sine", "controller_params": {}, "seed": 7,
        "indicators": None, "start_s": 1.0, "cycles": 2, "duration_s": 3.0}


def test_noise_sd_is_the_level_times_the_nominal_range() -> None:
    with Session("mujoco", "hoap2") as s:
        b, robot = s.backend, s.robot
        place_standing(b, robot)
        hold(b, robot.standing_joints, 0.2)
        noise = SensorNoise({"sd": 0.1})
        noise.reset(np.random.default_rng(1), b, robot)
        noisy, clean = noise.sensors(RobotSensors(b, robot)), RobotSensors(b, robot)
        dq = np.array([noisy.q() - clean.q() for _ in range(4000)])
        dl = np.array([noisy.foot_loads() - clean.foot_loads() for _ in range(4000)])
    want = 0.1 * (robot.joint_upper - robot.joint_lower)
    assert np.allclose(dq.std(axis=0), want, rtol=0.05)
    assert np.allclose(dl.std(axis=0), 0.1 * robot.mass * GRAVITY, rtol=0.05)
    assert np.allclose(dq.mean(axis=0), 0.0, atol=4 * want.max() / np.sqrt(4000))


def test_open_loop_runs_are_the_same_bits_with_noise() -> None:
    """A pushed sampled walk (sine: reads no sensor) with sensor noise fixed at 0.2, through
    the step loop and the open-loop runner, equals the one without: record and samples."""
    noisy = {**SPEC, "fixed": {"sensor-noise": {"sd": 0.2}}}
    with Session("mujoco", "hoap2") as s:
        for step_loop in (True, False):
            job = {"k": 0, "r": 1, "force": 6.0, "stepping": "step" if step_loop else None}
            a, sa = pushed_walk(s, {**job, "spec": SPEC})
            b, sb = pushed_walk(s, {**job, "spec": noisy})
            assert a == b
            pd.testing.assert_frame_equal(sa, sb, check_exact=True)
            assert len(sa)


def test_load_feedback_reads_the_noise() -> None:
    with Session("mujoco", "hoap2") as s:
        _, gait = resolve_gait(s.robot, "starter")
        out = []
        for sd in (0.0, 0.05):
            ctrl = make_controller("cpg", s.robot, gait, {"feedback_gains": (0.01, 0.01)})
            out.append(run(s.backend, s.robot, ctrl, duration_s=3.0, seed=2,
                           perturbations=[SensorNoise({"sd": sd})]))
    assert (out[0].forward_m, out[0].lateral_m) != (out[1].forward_m, out[1].lateral_m)
