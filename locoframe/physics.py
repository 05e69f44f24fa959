"""Whole-body quantities from a snapshot: CoM, CoP, ZMP, CMP, FRI; identities of docs/physics.md §2.

All on the floor plane z = 0 of the ground frame (:mod:`locoframe.world`). ``g`` is gravity:
(0, 0, −g) on flat ground, any vector with g_z < 0 on an incline (the snapshot's ``gravity``;
docs/physics.md §5), where every point below lies in the floor's contact plane and the
formulas hold with the vector g in place of −g ẑ. Equations:

* CoP from contacts (5.2, contact-wrench form valid for contact points off z = 0):
  p_x = −M_Oy / F_z, p_y = M_Ox / F_z with M_O = Σ q_j × f_j (h = 0).
* ZMP from the dynamics (docs/physics.md I2, with push terms), via the total rate of angular
  momentum about the origin L̇_O = Σ (r_i × m_i a_i + Ḣ_i),
  Ḣ_i = I_i (ω_{k+1} − ω_k)/dt + ω_i × I_i ω_i.
* CMP (5.5): G_xy − (F_xy / F_z) G_z with F the ground reaction force.
* FRI (5.4 corrected): the stance foot treated as motionless.

Two helpers for an engine's inverse dynamics (``Backend.engine_joint_torques``), engine-free:
the contact forces' share at each joint (:func:`contact_joint_torques`, Jᵀ f by virtual work)
and a floating base's motion over a step in its own frame (:func:`base_frame_motion`);
docs/physics.md §6.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from locoframe.backend import GRAVITY, Snapshot
from locoframe.robot import Robot
from locoframe.rotations import cross

Z = np.array([0.0, 0.0, 1.0])


def gravity_of(snap: Snapshot) -> np.ndarray:
    """Gravity (3,) of the snapshot's world."""
    return -GRAVITY * Z if snap.gravity is None else snap.gravity


def com(snap: Snapshot) -> np.ndarray:
    """Whole-body COM G (3,)."""
    m = snap.bodies.mass
    return (m[:, None] * snap.bodies.com).sum(0) / m.sum()


def body_hdot(snap: Snapshot) -> np.ndarray:
    """Ḣ_i (n, 3) = I_i ω̇_i + ω_i × I_i ω_i, about each body's COM."""
    b = snap.bodies
    iw = np.einsum("nij,nj->ni", b.inertia, b.ang_vel)
    return np.einsum("nij,nj->ni", b.inertia, b.ang_acc) + cross(b.ang_vel, iw)


def grf(snap: Snapshot) -> np.ndarray:
    """Ground reaction force F (3,): the sum of contact forces on the robot."""
    return snap.contacts.force.sum(0)


def contact_moment(snap: Snapshot) -> np.ndarray:
    """Moment M_O (3,) of the contact forces about the origin."""
    c = snap.contacts
    return cross(c.position, c.force).sum(0)


def cop(snap: Snapshot) -> np.ndarray:
    """CoP (2,) on z = 0 from the contact wrench; NaN without vertical load."""
    f = grf(snap)
    if f[2] <= 0:
        return np.full(2, np.nan)
    m = contact_moment(snap)
    return np.array([-m[1], m[0]]) / f[2]


def cop_points(snap: Snapshot) -> np.ndarray:
    """CoP (2,) as the normal-load-weighted mean of the contact points (eq. 5.2 as printed),
    contacts with positive normal load only: a convex combination, so inside their hull."""
    c = snap.contacts
    fz = c.force[:, 2]
    w = np.where(fz > 0, fz, 0.0)
    if w.sum() <= 0:
        return np.full(2, np.nan)
    return (c.position[:, :2] * w[:, None]).sum(0) / w.sum()


