"""URDF forward kinematics of single links, cheap enough for the per-step path.

A chain is the list of URDF joints from the root link to one link, prepared once
(:func:`fk_chains`); :func:`chain_pose` then evaluates that link's frame from the root's pose and
the joint angles with Rodrigues' formula. Backends use it for ``link_pose`` where the engine's
own read is slow (docs/engines.md), and the conformance suite checks every engine against the
full :meth:`locoframe.urdf.UrdfModel.link_poses`.
"""

from __future__ import annotations

import math

import numpy as np

from locoframe.robot import Robot

#: One URDF joint of a chain: (role index or None, xyz, J, J K, J K²), see :func:`fk_chains`.
ChainJoint = tuple[int | None, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def fk_chains(robot: Robot, names: tuple[str, ...]) -> list[list[ChainJoint]]:
    """Per link in ``names``, the URDF joints from the root: (role or None, xyz, J, J K, J K²).

    J is the joint origin's rotation and K the cross-product matrix of its axis, so that the
    child frame is rotated by J R(q) = J + sin q (J K) + (1 - cos q) (J K²) (Rodrigues).
    """
    urdf = robot.urdf
    anchors = getattr(urdf, "anchors", {})
    if anchors:  # MJCF joints away from their body origin: the full forward kinematics
        return [[("anchored", name)] for name in names]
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

    ``q``: the joint angles (nj,), joint convention, indexed by the chain's role indices.
    """
    if chain and chain[0][0] == "anchored":
        raise NotImplementedError("link_pose of a model with joint anchors: use the engine's")
    for role, xyz, jrot, jk, jk2 in chain:
        pos = pos + rot @ xyz
        if role is None:
            rot = rot @ jrot
        else:
            angle = float(q[role])
            rot = rot @ (jrot + math.sin(angle) * jk + (1.0 - math.cos(angle)) * jk2)
    return pos, rot
