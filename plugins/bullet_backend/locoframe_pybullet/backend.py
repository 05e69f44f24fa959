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
from dataclasses import replace
from typing import Any

import numpy as np

from locoframe.backend import Backend, Bodies, Contacts, ExternalForces, Snapshot
from locoframe.errors import LocoframeError, ModelLoadError, SimulationDivergedError
from locoframe.quiet import quiet_stdout
from locoframe.robot import Robot
from locoframe.servo import servo_torque
from locoframe_pybullet.bodies import _PreStep, read_bodies, write_forces
from locoframe_pybullet.contacts import decode_contacts
from locoframe_pybullet.engine import p
from locoframe_pybullet.kinematics import chain_pose, fk_chains, link_from_com, root_from_com
from locoframe_pybullet.quaternions import (
    _qmul,
    _qrot,
    _quat_matrix,
    _quats_to_matrices,
    _wxyz,
    _xyzw,
)
from locoframe_pybullet.settings import PybulletSettings
from locoframe_pybullet.world import build_world, link_name

__all__ = ["PybulletBackend", "PybulletSettings"]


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
        self._ground, self._rid = build_world(self._client, self.settings, self.robot)
        self._fresh = True  # built, not stepped yet

    def _link_name(self, link: int) -> str:
        return link_name(self._client, self._rid, link)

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
        self._chains = fk_chains(self.robot, self._names)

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
        applied = write_forces(self._client, self._rid, self._links, self._pending)
        self._pending.clear()
        return applied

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
        return root_from_com(raw, self._base_orn_inv, self._base_com)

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

        ``base``: the base row (COM position, quaternion, velocities) if already read (see
        :func:`~locoframe_pybullet.bodies.read_bodies`).
        """
        return read_bodies(self._client, self._rid, self._child_links, self._has_base, base)

    def contacts(self) -> Contacts:
        """Robot–ground contacts of the step just taken, forces on the robot (world frame)."""
        pts = p.getContactPoints(bodyA=self._rid, bodyB=self._ground,
                                 physicsClientId=self._client)
        return decode_contacts(pts, self._body_of_link)

    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Link frame position (3,) and rotation (3, 3) at the start of the step just taken.

        That is the instant PyBullet's contact points refer to. After a prepared step it comes
        from the state read then; otherwise from the URDF kinematics at that step's joint
        angles and base pose (both kept by ``step``, so the plain path reads nothing more).
        """
        pre = self._pre
        if pre is not None and pre.k == self._k - 1:
            return link_from_com(pre.com[body], tuple(pre.orn[body]), self._inertial_inv[body],
                                 self._inertial_com[body])
        if self._last is None:  # not stepped since reset: the current pose
            q = self.joint_state()[0]
            raw = p.getBasePositionAndOrientation(self._rid, physicsClientId=self._client)
        else:
            q, raw = self._last[0], self._base_raw
        pos, orn = self._root_from_com(raw)
        rot = _quat_matrix(orn)
        return chain_pose(np.array(pos), rot, self._chains[body], q)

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