def dynamic_wrench(snap: Snapshot, *, with_push: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The ground wrench the dynamics require: force (3,) and moment about the origin (3,).

    F = Σ m_i (a_i − g) − F_e;  M_O = L̇_O − Σ r_i × m_i g − Σ (r_e × F_e)  (g = −g ẑ flat).
    """
    b = snap.bodies
    up = GRAVITY * Z if snap.gravity is None else -snap.gravity
    ma = b.mass[:, None] * (b.lin_acc + up)
    force = ma.sum(0)
    moment = cross(b.com, ma).sum(0) + body_hdot(snap).sum(0)
    if with_push and len(snap.external.body):
        e = snap.external
        force = force - e.force.sum(0)
        moment = moment - cross(e.point, e.force).sum(0)
    return force, moment


def zmp(snap: Snapshot, *, with_push: bool = True) -> np.ndarray:
    """ZMP (2,) from the multibody dynamics (docs/physics.md I2), push terms included by default."""
    f, m = dynamic_wrench(snap, with_push=with_push)
    return np.array([-m[1], m[0]]) / f[2]


def cmp_point(snap: Snapshot) -> np.ndarray:
    """CMP (2,) = G_xy − (F_xy / F_z) G_z from the contact GRF."""
    g = com(snap)
    f = grf(snap)
    return g[:2] - f[:2] / f[2] * g[2]


def cmp_from_moment(snap: Snapshot) -> np.ndarray:
    """CMP (2,) by the I5 identity: CoP + (τ_Gy, −τ_Gx) / F_z, τ_G the GRF moment about G."""
    g = com(snap)
    c = snap.contacts
    f = grf(snap)
    tau = cross(c.position - g, c.force).sum(0)
    p = cop(snap)
    return np.array([p[0] + tau[1] / f[2], p[1] - tau[0] / f[2]])


def ground_com(snap: Snapshot) -> np.ndarray:
    """Ground CoM (2,): G projected along gravity onto the floor plane (eq. 5.1); G_xy on flat
    ground."""
    g = com(snap)
    if snap.gravity is None:
        return g[:2]
    v = snap.gravity
    return g[:2] - v[:2] / v[2] * g[2]


def fri(snap: Snapshot, foot: int) -> np.ndarray:
    """FRI (2,) with body ``foot`` the stance foot (docs/physics.md eq. 5.4, with push terms)."""
    if snap.gravity is not None:
        return _fri_inclined(snap, foot)
    b = snap.bodies
    others = np.arange(len(b.mass)) != foot
    m, r, a = b.mass[others], b.com[others], b.lin_acc[others]
    hd = body_hdot(snap)[others].sum(0)
    mf, rf = b.mass[foot], b.com[foot]
    az = a[:, 2] + GRAVITY
    den = mf * GRAVITY + (m * az).sum()
    nx = mf * rf[0] * GRAVITY + (m * r[:, 0] * az).sum() - (m * r[:, 2] * a[:, 0]).sum() - hd[1]
    ny = mf * rf[1] * GRAVITY + (m * r[:, 1] * az).sum() - (m * r[:, 2] * a[:, 1]).sum() + hd[0]
    e = snap.external
    for p, f in zip(e.point, e.force, strict=True):
        nx += p[2] * f[0] - p[0] * f[2]
        ny += p[2] * f[1] - p[1] * f[2]
        den -= f[2]
    return np.array([nx, ny]) / den


def _fri_inclined(snap: Snapshot, foot: int) -> np.ndarray:
    """FRI on an incline: the ZMP of the dynamic wrench with the stance foot at rest (its
    acceleration and Ḣ dropped), gravity the snapshot's vector; equal to :func:`fri` for
    g = (0, 0, −g) (tests/test_world.py)."""
    b = snap.bodies
    acc = b.lin_acc.copy()
    acc[foot] = 0.0
    ma = b.mass[:, None] * (acc - snap.gravity)
    hd = body_hdot(snap)
    hd[foot] = 0.0
    force = ma.sum(0)
    moment = cross(b.com, ma).sum(0) + hd.sum(0)
    e = snap.external
    if len(e.body):
        force = force - e.force.sum(0)
        moment = moment - cross(e.point, e.force).sum(0)
    return np.array([-moment[1], moment[0]]) / force[2]


@dataclass(frozen=True)
class Residuals:
    """Identity residuals of one snapshot."""

    force_balance: float  # |F_contacts − F_dynamics| / (M g)
    cop_zmp: float  # |CoP − ZMP(dyn, with push)| m
    cop_zmp_no_push: float  # |CoP − ZMP(dyn, push ignored)| m
    cop_gcom: float  # |CoP − ground CoM| m (G projected along gravity)
    cmp_identity: float  # |CMP(5.5) − CMP(I5)| m
    normal_load: float  # F_z / (M g)


def residuals(snap: Snapshot) -> Residuals:
    """The identities I1, I2, I4, I5 of docs/physics.md §2 evaluated on one snapshot."""
    weight = snap.bodies.mass.sum() * float(np.linalg.norm(gravity_of(snap)))
    f_dyn, _ = dynamic_wrench(snap)
    f = grf(snap)
    p = cop(snap)
    return Residuals(
        force_balance=float(np.linalg.norm(f - f_dyn) / weight),
        cop_zmp=float(np.linalg.norm(p - zmp(snap))),
        cop_zmp_no_push=float(np.linalg.norm(p - zmp(snap, with_push=False))),
        cop_gcom=float(np.linalg.norm(p - ground_com(snap))),
        cmp_identity=float(np.linalg.norm(cmp_point(snap) - cmp_from_moment(snap))),
        normal_load=float(f[2] / weight),  # cos θ on an incline of θ
    )


def contact_joint_torques(snap: Snapshot, robot: Robot) -> np.ndarray:
    """The contact forces' generalised force at each joint (nj,), role order, joint convention:
    Jᵀ f, the torque (N m; N for a prismatic joint) the contacts exert about each joint.

    By virtual work: moving joint i by δq moves a point p on a link below it by a × (p − o) δq
    (revolute; a δq prismatic), with o and a the joint's origin and axis in the world, so a
    force f there contributes a · ((p − o) × f) (a · f). o and a are the child link's frame at
    the snapshot's instant (``link_pos``, ``link_rot``: a URDF joint frame is its child's), and
    the contacts are the snapshot's, which the frames belong to (docs/timing.md §1)."""
    tau = np.zeros(len(robot.joint_names))
    con = snap.contacts
    if not len(con.body):
        return tau
    urdf, names = robot.urdf, snap.body_names
    parent = {j.child: j.parent for j in urdf.joints}
    chains = []
    for b in con.body:  # the links from each contact's link up to the root
        link, chain = names[b], {names[b]}
        while link in parent:
            link = parent[link]
            chain.add(link)
        chains.append(chain)
    for i, name in enumerate(robot.joint_names):
        joint = urdf.joint(name)
        below = np.array([joint.child in chain for chain in chains])
        if below.any():
            child = names.index(joint.child)
            o, axis = snap.link_pos[child], snap.link_rot[child] @ joint.axis
            if joint.type == "prismatic":
                tau[i] = axis @ con.force[below].sum(0)
            else:
                tau[i] = axis @ cross(con.position[below] - o, con.force[below]).sum(0)
    return tau


def base_frame_motion(rot: np.ndarray, w0: np.ndarray, v0: np.ndarray, w1: np.ndarray,
                      v1: np.ndarray, dt: float, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A floating base's velocity (ω, v) (6,) at a step's start and its acceleration over the
    step (6,), both in the base's own frame ``rot`` (3, 3) at the start, for an inverse dynamics
    that puts the base at the identity orientation under the world's gravity ``g`` (3,).

    ω, v at the start (``w0``, ``v0``) and end (``w1``, ``v1``) of the step, world frame, v of
    the frame's origin; the acceleration is the semi-implicit step's (v_{k+1} − v_k) / dt.
    Uniform gravity is a uniform acceleration field, so the frame's gravity error (the engine
    applies ``g`` in base axes, where it is Rᵀ g) is added to the linear acceleration:
    m (a − g) in base axes is then Rᵀ m (a_world − g) (docs/physics.md §6)."""
    rt = rot.T
    return (np.r_[rt @ w0, rt @ v0],
            np.r_[rt @ (w1 - w0) / dt, rt @ (v1 - v0) / dt + g - rt @ g])
