"""``locoframe/Walk-v0``: Gymnasium's own checker on every installed engine, the env's step being
the episode loop's (a zero residual walks ``locoframe.run.run``'s walk exactly), termination,
seeding. Its speed against the walk loop: ``benchmarks/bench_gym.py``."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

import locoframe.gym  # noqa: E402, F401  (registers locoframe/Walk-v0)
from locoframe.gym import WalkEnv  # noqa: E402
from locoframe.perturbations.push import RandomPush  # noqa: E402
from locoframe.registry import get_registry  # noqa: E402
from locoframe.run import run  # noqa: E402
from locoframe.session import make_controller, resolve_gait  # noqa: E402

BACKENDS = sorted(get_registry().classes("backends"))
HAS_RENDERER = "tiny" in get_registry().classes("renderers")  # the default: rgb_array
PUSH = {"force_n": 3.0, "start_s": 0.1, "pause_s": (0.0, 0.1), "duration_s": (0.1, 0.2)}


@pytest.mark.parametrize("backend", BACKENDS)
def test_check_env_passes(backend: str) -> None:
    """Spaces, reset and step determinism, fresh data, render_mode="rgb_array" (a second env
    made from the spec), close twice: without a warning."""
    env = gymnasium.make("locoframe/Walk-v0", backend=backend, settle_s=0.1)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env.unwrapped, skip_render_check=not HAS_RENDERER)
        assert not [str(w.message) for w in caught if "gymnasium" in w.filename]
    finally:
        env.close()


@pytest.mark.parametrize("backend", BACKENDS)
def test_zero_residual_walks_the_episode_loop(backend: str) -> None:
    """Residual mode with a zero action is ``locoframe.run.run`` with the episode seed: the same
    root pose and joint angles bit for bit, and the same pushes."""
    env = WalkEnv(backend, controller="sine", perturbation={"name": "push", **PUSH},
                  settle_s=0.1, duration_s=0.4, indicator_every=4)  # snapshots change nothing
    try:
        _, info = env.reset(seed=11)
        zero = np.zeros(env.action_space.shape, np.float32)
        done, steps = False, 0
        while not done:
            obs, reward, terminated, truncated, step_info = env.step(zero)
            done, steps = terminated or truncated, steps + 1
        assert truncated and not terminated and steps == 20
        assert obs in env.observation_space and np.isfinite(reward)
        assert step_info["pushes"], "the test wants pushes within the episode"
        assert {"cop", "zmp", "cmp", "support_margin", "reward_terms"} <= set(step_info)
        pos, quat = (a.copy() for a in env.backend.base_pose())
        q = env.backend.joint_state()[0].copy()
        _, sine = resolve_gait(env.robot, None)
        res = run(env.backend, env.robot, make_controller("sine", env.robot, sine),
                  duration_s=0.4, seed=info["episode_seed"], settle_s=0.1,
                  perturbations=[RandomPush(PUSH)])
        assert res.steps == 400
        np.testing.assert_array_equal(env.backend.base_pose()[0], pos)
        np.testing.assert_array_equal(env.backend.base_pose()[1], quat)
        np.testing.assert_array_equal(env.backend.joint_state()[0], q)
        assert res.perturbation_log == step_info["pushes"]
    finally:
        env.close()


def test_fall_terminates_and_is_penalised() -> None:
    """A hard constant push topples the robot: terminated, the fall term paid once."""
    env = WalkEnv(BACKENDS[0], perturbation={"name": "constant-push", "force_n": (25, 0, 0)},
                  settle_s=0.1)
    try:
        env.reset(seed=0)
        terminated = truncated = False
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        assert terminated and not truncated and info["t"] < 3.0
        assert info["reward_terms"]["fall"] == -env.weights.fall
        assert info["reward_terms"]["alive"] == 0.0
        with pytest.raises(gymnasium.error.ResetNeeded):
            env.step(np.zeros(env.action_space.shape))
    finally:
        env.close()


def test_seeding_follows_gymnasium() -> None:
    env = WalkEnv(BACKENDS[0], settle_s=0.05)
    try:
        a = env.reset(seed=5)[1]["episode_seed"]
        b = env.reset()[1]["episode_seed"]
        assert env.reset(seed=5)[1]["episode_seed"] == a and env.reset()[1]["episode_seed"] == b
        assert a != b != env.reset(seed=6)[1]["episode_seed"]
    finally:
        env.close()


@pytest.mark.skipif(not HAS_RENDERER, reason="no tiny renderer (locoframe-pybullet)")
def test_rgb_array_frames_follow_the_robot() -> None:
    env = gymnasium.make("locoframe/Walk-v0", backend=BACKENDS[0], controller="sine",
                         settle_s=0.05, render_mode="rgb_array", render_size=(160, 120))
    try:
        env.reset(seed=0)
        first = env.render()
        for _ in range(5):
            env.step(env.action_space.sample() * 0)
        frame = env.render()
        assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8
        assert frame.std() > 10 and not np.array_equal(first, frame)
    finally:
        env.close()


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("mode", [None, "sine"])
def test_nan_action_terminates_with_a_finite_penalty(backend: str, mode: str | None) -> None:
    """A NaN entry ends the episode before the engine sees it: finite reward (the fall term,
    the action term at |a| = 1), ``info["diverged"]`` naming the role, the state unchanged."""
    env = WalkEnv(backend, controller=mode, settle_s=0.05)
    try:
        obs0, _ = env.reset(seed=0)
        action = np.zeros(env.action_space.shape, np.float32)
        action[2] = np.nan
        obs, reward, terminated, truncated, info = env.step(action)
        assert terminated and not truncated and np.isfinite(reward)
        assert reward == pytest.approx(-env.weights.fall - env.weights.action / len(action))
        assert env.robot.roles[2] in info["diverged"] and "NaN or Inf" in info["diverged"]
        assert np.array_equal(obs, obs0) and info["t"] == 0.0
        with pytest.raises(gymnasium.error.ResetNeeded):
            env.step(np.zeros(env.action_space.shape, np.float32))
    finally:
        env.close()


@pytest.mark.parametrize(("kwargs", "needles"), [
    ({"control_dt": float("nan")}, ["field 'control_dt'", "finite", "nan", "allowed: "]),
    ({"control_dt": float("inf")}, ["field 'control_dt'", "inf", "allowed: "]),
    ({"control_dt": 1e-5}, ["field 'control_dt'", "below the physics step", "allowed: "]),
    ({"duration_s": float("nan")}, ["field 'duration_s'", "nan", "allowed: "]),
    ({"settle_s": -1.0}, ["field 'settle_s'", "greater than or equal to 0", "allowed: "]),
    ({"residual_scale": float("inf")}, ["field 'residual_scale'", "allowed: "]),
    ({"indicator_every": 1.5}, ["field 'indicator_every'", "integer", "allowed: "]),
], ids=lambda v: " ".join(f"{k}={x}" for k, x in v.items()) if isinstance(v, dict) else "")
def test_bad_numbers_are_config_errors_naming_field_and_range(kwargs, needles) -> None:
    from locoframe.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        gymnasium.make("locoframe/Walk-v0", backend=BACKENDS[0], **kwargs)
    for needle in needles:
        assert needle in str(info.value)


def test_bad_arguments_are_config_errors() -> None:
    from locoframe.errors import ConfigError

    with pytest.raises(ConfigError, match="control_dt"):
        WalkEnv(BACKENDS[0], control_dt=1e-5)
    with pytest.raises(ConfigError, match="render_mode"):
        WalkEnv(BACKENDS[0], render_mode="human")
    with pytest.raises(ConfigError, match="controller"):
        WalkEnv(BACKENDS[0], gait="starter")
    with pytest.raises(ConfigError, match="indicator_every"):
        WalkEnv(BACKENDS[0], indicator_every=-1)


def test_gym_and_render_import_no_engine() -> None:
    code = ("import sys, locoframe.gym, locoframe.render, locoframe.render.runs;"
            "print([m for m in ('mujoco', 'pybullet', 'dartpy') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
