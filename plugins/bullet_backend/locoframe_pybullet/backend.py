"""PyBullet backend: the robot's URDF as a floating-base multibody on a ground plane, DIRECT mode.

Loading follows the engine notes: ``URDF_USE_INERTIA_FROM_FILE``, the default velocity motors
disabled, the default link damping removed, self-collision off. PyBullet's base pose and velocity
refer to the base's COM (inertial) frame; this backend converts them to the root link frame.

Servos: the law tau = clip(kp (q* - q) - kd qd, ±tau_max) is evaluated here from the joint state
at the start of each step and applied as ``TORQUE_CONTROL`` torques for that one step.

Timing: after ``stepSimulation`` PyBullet reports the post-step positions and velocities, while
its contact points (positions, forces) are those of the step just taken, computed at the start
of it. ``prepare_snapshot()`` reads the pre-step body state; ``snapshot()`` after the step
combines it with the post-step velocities (accelerations (v_{k+1} - v_k) / dt) and the contacts.

Determinism: ``reset`` rebuilds the world (``resetSimulation`` and a fresh ``loadURDF``), so a
run depends only on what follows the reset: an in-place reset keeps solver caches and is not
bit-identical.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import replace
from typing import Any

import numpy as np
from pydantic import Field, model_validator

from locoframe.backend import (
    GRAVITY,
    Backend,
    BackendSettings,
    Bodies,
    Contacts,
    ExternalForces,
    Snapshot,
)
from locoframe.errors import LocoframeError, ModelLoadError, SimulationDivergedError
from locoframe.quiet import quiet_stdout, silence_stdout_at_exit
from locoframe.robot import Robot
from locoframe.servo import servo_torque

with quiet_stdout():
    import pybullet as p
silence_stdout_at_exit()

#: Mass given to links without ``<inertial>`` (PyBullet would give them 1 kg); they are left out
#: of the snapshot's bodies.
_MASSLESS_KG = 1e-9
#: Bullet's default contact stiffness (BT_LARGE_FLOAT): rigid, in series with the robot's.
_RIGID = 1e18


class PybulletSettings(BackendSettings):
    """PyBullet settings that change results (defaults: PyBullet 3.2's own, except friction)."""

    friction: float = Field(1.0, ge=0, description="lateral (Coulomb) friction coefficient")
    rolling_friction: float = Field(0.0, ge=0, description="rolling friction coefficient")
    spinning_friction: float = Field(0.0, ge=0, description="torsional friction coefficient")
    restitution: float = Field(0.0, ge=0, le=1, description="coefficient of restitution")
    contact_stiffness: float | None = Field(
        None, gt=0, description="contact spring, N/m (None: PyBullet's rigid contact)")
    contact_damping: float | None = Field(
        None, ge=0, description="contact damper, N s/m (None: PyBullet's rigid contact)")
    solver_iterations: int = Field(50, gt=0, description="numSolverIterations")
    solver_residual_threshold: float = Field(
        1e-7, ge=0, description="solver stops when the least-squares residual is below this")
    erp: float = Field(0.2, ge=0, le=1, description="non-contact ERP (joint limits)")
    contact_erp: float = Field(0.08, ge=0, le=1, description="contact ERP")
    friction_erp: float = Field(0.2, ge=0, le=1, description="friction anchor ERP")
    global_cfm: float = Field(0.0, ge=0, description="constraint force mixing")
    split_impulse: bool = Field(True, description="penetration recovery outside the velocities")
    split_impulse_threshold: float = Field(
        -0.04, le=0, description="penetration (m, negative) below which split impulse applies")
    max_joint_velocity: float = Field(
        100.0, gt=0, description="Bullet clamps every joint speed to this, rad/s")
    self_collision: bool = Field(False, description="robot links collide with each other")

    @model_validator(mode="after")
    def _stiffness_with_damping(self) -> PybulletSettings:
        if (self.contact_stiffness is None) != (self.contact_damping is None):
            raise ValueError("contact_stiffness and contact_damping go together: give both "
                             "(a soft contact) or neither (PyBullet's rigid contact)")
        return self


def _quats_to_matrices(quats: np.ndarray) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of quaternions (n, 4) in PyBullet's x y z w order."""
    x, y, z, w = quats.T
    return np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
    ], axis=1).reshape(-1, 3, 3)


