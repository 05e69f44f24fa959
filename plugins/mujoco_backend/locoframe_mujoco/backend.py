"""MuJoCo backend: the robot's URDF through MjSpec, a free joint on the root link, a floor plane
(and the world's static boxes: geoms of the world body; docs/physics.md §5).

Servos (locoframe.servo). ``pd``: MuJoCo position actuators (gain kp, bias -kp q - kv qd, force
range ±tau_max), which with the Euler integrator and no joint damping is exactly the servo law
tau = clip(kp (q* - q) - kd qd, ±tau_max) evaluated at the start of the step.
``velocity-limited``: stiff velocity actuators with the implicitfast integrator and an active
set for the torque limit (:mod:`locoframe_mujoco.velocity_servo`).

Timing: after ``mj_step`` only qpos/qvel are post-step; positions, velocities, contacts and
actuator forces in ``data`` describe the start of the step. The pre-step record is therefore
only qpos/qvel; the rest is read after the step (``_complete_pre_step``), and the kinematics
are recomputed at the post-step state for v_{k+1} (docs/timing.md §4). The bookkeeping around
the engine is :class:`locoframe.backend_core.BackendCore`'s.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any, Literal

import mujoco
import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from locoframe.backend import GRAVITY, BackendSettings, Capabilities, Contacts
from locoframe.backend_core import MAX_TARGET, BackendCore, PreStep, rotation_inertia
from locoframe.errors import ModelLoadError
from locoframe.robot import Robot
from locoframe.rotations import cross
from locoframe.world import BOXES_CHANGE, FRICTION_CHANGE, GRAVITY_CHANGE, World
from locoframe_mujoco.contacts import ContactReader
from locoframe_mujoco.velocity_servo import VelocityServo

_INTEGRATORS = {"Euler": mujoco.mjtIntegrator.mjINT_EULER,
                "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
                "RK4": mujoco.mjtIntegrator.mjINT_RK4}
_CONES = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
_SOLVERS = {"Newton": mujoco.mjtSolver.mjSOL_NEWTON, "CG": mujoco.mjtSolver.mjSOL_CG,
            "PGS": mujoco.mjtSolver.mjSOL_PGS}
try:  # mujoco.rollout.Rollout: MuJoCo 3.3 and later
    from mujoco.rollout import Rollout as _Rollout  # noqa: F401
    _HAS_ROLLOUT = True
except ImportError:
    _HAS_ROLLOUT = False


#: Largest friction coefficient with the pyramidal cone. Its contacts soften as friction grows
#: (google-deepmind/mujoco#449, #1649): standing, the HOAP-2 sinks 0.4 mm deeper at 2 than
#: at 1, 2 mm at 4.5, and through the floor at 5 (docs/engines.md §2).
PYRAMIDAL_MAX_FRICTION = 2.0


class MujocoSettings(BackendSettings):
    """MuJoCo settings that change results."""

    integrator: Literal["Euler", "implicitfast", "RK4"] = Field(
        "Euler", description="Euler makes the native servo identical to the explicit law")
    solref_timeconst: float = Field(0.004, gt=0, description="contact stiffness time constant, s")
    solref_dampratio: float = Field(1.0, gt=0, description="contact damping ratio")
    solimp: tuple[float, float, float, float, float] = Field(
        (0.9, 0.95, 0.001, 0.5, 2.0), description="contact impedance: dmin, dmax, width (m), "
        "midpoint, power (MuJoCo's ranges: 0 < dmin <= dmax < 1, width > 0, "
        "0 < midpoint < 1, power >= 1)")
    cone: Literal["pyramidal", "elliptic"] = "pyramidal"
    friction: float = Field(1.0, ge=0, description="sliding friction coefficient (at most "
                            f"{PYRAMIDAL_MAX_FRICTION:g} with the pyramidal cone)")
    solver: Literal["Newton", "CG", "PGS"] = "Newton"
    iterations: int = Field(100, gt=0)
    tolerance: float = Field(1e-8, gt=0)
    self_collision: bool = Field(False, description="robot links collide with each other")
    velocity_servo_kv: float = Field(
        5.0, gt=0, description="velocity-limited servo: the velocity actuators' gain, "
        "N·m·s/rad (implicit; leaves a q̇ error of at most tau_max / kv)")

    @field_validator("friction")
    @classmethod
    def _friction_fits_the_cone(cls, v: float, info: ValidationInfo) -> float:
        if info.data.get("cone") == "pyramidal" and v > PYRAMIDAL_MAX_FRICTION:
            raise ValueError(
                "too large for MuJoCo's pyramidal cone, whose contacts "
                "soften as friction grows (the robot sinks into the floor; docs/engines.md "
                f"§2); allowed: 0 <= friction <= {PYRAMIDAL_MAX_FRICTION:g}, or cone = "
                "\"elliptic\" for larger coefficients")
        return v

    @field_validator("solimp")
    @classmethod
    def _solimp_in_range(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        dmin, dmax, width, midpoint, power = v
        if not (0 < dmin <= dmax < 1 and width > 0 and 0 < midpoint < 1 and power >= 1):
            raise ValueError("solimp is (dmin, dmax, width, midpoint, power) with "
                             "0 < dmin <= dmax < 1, width > 0, 0 < midpoint < 1, power >= 1")
        return v


class MujocoBackend(BackendCore):
    """MuJoCo (``mujoco`` Python bindings)."""

    name = "mujoco"
    distribution = "locoframe-mujoco"
    model_formats = ("urdf", "mjcf")
    Settings = MujocoSettings
    settings: MujocoSettings
    #: gravity and friction change in the compiled model; boxes recompile it. A loaded backend
    #: narrows these: no rollout with the velocity-limited servo (its control follows the
    #: state), no one-call load sensors with the elliptic cone.
    capabilities = Capabilities(
        open_loop_rollout=_HAS_ROLLOUT, foot_sensor_loads=True, engine_joint_torques=True,
        world_changes=frozenset({GRAVITY_CHANGE, FRICTION_CHANGE, BOXES_CHANGE}),
        renderers=("mujoco",))

    @classmethod
    def engine_version(cls) -> str:
        """MuJoCo's version."""
        return mujoco.__version__

    # -- loading -------------------------------------------------------------------------
    def load(self, robot: Robot, world: World | None = None) -> None:
        """:meth:`_compile` ``robot`` on ``world`` (default: flat ground), the runs' base world."""
        self.base_world = world or World()
        self._compile(robot, self.base_world)

    def _compile(self, robot: Robot, world: World) -> None:
        """Compile the robot's model (its engine URDF, or its MJCF) with a free joint, a floor
        and one actuator per role. Only collision geometry collides (visual geoms, which MuJoCo
        gives contype = conaffinity = 0, are left alone); the model's own actuators, keyframes,
        contact pairs and world geoms (an MJCF's floor) are removed, and joint damping,
        friction loss, armature and springs are zeroed, as on the other engines. ``world``'s
        boxes are box geoms of the world body beside the floor."""
        self.robot = robot
        self.world = world
        s = self.settings
        path = robot.engine_model_path
        try:
            spec = mujoco.MjSpec.from_file(str(path))
        except Exception as exc:
            raise ModelLoadError(f"{path}: MuJoCo cannot load it: {exc}") from exc
        for obj in [*spec.actuators, *spec.keys, *spec.pairs, *spec.worldbody.geoms]:
            spec.delete(obj)
        for joint in spec.joints:
            joint.damping = 0.0 * joint.damping
            joint.frictionloss = 0.0
            joint.armature = 0.0
            joint.stiffness = 0.0 * joint.stiffness
        root = spec.body(robot.urdf.root)
        if root is None:
            raise ModelLoadError(f"{path}: MuJoCo has no body {robot.urdf.root!r}")
        if not any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in root.joints):
            root.add_freejoint()
        for name in getattr(robot.urdf, "massless", ()):  # an MJCF's massless bodies
            body = spec.body(name)
            if body is not None and robot.model_format == "mjcf":
                inertial = robot.urdf.inertials[name]
                body.explicitinertial = True
                body.mass = inertial.mass
                body.ipos = [0.0, 0.0, 0.0]
                body.inertia = np.diag(inertial.inertia).tolist()
        self._servo = self._use_servo(robot).model
        velocity = self._servo == "velocity-limited"
        off = (("open_loop_rollout",) if velocity else ()) + (
            ("foot_sensor_loads",) if s.cone != "pyramidal" else ())
        self.capabilities = type(self).capabilities.without(*off)
        spec.option.timestep = s.timestep
        spec.option.integrator = _INTEGRATORS["implicitfast" if velocity else s.integrator]
        spec.option.cone = _CONES[s.cone]
        spec.option.solver = _SOLVERS[s.solver]
        spec.option.iterations = s.iterations
        spec.option.tolerance = s.tolerance
        spec.option.gravity = [0.0, 0.0, -GRAVITY] if world.flat else list(world.gravity)
        colliding = [g for g in spec.geoms if g.contype or g.conaffinity]
        for geom in colliding:
            geom.contype, geom.conaffinity = (1, 1) if s.self_collision else (0, 1)
        colliding.append(spec.worldbody.add_geom(
            type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], name="floor", contype=1,
            conaffinity=1))
        for i, box in enumerate(world.boxes):
            colliding.append(spec.worldbody.add_geom(
                type=mujoco.mjtGeom.mjGEOM_BOX, size=[e / 2 for e in box.size],
                pos=list(box.center), name=f"box{i}", contype=1, conaffinity=1))
        for geom in colliding:
            geom.solref = [s.solref_timeconst, s.solref_dampratio]
            geom.solimp = list(s.solimp)
            geom.friction = [s.friction, 0.005, 0.0001]
        for i, joint in enumerate(robot.joint_names):
            act = spec.add_actuator(target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                                    name=f"servo_{joint}")
            act.set_to_position(kp=float(robot.kp[i]), kv=float(robot.kd[i]))
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-float(robot.torque_limit[i]), float(robot.torque_limit[i])]
            if velocity:
                VelocityServo.configure(act, s.velocity_servo_kv)
                spec.joint(joint).actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        try:
            self.model = spec.compile()
        except Exception as exc:
            raise ModelLoadError(f"{path}: MuJoCo cannot compile it: {exc}") from exc
        self.data = mujoco.MjData(self.model)
        self._aux = mujoco.MjData(self.model)  # kinematics of other instants, leaves data intact
        self._index()
        self._ground_friction(world)

    def _ground_friction(self, world: World) -> None:
        """The floor's and boxes' sliding friction where the world sets it: those geoms get
        priority 1, so that MuJoCo's contact takes their coefficient instead of the larger of
        the pair's (MuJoCo's rule for equal priorities)."""
        m = self.model
        ground = np.flatnonzero(m.geom_bodyid == 0)
        own = [world.friction, *(b.friction for b in world.boxes)]
        default = self.settings.friction
        for g, mu in zip(ground, own, strict=True):
            base = world.friction if mu is None else mu
            m.geom_friction[g, 0] = default if base is None else base
            m.geom_priority[g] = 0 if base is None else 1

    def _engine_world(self, world: World) -> None:
        """Gravity and friction in the compiled model; other boxes: compiled afresh (then
        ``reset`` before stepping, as after ``load``)."""
        if world.boxes != self.world.boxes:
            self._compile(self._robot(), world)
            return
        self.model.opt.gravity[:] = [0.0, 0.0, -GRAVITY] if world.flat else world.gravity
        self._ground_friction(world)

    def _index(self) -> None:
        m, d = self.model, self.data
        self._names = tuple(m.body(i).name for i in range(1, m.nbody))
        self._qadr = np.array([m.joint(j).qposadr[0] for j in self.robot.joint_names])
        self._dadr = np.array([m.joint(j).dofadr[0] for j in self.robot.joint_names])
        self._floor = m.geom("floor").id
        self._root_of = m.body_rootid[1:]
        self._mass = m.body_mass[1:].copy()
        self._contacts = ContactReader(m, d, self._floor)
        self._q_target = np.zeros(len(self.robot.joint_names))  # velocity-limited: q*
        self._velocity = VelocityServo(
            m, d, self._qadr, self._dadr, self.settings.velocity_servo_kv,
            self.robot.spec.servo_gain, self.robot.velocity_limit, self.robot.torque_limit
        ) if self._servo == "velocity-limited" else None
        self._xfrc_dirty = False
        self._forced = True  # until a reset: whether anything pushed (rollout_memo)
        #: the open-loop rollout's runner of this model (locoframe_mujoco.rollout), made at the
        #: first rollout
        self.rollout_runner: Any = None
        # views held once: attribute reads on MjData cost more than the arithmetic
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._pose_view = (d.qpos[0:3], d.qpos[3:7])  # base_pose_view
        for view in self._pose_view:
            view.flags.writeable = False
        self._xpos, self._xmat = d.xpos[1:], d.xmat[1:].reshape(-1, 3, 3)  # without the world
        self._badctrl = d.warning[int(mujoco.mjtWarning.mjWARN_BADCTRL)]
        self._resets = [d.warning[int(w)] for w in (mujoco.mjtWarning.mjWARN_BADQACC,
                                                     mujoco.mjtWarning.mjWARN_BADQPOS,
                                                     mujoco.mjtWarning.mjWARN_BADQVEL)]

    # -- engine primitives ---------------------------------------------------------------
    def _engine_reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[0:3] = base_pos
        d.qpos[3:7] = base_quat
        d.qpos[self._qadr] = q
        d.ctrl[:] = 0.0 if self._servo == "velocity-limited" else q
        self._q_target = np.array(q, dtype=float)
        mujoco.mj_forward(m, d)
        self._xfrc_dirty = False
        self._forced = False  # no force since the reset (rollout_memo)

    def set_targets(self, q_target: np.ndarray) -> None:
        """Servo targets (nj,), joint convention (pd: the native position actuators' ctrl)."""
        if self._servo == "velocity-limited":
            self._q_target[:] = q_target
        else:
            self._ctrl[:] = q_target

    def _engine_step(self) -> None:
        if self._velocity is not None:  # v* from the state at the step's start
            target = self._q_target
            if self._law.refuses(target):  # the core's screen (locoframe.servo)
                raise self._bad_targets(target)
            self._velocity.step(target)
        else:
            mujoco.mj_step(self.model, self.data)
        if self._xfrc_dirty:
            self.data.xfrc_applied[:] = 0.0
            self._xfrc_dirty = False

    def _engine_health(self) -> tuple[np.ndarray, float]:
        return self._qvel, self._qpos[2]

    def _engine_fault(self) -> str | None:
        """MuJoCo resets the whole state after a bad position, velocity or acceleration,
        setting the time back to 0, and computes a step whose control is NaN, Inf or beyond
        mjMAXVAL = 1e10 with every control at 0 (BADCTRL; docs/engines.md §2). The bad
        control raises here, as the bad servo target it is (``MAX_TARGET``)."""
        d = self.data
        reset = d.time < (self._k - 0.5) * self.dt or (
            self._k == 1 and any(w.number for w in self._resets))
        if reset:
            return ("MuJoCo reset the state after a NaN/Inf or huge position, velocity or "
                    "acceleration")
        if self._badctrl.number:
            i = self._badctrl.lastinfo
            joint = self.robot.joint_names[i] if 0 <= i < len(self.robot.joint_names) else i
            raise self._diverged(
                f"a servo target was NaN, Inf or beyond {MAX_TARGET:g} rad ({joint}; MuJoCo "
                "warned BADCTRL)", "MuJoCo computed the step with every control at 0")
        return None

    def _engine_forces(self, pending: list[tuple[int, np.ndarray, np.ndarray | None]]
                       ) -> np.ndarray:
        """Write the forces into xfrc_applied (force at the COM plus the moment about it)."""
        d = self.data
        com_now = self._kinematics_at(d.qpos, d.qvel).xipos  # COMs at the start of the step
        points = []
        for body, force, point in pending:
            com = com_now[body + 1]
            p = com.copy() if point is None else point
            d.xfrc_applied[body + 1, :3] += force
            d.xfrc_applied[body + 1, 3:] += cross(p - com, force)
            points.append(p)
        self._xfrc_dirty = True
        self._forced = self._forced or any(np.any(f) for _, f, _ in pending)
        return np.array(points)

    def _read_pre_step(self) -> PreStep:
        """Only the generalised state: the rest of data still describes the step's start
        after ``mj_step`` and is read in ``_complete_pre_step``."""
        qpos, qvel = self._qpos, self._qvel
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, qpos[3:7])
        return PreStep(k=self._k, q=qpos[self._qadr], qd=qvel[self._dadr],
                       base_pos=qpos[0:3].copy(), base_quat=qpos[3:7].copy(),
                       base_lin_vel=qvel[0:3].copy(),
                       base_ang_vel=rot.reshape(3, 3) @ qvel[3:6])  # free joint: local axes

    def _complete_pre_step(self, pre: PreStep) -> None:
        if pre.com is not None:
            return
        m, d = self.model, self.data
        pre.com = d.xipos[1:].copy()
        pre.inertia = rotation_inertia(d.ximat[1:].reshape(-1, 3, 3), m.body_inertia[1:])
        pre.lin_vel, pre.ang_vel = self._body_velocities(d)
        pre.link_pos = d.xpos[1:].copy()
        pre.link_rot = d.xmat[1:].reshape(-1, 3, 3).copy()

    def _read_body_velocities(self) -> tuple[np.ndarray, np.ndarray]:
        d = self.data
        return self._body_velocities(self._kinematics_at(d.qpos, d.qvel))

    def _read_torques(self) -> np.ndarray:
        if self._velocity is not None:
            return self._velocity.tau.copy()
        return self.data.actuator_force.copy()

    def _read_masses(self) -> np.ndarray:
        return self._mass.copy()

    # -- cheap reads ---------------------------------------------------------------------
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current (post-step) joint angles and velocities."""
        return self._qpos[self._qadr], self._qvel[self._dadr]

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root position (3,) and orientation (4,) wxyz."""
        qpos = self._qpos
        return qpos[0:3].copy(), qpos[3:7].copy()

    def base_pose_view(self) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`base_pose` as read-only views onto ``qpos``, held since load."""
        return self._pose_view

    def base_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root origin velocity and angular velocity, world (free joint: local ω)."""
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self._qpos[3:7])
        return self._qvel[0:3].copy(), rot.reshape(3, 3) @ self._qvel[3:6]

    @property
    def body_names(self) -> tuple[str, ...]:
        """Link names, in snapshot order."""
        return self._names

    # -- contacts (decoded in locoframe_mujoco.contacts) ---------------------------------
    def contacts(self) -> Contacts:
        """Robot–floor contacts of the step just taken, forces on the robot (world frame)."""
        return self._contacts.all()

    def contact_bodies(self) -> frozenset[int]:
        """Bodies touching the floor (active contacts), without decoding forces."""
        return self._contacts.bodies()

    def foot_contacts(self, bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Contacts on ``bodies``: body (k,), position (k, 3), normal force (k,) N."""
        return self._contacts.on(bodies)

    def foot_sensor_loads(self, feet: tuple[int, int], sensors: np.ndarray, tol: float,
                          out: np.ndarray) -> bool:
        """The load sensors from the contact arrays and the link frames in one compiled call
        (``ContactReader.sensor_loads``; docs/timing.md §3); refused with the elliptic cone."""
        if not self.capabilities.foot_sensor_loads:
            raise self._refuse("foot_sensor_loads")
        return self._contacts.sensor_loads(feet, self._xpos, self._xmat, sensors, tol, out)

    def foot_sensor_reader(self, feet: tuple[int, int], sensors: np.ndarray, tol: float
                           ) -> Callable[[np.ndarray], bool]:
        """:meth:`foot_sensor_loads` with its arguments bound (``ContactReader.loads_reader``
        on views held since load); a model compiled since (``set_world``) is read through
        :meth:`foot_sensor_loads`."""
        if not self.capabilities.foot_sensor_loads:
            raise self._refuse("foot_sensor_loads")
        contacts = self._contacts
        fast = contacts.loads_reader(feet, self._xpos, self._xmat, sensors, tol)

        def read(out: np.ndarray) -> bool:
            if self._contacts is contacts:
                return fast(out)  # type: ignore[misc]
            return self.foot_sensor_loads(feet, sensors, tol, out)
        return read

    # -- kinematics ----------------------------------------------------------------------
    def _kinematics_at(self, qpos: np.ndarray, qvel: np.ndarray) -> mujoco.MjData:
        """The auxiliary data with positions and velocities computed at (qpos, qvel)."""
        m, a = self.model, self._aux
        a.qpos[:] = qpos
        a.qvel[:] = qvel
        mujoco.mj_kinematics(m, a)
        mujoco.mj_comPos(m, a)
        mujoco.mj_comVel(m, a)
        return a

    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Link frame position (3,) and rotation (3, 3) at the instant of ``contacts()``
        (MuJoCo's own: its kinematics in data are those of the step's start)."""
        return self.data.xpos[body + 1].copy(), self.data.xmat[body + 1].reshape(3, 3).copy()

    def link_frames(self, bodies: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``link_pose`` of several links (k, 3), (k, 3, 3): two reads of MuJoCo's arrays
        (``take`` on views held since load: a third of the cost of fancy indexing)."""
        return self._xpos.take(bodies, 0), self._xmat.take(bodies, 0)

    def _body_velocities(self, d: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """COM linear (n, 3) and angular (n, 3) velocities from the kinematics in ``d``."""
        ang = d.cvel[1:, :3].copy()
        lin = d.cvel[1:, 3:] + cross(ang, d.xipos[1:] - d.subtree_com[self._root_of])
        return lin, ang

    def render_scene(self, colours: dict[str, tuple[float, float, float, float]],
                     body: tuple[float, float, float, float]) -> Any:
        """MuJoCo's own renderer (EGL) on a copy of this backend's model."""
        from locoframe_mujoco.render import MujocoScene

        return MujocoScene(copy.deepcopy(self.model), self._qadr, colours, body)

    @property
    def velocity_servo_kv(self) -> float:
        """The velocity-limited servo's gain kv, N m s/rad (its motor is a stiff implicit
        damper, not a constraint: tau = kv (v* - q̇) at the step's end)."""
        return self.settings.velocity_servo_kv

    def describe(self) -> dict:
        """Engine, version, settings, and the servo implementation."""
        out = super().describe()
        out["servo"] = (
            "velocity-limited: native velocity actuators, control clip(P (q* - q), ±v_max), "
            f"kv = {self.settings.velocity_servo_kv:g}, integrator implicitfast"
            if self._servo == "velocity-limited" else
            "pd: native position actuators (identical to the explicit law with Euler)")
        return out

    def open_loop_rollout(self, targets: np.ndarray, forces: np.ndarray,
                          contacts_after: np.ndarray | None = None) -> tuple | None:
        """``n`` steps in ``mujoco.rollout``, bit-identical to the step loop (see
        :mod:`locoframe_mujoco.rollout`), where the capability is declared."""
        if not self.capabilities.open_loop_rollout:
            return super().open_loop_rollout(targets, forces, contacts_after)
        from locoframe_mujoco.rollout import Runner

        if self.rollout_runner is None or self.rollout_runner.model is not self.model:
            self.rollout_runner = Runner(self.model)
        return self.rollout_runner.run(self, targets, forces, contacts_after)

    def forget_rollouts(self) -> None:
        """Drop the stored push-free stretches (``rollout_memo``): for benchmarks that time
        computing them rather than reusing them."""
        if self.rollout_runner is not None:
            self.rollout_runner.memo.clear()

    def engine_joint_torques(self) -> np.ndarray:
        """Joint torques MuJoCo applied during the step just taken: ``qfrc_actuator`` at the
        joints' dofs, the generalised actuator force of ``mj_fwdActuation`` at the step's
        start (``mj_step`` leaves it in ``data``), after MuJoCo's own force clamping; not
        ``actuator_force``, which is the same law in actuator space."""
        dofs = [self.model.joint(j).dofadr[0] for j in self._robot().joint_names]
        if self._velocity is not None:  # the force the implicit step integrated
            return self._velocity.tau.copy()
        return self.data.qfrc_actuator[dofs].copy()
