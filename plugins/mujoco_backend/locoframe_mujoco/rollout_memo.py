"""Exact memoisation of push-free open-loop stretches (docs/timing.md §3).

A sweep's runs all start from the same settled posture and walk the same gait without a push
until ``start_s`` (5 s of a 15 s run): the first third of every run's physics is the same
computation. MuJoCo is deterministic: ``mj_step`` from the same model, the same
``mjSTATE_INTEGRATION`` state (everything a step reads: time, positions, velocities, controls,
applied forces, warm start) and the same controls gives the same bits. So a stretch of steps is
a pure function of (model, start state, step index, targets), and its result can be reused,
with the floor contacts after the steps asked for (the sampler's windows) when there were.

:class:`RolloutMemo` keys a stretch by a digest of the compiled model (``mj_saveModel``, taken
at every look-up, so a model changed in place never reuses an old result), of the start state
and of the targets. It keeps, per stretch, the base poses of every step and the integration
state *before the last step*; a hit restores that state and steps the last step again, so
``MjData`` ends exactly as after the whole stretch (derived fields such as contacts included).

Only stretches that may recur are stored: no force since the last reset and none in the
stretch (``open_loop_rollout`` decides). A bounded LRU (``MAX_STEPS`` steps of poses) evicts
the least recently used stretch.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from dataclasses import dataclass

import mujoco
import numpy as np

INTEGRATION = int(mujoco.mjtState.mjSTATE_INTEGRATION)
MAX_STEPS = 200_000  # poses kept: 7 floats a step, about 11 MB


@dataclass(frozen=True)
class Stretch:
    """A stored stretch: poses after each step (n, 3), (n, 4); the integration state before
    its last step (its controls not yet written)."""

    base_pos: np.ndarray
    base_quat: np.ndarray
    before_last: np.ndarray
    contacts: list[frozenset[int]] | None = None  # after the asked steps (part of the key)


class RolloutMemo:
    """The stored stretches of one compiled model, least recently used first."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self._mjb = np.empty(mujoco.mj_sizeModel(model), np.uint8)
        self._state = np.empty(mujoco.mj_stateSize(model, INTEGRATION))
        self._stretches: OrderedDict[bytes, Stretch] = OrderedDict()
        self._steps = 0
        self.hits = self.misses = 0

    def key(self, data: mujoco.MjData, k0: int, targets: np.ndarray,
            ask: np.ndarray | None = None) -> bytes:
        """Digest of the model, the step index ``k0``, the state of ``data``, the
        stretch's ``targets`` (n, nu) and the steps ``ask`` whose contacts are wanted."""
        h = hashlib.blake2b(digest_size=20)
        mujoco.mj_saveModel(self.model, None, self._mjb)
        h.update(self._mjb)
        mujoco.mj_getState(self.model, data, self._state, INTEGRATION)
        h.update(self._state)
        h.update(np.array([k0, *targets.shape], np.int64))
        h.update(np.ascontiguousarray(targets, dtype=float))
        if ask is not None:
            h.update(b"ask")
            h.update(np.ascontiguousarray(ask, dtype=np.int64))
        return h.digest()

    def get(self, key: bytes) -> Stretch | None:
        """The stretch stored under ``key`` (then the most recently used), or None."""
        found = self._stretches.get(key)
        if found is None:
            self.misses += 1
            return None
        self._stretches.move_to_end(key)
        self.hits += 1
        return found

    def put(self, key: bytes, stretch: Stretch) -> None:
        """Store ``stretch``, evicting the least recently used beyond ``MAX_STEPS``."""
        n = len(stretch.base_pos)
        if n > MAX_STEPS or key in self._stretches:
            return
        self._stretches[key] = stretch
        self._steps += n
        while self._steps > MAX_STEPS:
            _, old = self._stretches.popitem(last=False)
            self._steps -= len(old.base_pos)

    def clear(self) -> None:
        """Forget every stored stretch."""
        self._stretches.clear()
        self._steps = 0

    def before_last(self, data: mujoco.MjData) -> np.ndarray:
        """The integration state of ``data`` now (a copy)."""
        out = np.empty_like(self._state)
        mujoco.mj_getState(self.model, data, out, INTEGRATION)
        return out

    def restore(self, data: mujoco.MjData, stretch: Stretch) -> None:
        """Put ``data`` in the state before the stretch's last step."""
        mujoco.mj_setState(self.model, data, stretch.before_last, INTEGRATION)