def _quat_matrix(q: tuple[float, ...]) -> np.ndarray:
    """Rotation matrix (3, 3) of one quaternion x y z w."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _qmul(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float, float]:
    """Quaternion product a b, x y z w (in double precision: PyBullet's multiplyTransforms
    works in single precision)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def _qrot(q: tuple[float, ...], v: tuple[float, ...]) -> tuple[float, float, float]:
    """Vector v rotated by the unit quaternion q (x y z w)."""
    x, y, z, w = q
    vx, vy, vz = v
    # t = 2 (q_vec x v); v' = v + w t + q_vec x t
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return (vx + w * tx + y * tz - z * ty, vy + w * ty + z * tx - x * tz,
            vz + w * tz + x * ty - y * tx)


def _wxyz(q: tuple[float, ...]) -> np.ndarray:
    return np.array([q[3], q[0], q[1], q[2]])


def _xyzw(q: np.ndarray) -> list[float]:
    return [float(q[1]), float(q[2]), float(q[3]), float(q[0])]


class _PreStep:
    """The body state read by ``prepare_snapshot`` before step ``k``."""

    __slots__ = ("ang_vel", "base_ang_vel", "base_lin_vel", "base_pos", "base_quat", "com", "k",
                 "lin_vel", "orn")

    def __init__(self, **kw: Any):
        for key, value in kw.items():
            setattr(self, key, value)


