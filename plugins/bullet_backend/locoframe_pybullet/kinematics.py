"""Frame conversions for the PyBullet backend.

PyBullet's base and link poses refer to the bodies' COM (inertial) frames; these helpers turn
them into link frames.
"""

from __future__ import annotations

import numpy as np

from locoframe_pybullet.quaternions import _qmul, _qrot, _quat_matrix


def root_from_com(raw: tuple, base_orn_inv: tuple[float, ...],
                  base_com: tuple[float, ...]) -> tuple:
    """Root link frame (pos, xyzw) from PyBullet's base COM frame pose ``raw`` (pos, xyzw).

    ``base_orn_inv``: the conjugate of the base's inertial-frame rotation; ``base_com``: the
    inertial frame's offset in the root link frame.
    """
    orn = _qmul(raw[1], base_orn_inv)
    offset = _qrot(orn, base_com)
    pos = raw[0]
    return (pos[0] - offset[0], pos[1] - offset[1], pos[2] - offset[2]), orn


def link_from_com(com: np.ndarray, orn: tuple[float, ...], inertial_inv: tuple[float, ...],
                  inertial_com: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Link frame position (3,) and rotation (3, 3) from its COM frame (position, xyzw)."""
    orn = _qmul(orn, inertial_inv)
    offset = _qrot(orn, inertial_com)
    pos = com - offset
    return pos, _quat_matrix(orn)
