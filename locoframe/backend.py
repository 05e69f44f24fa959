"""The Backend interface (one physics engine) and the snapshot it returns.

Timing contract. ``snapshot()`` called after ``step()`` describes the step just taken, k:
positions, orientations, velocities and applied torques at the *start* of step k, the contact
forces acting during step k, and accelerations ``a_k = (v_{k+1} - v_k) / dt`` (COM linear and
angular), so that the Newton–Euler identities of docs/physics.md §2 hold sample by sample
(per engine: docs/timing.md).

Call ``prepare_snapshot()`` before a ``step()`` whose snapshot you will want: the backend then
records the state at the start of that step (on engines that report only the post-step state,
PyBullet and DART, that is a full state read; on MuJoCo a copy of qpos/qvel). The loop does it
only at the steps it samples. The engine-independent half of every backend, and the place
where this contract is met, is :class:`locoframe.backend_core.BackendCore`.

Arrays are world-frame float64, SI units; joints are in the robot's role order but joint
convention (``role = sign * joint``); bodies follow ``body_names``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, fields, replace
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from locoframe.errors import ConfigError, LocoframeError
from locoframe.robot import Robot
from locoframe.world import GRAVITY, World

__all__ = ["GRAVITY", "Backend", "BackendSettings", "Bodies", "Capabilities", "CapabilityError",
           "Contacts", "ExternalForces", "Snapshot", "World"]
#: An observer's plan for a step at which it needs only the contacts after the step
#: (:class:`locoframe.observer.Needs`, the rollout plans of :mod:`locoframe.run.plan`).
CONTACTS = "contacts"


@dataclass(frozen=True)
class Bodies:
    """Per-body state, n bodies (the robot's links)."""

    mass: np.ndarray  # (n,) kg
    com: np.ndarray  # (n, 3) m
    lin_vel: np.ndarray  # (n, 3) m/s, COM velocity
    ang_vel: np.ndarray  # (n, 3) rad/s
    inertia: np.ndarray  # (n, 3, 3) kg m^2 about the COM, world axes
    lin_acc: np.ndarray  # (n, 3) m/s^2, COM acceleration over the step
    ang_acc: np.ndarray  # (n, 3) rad/s^2


@dataclass(frozen=True)
class Contacts:
    """Robot–ground contacts, k points; forces act on the robot."""

    body: np.ndarray  # (k,) int index into body_names
    position: np.ndarray  # (k, 3) m
    normal: np.ndarray  # (k, 3) unit, pointing from the ground into the robot
    force: np.ndarray  # (k, 3) N

    @staticmethod
    def empty() -> Contacts:
        """No contact."""
        z = np.zeros((0, 3))
        return Contacts(np.zeros(0, dtype=int), z, z.copy(), z.copy())


@dataclass(frozen=True)
class ExternalForces:
    """External (non-contact) forces applied during the step, e of them."""

    body: np.ndarray  # (e,) int
    point: np.ndarray  # (e, 3) m, point of application
    force: np.ndarray  # (e, 3) N

    @staticmethod
    def empty() -> ExternalForces:
        """No external force."""
        return ExternalForces(np.zeros(0, dtype=int), np.zeros((0, 3)), np.zeros((0, 3)))


@dataclass(frozen=True)
class Snapshot:
    """Full state of one step (see the module docstring for the timing contract)."""

    time: float  # s, start of the step
    dt: float  # s
    q: np.ndarray  # (nj,) rad, joint convention, role order
    qd: np.ndarray  # (nj,) rad/s
    tau: np.ndarray  # (nj,) N m applied by the servos during the step
    base_pos: np.ndarray  # (3,) root link origin
    base_quat: np.ndarray  # (4,) root link orientation, w x y z
    base_lin_vel: np.ndarray  # (3,) root link origin velocity
    base_ang_vel: np.ndarray  # (3,)
    body_names: tuple[str, ...]
    bodies: Bodies
    contacts: Contacts
    external: ExternalForces
    link_pos: np.ndarray | None = None  # (n, 3) link frame origins (URDF frames)
    link_rot: np.ndarray | None = None  # (n, 3, 3) link frame orientations, world axes
    #: (3,) gravity, m/s^2, where it is not (0, 0, -GRAVITY) (an incline: docs/physics.md §5)
    gravity: np.ndarray | None = None


#: Physics step bounds, s. Below 1 µs even a one-second run is a million steps; above 20 ms
#: (50 Hz) the joint servos (kp up to 300 N·m/rad on HOAP-2's light links) are unstable on every
#: engine (tests/test_engines.py shows MuJoCo diverging at 20 ms): larger is a typo.
TIMESTEP_RANGE = (1e-6, 0.02)


class CapabilityError(LocoframeError, NotImplementedError):
    """A backend was asked for something its :class:`Capabilities` do not declare."""


@dataclass(frozen=True)
class Capabilities:
    """What a backend offers beyond the engine I/O every backend has, declared up front so that
    a caller chooses how to run before stepping (docs/engines.md §1). A method whose capability
    is not declared raises :class:`CapabilityError`, naming the capability (the conformance
    suite checks both sides, :mod:`locoframe.testing.capability_conformance`).

    An engine declares its own as the class attribute ``capabilities`` (what it offers at its
    default settings); a loaded backend may narrow its instance's for its settings or robot
    (:meth:`without`), never widen them.
    """

    #: ``open_loop_rollout``: n steps whose targets and COM forces are known in advance, run by
    #: the engine alone, bit-identical to the step loop (MuJoCo: ``mujoco.rollout``).
    open_loop_rollout: bool = False
    #: ``foot_sensor_loads``: the foot load sensors straight from the engine's contact arrays
    #: in one call, the same bits as the generic path (MuJoCo; docs/timing.md §3).
    foot_sensor_loads: bool = False
    #: ``engine_joint_torques``: the joint torques as the engine's own state reports them (the
    #: conformance suite's servo checks compare them with the law).
    engine_joint_torques: bool = False
    #: What of the world ``set_world`` can change once loaded (:mod:`locoframe.world`'s
    #: ``GRAVITY_CHANGE``, ``FRICTION_CHANGE``, ``BOXES_CHANGE``).
    world_changes: frozenset[str] = frozenset()
    #: The renderer plugins (``--renderer NAME``) the engine's distribution registers.
    renderers: tuple[str, ...] = ()

    def without(self, *names: str) -> Capabilities:
        """These capabilities with the flags ``names`` off (a backend narrowing its own)."""
        flags = {f.name for f in fields(self) if f.type in ("bool", bool)}
        unknown = set(names) - flags
        if unknown:
            raise ValueError(f"not a capability flag: {sorted(unknown)}; flags: {sorted(flags)}")
        return replace(self, **dict.fromkeys(names, False))

    def within(self, other: Capabilities) -> bool:
        """Whether every capability declared here is declared in ``other`` too."""
        return (all(getattr(other, f.name) or not getattr(self, f.name) for f in fields(self)
                    if f.type in ("bool", bool))
                and self.world_changes <= other.world_changes
                and set(self.renderers) <= set(other.renderers))

    def as_dict(self) -> dict[str, Any]:
        """For ``describe()`` and ``plugins --json``: flags, sorted lists."""
        out: dict[str, Any] = {f.name: getattr(self, f.name) for f in fields(self)}
        out["world_changes"] = sorted(self.world_changes)
        out["renderers"] = list(self.renderers)
        return out


class BackendSettings(BaseModel):
    """Engine settings that change results; each backend subclasses this (validated: every
    number finite, ``extra`` keys rejected)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    timestep: float = Field(0.001, ge=TIMESTEP_RANGE[0], le=TIMESTEP_RANGE[1],
                            description="physics step, s")
    servo: Literal["pd", "velocity-limited"] | None = Field(
        None, description="servo model (locoframe.servo); default: the robot spec's servo")


class Backend(ABC):
    """One physics engine, holding one robot on the ground of a :class:`~locoframe.world.World`
    (flat at z = 0 by default; ``load(robot, world)``).

    Per-step methods are plain method calls; ``snapshot`` is the expensive full read.
    """

    name: ClassVar[str]
    distribution: ClassVar[str]
    Settings: ClassVar[type[BackendSettings]] = BackendSettings
    #: The model formats the engine loads (:mod:`locoframe.model`).
    model_formats: ClassVar[tuple[str, ...]] = ("urdf",)
    #: What the engine offers beyond the required methods: declared on the class by each engine
    #: (at its default settings); a loaded backend may narrow its own (:class:`Capabilities`).
    capabilities: Capabilities = Capabilities()

    def __init__(self, settings: BackendSettings | dict[str, Any] | None = None):
        if isinstance(settings, BackendSettings):
            self.settings = settings
        else:
            self.settings = self.Settings.model_validate(settings or {})
        self.robot: Robot | None = None
        #: the ground being simulated, and the one it was loaded with (each run starts from it)
        self.world = self.base_world = World()

    @property
    def gravity(self) -> np.ndarray:
        """Gravity (3,), m/s^2, in the ground frame."""
        return self.world.gravity_vector()

    def set_world(self, world: World) -> None:
        """Build ``world`` in place of the present one, from the next step on; nothing happens
        if it is the same world. Gravity and friction may change during a run; other boxes
        rebuild the engine's world, so ``reset`` must come before the next step (perturbations
        change them before the robot is placed). A change the engine did not declare in
        ``capabilities.world_changes`` is refused."""
        if world == self.world:
            return
        declared = self.capabilities.world_changes
        missing = world.changes(self.world) - declared
        if missing:
            raise ConfigError(f"{self.name}: cannot change the world's "
                              f"{', '.join(sorted(missing))} once loaded; it can change: "
                              f"{', '.join(sorted(declared)) or 'nothing'}",
                              field="world")
        self._engine_world(world)
        self.world = world

    def _engine_world(self, world: World) -> None:
        """Make the engine's ground ``world`` (the plugin's part of ``set_world``)."""
        raise NotImplementedError(f"{self.name}: no world changes")

    @property
    def dt(self) -> float:
        """Physics step, s."""
        return self.settings.timestep

    @classmethod
    @abstractmethod
    def engine_version(cls) -> str:
        """Version string of the physics engine."""

    @abstractmethod
    def load(self, robot: Robot, world: World | None = None) -> None:
        """Load ``robot`` with a floating base above the ground of ``world`` (default: flat
        ground at z = 0, ``World()``)."""

    @abstractmethod
    def reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Put the robot at joint angles ``q`` (nj,), root pose (3,), (4,) wxyz; at rest; t = 0."""

    @abstractmethod
    def set_targets(self, q_target: np.ndarray) -> None:
        """Servo targets (nj,) for the next steps: tau = clip(kp (q* - q) - kd qd, ±tau_max)."""

    @abstractmethod
    def apply_force(self, body: int, force: np.ndarray, point: np.ndarray | None = None) -> None:
        """Apply ``force`` (3,) N at world ``point`` (3,) (default: the COM), next step only."""

    def prepare_snapshot(self) -> None:  # noqa: B027 - optional hook
        """Record what ``snapshot()`` will need of the state before the next step (if anything)."""

    @abstractmethod
    def step(self) -> None:
        """Advance one ``dt``."""

    @abstractmethod
    def snapshot(self) -> Snapshot:
        """Full state of the step just taken (timing contract in the module docstring)."""

    @abstractmethod
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Current joint angles and velocities (nj,), (nj,), joint convention (cheap)."""

    @abstractmethod
    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root link position (3,) and orientation (4,) wxyz (cheap)."""

    def base_pose_view(self) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`base_pose`, possibly as read-only views onto the engine's state that the next
        step overwrites: for a caller that reads them at once and keeps nothing (the step
        loop's fall check; docs/timing.md §3). Default: :meth:`base_pose`."""
        return self.base_pose()

    @abstractmethod
    def base_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """Current root link origin velocity (3,) and angular velocity (3,), world (cheap)."""

    @abstractmethod
    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Link frame position (3,) and rotation (3, 3) at the instant ``contacts()`` refers to."""

    def link_frames(self, bodies: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``link_pose`` of several links: positions (k, 3), rotations (k, 3, 3). Engines with
        the frames in arrays answer in one read (the load-feedback path calls this every step);
        the conformance suite checks it against ``link_pose``."""
        poses = [self.link_pose(int(b)) for b in bodies]
        return np.array([p for p, _ in poses]), np.array([r for _, r in poses])

    @abstractmethod
    def contacts(self) -> Contacts:
        """Contacts of the step just taken (cheaper than a snapshot)."""

    def contact_bodies(self) -> frozenset[int]:
        """Bodies touching the ground in the step just taken (engines may do this cheaply)."""
        return frozenset(int(b) for b in self.contacts().body)

    def foot_contacts(self, bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Contacts of the step just taken on ``bodies`` only: body (k,), position (k, 3) and
        normal force (k,) N (force along the contact normal; what a load sensor measures).

        Engines read only those bodies' contacts where that is cheaper (the load-feedback path
        calls this every step); the conformance suite checks it against ``contacts()``.
        """
        c = self.contacts()
        keep = (c.body[:, None] == np.asarray(bodies)[None, :]).any(axis=1)  # not np.isin: slow
        return c.body[keep], c.position[keep], (c.force[keep] * c.normal[keep]).sum(axis=1)

    def foot_sensor_loads(self, feet: tuple[int, int], sensors: np.ndarray, tol: float,
                          out: np.ndarray) -> bool:
        """Capability ``foot_sensor_loads``: the foot load sensors (corrected eq. 5.6,
        :mod:`locoframe.sensor_kernels`) straight from the engine's contact arrays into ``out``
        (2, S) N, for ``feet`` (left, right) with ``sensors`` (2, S, 2) in the link frames.
        False: this step's contacts cannot be read that way (then
        :class:`~locoframe.sensors.RobotSensors` uses ``foot_contacts`` and ``link_frames``,
        which the loads must equal bit for bit; conformance suite)."""
        raise self._refuse("foot_sensor_loads")

    def foot_sensor_reader(self, feet: tuple[int, int], sensors: np.ndarray, tol: float
                           ) -> Callable[[np.ndarray], bool]:
        """:meth:`foot_sensor_loads` with every argument but ``out`` bound, for a caller that
        reads it every step (:class:`~locoframe.sensors.RobotSensors`): ``read(out) -> bool``.
        An engine may bind more of its own arrays once here (docs/timing.md §3)."""
        if not self.capabilities.foot_sensor_loads:
            raise self._refuse("foot_sensor_loads")
        return lambda out: self.foot_sensor_loads(feet, sensors, tol, out)

    def engine_joint_torques(self) -> np.ndarray:
        """Capability ``engine_joint_torques``: joint torques (nj,) the engine applied during
        the step just taken, N m.

        Joint convention, role order, as the engine's *own* state reports them (not this
        package's servo law): the conformance suite compares them with the law evaluated at the
        snapshot's q, qd, so they must come from somewhere the law cannot reach, e.g. the
        engine's generalised actuator force or its inverse dynamics of the measured motion
        (generic mechanics for that: :func:`locoframe.physics.contact_joint_torques`).
        Contact forces are not included; a joint-limit constraint acting during the step may
        be (engines differ), so a check keeps the joints off their limits. Call it after a step
        prepared with ``prepare_snapshot()`` (engines that can do without may).
        """
        raise self._refuse("engine_joint_torques")

    @property
    def velocity_servo_kv(self) -> float:
        """The velocity-limited servo's motor: ``inf`` where it is a velocity constraint (the
        default: PyBullet, DART), else the gain kv, N m s/rad, of a stiff implicit damper
        tau = kv (v* − q̇) (MuJoCo; :mod:`locoframe.testing.servo_conformance`)."""
        return math.inf

    def _refuse(self, capability: str) -> CapabilityError:
        """The error for a method whose capability this backend does not declare."""
        offered = [k for k, v in self.capabilities.as_dict().items() if v is True]
        return CapabilityError(f"{self.name}: {capability}() is not offered by this engine "
                               f"(capabilities.{capability} is False; it offers: "
                               f"{', '.join(offered) or 'no optional method'})")

    @property
    @abstractmethod
    def body_names(self) -> tuple[str, ...]:
        """Link names, in the order of the snapshot's body arrays."""

    @property
    @abstractmethod
    def time(self) -> float:
        """Simulated time since reset, s."""

    def describe(self) -> dict[str, Any]:
        """Engine name, version, the settings that change results and the capabilities
        (recorded in every result); no side effects."""
        return {"backend": self.name, "engine_version": self.engine_version(),
                "settings": self.settings.model_dump(),
                "capabilities": self.capabilities.as_dict()}

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release engine resources."""

    def body_index(self, name: str) -> int:
        """Index of the link called ``name`` in the snapshot's body arrays."""
        return self.body_names.index(name)

    def forget_rollouts(self) -> None:  # noqa: B027 - optional hook
        """Drop what the engine stored of past open-loop stretches (MuJoCo's rollout memo), so
        that a benchmark times computing them rather than reusing them; nothing by default."""

    def open_loop_rollout(self, targets: np.ndarray, forces: np.ndarray,
                          contacts_after: np.ndarray | None = None) -> tuple | None:
        """Capability ``open_loop_rollout``: ``n`` steps whose inputs are known in advance, run
        by the engine alone.

        Exactly (bit for bit) the step loop ``set_targets(targets[i])``; ``apply_force(b,
        forces[i, b])`` for each body with a nonzero force; ``step()``. ``targets`` (n, nj):
        servo targets, joint convention; ``forces`` (n, nb, 3): N at each body's COM, world
        frame (nb = ``len(body_names)``). Returns the root positions (n, 3) and orientations
        (n, 4) wxyz after each step and leaves the engine in the state after the last one
        (``base_pose``, ``joint_state``, ``time`` as after the loop; ``snapshot()`` needs a
        ``prepare_snapshot()`` before a later ``step()``). No force may be queued on entry.

        On divergence raises :class:`SimulationDivergedError` as ``step()`` would (engine left
        after the diverged step), with attributes ``step`` (its index in this call) and
        ``base_pos``, ``base_quat`` (the poses after the steps before it).

        ``contacts_after`` (k,) step indices of this call: a third item is returned, the list
        of what ``contact_bodies()`` would have returned right after each of those steps (the
        sampler's contact windows, docs/timing.md §3).

        A zero-step call (``n = 0``) changes nothing: empty arrays with the capability, None
        without it; any other call without it raises :class:`CapabilityError`.
        """
        if len(targets) == 0:
            return None
        raise self._refuse("open_loop_rollout")
