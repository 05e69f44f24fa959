"""Rotation conversions for the DART backend: rotation vectors, wxyz quaternions, isometries."""

from __future__ import annotations

import math

import numpy as np

from locoframe_dart.engine import dartpy


def _quat_from_rotvec(r: np.ndarray) -> np.ndarray:
    """Unit quaternion (4,) wxyz of a rotation vector (3,)."""
    x, y, z = float(r[0]), float(r[1]), float(r[2])
    theta = math.sqrt(x * x + y * y + z * z)
    half = 0.5 * theta
    s = math.sin(half) / theta if theta > 1e-8 else 0.5 - theta * theta / 48.0
    return np.array([math.cos(half), s * x, s * y, s * z])


def _rotvec_from_quat(q: np.ndarray) -> np.ndarray:
    """Rotation vector (3,) of a quaternion (4,) wxyz (normalised here)."""
    q = np.asarray(q, float)
    q = q / np.linalg.norm(q)
    if q[0] < 0:
        q = -q
    v = q[1:]
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        return 2.0 * v
    return (2.0 * math.atan2(n, float(q[0])) / n) * v


def _isometry(rotation: np.ndarray, translation: np.ndarray) -> dartpy.math.Isometry3:
    t = dartpy.math.Isometry3()
    t.set_identity()
    t.set_rotation(np.asarray(rotation, float))
    t.set_translation(np.asarray(translation, float))
    return t
