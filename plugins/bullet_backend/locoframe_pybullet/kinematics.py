"""Frame conversions and URDF forward kinematics for the PyBullet backend.

PyBullet's base and link poses refer to the bodies' COM (inertial) frames; these helpers turn
them into link frames, and evaluate a link's frame from the joint angles along its URDF chain.
"""

from __future__ import annotations

import math

import numpy as np

from locoframe.robot import Robot
from locoframe_pybullet.quaternions import _qmul, _qrot, _quat_matrix

#: One URDF joint of a chain: (role index or None, xyz, J, J K, J K²), see :func:`fk_chains`.
ChainJoint = tuple[int | None, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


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


def fk_chains(robot: Robot, names: tuple[str, ...]) -> list[list[ChainJoint]]:
    """Per body, the URDF joints from the root: (role index or None, xyz, J, J K, J K²).

    J is the joint origin's rotation and K the cross-product matrix of its axis, so that the
    child frame is rotated by J R(q) = J + sin q (J K) + (1 - cos q) (J K²) (Rodrigues).
    """
    urdf = robot.urdf
    role = {j: i for i, j in enumerate(robot.joint_names)}
    parent_joint = {j.child: j for j in urdf.joints}
    chains = []
    for name in names:
        chain = []
        link = name
        while link in parent_joint:
            j = parent_joint[link]
            x, y, z = j.axis
            k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
            movable = j.type in ("revolute", "continuous")
            chain.append((role.get(j.name) if movable else None, j.xyz, j.rot, j.rot @ k,
                          j.rot @ k @ k))
            link = j.parent
        chains.append(chain[::-1])
    return chains


def chain_pose(pos: np.ndarray, rot: np.ndarray, chain: list[ChainJoint],
               q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The frame (position (3,), rotation (3, 3)) at the end of ``chain`` from the root's.

    ``q``: the joint angles (nj,) indexed by the chain's role indices.
    """
    for role, xyz, jrot, jk, jk2 in chain:
        pos = pos + rot @ xyz
        if role is None:
            rot = rot @ jrot
        else:
            angle = float(q[role])
            rot = rot @ (jrot + math.sin(angle) * jk + (1.0 - math.cos(angle)) * jk2)
    return pos, rot
