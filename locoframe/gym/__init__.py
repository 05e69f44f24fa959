"""Gymnasium environments (the optional extra ``locoframe[gym]``).

Importing this package registers ``locoframe/Walk-v0``
(:class:`~locoframe.gym.walk_env.WalkEnv`; its module docstring documents the action,
observation, reward, termination, ``info`` and seeding)::

    import gymnasium as gym
    import locoframe.gym  # noqa: F401  (registers the environments)

    env = gym.make("locoframe/Walk-v0", backend="pybullet", controller="sine")

``gym.make("locoframe.gym:locoframe/Walk-v0", ...)`` imports it on the way.
"""

from gymnasium.envs.registration import register, registry

from locoframe.gym.walk_env import WalkEnv

__all__ = ["WalkEnv"]

if "locoframe/Walk-v0" not in registry:
    register(id="locoframe/Walk-v0", entry_point="locoframe.gym.walk_env:WalkEnv")
