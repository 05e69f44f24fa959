"""PyBullet backend: the robot's URDF as a floating-base multibody on a ground plane, DIRECT mode.

Loading follows the engine notes: ``URDF_USE_INERTIA_FROM_FILE``, the default velocity motors
disabled, the default link damping removed, self-collision off. PyBullet's base pose and velocity
refer to the base's COM (inertial) frame; this backend converts them to the root link frame.

Servos (locoframe.servo). ``pd``: the law tau = clip(kp (q* - q) - kd qd, ±tau_max) is evaluated
here from the joint state at the start of each step and applied as ``TORQUE_CONTROL`` torques
for that one step. ``velocity-limited``: the velocity command clip(P (q* - q), ±v_max) of the
step's start goes to Bullet's own ``VELOCITY_CONTROL`` motors with force ±tau_max: a velocity
constraint in Bullet's solver, reached within the torque limit, which is this law.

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
from typing import Any

import numpy as np

from locoframe.backend import Capabilities, Contacts
from locoframe.backend_core import MAX_ROOT_SPEED, BackendCore, PreStep, rotation_inertia
from locoframe.errors import ModelLoadError
from locoframe.physics import base_frame_motion, contact_joint_torques
from locoframe.quiet import quiet_stdout
from locoframe.robot import Robot
from locoframe.rotations import cross, quat_to_matrix
from locoframe.world import BOXES_CHANGE, FRICTION_CHANGE, GRAVITY_CHANGE, World
from locoframe_pybullet.bodies import read_bodies, write_forces
from locoframe_pybullet.contacts import decode_contacts, has_force
from locoframe_pybullet.engine import p
from locoframe_pybullet.kinematics import link_from_com, root_from_com
from locoframe_pybullet.quaternions import (
    _qmul,
    _qrot,
    _quat_matrix,
    _quats_to_matrices,
    _wxyz,
    _xyzw,
)
from locoframe_pybullet.settings import PybulletSettings
from locoframe_pybullet.world import build_world, link_name, set_gravity, set_ground_friction

__all__ = ["PybulletBackend", "PybulletSettings"]


class PybulletBackend(BackendCore):
    """PyBullet (``pybullet``, DIRECT mode, one physics client per backend)."""

    name = "pybullet"
    distribution = "locoframe-pybullet"
    model_formats = ("urdf", "mjcf")  # MJCF as locoframe's URDF of it (locoframe.model)
    Settings = PybulletSettings
    settings: PybulletSettings
    #: gravity and friction change at once; boxes rebuild the world. ``engine_joint_torques``
    #: needs every movable joint of the model to have a role (narrowed at load).
    capabilities = Capabilities(
        engine_joint_torques=True,
        world_changes=frozenset({GRAVITY_CHANGE, FRICTION_CHANGE, BOXES_CHANGE}),
        renderers=("tiny",))

    @classmethod
    def engine_version(cls) -> str:
        """PyBullet's version (the distribution's, with Bullet's API version)."""
        from importlib.metadata import version

        return f"{version('pybullet')} (API {p.getAPIVersion()})"

    def __init__(self, settings: PybulletSettings | dict[str, Any] | None = None):
        super().__init__(settings)
        self._client: int | None = None
        cap = self.settings.max_joint_velocity  # Bullet clamps every coordinate speed to it
        self._velocity_cap = cap if cap >= MAX_ROOT_SPEED else None

    # -- loading -------------------------------------------------------------------------
    def load(self, robot: Robot, world: World | None = None) -> None:
        """Connect (DIRECT), build the world and index the robot's links and joints."""
        self.robot = robot
        self.base_world = self.world = world or World()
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
        self._ground, self._rid = build_world(self._client, self.settings, self.robot,
                                              self.world)
        self._fresh = True  # built, not stepped yet

    def _engine_world(self, world: World) -> None:
        """Gravity and friction at once; other boxes: the world rebuilt (then ``reset``
        before stepping, as after ``load``)."""
        if world.boxes != self.world.boxes:
            self.world = world
            with quiet_stdout():
                self._build()
            return
        set_gravity(self._client, world)
        set_ground_friction(self._client, self._ground, self.settings, world)

    def _link_name(self, link: int) -> str:
        return link_name(self._client, self._rid, link)

    def _index(self) -> None:
        """Link and joint indices, masses, inertias and the FK chains (fixed for the robot)."""
        c, rid, robot = self._client, self._rid, self.robot
        if self._link_name(-1) != robot.urdf.root:
            raise ModelLoadError(f"{robot.urdf_path}: PyBullet's base link is "
                                 f"{self._link_name(-1)!r}, not the URDF root {robot.urdf.root!r}")
        nlinks = p.getNumJoints(rid, physicsClientId=c)
        info = [p.getJointInfo(rid, j, physicsClientId=c) for j in range(nlinks)]
        joint_of = {row[1].decode(): j for j, row in enumerate(info)}
        self._jidx = [joint_of[name] for name in robot.joint_names]
        role_of = {j: i for i, j in enumerate(self._jidx)}
        movable = [j for j, row in enumerate(info) if row[2] != p.JOINT_FIXED]
        # Bullet's inverse dynamics takes every movable joint: the roles must be all of them
        self._dof_roles = [role_of[j] for j in movable] if set(movable) == set(role_of) else None
        self._movable = movable
        self.capabilities = type(self).capabilities if self._dof_roles is not None else (
            type(self).capabilities.without("engine_joint_torques"))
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
        self._servo = self._use_servo(robot).model
        self._forces_max = robot.torque_limit.tolist()

    # -- engine primitives ---------------------------------------------------------------
    def _engine_reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Rebuild the world (determinism: docs/engines.md §3), then place the robot at rest."""
        c = self._client
        if not self._fresh:
            with quiet_stdout():  # a rebuilt world prints PyBullet's banner
                self._build()
        rid = self._rid
        for j, angle in zip(self._jidx, q, strict=True):
            p.resetJointState(rid, j, float(angle), 0.0, physicsClientId=c)
        root_orn = _xyzw(base_quat)
        offset = _qrot(root_orn, self._base_com)
        com_pos = [float(base_pos[i]) + offset[i] for i in range(3)]
        p.resetBasePositionAndOrientation(rid, com_pos, _qmul(root_orn, self._base_orn),
                                          physicsClientId=c)
        p.resetBaseVelocity(rid, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=c)
        self._target = q.copy()
        self._js: tuple[np.ndarray, np.ndarray] | None = None
        self._raw: tuple | None = None  # base COM pose now (read at most once per step)
        self._last: tuple[np.ndarray, np.ndarray, np.ndarray, tuple] | None = None

    def set_targets(self, q_target: np.ndarray) -> None:
        """Servo targets (nj,), joint convention."""
        self._target[:] = q_target

    def _engine_step(self) -> None:
        """The core's servo law (``_servo_command``: the target screen, then torques or velocity
        commands) on the state at the step's start, one ``stepSimulation``."""
        c, rid = self._client, self._rid
        q, qd = self._joint_state()
        command = self._servo_command(self._target, q, qd)
        if self._servo == "velocity-limited":
            p.setJointMotorControlArray(rid, self._jidx, p.VELOCITY_CONTROL,
                                        targetVelocities=command.tolist(),
                                        forces=self._forces_max, physicsClientId=c)
            tau = None  # the motors' torques, read after the step
        else:
            tau = command
            p.setJointMotorControlArray(rid, self._jidx, p.TORQUE_CONTROL,
                                        forces=tau.tolist(), physicsClientId=c)
        raw = self._base_raw()
        p.stepSimulation(physicsClientId=c)
        if tau is None:
            states = p.getJointStates(rid, self._jidx, physicsClientId=c)
            tau = np.array([st[3] for st in states])
            self._js = (np.array([st[0] for st in states]), np.array([st[1] for st in states]))
            self._last = (q, qd, tau, raw)
            self._fresh = False
            self._raw = None
            return
        self._last = (q, qd, tau, raw)
        self._fresh = False
        self._js = None
        self._raw = None

    def _engine_health(self) -> tuple[np.ndarray, float]:
        return self._joint_state()[1], self._base_raw()[0][2]

    def _engine_forces(self, pending: list[tuple[int, np.ndarray, np.ndarray | None]]
                       ) -> np.ndarray:
        """Apply the forces (world frame) at their points, the COM by default."""
        return write_forces(self._client, self._rid, self._links, pending)

    def _joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        if self._js is None:
            states = p.getJointStates(self._rid, self._jidx, physicsClientId=self._client)
            self._js = (np.array([s[0] for s in states]), np.array([s[1] for s in states]))
        return self._js

    def _base_raw(self) -> tuple:
        if self._raw is None:
            self._raw = p.getBasePositionAndOrientation(self._rid, physicsClientId=self._client)
        return self._raw

    def _read_pre_step(self) -> PreStep:
        """The body state before the step (COM frames, converted to link frames)."""
        c, rid = self._client, self._rid
        raw = self._base_raw()
        bv, w = p.getBaseVelocity(rid, physicsClientId=c)
        com, orn, lin, ang = self._read_bodies((*raw[0], *raw[1], *bv, *w))
        pos, quat = self._root_from_com(raw)
        r = (pos[0] - raw[0][0], pos[1] - raw[0][1], pos[2] - raw[0][2])
        base_lin = np.array([bv[0] + w[1] * r[2] - w[2] * r[1], bv[1] + w[2] * r[0] - w[0] * r[2],
                             bv[2] + w[0] * r[1] - w[1] * r[0]])
        frames = [link_from_com(com[i], tuple(orn[i]), self._inertial_inv[i],
                                self._inertial_com[i]) for i in range(len(self._names))]
        q, qd = self._joint_state()
        return PreStep(k=self._k, q=q.copy(), qd=qd.copy(), base_pos=np.array(pos),
                       base_quat=_wxyz(quat), base_lin_vel=base_lin, base_ang_vel=np.array(w),
                       com=com, lin_vel=lin, ang_vel=ang,
                       inertia=rotation_inertia(_quats_to_matrices(orn), self._inertia_diag),
                       link_pos=np.array([f[0] for f in frames]),
                       link_rot=np.array([f[1] for f in frames]))

    def _read_body_velocities(self) -> tuple[np.ndarray, np.ndarray]:
        _, _, lin, ang = self._read_bodies()
        return lin, ang

    def _read_torques(self) -> np.ndarray:
        if self._last is None:
            return np.zeros(len(self._jidx))
        return self._last[2].copy()

    def _read_masses(self) -> np.ndarray:
        return self._mass.copy()

    def _link_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint angles and root pose at the start of the step just taken (kept by the step),
        or now if none was taken: the instant PyBullet's contact points refer to."""
        if self._last is None:
            q, raw = self._joint_state()[0], self._base_raw()
        else:
            q, raw = self._last[0], self._last[3]
        pos, orn = self._root_from_com(raw)
        return q, np.array(pos), _quat_matrix(orn)

    # -- cheap reads ---------------------------------------------------------------------
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current joint angles and velocities (nj,), joint convention."""
        q, qd = self._joint_state()
        return q.copy(), qd.copy()

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root link position (3,) and orientation (4,) wxyz."""
        pos, orn = self._root_from_com(self._base_raw())
        return np.array(pos), _wxyz(orn)

    def base_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root origin velocity and angular velocity, world (from the base COM's)."""
        raw = self._base_raw()
        bv, w = p.getBaseVelocity(self._rid, physicsClientId=self._client)
        pos, _ = self._root_from_com(raw)
        r = np.array(pos) - np.array(raw[0])
        w = np.array(w)
        return np.array(bv) + np.array([w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                                        w[0] * r[1] - w[1] * r[0]]), w

    def _root_from_com(self, raw: tuple) -> tuple:
        """Root link frame (pos, xyzw) from PyBullet's base COM frame pose."""
        return root_from_com(raw, self._base_orn_inv, self._base_com)

    @property
    def body_names(self) -> tuple[str, ...]:
        """URDF link names (links with an inertial): the root first, then PyBullet's order."""
        return self._names

    def _read_bodies(self, base: tuple[float, ...] | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """COM (n, 3), inertial-frame quaternions (n, 4) xyzw, COM velocities (n, 3), (n, 3)."""
        return read_bodies(self._client, self._rid, self._child_links, self._has_base, base)

    def contacts(self) -> Contacts:
        """Robot–ground contacts of the step just taken, forces on the robot (world frame)."""
        pts = p.getContactPoints(bodyA=self._rid, bodyB=self._ground,
                                 physicsClientId=self._client)
        return decode_contacts(pts, self._body_of_link)

    def contact_bodies(self) -> frozenset[int]:
        """Bodies touching the ground in the step just taken: the links of the points with a
        force, as ``contacts()`` keeps them, without decoding the forces (the sampler's
        contact windows; conformance suite: equal to ``contacts().body`` every step)."""
        pts = p.getContactPoints(bodyA=self._rid, bodyB=self._ground,
                                 physicsClientId=self._client)
        link = self._body_of_link
        return frozenset(link[pt[3]] for pt in pts if has_force(pt))

    def foot_contacts(self, bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Contacts on ``bodies`` (one ``getContactPoints`` per link): body (k,), position on the
        robot (k, 3), normal force (k,) N; points without force are dropped, as in
        ``contacts()``."""
        rows = []
        for b in bodies:
            pts = p.getContactPoints(bodyA=self._rid, bodyB=self._ground,
                                     linkIndexA=self._links[b], physicsClientId=self._client)
            rows += [(b, *pt[5], pt[9]) for pt in pts if has_force(pt)]
        if not rows:
            return np.zeros(0, int), np.zeros((0, 3)), np.zeros(0)
        a = np.array(rows)
        return a[:, 0].astype(int), a[:, 1:4], a[:, 4]

    def describe(self) -> dict:
        """Engine, version, settings, and the servo implementation."""
        out = super().describe()
        out["servo"] = (
            "velocity-limited: Bullet's VELOCITY_CONTROL motors, target clip(P (q* - q), "
            "±v_max) of the step's start, force ±tau_max"
            if self._servo == "velocity-limited" else
            "pd: explicit law applied as TORQUE_CONTROL torques (start-of-step state)")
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

    def engine_joint_torques(self) -> np.ndarray:
        """Joint torques PyBullet applied during the step just taken, by Bullet's own inverse
        dynamics of the measured motion; needs a prepared step, like ``snapshot()``.

        ``getJointState``'s appliedJointMotorTorque reports only the POSITION/VELOCITY motors
        (0 under TORQUE_CONTROL). So ``calculateInverseDynamics`` (btInverseDynamics, separate
        from the Featherstone solver that steps) is evaluated at the step's start state with the
        accelerations (u_{k+1} - u_k) / dt the semi-implicit step produced: every generalised
        force that acted. The contacts' share (:func:`locoframe.physics.contact_joint_torques`)
        is then taken off. Bullet's floating-base entry gets the base orientation wrong (its
        quaternion-to-Euler conversion), so the base is passed at the identity with its motion
        in its (COM) frame (:func:`locoframe.physics.base_frame_motion`). A joint-limit impulse
        or the max_joint_velocity clamp during the step would show up here too.
        """
        if self._dof_roles is None:
            raise self._refuse("engine_joint_torques")
        snap = self.snapshot()
        c, rid, dof_roles = self._client, self._rid, self._dof_roles
        x, y, z, w = self._base_orn
        root_rot = quat_to_matrix(snap.base_quat)
        rot = root_rot @ quat_to_matrix(np.array([w, x, y, z]))  # base COM frame, step start
        w0 = snap.base_ang_vel
        v0 = snap.base_lin_vel + cross(w0, root_rot @ np.asarray(self._base_com, dtype=float))
        v1, w1 = (np.asarray(a, dtype=float) for a in
                  p.getBaseVelocity(rid, physicsClientId=c))
        qd1 = np.array([s[1] for s in p.getJointStates(rid, self._movable, physicsClientId=c)])
        dt = snap.dt
        base_u, base_a = base_frame_motion(rot, w0, v0, w1, v1, dt, self.gravity)
        q0, qd0 = snap.q[dof_roles], snap.qd[dof_roles]
        gen = p.calculateInverseDynamics(
            rid, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, *q0], [*base_u, *qd0],
            [*base_a, *((qd1 - qd0) / dt)], physicsClientId=c)
        tau = np.empty(len(dof_roles))
        tau[dof_roles] = gen[6:]
        return tau - contact_joint_torques(snap, self._robot())
