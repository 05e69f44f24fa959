"""DART backend: the robot's URDF through ``DartLoader`` (free root joint), a ground box.

Servos are explicit: each step applies tau = clip(kp (q* - q) - kd qd, ±tau_max) as joint forces
(FORCE actuators), computed from the state at the start of the step. DART's own joint damping,
springs, Coulomb friction and velocity limits are switched off so nothing else acts on the joints;
position limits are enforced (``setLimitEnforcement(True)`` with the velocity limits set to ±inf:
DART would otherwise also enforce the URDF ``velocity`` limit as a constraint).

Timing: DART reports the post-step state (semi-implicit Euler: v_{k+1} from the forces and
constraint impulses at q_k, then q_{k+1} = q_k + dt v_{k+1}); the contacts of
``getLastCollisionResult()`` were detected at q_k. ``prepare_snapshot()`` therefore reads the
pre-step body state; ``snapshot()`` after the step adds the post-step velocities and the contacts.
The snapshot's link frames are those of q_k too; ``link_pose`` (no snapshot needed) evaluates
the link pose at q_k on an auxiliary copy of the skeleton.

Determinism: every ``reset`` builds a fresh world from clones of the loaded skeletons, so no
solver or collision cache survives from one episode to the next.
"""

from __future__ import annotations

import numpy as np

from locoframe.backend import Capabilities, Contacts
from locoframe.backend_core import BackendCore, PreStep
from locoframe.errors import ModelLoadError
from locoframe.robot import Robot
from locoframe.rotations import quat_to_matrix
from locoframe.world import BOXES_CHANGE, FRICTION_CHANGE, GRAVITY_CHANGE, World
from locoframe_dart.contact_constraint import _CONTACT
from locoframe_dart.contacts import decode_contacts
from locoframe_dart.engine import dartpy
from locoframe_dart.rotations import _quat_from_rotvec, _rotvec_from_quat
from locoframe_dart.settings import DartSettings
from locoframe_dart.world import (
    GROUND_SIZE,
    choose_detector,
    configure_skeleton,
    make_ground,
    make_world,
    robot_friction,
    world_gravity,
)

__all__ = ["DEFAULT_LINK_MASS", "GROUND_SIZE", "DartBackend", "DartSettings"]

_WORLD = dartpy.dynamics.Frame.World()
#: Links without <inertial>: DART would give them 1 kg; this keeps them (nearly) massless.
DEFAULT_LINK_MASS = 1e-9  # kg