class PybulletBackend(Backend):
    """PyBullet (``pybullet``, DIRECT mode, one physics client per backend)."""

    name = "pybullet"
    distribution = "locoframe-pybullet"
    Settings = PybulletSettings
    settings: PybulletSettings

    @classmethod
    def engine_version(cls) -> str:
        """PyBullet's version (the distribution's, with Bullet's API version)."""
        from importlib.metadata import version

        return f"{version('pybullet')} (API {p.getAPIVersion()})"

    def __init__(self, settings: PybulletSettings | dict[str, Any] | None = None):
        super().__init__(settings)
        self._client: int | None = None

    # -- loading -------------------------------------------------------------------------
    def load(self, robot: Robot) -> None:
        """Connect (DIRECT), build the world and index the robot's links and joints."""
        self.robot = robot
        if self._client is None:
            with quiet_stdout():
                self._client = p.connect(p.DIRECT)
            if self._client < 0:
                raise ModelLoadError("PyBullet could not start a DIRECT physics client")
        with quiet_stdout():
            self._build()
        self._index()
        self._target = robot.standing_joints.copy()
        self.reset(robot.standing_joints, np.array([0.0, 0.0, robot.standing_base_height()]),
                   np.array([1.0, 0.0, 0.0, 0.0]))

    def _build(self) -> None:
        """An empty world with the ground and the robot, every setting applied (also on reset)."""
        c, s = self._client, self.settings
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0.0, 0.0, -GRAVITY, physicsClientId=c)
        p.setTimeStep(s.timestep, physicsClientId=c)
        p.setPhysicsEngineParameter(
            numSubSteps=0, numSolverIterations=s.solver_iterations,
            solverResidualThreshold=s.solver_residual_threshold, erp=s.erp,
            contactERP=s.contact_erp, frictionERP=s.friction_erp, globalCFM=s.global_cfm,
            useSplitImpulse=int(s.split_impulse),
            splitImpulsePenetrationThreshold=s.split_impulse_threshold,
            deterministicOverlappingPairs=1, physicsClientId=c)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=c)
        self._ground = p.createMultiBody(0, plane, physicsClientId=c)
        flags = p.URDF_USE_INERTIA_FROM_FILE
        if s.self_collision:
            flags |= p.URDF_USE_SELF_COLLISION
        try:
            self._rid = p.loadURDF(str(self.robot.urdf_path), useFixedBase=False, flags=flags,
                                   physicsClientId=c)
        except p.error as exc:
            raise ModelLoadError(f"{self.robot.urdf_path}: PyBullet cannot load it: {exc}") from exc
        rid = self._rid
        nlinks = p.getNumJoints(rid, physicsClientId=c)
        p.setJointMotorControlArray(rid, list(range(nlinks)), p.VELOCITY_CONTROL,
                                    forces=[0.0] * nlinks, physicsClientId=c)
        # Bullet combines the two bodies' coefficients (friction and restitution multiply,
        # rolling/spinning friction r0 f1 + r1 f0, stiffness in series, damping adds): the robot
        # carries the settings and the ground is neutral.
        p.changeDynamics(self._ground, -1, lateralFriction=1.0, rollingFriction=0.0,
                         spinningFriction=0.0, restitution=1.0, physicsClientId=c,
                         **({} if s.contact_stiffness is None else
                            {"contactStiffness": _RIGID, "contactDamping": 0.0}))
        contact = ({} if s.contact_stiffness is None else
                   {"contactStiffness": s.contact_stiffness, "contactDamping": s.contact_damping})
        p.changeDynamics(rid, -1, maxJointVelocity=s.max_joint_velocity, physicsClientId=c)
        inertials = self.robot.urdf.inertials
        for link in range(-1, nlinks):
            p.changeDynamics(rid, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                             lateralFriction=s.friction, rollingFriction=s.rolling_friction,
                             spinningFriction=s.spinning_friction, restitution=s.restitution,
                             physicsClientId=c, **contact)
            if self._link_name(link) not in inertials:
                p.changeDynamics(rid, link, mass=_MASSLESS_KG,
                                 localInertiaDiagonal=[_MASSLESS_KG * 1e-4] * 3,
                                 physicsClientId=c)
        self._fresh = True  # built, not stepped yet

    def _link_name(self, link: int) -> str:
        c = self._client
        if link < 0:
            return p.getBodyInfo(self._rid, physicsClientId=c)[0].decode()
        return p.getJointInfo(self._rid, link, physicsClientId=c)[12].decode()

    def _index(self) -> None:
        """Link and joint indices, masses, inertias and the FK chains (fixed for the robot)."""
        c, rid, robot = self._client, self._rid, self.robot
        if self._link_name(-1) != robot.urdf.root:
            raise ModelLoadError(f"{robot.urdf_path}: PyBullet's base link is "
                                 f"{self._link_name(-1)!r}, not the URDF root {robot.urdf.root!r}")
        nlinks = p.getNumJoints(rid, physicsClientId=c)
        joint_of = {p.getJointInfo(rid, j, physicsClientId=c)[1].decode(): j
                    for j in range(nlinks)}
        self._jidx = [joint_of[name] for name in robot.joint_names]
        links = [lk for lk in range(-1, nlinks) if self._link_name(lk) in robot.urdf.inertials]
        self._links = links
        self._child_links = [lk for lk in links if lk >= 0]
        self._has_base = links[0] == -1
        self._names = tuple(self._link_name(lk) for lk in links)
        self._body_of_link = {lk: i for i, lk in enumerate(links)}
        info = [p.getDynamicsInfo(rid, lk, physicsClientId=c) for lk in links]
        self._mass = np.array([d[0] for d in info])
        self._inertia_diag = np.array([d[2] for d in info])
        # each body's COM (inertial) frame in its link frame: offset and conjugate rotation
        self._inertial_com = [tuple(d[3]) for d in info]
        self._inertial_inv = [(-d[4][0], -d[4][1], -d[4][2], d[4][3]) for d in info]
        base = p.getDynamicsInfo(rid, -1, physicsClientId=c)
        self._base_com = tuple(base[3])
        self._base_orn = tuple(base[4])
        x, y, z, w = self._base_orn
        self._base_orn_inv = (-x, -y, -z, w)
        self._kp, self._kd, self._tau_max = robot.kp, robot.kd, robot.torque_limit
        self._dt = self.settings.timestep
        self._chains = self._fk_chains()

    def _fk_chains(self) -> list[list[tuple[int | None, np.ndarray, np.ndarray, np.ndarray,
                                            np.ndarray]]]:
        """Per body, the URDF joints from the root: (role index or None, xyz, J, J K, J K²).

        J is the joint origin's rotation and K the cross-product matrix of its axis, so that the
        child frame is rotated by J R(q) = J + sin q (J K) + (1 - cos q) (J K²) (Rodrigues).
        """
        urdf = self.robot.urdf
        role = {j: i for i, j in enumerate(self.robot.joint_names)}
        parent_joint = {j.child: j for j in urdf.joints}
        chains = []
        for name in self._names:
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

    # -- per step ------------------------------------------------------------------------
    def reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Rebuild the world; joint angles (nj,), root link pose; at rest, t = 0; targets = q."""
        c, rid = self._client, self._rid
        if not self._fresh:
            with quiet_stdout():  # a rebuilt world prints PyBullet's banner
                self._build()
            rid = self._rid
        q = np.asarray(q, dtype=float)
        for j, angle in zip(self._jidx, q, strict=True):
            p.resetJointState(rid, j, float(angle), 0.0, physicsClientId=c)
        root_orn = _xyzw(np.asarray(base_quat, float))
        offset = _qrot(root_orn, self._base_com)
        com_pos = [float(base_pos[i]) + offset[i] for i in range(3)]
        p.resetBasePositionAndOrientation(rid, com_pos, _qmul(root_orn, self._base_orn),
                                          physicsClientId=c)
        p.resetBaseVelocity(rid, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=c)
        self._target = q.copy()
        self._k = 0
        self._js: tuple[np.ndarray, np.ndarray] | None = None
        self._pending: list[tuple[int, np.ndarray, np.ndarray | None]] = []
        self._applied = ExternalForces.empty()
        self._pre: _PreStep | None = None
        self._last: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._base_raw = None
        self._cache: Snapshot | None = None

    def set_targets(self, q_target: np.ndarray) -> None:
        """Servo targets (nj,), joint convention."""
        self._target = np.array(q_target, dtype=float)

    def apply_force(self, body: int, force: np.ndarray, point: np.ndarray | None = None) -> None:
        """Queue ``force`` (3,) at world ``point`` (default: the COM) for the next step."""
        self._pending.append((body, np.array(force, dtype=float),
                              None if point is None else np.array(point, dtype=float)))

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current joint angles and velocities (nj,), joint convention."""
        if self._js is None:
            states = p.getJointStates(self._rid, self._jidx, physicsClientId=self._client)
            self._js = (np.array([s[0] for s in states]), np.array([s[1] for s in states]))
        return self._js[0].copy(), self._js[1].copy()

    def step(self) -> None:
        """Servo torques from the current state, queued forces, one ``stepSimulation``."""
        c, rid = self._client, self._rid
        q, qd = self.joint_state()
        if not (np.isfinite(q).all() and np.isfinite(qd).all()):
            raise SimulationDivergedError(
                f"PyBullet state became non-finite at t = {self.time:.4f} s")
        tau = servo_torque(self._target, q, qd, self._kp, self._kd, self._tau_max)
        p.setJointMotorControlArray(rid, self._jidx, p.TORQUE_CONTROL, forces=tau.tolist(),
                                    physicsClientId=c)
        prepared = self._pre is not None and self._pre.k == self._k
        if not prepared:
            self._pre = None
            self._base_raw = p.getBasePositionAndOrientation(rid, physicsClientId=c)
        self._applied = self._write_forces() if self._pending else ExternalForces.empty()
        p.stepSimulation(physicsClientId=c)
        self._last = (q, qd, tau)
        self._k += 1
        self._fresh = False
        self._js = None
        self._cache = None

    def _write_forces(self) -> ExternalForces:
        """Apply the queued forces (world frame) at their points, the COM by default."""
        c, rid = self._client, self._rid
        bodies, points, forces = [], [], []
        for body, force, point in self._pending:
            link = self._links[body]
            if point is None:
                if link < 0:
                    point = np.array(p.getBasePositionAndOrientation(rid, physicsClientId=c)[0])
                else:
                    point = np.array(p.getLinkState(rid, link, computeForwardKinematics=1,
                                                    physicsClientId=c)[0])
            p.applyExternalForce(rid, link, force.tolist(), point.tolist(), p.WORLD_FRAME,
                                 physicsClientId=c)
            bodies.append(body)
            points.append(point)
            forces.append(force)
        self._pending.clear()
        return ExternalForces(np.array(bodies, int), np.array(points), np.array(forces))

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root link position (3,) and orientation (4,) wxyz."""
        raw = p.getBasePositionAndOrientation(self._rid, physicsClientId=self._client)
        pos, orn = self._root_from_com(raw)
        return np.array(pos), _wxyz(orn)

    def base_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root origin velocity and angular velocity, world (from the base COM's)."""
        raw = p.getBasePositionAndOrientation(self._rid, physicsClientId=self._client)
        bv, w = p.getBaseVelocity(self._rid, physicsClientId=self._client)
        pos, _ = self._root_from_com(raw)
        r = np.array(pos) - np.array(raw[0])
        w = np.array(w)
        return np.array(bv) + np.array([w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                                        w[0] * r[1] - w[1] * r[0]]), w

    def _root_from_com(self, raw: tuple) -> tuple:
        """Root link frame (pos, xyzw) from PyBullet's base COM frame pose."""
        orn = _qmul(raw[1], self._base_orn_inv)
        offset = _qrot(orn, self._base_com)
        pos = raw[0]
        return (pos[0] - offset[0], pos[1] - offset[1], pos[2] - offset[2]), orn

    @property
    def body_names(self) -> tuple[str, ...]:
        """URDF link names (links with an inertial): the root first, then PyBullet's order."""
        return self._names

    @property
    def time(self) -> float:
        """Simulated time since reset, s."""
        return self._k * self._dt

    # -- reading -------------------------------------------------------------------------
    def prepare_snapshot(self) -> None:
        """Read the body state before the next step (what ``snapshot()`` needs of it)."""
        c, rid = self._client, self._rid
        raw = p.getBasePositionAndOrientation(rid, physicsClientId=c)
        bv, w = p.getBaseVelocity(rid, physicsClientId=c)
        com, orn, lin, ang = self._read_bodies((*raw[0], *raw[1], *bv, *w))
        pos, quat = self._root_from_com(raw)
        r = (pos[0] - raw[0][0], pos[1] - raw[0][1], pos[2] - raw[0][2])
        base_lin = np.array([bv[0] + w[1] * r[2] - w[2] * r[1], bv[1] + w[2] * r[0] - w[0] * r[2],
                             bv[2] + w[0] * r[1] - w[1] * r[0]])
        self._pre = _PreStep(k=self._k, com=com, orn=orn, lin_vel=lin, ang_vel=ang,
                             base_pos=np.array(pos), base_quat=_wxyz(quat), base_lin_vel=base_lin,
                             base_ang_vel=np.array(w))
        self._base_raw = raw

    def _read_bodies(self, base: tuple[float, ...] | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """COM (n, 3), inertial-frame quaternions (n, 4) xyzw, COM velocities (n, 3), (n, 3).

        ``base``: the base row (COM position, quaternion, velocities) if already read. Only the
        COM (inertial) frames are used: getLinkStates' link frames ([4], [5]) are composed in
        single precision by the client.
        """
        c, rid = self._client, self._rid
        states = p.getLinkStates(rid, self._child_links, computeLinkVelocity=1,
                                 computeForwardKinematics=1, physicsClientId=c)
        rows = [(*s[0], *s[1], *s[6], *s[7]) for s in states]
        if self._has_base:
            if base is None:
                bpos, born = p.getBasePositionAndOrientation(rid, physicsClientId=c)
                bv, bw = p.getBaseVelocity(rid, physicsClientId=c)
                base = (*bpos, *born, *bv, *bw)
            rows.insert(0, base)
        a = np.array(rows)
        return a[:, 0:3], a[:, 3:7], a[:, 7:10], a[:, 10:13]

    def contacts(self) -> Contacts:
        """Robot–ground contacts of the step just taken, forces on the robot (world frame)."""
        pts = p.getContactPoints(bodyA=self._rid, bodyB=self._ground,
                                 physicsClientId=self._client)
        rows = [(pt[3], *pt[5], *pt[7], pt[9], pt[10], *pt[11], pt[12], *pt[13]) for pt in pts]
        if not rows:
            return Contacts.empty()
        a = np.array(rows)
        n = a[:, 4:7]
        force = a[:, 7:8] * n + a[:, 8:9] * a[:, 9:12] + a[:, 12:13] * a[:, 13:16]
        keep = np.any(force != 0.0, axis=1)
        if not keep.all():
            a, n, force = a[keep], n[keep], force[keep]
            if not len(a):
                return Contacts.empty()
        body = np.array([self._body_of_link[int(lk)] for lk in a[:, 0]], dtype=int)
        return Contacts(body, a[:, 1:4].copy(), n.copy(), force)

    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Link frame position (3,) and rotation (3, 3) at the start of the step just taken.

        That is the instant PyBullet's contact points refer to. After a prepared step it comes
        from the state read then; otherwise from the URDF kinematics at that step's joint
        angles and base pose (both kept by ``step``, so the plain path reads nothing more).
        """
        pre = self._pre
        if pre is not None and pre.k == self._k - 1:
            orn = _qmul(tuple(pre.orn[body]), self._inertial_inv[body])
            offset = _qrot(orn, self._inertial_com[body])
            pos = pre.com[body] - offset
            return pos, _quat_matrix(orn)
        if self._last is None:  # not stepped since reset: the current pose
            q = self.joint_state()[0]
            raw = p.getBasePositionAndOrientation(self._rid, physicsClientId=self._client)
        else:
            q, raw = self._last[0], self._base_raw
        pos, orn = self._root_from_com(raw)
        rot = _quat_matrix(orn)
        pos = np.array(pos)
        for role, xyz, jrot, jk, jk2 in self._chains[body]:
            pos = pos + rot @ xyz
            if role is None:
                rot = rot @ jrot
            else:
                angle = float(q[role])
                rot = rot @ (jrot + math.sin(angle) * jk + (1.0 - math.cos(angle)) * jk2)
        return pos, rot

    def snapshot(self) -> Snapshot:
        """The step just taken (see the module docstring); needs ``prepare_snapshot()`` first."""
        if self._cache is not None:
            return self._cache
        pre = self._pre
        if self._k == 0 or pre is None or pre.k != self._k - 1:
            raise LocoframeError(
                "PyBullet reports only the post-step state: call prepare_snapshot() before the "
                "step() whose snapshot() you want" + ("" if self._k else " (no step taken yet)"))
        _, _, lin1, ang1 = self._read_bodies()
        dt = self._dt
        rot = _quats_to_matrices(pre.orn)
        inertia = rot @ (self._inertia_diag[:, :, None] * np.swapaxes(rot, 1, 2))
        q, qd, tau = self._last
        snap = Snapshot(
            time=(self._k - 1) * dt, dt=dt, q=q.copy(), qd=qd.copy(), tau=tau.copy(),
            base_pos=pre.base_pos.copy(), base_quat=pre.base_quat.copy(),
            base_lin_vel=pre.base_lin_vel.copy(), base_ang_vel=pre.base_ang_vel.copy(),
            body_names=self._names,
            bodies=Bodies(mass=self._mass.copy(), com=pre.com.copy(), lin_vel=pre.lin_vel.copy(),
                          ang_vel=pre.ang_vel.copy(), inertia=inertia,
                          lin_acc=(lin1 - pre.lin_vel) / dt, ang_acc=(ang1 - pre.ang_vel) / dt),
            contacts=self.contacts(), external=self._applied,
        )
        frames = [self.link_pose(i) for i in range(len(self._names))]
        snap = replace(snap, link_pos=np.array([f[0] for f in frames]),
                       link_rot=np.array([f[1] for f in frames]))
        self._cache = snap
        return snap

    def describe(self) -> dict:
        """Engine, version, settings, and the servo implementation."""
        out = super().describe()
        out["servo"] = "explicit law applied as TORQUE_CONTROL torques (start-of-step state)"
        out["mode"] = "DIRECT"
        return out

    def close(self) -> None:
        """Disconnect the physics client."""
        if self._client is not None:
            if p.isConnected(physicsClientId=self._client):
                with quiet_stdout():  # PyBullet prints its build banner on disconnect
                    p.disconnect(physicsClientId=self._client)
            self._client = None

    def __del__(self) -> None:
        with contextlib.suppress(Exception):  # interpreter shutdown: pybullet may be gone
            self.close()

