"""Open-loop stretches on MuJoCo through ``mujoco.rollout``: no Python between the steps.

A :class:`Runner` runs ``n`` steps whose servo targets and COM forces are known in advance
(``Backend.open_loop_rollout``; the backend keeps one per compiled model).
``mujoco.rollout`` takes them as per-step controls with
``control_spec = mjSTATE_CTRL | mjSTATE_XFRC_APPLIED``, starts from the backend's own
``mjSTATE_FULLPHYSICS`` state and ``qacc_warmstart``, and steps the backend's own ``MjData``
with ``mj_step`` in C (GIL released), so the engine is left in the state after the last step.
That is exactly what the step loop computes, bit for bit: a force at the COM is written by the
step loop as ``xfrc_applied = (force, 0)``, the same row the control carries.

Divergence. ``mujoco.rollout`` stops stepping at the first MuJoCo warning (it copies the last
state into the remaining rows) and knows nothing of locoframe's divergence rule
(``locoframe.backend_core``: velocity, root-speed and root-height limits, MuJoCo's automatic
resets and bad controls). So the returned states are screened, vectorised and with a safety
margin, for anything that could make ``step()`` raise: any warning, a time that did not
advance, a non-finite value, or a state past the step loop's own screen (generalised velocity
``MAX_ROOT_SPEED``, root height ``MIN_ROOT_Z``). A chunk that fails the screen is replayed from its
start with the backend's own ``set_targets``/``apply_force``/``step``, which raises exactly the
error (message, step) the step loop raises. Only states that pass the screen are trusted.

Asked for (``contacts_after``), the floor contacts after given steps are found from the
returned states (:meth:`Runner.contacts`). Push-free stretches are stored and reused exactly
(:mod:`locoframe_mujoco.rollout_memo`; docs/timing.md §3).

One :class:`mujoco.rollout.Rollout` is kept per backend (``nthread=0``: a single trajectory
always runs on the calling thread; a thread pool only helps a batch of trajectories). The
runner tells the backend's core what happened through its public methods (``steps``,
``forces_queued``, ``engine_advanced``, ``engine_restored``).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from locoframe.backend import ExternalForces
from locoframe.backend_core import MAX_ROOT_SPEED, MIN_ROOT_Z
from locoframe.errors import LocoframeError, SimulationDivergedError
from locoframe_mujoco.contacts import ContactReader
from locoframe_mujoco.rollout_memo import RolloutMemo, Stretch

_FULL = int(mujoco.mjtState.mjSTATE_FULLPHYSICS)
_CONTROL = int(mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_XFRC_APPLIED)
_MARGIN = 1e-6  # relative, on the squared norms: far above the rounding of a dot product

class Runner:
    """The Rollout object, sizes and scratch data of one compiled model."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.rollout = mj_rollout.Rollout(nthread=0)
        self.nstate = mujoco.mj_stateSize(model, _FULL)
        self.ncontrol = mujoco.mj_stateSize(model, _CONTROL)
        self.qpos0 = mujoco.mj_stateSize(model, int(mujoco.mjtState.mjSTATE_TIME))
        self.qvel0 = self.qpos0 + model.nq
        if self.ncontrol != model.nu + 6 * model.nbody:
            raise LocoframeError("unexpected mujoco.rollout control layout")
        self.kin = mujoco.MjData(model)  # COMs for the record of the last step's forces
        self.memo = RolloutMemo(model)
        self._reader = ContactReader(model, self.kin, model.geom("floor").id)

    def run(self, be: Any, targets: np.ndarray, forces: np.ndarray,
            contacts_after: np.ndarray | None = None) -> tuple:
        """Steps ``targets`` (n, nj) joint-convention servo targets with ``forces`` (n, nb, 3)
        N at the body COMs (world) on the backend ``be``; base positions (n, 3) and quaternions
        (n, 4) after each step, and, if ``contacts_after`` (k,) step indices are given, the
        bodies touching the floor after each of those steps (as ``contact_bodies()`` then;
        :meth:`contacts`).

        Raises :class:`SimulationDivergedError` as ``step()`` would, with ``step`` (index within
        this call of the step that diverged), ``base_pos`` and ``base_quat`` (the poses of the
        steps before it) set on the exception.
        """
        m, d = self.model, be.data
        targets = np.asarray(targets, dtype=float)
        forces = np.asarray(forces, dtype=float)
        n, nb = len(targets), m.nbody - 1
        if targets.shape != (n, m.nu) or forces.shape != (n, nb, 3):
            raise ValueError(f"targets must be (n, {m.nu}) and forces (n, {nb}, 3), got "
                             f"{targets.shape} and {forces.shape}")
        if be.forces_queued:
            raise LocoframeError("open_loop_rollout: forces queued with apply_force() would "
                                 "act in its first step; pass them in `forces` instead")
        ask = None if contacts_after is None else np.asarray(contacts_after, dtype=int)
        if n == 0:
            return (np.empty((0, 3)), np.empty((0, 4))) + (() if ask is None else ([],))
        k0 = be.steps
        warnings0 = d.warning.number.copy()  # one array read (a list of structs: 0.3 ms)
        state0 = self._now(d)
        warm0 = d.qacc_warmstart.copy()[None]
        pushed = bool(forces.any())
        # a stretch that may recur (rollout_memo): nothing pushed since the reset, nor in it
        key = (None if pushed or n < 2 or be._forced or warnings0.any()
               else self.memo.key(d, k0, targets, ask))
        be._forced = be._forced or pushed
        hit = None if key is None else self.memo.get(key)
        if hit is not None:
            pos, quat = self._reuse(d, hit, targets[-1:], forces[-1:])
            touching = None if ask is None else list(hit.contacts)
        else:
            if key is None:
                state = self._roll(d, state0, warm0, targets, forces)
            else:  # split before the last step, to store the state there
                head = self._roll(d, state0, warm0, targets[:-1], forces[:-1])
                before_last = self.memo.before_last(d)
                state = np.concatenate([head, self._roll(
                    d, self._now(d), d.qacc_warmstart.copy()[None], targets[-1:],
                    forces[-1:])])
            qpos = state[:, self.qpos0:self.qvel0]
            if not self._trusted(d, state, qpos, k0, be.dt):
                return self._replay(be, state0[0], warm0[0], warnings0, k0, targets, forces,
                                    ask)
            pos, quat = qpos[:, 0:3].copy(), qpos[:, 3:7].copy()
            touching = None if ask is None else self.contacts(state0[0], state, ask)
            if key is not None:
                self.memo.put(key, Stretch(pos.copy(), quat.copy(), before_last, touching))
        # a stored stretch has no push
        applied = (None if hit is not None
                   else self._applied(state0[0] if n == 1 else state[-2], forces[-1]))
        d.xfrc_applied[:] = 0.0  # the step loop clears them after each step
        d.warning.number[:] = warnings0  # no warning arose (else not trusted): as before
        be._xfrc_dirty = False
        be.engine_advanced(n, applied)
        return (pos, quat) if ask is None else (pos, quat, touching)

    def _reuse(self, d: mujoco.MjData, hit: Stretch, last_target: np.ndarray,
               last_force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Leave ``d`` as after the stored stretch ``hit``: its state before the last step,
        then that step (``last_target`` (1, nu), ``last_force`` (1, nb, 3)) run again; its
        poses (copies)."""
        self.memo.restore(d, hit)
        last = self._roll(d, self._now(d), d.qacc_warmstart.copy()[None], last_target,
                          last_force)
        if not np.array_equal(last[0, self.qpos0:self.qpos0 + 3], hit.base_pos[-1]):
            raise LocoframeError("rollout memo: the replayed last step differs from the "
                                 "stored one (MuJoCo not deterministic here?)")
        return hit.base_pos.copy(), hit.base_quat.copy()

    def contacts(self, state0: np.ndarray, state: np.ndarray, ask: np.ndarray
                 ) -> list[frozenset[int]]:
        """The floor-contact bodies after each step ``ask`` of a stretch that started at
        ``state0`` (nstate,) and went through ``state`` (n, nstate).

        ``mj_step`` finds the contacts at the positions it starts from, so those after step
        ``j`` are the contacts at the positions after step ``j - 1``: ``mj_fwdPosition`` (the
        position stage of a step: kinematics, collision, constraints) on scratch data gives
        the same contacts with the same constraint rows (tested against ``contact_bodies``
        after every step of a walk)."""
        m, k = self.model, self.kin
        out = []
        for j in ask:
            k.qpos[:] = (state0 if j == 0 else state[j - 1])[self.qpos0:self.qvel0]
            mujoco.mj_fwdPosition(m, k)
            out.append(self._reader.bodies())
        return out

    def _now(self, d: mujoco.MjData) -> np.ndarray:
        """The full physics state of ``d`` (1, nstate)."""
        out = np.empty((1, self.nstate))
        mujoco.mj_getState(self.model, d, out[0], _FULL)
        return out

    def _roll(self, d: mujoco.MjData, state0: np.ndarray, warm0: np.ndarray,
              targets: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """Step ``d`` through ``targets`` (n, nu) and COM ``forces`` (n, nb, 3) from
        ``state0`` (1, nstate) and warm start ``warm0`` (1, nv); the states (n, nstate)."""
        m, n = self.model, len(targets)
        control = np.zeros((1, n, self.ncontrol))
        control[0, :, :m.nu] = targets
        xfrc = control[0, :, m.nu:].reshape(n, m.nbody, 6)
        xfrc[:, 1:, :3] = forces
        state = np.empty((1, n, self.nstate))
        self.rollout.rollout([m], [d], state0, control, control_spec=_CONTROL, skip_checks=True,
                             nstep=n, initial_warmstart=warm0, state=state)
        return state[0]

    def _trusted(self, d: mujoco.MjData, state: np.ndarray, qpos: np.ndarray, k0: int,
                 dt: float) -> bool:
        """Whether no step can have tripped a warning or the divergence rule (with margin)."""
        if d.warning.number.any():
            return False
        if not np.isfinite(state).all():
            return False
        times = state[:, 0]
        steps = k0 + 1 + np.arange(len(times))
        if (times < (steps - 0.5) * dt).any() or (np.diff(times) <= 0).any():
            return False
        qvel = state[:, self.qvel0:self.qvel0 + self.model.nv]
        vv = np.einsum("ij,ij->i", qvel, qvel)
        # the step loop's per-step screen (below it only the engine's warnings could fail a
        # step, and there were none); past it the replay applies the whole rule
        return bool((vv < MAX_ROOT_SPEED**2 * (1 - _MARGIN)).all()
                    and (qpos[:, 2] > MIN_ROOT_Z + _MARGIN).all())

    def _replay(self, be: Any, state0: np.ndarray, warm0: np.ndarray, warnings0: np.ndarray,
                k0: int, targets: np.ndarray, forces: np.ndarray, ask: np.ndarray | None
                ) -> tuple:
        """The same steps through the backend's own step loop, from the same start."""
        m, d = self.model, be.data
        mujoco.mj_setState(m, d, state0, _FULL)
        d.qacc_warmstart[:] = warm0
        d.xfrc_applied[:] = 0.0
        d.warning.number[:] = warnings0
        be._xfrc_dirty = False
        be.engine_restored(k0)
        n = len(targets)
        pos, quat = np.empty((n, 3)), np.empty((n, 4))
        pushed = np.flatnonzero(forces.any(axis=2).any(axis=1))
        bodies = {int(i): np.flatnonzero(forces[i].any(axis=1)) for i in pushed}
        wanted = set() if ask is None else {int(j) for j in ask}
        touching: dict[int, frozenset[int]] = {}
        for i in range(n):
            be.set_targets(targets[i])
            for b in bodies.get(i, ()):
                be.apply_force(int(b), forces[i, b])
            try:
                be.step()
            except SimulationDivergedError as exc:
                exc.step = i
                exc.base_pos, exc.base_quat = pos[:i].copy(), quat[:i].copy()
                raise
            pos[i], quat[i] = be.base_pose()
            if i in wanted:
                touching[i] = be.contact_bodies()
        return (pos, quat) + (() if ask is None else ([touching[int(j)] for j in ask],))

    def _applied(self, pre: np.ndarray, force: np.ndarray) -> ExternalForces:
        """The forces of the last step as ``step()`` records them (points: the COMs then)."""
        bodies = np.flatnonzero(force.any(axis=1))
        if not len(bodies):
            return ExternalForces.empty()
        m, k = self.model, self.kin
        k.qpos[:] = pre[self.qpos0:self.qvel0]
        mujoco.mj_kinematics(m, k)
        mujoco.mj_comPos(m, k)
        return ExternalForces(bodies.astype(int), k.xipos[bodies + 1].copy(),
                              force[bodies].copy())