class DartBackend(BackendCore):
    """DART (``dartpy``)."""

    name = "dart"
    distribution = "locoframe-dart"
    model_formats = ("urdf", "mjcf")  # MJCF as locoframe's URDF of it (locoframe.model)
    Settings = DartSettings
    settings: DartSettings
    #: every change rebuilds the templates each reset clones; gravity and friction also act
    #: at once
    capabilities = Capabilities(
        engine_joint_torques=True,
        world_changes=frozenset({GRAVITY_CHANGE, FRICTION_CHANGE, BOXES_CHANGE}))

    @classmethod
    def engine_version(cls) -> str:
        """dartpy's version."""
        return str(dartpy.__version__)

    # -- loading -------------------------------------------------------------------------
    def load(self, robot: Robot, world: World | None = None) -> None:
        """Parse the URDF once (free root joint) and build the world around a copy of it."""
        self.robot = robot
        self.base_world = self.world = world or World()
        loader = dartpy.utils.DartLoader()
        opts = loader.getOptions()
        opts.mDefaultRootJointType = dartpy.utils.DartLoaderRootJointType.FLOATING
        opts.mDefaultInertia = dartpy.dynamics.Inertia(
            DEFAULT_LINK_MASS, np.zeros(3), DEFAULT_LINK_MASS * 1e-3 * np.eye(3))
        loader.setOptions(opts)
        # ``auto`` is resolved per robot, and the settings record the detector that runs
        self._asked = getattr(self, "_asked", self.settings)
        self.settings = self._asked.model_copy(
            update={"collision_detector": choose_detector(self._asked, robot)})
        path = robot.engine_urdf_path  # a URDF normalised for engines (locoframe.model)
        try:
            skel = loader.parseSkeleton(str(path))
        except Exception as exc:
            raise ModelLoadError(f"{path}: DART cannot load it: {exc}") from exc
        if skel is None:
            raise ModelLoadError(f"{path}: DART cannot load it (see its log)")
        root = skel.getRootBodyNode()
        if root.getName() != robot.urdf.root or skel.getRootJoint().getType() != "FreeJoint":
            raise ModelLoadError(f"{robot.urdf_path}: DART's root is {root.getName()!r} with a "
                                 f"{skel.getRootJoint().getType()}, want {robot.urdf.root!r} free")
        configure_skeleton(skel, self.settings, robot_friction(self.settings, self.world))
        self._servo = self._use_servo(robot).model
        if self._servo == "velocity-limited":  # DART's servo motors: velocity constraints
            for name, tau_max in zip(robot.joint_names, robot.torque_limit, strict=True):
                joint = skel.getJoint(name)
                joint.setActuatorType(dartpy.dynamics.ActuatorType.SERVO)
                joint.setForceLowerLimit(0, -float(tau_max))
                joint.setForceUpperLimit(0, float(tau_max))
        self._template = skel
        self._ground_template = make_ground(self.settings, self.world)
        self._aux = skel.clone()  # kinematics at other instants; never simulated
        self._names = tuple(bn.getName() for bn in skel.getBodyNodes())
        self._dofs = np.array([skel.getJoint(j).getIndexInSkeleton(0)
                               for j in robot.joint_names])
        self._ndof = skel.getNumDofs()
        self._mass = np.array([bn.getMass() for bn in skel.getBodyNodes()])
        self._moment = np.array([bn.getInertia().getMoment() for bn in skel.getBodyNodes()])
        self._forces = np.zeros(self._ndof)
        self._targets = np.zeros(len(self._dofs))
        self.reset(robot.standing_joints, np.array([0.0, 0.0, 1.0]), np.array([1.0, 0, 0, 0]))

    def _build_world(self) -> None:
        """A fresh world holding fresh clones of the robot and the ground."""
        s = self.settings
        self._contact_params = (s.contact_erp, s.contact_cfm, s.contact_error_allowance)
        _CONTACT.apply(self._contact_params)
        world = make_world(s, self.world)
        skel = self._template.clone()
        ground = self._ground_template.clone()
        world.addSkeleton(skel)
        world.addSkeleton(ground)
        self.dart_world = world
        self.skel = skel
        self._bodies = list(skel.getBodyNodes())
        # Contacts name their shapes; dartpy hands back the same Python object for a shape
        # that is alive, so the shapes are kept here and looked up by identity (fast).
        self._shapes = [sn.getShape() for bn in self._bodies for sn in bn.getShapeNodes()]
        self._shape_body = {id(sn.getShape()): i for i, bn in enumerate(self._bodies)
                            for sn in bn.getShapeNodes()}
        self._ground_skel = ground
        self._ground_shapes = [sn.getShape() for sn in ground.getBodyNode(0).getShapeNodes()]
        self._ground_ids = frozenset(id(g) for g in self._ground_shapes)

    def _engine_world(self, world: World) -> None:
        """The templates rebuilt with ``world`` (every reset clones them); with the same boxes,
        gravity and friction also in the running world, at once."""
        same_boxes = world.boxes == self.world.boxes
        self.world = world
        friction = robot_friction(self.settings, world)
        configure_skeleton(self._template, self.settings, friction)
        self._ground_template = make_ground(self.settings, world)
        if same_boxes and getattr(self, "skel", None) is not None:
            self.dart_world.setGravity(world_gravity(world))
            configure_skeleton(self.skel, self.settings, friction)
            new = self._ground_template.getBodyNode(0).getShapeNodes()
            for live, sn in zip(self._ground_skel.getBodyNode(0).getShapeNodes(), new,
                                strict=True):
                live.getDynamicsAspect().setFrictionCoeff(
                    sn.getDynamicsAspect().getFrictionCoeff())

    # -- engine primitives ---------------------------------------------------------------
    def _engine_reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """A fresh world (determinism: docs/engines.md §4), the robot placed at rest."""
        self._build_world()
        pos = np.zeros(self._ndof)
        pos[0:3] = _rotvec_from_quat(base_quat)
        pos[3:6] = base_pos
        pos[self._dofs] = q
        self.skel.setPositions(pos)
        self.skel.setVelocities(np.zeros(self._ndof))
        self._targets = q.copy()
        self._q = self.skel.getPositions()
        self._v = self.skel.getVelocities()
        self._q_pre: np.ndarray | None = None  # generalised positions at the last step's start
        self._tau = np.zeros(len(self._dofs))

    def set_targets(self, q_target: np.ndarray) -> None:
        """Servo targets (nj,), joint convention."""
        self._targets[:] = q_target

    def _engine_step(self) -> None:
        """One world step with the core's servo law (``_servo_command``: the target screen,
        then torques or velocity commands) on the state at its start (DART would zero NaN
        accelerations, the law clip Inf: the screen refuses both first)."""
        q, v = self._q, self._v
        command = self._servo_command(self._targets, q[self._dofs], v[self._dofs])
        self._forces[self._dofs] = command
        if self._servo == "velocity-limited":
            self.skel.setCommands(self._forces)
            tau = None
        else:
            tau = command
            self.skel.setForces(self._forces)
        if _CONTACT.active != self._contact_params:  # another backend in this process
            _CONTACT.apply(self._contact_params)
        self.dart_world.step()
        if tau is None:  # the servo motors' impulses over the step
            tau = self._servo_torques()
        self._q_pre, self._tau = q, tau
        self._q = self.skel.getPositions()
        self._v = self.skel.getVelocities()

    def _servo_torques(self) -> np.ndarray:
        """The servo motors' torques of the step just taken: their constraint impulses / dt."""
        names = self._robot().joint_names
        return np.array([self.skel.getJoint(n).getConstraintImpulse(0) for n in names]
                        ) / self.dt

    def _engine_health(self) -> tuple[np.ndarray, float]:
        return self._v, self._q[5]

    def _engine_forces(self, pending: list[tuple[int, np.ndarray, np.ndarray | None]]
                       ) -> np.ndarray:
        """External forces on the bodies (DART clears them in ``world.step``)."""
        points = []
        for body, force, point in pending:
            bn = self._bodies[body]
            if point is None:
                p = bn.getCOM()
                offset = bn.getLocalCOM()
            else:
                p = point
                tf = bn.getWorldTransform()
                offset = tf.rotation().T @ (p - tf.translation())
            bn.addExtForce(force, offset, False, True)
            points.append(np.array(p, dtype=float))
        return np.array(points)

    def _read_pre_step(self) -> PreStep:
        """The pre-step body state a snapshot needs (about 0.1 ms)."""
        n = len(self._bodies)
        com = np.empty((n, 3))
        pos = np.empty((n, 3))
        rot = np.empty((n, 3, 3))
        lin = np.empty((n, 3))
        ang = np.empty((n, 3))
        world = _WORLD
        for i, bn in enumerate(self._bodies):
            com[i] = bn.getCOM()
            tf = bn.getTransform(world, world)
            pos[i] = tf.translation()
            rot[i] = tf.rotation()
            vel = bn.getCOMSpatialVelocity(world, world)  # [angular, COM linear], world
            ang[i] = vel[:3]
            lin[i] = vel[3:]
        q, v = self._q, self._v
        return PreStep(
            k=self._k, q=q[self._dofs], qd=v[self._dofs], base_pos=q[3:6].copy(),
            base_quat=_quat_from_rotvec(q[0:3]),
            base_lin_vel=np.array(self._bodies[0].getLinearVelocity(), dtype=float),
            base_ang_vel=ang[0].copy(), com=com, lin_vel=lin, ang_vel=ang,
            inertia=rot @ self._moment @ np.swapaxes(rot, 1, 2), link_pos=pos, link_rot=rot)

    def _read_body_velocities(self) -> tuple[np.ndarray, np.ndarray]:
        n = len(self._bodies)
        vel1 = np.empty((n, 6))
        world = _WORLD
        for i, bn in enumerate(self._bodies):
            vel1[i] = bn.getCOMSpatialVelocity(world, world)
        return vel1[:, 3:], vel1[:, :3]

    def _read_torques(self) -> np.ndarray:
        return self._tau.copy()

    def _read_masses(self) -> np.ndarray:
        return self._mass.copy()

    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Link frame (3,), (3, 3) at the step's start, from DART's own kinematics on the
        auxiliary skeleton: about 5x cheaper than the core's Python forward kinematics, and
        equal to it within 1e-12 (conformance suite)."""
        self._aux.setPositions(self._q if self._q_pre is None else self._q_pre)
        tf = self._aux.getBodyNode(body).getWorldTransform()
        return np.array(tf.translation(), dtype=float), np.array(tf.rotation(), dtype=float)

    def foot_contacts(self, bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Contacts on ``bodies``: body (k,), position (k, 3), normal force (k,) N, reading
        only the point and force · normal of those bodies' contacts (the signs cancel)."""
        wanted, ground, shape_body = set(bodies), self._ground_ids, self._shape_body
        owner, pos, fn = [], [], []
        for c in self.dart_world.getLastCollisionResult().getContacts():
            s1 = id(c.collisionObject1.getShape())
            s2 = id(c.collisionObject2.getShape())
            b = shape_body.get(s1, -1) if s2 in ground else (
                shape_body.get(s2, -1) if s1 in ground else -1)
            if b in wanted:
                owner.append(b)
                pos.append(c.point)
                fn.append(float(np.dot(c.force, c.normal)))
        if not owner:
            return np.zeros(0, int), np.zeros((0, 3)), np.zeros(0)
        return np.array(owner), np.array(pos, dtype=float), np.array(fn)

    def _link_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint angles and root pose at the start of the step just taken (now, if none)."""
        q = self._q if self._q_pre is None else self._q_pre
        return q[self._dofs], q[3:6], quat_to_matrix(_quat_from_rotvec(q[0:3]))

    # -- cheap reads ---------------------------------------------------------------------
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current (post-step) joint angles and velocities."""
        return self._q[self._dofs], self._v[self._dofs]

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root link position (3,) and orientation (4,) wxyz."""
        return self._q[3:6].copy(), _quat_from_rotvec(self._q[0:3])

    def base_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root origin velocity and angular velocity, world."""
        root = self.skel.getRootBodyNode()
        return (np.asarray(root.getLinearVelocity(), float).copy(),
                np.asarray(root.getAngularVelocity(), float).copy())

    @property
    def body_names(self) -> tuple[str, ...]:
        """Link names, in snapshot order."""
        return self._names

    def contacts(self) -> Contacts:
        """Robot–ground contacts of the step just taken, forces on the robot (world frame)."""
        return decode_contacts(self.dart_world.getLastCollisionResult(), self._shape_body,
                               self._ground_ids)

    def describe(self) -> dict:
        """Engine, version, settings, and the servo and limit implementation; no side effects:
        the contact parameters are this backend's (DART accepted them when they were applied,
        ``contact_constraint``), whatever another DART backend in the process set since."""
        out = super().describe()
        out["servo"] = (
            "velocity-limited: DART's SERVO actuators (velocity constraints), command "
            "clip(P (q* - q), ±v_max) of the step's start, force limits ±tau_max"
            if self._servo == "velocity-limited" else
            "pd: explicit law applied as joint forces (FORCE actuators)")
        out["joint_limits"] = "position limits enforced; velocity limits, damping, springs off"
        out["ground"] = (f"box {list(GROUND_SIZE)} m, top face z = 0"
                         if self.settings.ground_shape == "box" else "plane z = 0")
        out["contact_constraint"] = dict(zip(("erp", "cfm", "allowance"), self._contact_params,
                                             strict=True))
        joint = dartpy.constraint.JointConstraint
        out["joint_limit_constraint"] = {"erp": joint.getErrorReductionParameter(),
                                         "cfm": joint.getConstraintForceMixing(),
                                         "allowance": joint.getErrorAllowance()}
        return out

    def close(self) -> None:
        """Drop the world (DART frees it with the last reference)."""
        self.dart_world = None
        self.skel = None
        self._bodies = []

    def engine_joint_torques(self) -> np.ndarray:
        """Joint torques DART applied during the step just taken, from its forward dynamics.

        ``getForces()`` is cleared by ``world.step``; what stays is the spatial force each joint
        transmitted to its child body in the articulated-body pass at the step's start
        (``getBodyForce``, child frame), whose projection on the joint's motion subspace
        (``getRelativeJacobian``) is the joint force that pass applied: the servo torque, plus
        damping, spring or friction forces were any on. Joint-limit and contact impulses come in
        the separate impulse pass and are not included.
        """
        names = self._robot().joint_names
        out = np.empty(len(names))
        for i, name in enumerate(names):
            joint = self.skel.getJoint(name)
            axis = np.asarray(joint.getRelativeJacobian(), dtype=float)[:, 0]
            out[i] = axis @ np.asarray(joint.getChildBodyNode().getBodyForce(), dtype=float)
        return out
