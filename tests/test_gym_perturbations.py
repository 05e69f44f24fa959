"""The ``locoframe/Walk-v0`` environment takes perturbations by name (docs/gym.md): the world
ones change the ground at reset, and the next reset without them starts from flat ground."""

from __future__ import annotations

import gymnasium
import numpy as np

import locoframe.gym  # noqa: F401 - registers the environment
from locoframe.world import World


def test_walk_env_takes_world_perturbations_by_name() -> None:
    env = gymnasium.make("locoframe/Walk-v0", backend="mujoco", settle_s=0.1,
                         perturbation=[{"name": "slope", "angle_deg": 3.0},
                                       {"name": "friction", "mu": 0.4}, "sensor-noise"])
    try:
        env.reset(seed=1)
        world = env.unwrapped.backend.world
        assert world.friction == 0.4
        assert abs(world.slope_rad() - np.radians(3.0)) < 1e-12
        obs, *_ = env.step(env.action_space.sample())
        assert np.isfinite(obs).all()
    finally:
        env.close()
    flat = gymnasium.make("locoframe/Walk-v0", backend="mujoco", settle_s=0.1)
    try:
        flat.reset(seed=1)
        assert flat.unwrapped.backend.world == World()
    finally:
        flat.close()
