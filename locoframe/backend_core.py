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

import numpy as np

from locoframe.backend import Backend, BackendSettings, Bodies, Contacts, ExternalForces, Snapshot
from locoframe.errors import LocoframeError, SimulationDivergedError
from locoframe.kinematics import chain_pose, fk_chains
from locoframe.robot import Robot

#: Divergence thresholds, the same on every engine (docs/engines.md §1): a generalised velocity
#: vector longer than this (rad/s and m/s mixed; NaN and Inf fail too) is impossible for a
#: walking robot ...
MAX_SPEED = 1.0e3
_MAX_SPEED2 = MAX_SPEED**2
#: ... as is a root link this far below the floor (m). Positions need no check of their own:
#: they start finite and each step adds dt times a velocity that passed the check.
MIN_ROOT_Z = -1.0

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
        self._chains: list | None = None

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
        """An engine-specific sign that the step went wrong (e.g. an automatic reset), or None."""
        return None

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
        self._applied = _NO_FORCES
        self._want_pre = False
        self._pre = None
        self._cache = None

    def apply_force(self, body: int, force: np.ndarray, point: np.ndarray | None = None) -> None:
        """Queue ``force`` (3,) N at world ``point`` (default: the COM) for the next step only."""
        self._pending.append((body, np.array(force, dtype=float),
                              None if point is None else np.array(point, dtype=float)))

    def prepare_snapshot(self) -> None:
        """Record the pre-step state at the next ``step()`` (what its snapshot needs)."""
        self._want_pre = True

    def step(self) -> None:
        """One engine step; queued forces act during it; raises on divergence."""
        if self._want_pre:
            self._want_pre = False
            pre = self._read_pre_step()
            pre.k = self._k
            self._pre = pre
        if self._pending:
            pending, self._pending = self._pending, []
            points = self._engine_forces(pending)
            self._applied = ExternalForces(np.array([b for b, _, _ in pending], int),
                                           np.asarray(points, float).reshape(-1, 3),
                                           np.array([f for _, f, _ in pending]))
        elif self._applied is not _NO_FORCES:
            self._applied = _NO_FORCES
        self._engine_step()
        self._k += 1
        self._cache = None
        self._check_health()

    def _check_health(self) -> None:
        """Raise :class:`SimulationDivergedError` if the state left the physical (docs §1)."""
        v, z = self._engine_health()
        vv = float(v @ v)
        if vv < _MAX_SPEED2 and z > MIN_ROOT_Z:
            fault = self._engine_fault()
            if fault is None:
                return
            reason = fault
        elif not (math.isfinite(vv) and math.isfinite(z)):
            reason = "the state became non-finite (NaN/Inf)"
        elif vv >= _MAX_SPEED2:
            reason = f"the generalised velocity reached {math.sqrt(vv):.3g} (limit {MAX_SPEED:g})"
        else:
            reason = f"the root link fell through the floor (z = {z:.3g} m)"
        raise SimulationDivergedError(
            f"{self.name}: {reason} at t = {self.time:.4f} s; the run is void "
            "(try a smaller timestep or softer contacts)")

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
        if self._chains is None:
            self._chains = fk_chains(self._robot(), self.body_names)
        q, pos, rot = self._link_state()
        return chain_pose(pos, rot, self._chains[body], q)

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
            link_pos=pre.link_pos, link_rot=pre.link_rot)
        self._cache = snap
        return snap


def rotation_inertia(rot: np.ndarray, principal: np.ndarray) -> np.ndarray:
    """World inertia tensors (n, 3, 3) from body rotations (n, 3, 3) and diagonal (n, 3)."""
    return rot @ (principal[:, :, None] * np.swapaxes(rot, 1, 2))


def empty_contacts() -> Contacts:
    """No contact (shared helper for engines' decoders)."""
    return Contacts.empty()
