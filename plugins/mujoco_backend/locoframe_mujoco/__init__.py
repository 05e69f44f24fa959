"""MuJoCo backend for locoframe (distribution ``locoframe-mujoco``, backend name ``mujoco``)."""

from locoframe_mujoco.backend import MujocoBackend, MujocoSettings

__all__ = ["MujocoBackend", "MujocoSettings"]
