"""PyBullet backend for locoframe (distribution ``locoframe-pybullet``, backend ``pybullet``)."""

from locoframe_pybullet.backend import PybulletBackend, PybulletSettings

__all__ = ["PybulletBackend", "PybulletSettings"]
