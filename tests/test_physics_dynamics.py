"""The inverse-dynamics helpers of locoframe.physics against identities, engine-free:
``contact_joint_torques`` is Jᵀ f by virtual work (the Jacobian differenced through the URDF's
forward kinematics), ``base_frame_motion`` keeps Newton–Euler of a rigid body in its own frame."""

from __future__ import annotations

import numpy as np

from locoframe.backend import Bodies, Contacts, ExternalForces, Snapshot
from locoframe.physics import base_frame_motion, contact_joint_torques
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.rotations import cross, quat_to_matrix


def _robot() -> Robot:
    return load_robot(get_registry().robot_path("hoap2"))


def _frames(robot: Robot, q: np.ndarray, base: np.ndarray, rot: np.ndarray, names):
    """World link frames (n, 3), (n, 3, 3) at joint angles ``q`` (role order) and root pose."""
    poses = robot.urdf.link_poses(dict(zip(robot.joint_names, q, strict=True)))
    pos = np.array([base + rot @ poses[n][0] for n in names])
    return pos, np.array([rot @ poses[n][1] for n in names])


def _snapshot(names, link_pos, link_rot, contacts: Contacts) -> Snapshot:
    n, z = len(names), np.zeros(0)
    zn = np.zeros((n, 3))
    bodies = Bodies(np.ones(n), zn, zn, zn, np.zeros((n, 3, 3)), zn, zn)
    return Snapshot(0.0, 1e-3, z, z, z, np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(3),
                    np.zeros(3), tuple(names), bodies, contacts, ExternalForces.empty(),
                    link_pos=link_pos, link_rot=link_rot)


def test_contact_joint_torques_are_the_virtual_work_of_the_contact_forces() -> None:
    """τ_i = Σ_k f_k · ∂p_k/∂q_i, with p_k fixed in its link and ∂/∂q_i by central
    differences of the forward kinematics (error O(h²) ≈ 1e-12 of the lever arms)."""
    robot = _robot()
    names = sorted(robot.urdf.inertials)
    rng = np.random.default_rng(2)
    q = np.clip(robot.standing_joints + rng.normal(0, 0.3, len(robot.roles)),
                robot.joint_lower, robot.joint_upper)
    base = np.array([0.2, -0.1, 0.3])
    rot = quat_to_matrix(np.array([0.96, 0.1, -0.2, 0.15]) / np.linalg.norm([0.96, 0.1, -0.2,
                                                                            0.15]))
    pos, rots = _frames(robot, q, base, rot, names)
    feet = [names.index(robot.foot(s).link) for s in ("left", "right")]
    body = np.array([feet[0], feet[0], feet[1], feet[1], feet[1]])
    local = rng.normal(0, 0.05, (len(body), 3))  # contact points in their links' frames
    points = pos[body] + np.einsum("kij,kj->ki", rots[body], local)
    force = rng.normal(0, 30.0, (len(body), 3))
    normal = np.tile([0.0, 0.0, 1.0], (len(body), 1))
    tau = contact_joint_torques(_snapshot(names, pos, rots, Contacts(body, points, normal,
                                                                     force)), robot)
    h = 1e-6
    want = np.empty(len(robot.roles))
    for i in range(len(robot.roles)):
        moved = []
        for s in (1.0, -1.0):
            dq = q.copy()
            dq[i] += s * h
            p, r = _frames(robot, dq, base, rot, names)
            moved.append(p[body] + np.einsum("kij,kj->ki", r[body], local))
        want[i] = (force * (moved[0] - moved[1]) / (2 * h)).sum()
    assert np.abs(want).max() > 1.0, "the forces must load the leg joints"
    np.testing.assert_allclose(tau, want, rtol=0, atol=1e-7)
    arm = [i for i, n in enumerate(robot.joint_names) if "arm" in n or "shoulder" in n]
    assert all(tau[i] == 0.0 for i in arm), "no contact below the arm joints"


def test_no_contact_no_torque() -> None:
    robot = _robot()
    names = sorted(robot.urdf.inertials)
    pos, rots = _frames(robot, robot.standing_joints, np.zeros(3), np.eye(3), names)
    snap = _snapshot(names, pos, rots, Contacts.empty())
    assert not contact_joint_torques(snap, robot).any()


def test_base_frame_motion_keeps_newton_euler_of_a_rigid_body() -> None:
    """A rigid body (mass m, inertia I in its frame R): the wrench Newton–Euler asks for in
    the world, m (a − g) and I_w α + ω × I_w ω, is in the body's axes the one it asks for with
    the returned motion at the identity orientation under the same g."""
    rng = np.random.default_rng(4)
    q = rng.normal(size=4)
    rot = quat_to_matrix(q / np.linalg.norm(q))
    m, inertia = 2.5, np.diag([0.1, 0.2, 0.3])
    w0, v0, w1, v1 = (rng.normal(size=3) for _ in range(4))
    dt, g = 1e-3, np.array([1.2, -0.4, -9.7])
    u, a = base_frame_motion(rot, w0, v0, w1, v1, dt, g)
    acc, alpha = (v1 - v0) / dt, (w1 - w0) / dt
    iw = rot @ inertia @ rot.T
    force_world = m * (acc - g)
    moment_world = iw @ alpha + cross(w0, iw @ w0)
    np.testing.assert_allclose(u, np.r_[rot.T @ w0, rot.T @ v0], rtol=1e-14)
    np.testing.assert_allclose(m * (a[3:] - g), rot.T @ force_world, rtol=1e-12, atol=1e-9)
    wb = u[:3]
    np.testing.assert_allclose(inertia @ a[:3] + cross(wb, inertia @ wb),
                               rot.T @ moment_world, rtol=1e-12, atol=1e-9)
