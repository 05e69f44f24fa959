"""What every backend shares, whatever the engine: :class:`BackendCore`.

The core owns the force queue and its log, the snapshot cache, the divergence check, the record
of the pre-step state, the assembly of a :class:`~locoframe.backend.Snapshot` and link frames
from the URDF's forward kinematics. A backend plugin subclasses it and implements only the
engine primitives (the ``_engine_*`` and ``_read_*`` methods): read engine state, write forces
and servo targets, step. Timing contract: docs/timing.md; divergence rule: docs/engines.md §1.

The per-step path (``set_targets``, ``step``, ``base_pose``) is a few plain method calls with no
allocation; the pre-step state is read only before a step whose snapshot was asked for
(``prepare_snapshot``).
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from locoframe.backend import Backend, BackendSettings, Bodies, Contacts, ExternalForces, Snapshot
from locoframe.errors import LocoframeError, SimulationDivergedError
from locoframe.kinematics import Chains, fk_chains
from locoframe.robot import Robot
from locoframe.servo import MAX_TARGET, MAX_TARGET2, ServoLaw, servo_model

__all__ = ["MAX_ROOT_SPEED", "MAX_SPEED", "MAX_TARGET", "MAX_TARGET2", "MIN_ROOT_Z", "BackendCore",
           "PreStep", "empty_contacts", "rotation_inertia"]

#: Divergence thresholds, the same on every engine (docs/engines.md §1): a generalised velocity
#: vector longer than this (rad/s and m/s mixed; NaN and Inf fail too) is impossible for a
#: walking robot ...
MAX_SPEED = 1.0e3
_MAX_SPEED2 = MAX_SPEED**2
#: ... as is a root link (the floating base) moving faster than this, |(v, ω)| with m/s and
#: rad/s mixed: walking, pushed, kicked (10 N s) or falling onto the floor it stays below 20;
#: the 1e6 N push of tests/test_divergence.py gives 130 to 1100. It is also the per-step
#: screen: a generalised velocity shorter than this cannot carry a faster root, so the rule's
#: slower checks run only past it (``_diagnose``) ...
MAX_ROOT_SPEED = 1.0e2
_SCREEN2 = MAX_ROOT_SPEED**2
#: ... as is a root link this far below the floor (m). Positions need no check of their own:
#: they start finite and each step adds dt times a velocity that passed the check.
MIN_ROOT_Z = -1.0
_STATE_HINT = "an absurd force or target, or try a smaller timestep or softer contacts"
_INPUT_HINT = "the step was not taken"

_NO_FORCES = ExternalForces.empty()


@dataclass
class PreStep:
    """The state at the start of one step, as a snapshot of that step needs it.

    Shapes: nj joints, n bodies. Fields left ``None`` are filled in by the backend's
    ``_complete_pre_step`` at snapshot time (engines whose post-step data still describe the
    start of the step, like MuJoCo, read them then).
    """

    k: int  # index of the step this state starts
    q: np.ndarray  # (nj,) joint convention
    qd: np.ndarray  # (nj,)
    base_pos: np.ndarray  # (3,)
    base_quat: np.ndarray  # (4,) wxyz
    base_lin_vel: np.ndarray | None = None  # (3,)
    base_ang_vel: np.ndarray | None = None  # (3,)
    com: np.ndarray | None = None  # (n, 3)
    lin_vel: np.ndarray | None = None  # (n, 3)
    ang_vel: np.ndarray | None = None  # (n, 3)
    inertia: np.ndarray | None = None  # (n, 3, 3)
    link_pos: np.ndarray | None = None  # (n, 3)
    link_rot: np.ndarray | None = None  # (n, 3, 3)


class BackendCore(Backend):
    """A backend's engine-independent half; subclasses supply the engine primitives."""

    def __init__(self, settings: BackendSettings | dict[str, Any] | None = None):
        super().__init__(settings)
        self._k = 0
        self._pending: list[tuple[int, np.ndarray, np.ndarray | None]] = []
        self._applied = _NO_FORCES
        self._want_pre = False
        self._pre: PreStep | None = None
        self._cache: Snapshot | None = None
        self._chains: Chains | None = None
        self._bad_force: str | None = None  # why a queued force cannot be applied
        self._law: ServoLaw | None = None

    # -- engine primitives (the plugin's part) ------------------------------------------
    @abstractmethod
    def _engine_reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Put the engine at joint angles (nj,) and root pose, at rest, targets = q."""

    @abstractmethod
    def _engine_step(self) -> None:
        """Apply the servo targets (or law) and advance the engine by one ``dt``."""

    @abstractmethod
    def _engine_forces(self, pending: list[tuple[int, np.ndarray, np.ndarray | None]]
                       ) -> np.ndarray:
        """Write ``pending`` (body, force (3,), world point or None = COM) for the next step
        only; return the points of application (e, 3) actually used."""

    @abstractmethod
    def _engine_health(self) -> tuple[np.ndarray, float]:
        """Post-step generalised velocities (a view is fine) and root height, m."""

    def _engine_fault(self) -> str | None:
        """An engine-specific sign that the step went wrong (e.g. an automatic reset), or None.

        Called after every step (keep it to a few attribute reads), and first when the state
        fails the screen, so that the engine's own account of a fault is the reason given."""
        return None

    #: An engine that caps every coordinate speed (PyBullet's max_joint_velocity) sets this to
    #: the cap when the cap is at or above MAX_ROOT_SPEED: a velocity at the cap then means the
    #: engine discarded the speed its dynamics produced, and the step is reported as diverged.
    _velocity_cap: float | None = None

    @abstractmethod
    def _read_pre_step(self) -> PreStep:
        """The state now, before a step (``k`` is set by the core)."""

    def _complete_pre_step(self, pre: PreStep) -> None:
        """Fill the fields of ``pre`` left None (called once per snapshot, after the step)."""

    @abstractmethod
    def _read_body_velocities(self) -> tuple[np.ndarray, np.ndarray]:
        """Post-step COM linear (n, 3) and angular (n, 3) velocities of the bodies, world."""

    @abstractmethod
    def _read_torques(self) -> np.ndarray:
        """Servo torques (nj,) applied during the step just taken, joint convention."""

    @abstractmethod
    def _read_masses(self) -> np.ndarray:
        """Body masses (n,), kg."""

    def _link_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint angles (nj,), root position (3,) and rotation (3, 3) at the instant
        ``contacts()`` refers to (for the URDF forward kinematics of ``link_pose``)."""
        raise NotImplementedError

    # -- the Backend interface, engine-independent --------------------------------------
    def reset(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Joint angles (nj,), root pose (3,), (4,) wxyz; at rest, t = 0; servo targets = q."""
        self._engine_reset(np.asarray(q, float), np.asarray(base_pos, float),
                           np.asarray(base_quat, float))
        self._k = 0
        self._pending = []
        self._bad_force = None
        self._applied = _NO_FORCES
        self._want_pre = False
        self._pre = None
        self._cache = None

    def apply_force(self, body: int, force: np.ndarray, point: np.ndarray | None = None) -> None:
        """Queue ``force`` (3,) N at world ``point`` (default: the COM) for the next step only.

        A NaN/Inf force or point is not handed to the engine (MuJoCo would reset itself, DART
        ignore it, PyBullet turn the state into NaN): the next ``step()`` raises
        :class:`SimulationDivergedError` instead, without stepping."""
        f = np.array(force, dtype=float)
        p = None if point is None else np.array(point, dtype=float)
        if not (np.isfinite(f).all() and (p is None or np.isfinite(p).all())):
            names = self.body_names
            where = names[body] if 0 <= body < len(names) else body
            at = "its COM" if p is None else f"{p.tolist()}"
            self._bad_force = (f"an external force {f.tolist()} N at {at} on body {where!r} "
                               "was NaN/Inf")
        self._pending.append((body, f, p))

    def prepare_snapshot(self) -> None:
        """Record the pre-step state at the next ``step()`` (what its snapshot needs)."""
        self._want_pre = True

    def step(self) -> None:
        """One engine step; queued forces act during it; raises on divergence.

        The common step (no snapshot asked for, no forces now or at the step before) is a
        few attribute tests, the engine step and :meth:`_check_health`'s screen inlined: one
        compiled call and the engine's fault check (docs/timing.md §3)."""
        if self._want_pre or self._pending or self._applied is not _NO_FORCES:
            self._step_inputs()
        self._engine_step()
        self._k += 1
        self._cache = None
        v, z = self._engine_health()
        if not (_screen(v, z) and self._engine_fault() is None):
            self._check_health()

    def _step_inputs(self) -> None:
        """The pre-step record and the queued forces of the next step."""
        if self._want_pre:
            self._want_pre = False
            pre = self._read_pre_step()
            pre.k = self._k
            self._pre = pre
        if self._pending:
            pending, self._pending = self._pending, []
            if self._bad_force is not None:
                reason, self._bad_force = self._bad_force, None
                raise self._diverged(reason, _INPUT_HINT)
            points = self._engine_forces(pending)
            self._applied = ExternalForces(np.array([b for b, _, _ in pending], int),
                                           np.asarray(points, float).reshape(-1, 3),
                                           np.array([f for _, f, _ in pending]))
        elif self._applied is not _NO_FORCES:
            self._applied = _NO_FORCES

    # -- the servo law, for engines that evaluate it (docs/engines.md §1) ---------------------
    def _use_servo(self, robot: Robot) -> ServoLaw:
        """The servo law of ``robot`` under the ``servo`` setting (or the spec's), kept for
        :meth:`_servo_command`; call it at load."""
        self._law = ServoLaw(robot, servo_model(robot, self.settings.servo))
        return self._law

    def _servo_command(self, targets: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """What the engine applies this step, from the state at its start: the torques (pd) or
        velocity commands (velocity-limited) of :meth:`_use_servo`'s law, once the targets pass
        the screen (else the step is refused, not taken)."""
        law = self._law
        if law.refuses(targets):
            raise self._bad_targets(targets)
        return law.command(targets, q, qd)

    # -- steps taken by the engine outside step() (an open-loop rollout) ------------------
    @property
    def steps(self) -> int:
        """Steps taken since ``reset`` (``time`` is ``steps * dt``)."""
        return self._k

    @property
    def forces_queued(self) -> bool:
        """Whether ``apply_force`` queued forces for the next step."""
        return bool(self._pending)

    def engine_advanced(self, n: int, applied: ExternalForces | None = None) -> None:
        """The engine advanced ``n`` >= 0 steps outside ``step()`` (an open-loop rollout), with
        the state health-checked by the caller: the time moves on, the snapshot cache and the
        pre-step record are dropped (a snapshot needs a ``prepare_snapshot()`` before a later
        ``step()``), and ``applied`` (default none) are the forces of the last of those steps.
        No force may be queued."""
        if n < 0 or self._pending:
            raise LocoframeError(f"{self.name}: engine_advanced({n}) with "
                                 f"{len(self._pending)} forces queued")
        self._k += n
        self._applied = _NO_FORCES if applied is None else applied
        self._want_pre = False
        self._pre = None
        self._cache = None

    def engine_restored(self, k: int) -> None:
        """The engine's state was set back to the one after step ``k`` of this run (before a
        rollout that is then replayed through ``step()``): the time is step ``k``'s and the
        snapshot cache dropped."""
        if not 0 <= k <= self._k or self._pending:
            raise LocoframeError(f"{self.name}: engine_restored({k}) after {self._k} steps "
                                 f"with {len(self._pending)} forces queued")
        self._k = k
        self._cache = None

    def _check_health(self) -> None:
        """Raise :class:`SimulationDivergedError` if the state has left the physical (docs §1).

        Per step: one dot product, two comparisons and the engine's fault check (``step``
        runs the same screen as :func:`_screen` first). A state past the screen (generalised
        velocity >= MAX_ROOT_SPEED, or the root below MIN_ROOT_Z) goes to ``_diagnose``, which
        applies the rest of the rule."""
        v, z = self._engine_health()
        vv = float(v.dot(v))
        if vv < _SCREEN2 and z > MIN_ROOT_Z:
            reason = self._engine_fault()
            if reason is None:
                return
            hint = _STATE_HINT
        else:
            found = self._diagnose(v, vv, float(z))
            if found is None:
                return
            reason, hint = found
        raise self._diverged(reason, hint)

    def _diagnose(self, v: np.ndarray, vv: float, z: float) -> tuple[str, str] | None:
        """The rule for a state past the screen: (reason, hint), or None if it is healthy."""
        fault = self._engine_fault()
        if fault is not None:
            return fault, _STATE_HINT
        if not (math.isfinite(vv) and math.isfinite(z)):
            return "the state became non-finite (NaN/Inf)", _STATE_HINT
        if vv >= _MAX_SPEED2:
            return (f"moving impossibly fast: the generalised velocity reached "
                    f"{math.sqrt(vv):.3g} (limit {MAX_SPEED:g}, rad/s and m/s)"), _STATE_HINT
        if z <= MIN_ROOT_Z:
            return (f"the root link fell through the floor (z = {z:.3g} m, limit "
                    f"{MIN_ROOT_Z:g} m)"), _STATE_HINT
        cap = self._velocity_cap
        if cap is not None and float(np.abs(v).max()) >= cap * (1.0 - 1e-9):
            return (f"moving impossibly fast: a velocity reached the engine's cap, "
                    f"max_joint_velocity = {cap:g} (the dynamics asked for more)"), _STATE_HINT
        lin, ang = self.base_velocity()
        root2 = float(lin.dot(lin) + ang.dot(ang))
        if not root2 < _SCREEN2:
            return (f"moving impossibly fast: the root link reached {math.sqrt(root2):.3g} "
                    f"(limit {MAX_ROOT_SPEED:g}, m/s and rad/s)"), _STATE_HINT
        return None

    def _bad_targets(self, targets: np.ndarray) -> SimulationDivergedError:
        """The error for servo targets that failed ``targets @ targets < MAX_TARGET2``."""
        bad = np.flatnonzero(~(np.abs(targets) < MAX_TARGET))
        names = self._robot().joint_names
        which = ", ".join(f"{names[i]} = {targets[i]:g}" for i in bad[:3]) or "their norm"
        return self._diverged(f"a servo target was NaN, Inf or beyond {MAX_TARGET:g} rad "
                              f"({which})", _INPUT_HINT)

    def _diverged(self, reason: str, hint: str) -> SimulationDivergedError:
        """The error to raise: engine, reason, simulated time since reset (s), hint."""
        return SimulationDivergedError(
            f"{self.name}: {reason} at t = {self.time:.4f} s; the run is void ({hint})")

    @property
    def time(self) -> float:
        """Simulated time since reset, s (steps × dt)."""
        return self._k * self.dt

    @property
    def applied_forces(self) -> ExternalForces:
        """External forces that acted during the step just taken."""
        return self._applied

    def link_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Link frame position (3,) and rotation (3, 3) at the instant of ``contacts()``,
        from the URDF's forward kinematics."""
        q, pos, rot = self._link_state()
        return self._fk().pose(body, pos, rot, q)

    def link_frames(self, bodies: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``link_pose`` of several links (k, 3), (k, 3, 3), in one compiled call."""
        q, pos, rot = self._link_state()
        return self._fk().frames(bodies, pos, rot, q)

    def _fk(self) -> Chains:
        if self._chains is None:
            self._chains = fk_chains(self._robot(), self.body_names)
        return self._chains

    def _robot(self) -> Robot:
        if self.robot is None:
            raise LocoframeError(f"{self.name}: no robot loaded")
        return self.robot

    def snapshot(self) -> Snapshot:
        """The step just taken (timing contract: docs/timing.md); needs ``prepare_snapshot()``."""
        if self._cache is not None:
            return self._cache
        pre = self._pre
        if self._k == 0 or pre is None or pre.k != self._k - 1:
            raise LocoframeError(
                f"{self.name} snapshot(): call prepare_snapshot() before the step() whose "
                "snapshot you want" + ("" if self._k else " (no step taken yet)"))
        self._complete_pre_step(pre)
        lin1, ang1 = self._read_body_velocities()
        dt = self.dt
        snap = Snapshot(
            time=pre.k * dt, dt=dt, q=pre.q, qd=pre.qd, tau=self._read_torques(),
            base_pos=pre.base_pos, base_quat=pre.base_quat, base_lin_vel=pre.base_lin_vel,
            base_ang_vel=pre.base_ang_vel, body_names=self.body_names,
            bodies=Bodies(mass=self._read_masses(), com=pre.com, lin_vel=pre.lin_vel,
                          ang_vel=pre.ang_vel, inertia=pre.inertia,
                          lin_acc=(lin1 - pre.lin_vel) / dt, ang_acc=(ang1 - pre.ang_vel) / dt),
            contacts=self.contacts(), external=self._applied,
            link_pos=pre.link_pos, link_rot=pre.link_rot,
            gravity=None if self.world.flat else self.world.gravity_vector())
        self._cache = snap
        return snap


def rotation_inertia(rot: np.ndarray, principal: np.ndarray) -> np.ndarray:
    """World inertia tensors (n, 3, 3) from body rotations (n, 3, 3) and diagonal (n, 3)."""
    return rot @ (principal[:, :, None] * np.swapaxes(rot, 1, 2))


def empty_contacts() -> Contacts:
    """No contact (shared helper for engines' decoders)."""
    return Contacts.empty()


@numba.njit(cache=True, nogil=True)
def _screen(v: np.ndarray, z: float) -> bool:  # pragma: no cover - compiled
    """The per-step screen of :meth:`BackendCore._check_health`: |v|² < MAX_ROOT_SPEED² and
    z > MIN_ROOT_Z (False for NaN). A state that fails it gets the whole rule, so the sum's
    order (a loop here, BLAS's in ``v.dot(v)``) decides nothing."""
    vv = 0.0
    for x in v:
        vv += x * x
    return vv < _SCREEN2 and z > MIN_ROOT_Z
