"""The floating-base joint-space mass matrix of a :class:`~locoframe.model.tree.RobotModel`.

M = Σ_b (J_v,bᵀ m_b J_v,b + J_ω,bᵀ I_b J_ω,b) over the bodies, with generalised velocities
[v_root (3, world), ω_root (3, world), q̇ (the revolute/continuous joints, ``joint_names``
order)]. Used by ``robot init`` to size servo gains (the inertia a joint sees with the rest of
the robot free, 1 / (M⁻¹)_ii); no engine needed.
"""

from __future__ import annotations

import numpy as np

from locoframe.model.tree import RobotModel
from locoframe.urdf import axis_rotation


def mass_matrix(model: RobotModel, joint_names: list[str], q: dict[str, float]) -> np.ndarray:
    """(6 + n, 6 + n) mass matrix at joint angles ``q``, root at the origin."""
    n = len(joint_names)
    col = {name: 6 + i for i, name in enumerate(joint_names)}
    poses = model.link_poses(q)
    # each movable joint: world axis and a point on it
    axes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for j in model.joints:
        if j.name not in col:
            continue
        p, r = poses[j.parent]
        rot = r @ j.rot
        origin = p + r @ j.xyz
        anchor = model.anchors.get(j.name)
        if anchor is not None:
            origin = origin + rot @ anchor
        turned = rot @ axis_rotation(j.axis, q.get(j.name, 0.0))
        axes[j.name] = (turned @ j.axis, origin)
    parent = model.parent_joint()
    m_out = np.zeros((6 + n, 6 + n))
    for link, inertial in model.inertials.items():
        p, r = poses[link]
        c = p + r @ inertial.com
        jv = np.zeros((3, 6 + n))
        jw = np.zeros((3, 6 + n))
        jv[:, :3] = np.eye(3)
        jv[:, 3:6] = -_skew(c)  # ω × c
        jw[:, 3:6] = np.eye(3)
        walk = link
        while walk in parent:
            j = parent[walk]
            if j.name in axes:
                a, o = axes[j.name]
                jv[:, col[j.name]] = np.cross(a, c - o)
                jw[:, col[j.name]] = a
            walk = j.parent
        inertia = r @ inertial.inertia @ r.T
        m_out += inertial.mass * jv.T @ jv + jw.T @ inertia @ jw
    return m_out


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def free_joint_inertia(model: RobotModel, joint_names: list[str], q: dict[str, float]
                       ) -> np.ndarray:
    """(n,) 1 / (M⁻¹)_ii: the inertia each joint sees with the rest of the robot free."""
    m = mass_matrix(model, joint_names, q)
    inv = np.linalg.inv(m)
    return 1.0 / np.diag(inv)[6:]
