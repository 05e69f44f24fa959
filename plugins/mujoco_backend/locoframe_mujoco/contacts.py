"""Decoding MuJoCo's contacts with the ground into locoframe's terms (docs/engines.md §2).

The ground is every geom of the world body: the floor and the world's boxes (docs/physics.md §5).

Forces are those on the robot, world frame. The pyramidal cone is decoded vectorised
(mju_decodePyramid): normal = Σ edge forces, tangential_j = μ_j (f_2j − f_2j+1); other cones
fall back to ``mj_contactForce``. Only active contacts (with a constraint row) count.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numba
import numpy as np

from locoframe.backend import Contacts
from locoframe.sensor_kernels import add_contact


class ContactReader:
    """The ground contacts of one model/data pair (body indices exclude MuJoCo's world body).
    ``floor``: the floor geom's id."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, floor: int):
        self.model, self.data, self.floor = model, data, floor
        self._geom_body = model.geom_bodyid - 1
        self._mask_for: tuple[int, ...] | None = None
        self._geom_mask = np.zeros(model.ngeom, bool)
        self._pyramidal = model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
        self._edges = np.arange(4)
        self._f6 = np.zeros(6)
        self._owner, self._pos, self._fn = np.empty(0, np.int64), np.empty((0, 3)), np.empty(0)

    def all(self) -> Contacts:
        """Every robot–floor contact: body, position, normal (into the robot), force."""
        d = self.data
        n = d.ncon
        if n == 0:
            return Contacts.empty()
        con = d.contact
        geom = con.geom[:n]
        adr = con.efc_address[:n]
        gb = self._geom_body
        keep = (adr >= 0) & ((gb[geom[:, 0]] < 0) | (gb[geom[:, 1]] < 0))
        if not keep.any():
            return Contacts.empty()
        idx = np.flatnonzero(keep)
        local = self._local_forces(idx, adr[idx], con.dim[idx], con.friction[idx])
        frame = con.frame[idx].reshape(-1, 3, 3)
        force = np.einsum("kji,kj->ki", frame, local)  # frame.T @ f: force on geom2
        normal = frame[:, 0].copy()
        robot_is_1 = gb[geom[idx, 1]] < 0  # the ground is geom 2: flip to the force on the robot
        force[robot_is_1] *= -1.0
        normal[robot_is_1] *= -1.0
        robot_geom = np.where(robot_is_1, geom[idx, 0], geom[idx, 1])
        return Contacts(self._geom_body[robot_geom], con.pos[idx].copy(), normal, force)

    def bodies(self) -> frozenset[int]:
        """Bodies touching the floor, without decoding forces."""
        d = self.data
        n = d.ncon
        if n == 0:
            return frozenset()
        con = d.contact
        return frozenset(_touching(n, con.geom, con.efc_address,
                                   self._geom_body).tolist())

    def on(self, bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Contacts on ``bodies``: body (k,), position (k, 3), normal force (k,) N.

        The normal force is the contact frame's first component: the sum of the pyramid's edge
        forces (pyramidal cone), else ``mj_contactForce``; nothing is rotated. A feedback
        controller calls this every step: one compiled pass over the contact arrays
        (:func:`_select`; pyramidal cone), the mask of ``bodies`` kept.
        """
        d = self.data
        n = d.ncon
        if n == 0:
            return np.zeros(0, int), np.zeros((0, 3)), np.zeros(0)
        con = d.contact
        mask = self._mask(bodies)
        if self._pyramidal:
            if len(self._fn) < n:  # room for every contact
                self._owner = np.empty(n, np.int64)
                self._pos, self._fn = np.empty((n, 3)), np.empty(n)
            k = _select(n, con.geom, con.efc_address, con.dim, con.pos, d.efc_force,
                        mask, self._geom_body, self._owner, self._pos, self._fn)
            if k >= 0:  # else a contact with dim != 3
                return self._owner[:k].copy(), self._pos[:k].copy(), self._fn[:k].copy()
        geom, adr = con.geom[:n], con.efc_address[:n]
        g1, g2 = geom[:, 0], geom[:, 1]
        gb = self._geom_body
        other = np.where(gb[g1] < 0, g2, g1)  # the robot's geom if the ground is one
        keep = mask[other] & (adr >= 0) & ((gb[g1] < 0) | (gb[g2] < 0))
        idx = np.flatnonzero(keep)
        fn = self._local_forces(idx, adr[idx], con.dim[idx], con.friction[idx])[:, 0]
        return self._geom_body[other[idx]], con.pos[idx], fn

    def sensor_loads(self, feet: tuple[int, int], xpos: np.ndarray, xmat: np.ndarray,
                     sensors: np.ndarray, tol: float, out: np.ndarray) -> bool:
        """The foot load sensors into ``out`` (2, S) in one compiled call (pyramidal cone): the
        active ground contacts on ``feet`` (left, right), as :meth:`on` selects them, through
        :func:`locoframe.sensor_kernels.add_contact` in contact order on the feet's link
        frames from ``xpos`` (nb, 3) and ``xmat`` (nb, 3, 3): the operations of
        ``RobotSensors.contact_foot_loads`` (so the same bits). False, ``out`` untouched, where
        the cone is not pyramidal or a contact on the feet has ``dim != 3``."""
        read = self.loads_reader(feet, xpos, xmat, sensors, tol)
        return read is not None and read(out)

    def loads_reader(self, feet: tuple[int, int], xpos: np.ndarray, xmat: np.ndarray,
                     sensors: np.ndarray, tol: float) -> Callable[[np.ndarray], bool] | None:
        """:meth:`sensor_loads` with every argument but ``out`` bound: ``read(out) -> bool``,
        six reads of MuJoCo's arrays and one compiled call of few arguments (a feedback
        controller reads it every step; docs/timing.md §3). None where the cone is not
        pyramidal. ``xpos``, ``xmat`` must be views onto this reader's data."""
        if not self._pyramidal:
            return None
        d = self.data
        geom_map = self._geom_map(feet)
        left, right = int(feet[0]), int(feet[1])
        dist = np.empty(sensors.shape[1])

        def read(out: np.ndarray) -> bool:
            n = d.ncon
            if n == 0:
                out[:, :] = 0.0
                return True
            con = d.contact
            return _sensor_loads(n, con.geom, con.efc_address, con.dim, con.pos, d.efc_force,
                                 geom_map, left, right, xpos, xmat, sensors, tol, dist, out)
        return read

    def _geom_map(self, feet: tuple[int, int]) -> np.ndarray:
        """(ngeom,) int64: -1 for a ground geom (the world body's), the body index for a geom
        of one of ``feet``, -2 for the robot's other geoms."""
        gb = self._geom_body
        return np.where(gb < 0, -1, np.where(np.isin(gb, feet), gb, -2)).astype(np.int64)

    def _mask(self, bodies: tuple[int, ...]) -> np.ndarray:
        """(ngeom,) bool: the geom belongs to one of ``bodies`` (kept for the last tuple)."""
        if self._mask_for != bodies:
            self._geom_mask = np.isin(self._geom_body, np.asarray(bodies, dtype=np.int64))
            self._mask_for = bodies
        return self._geom_mask

    def _local_forces(self, idx: np.ndarray, adr: np.ndarray, dim: np.ndarray,
                      mu: np.ndarray) -> np.ndarray:
        """Contact-frame forces (k, 3): normal, tangential 1, tangential 2."""
        if self._pyramidal and np.all(dim == 3):
            pf = self.data.efc_force[adr[:, None] + self._edges]  # (k, 4) pyramid edges
            return np.column_stack([pf.sum(axis=1), (pf[:, 0] - pf[:, 1]) * mu[:, 0],
                                    (pf[:, 2] - pf[:, 3]) * mu[:, 1]])
        out = np.empty((len(idx), 3))
        for row, i in enumerate(idx):
            mujoco.mj_contactForce(self.model, self.data, int(i), self._f6)
            out[row] = self._f6[:3]
        return out


@numba.njit(cache=True, nogil=True)
def _touching(n: int, geom: np.ndarray, adr: np.ndarray, geom_body: np.ndarray
              ) -> np.ndarray:  # pragma: no cover - compiled
    """The bodies (with repeats) of the robot geoms in the first ``n`` contacts that are
    active (``efc_address >= 0``) and touch a ground geom."""
    out = np.empty(n, np.int64)
    k = 0
    for i in range(n):
        g1, g2 = geom[i, 0], geom[i, 1]
        f1, f2 = geom_body[g1] < 0, geom_body[g2] < 0  # a ground geom (the world body's)
        if adr[i] >= 0 and f1 != f2:
            out[k] = geom_body[g2 if f1 else g1]
            k += 1
    return out[:k]


@numba.njit(cache=True, nogil=True)
def _select(n: int, geom: np.ndarray, adr: np.ndarray, dim: np.ndarray, cpos: np.ndarray,
            efc_force: np.ndarray, mask: np.ndarray, geom_body: np.ndarray,
            owner: np.ndarray, pos: np.ndarray, fn: np.ndarray) -> int:  # pragma: no cover
    """The active ground contacts of geoms in ``mask`` written into the first k rows of
    ``owner`` (body), ``pos`` and ``fn`` (normal force: the pyramidal cone's four edge forces
    summed); returns k, or -1 at a contact with ``dim != 3`` (the caller then decodes with
    ``mj_contactForce``). Writing into the caller's buffers keeps the call cheap: no arrays
    are made and boxed here (docs/timing.md §3)."""
    k = 0
    for i in range(n):
        g1, g2 = geom[i, 0], geom[i, 1]
        f1, f2 = geom_body[g1] < 0, geom_body[g2] < 0  # a ground geom (the world body's)
        g = g2 if f1 and not f2 else g1 if f2 and not f1 else -1
        if g >= 0 and adr[i] >= 0 and mask[g]:
            if dim[i] != 3:
                return -1
            owner[k] = geom_body[g]
            pos[k, 0], pos[k, 1], pos[k, 2] = cpos[i, 0], cpos[i, 1], cpos[i, 2]
            a = adr[i]
            fn[k] = efc_force[a] + efc_force[a + 1] + efc_force[a + 2] + efc_force[a + 3]
            k += 1
    return k


@numba.njit(cache=True, nogil=True)
def _sensor_loads(n: int, geom: np.ndarray, adr: np.ndarray, dim: np.ndarray, cpos: np.ndarray,
                  efc_force: np.ndarray, geom_map: np.ndarray, left: int, right: int,
                  xpos: np.ndarray, xmat: np.ndarray, sensors: np.ndarray, tol: float,
                  dist: np.ndarray, out: np.ndarray) -> bool:  # pragma: no cover - compiled
    """``ContactReader.sensor_loads`` on the first ``n`` contacts: a contact counts where
    exactly one geom is ground (``geom_map`` -1), the other is on a foot (``geom_map`` >= 0)
    and it is active; its normal force is the pyramid's four edge forces summed (as
    :func:`_select`). False, ``out`` untouched, at a counted contact with ``dim != 3``."""
    for i in range(n):
        g = _foot_geom(geom[i, 0], geom[i, 1], geom_map)
        if g >= 0 and adr[i] >= 0 and dim[i] != 3:
            return False
    out[:, :] = 0.0
    for i in range(n):
        g = _foot_geom(geom[i, 0], geom[i, 1], geom_map)
        if g >= 0 and adr[i] >= 0:
            a = adr[i]
            fn = efc_force[a] + efc_force[a + 1] + efc_force[a + 2] + efc_force[a + 3]
            body = geom_map[g]
            s = 1 if body == right else 0
            foot = right if s else left
            add_contact(out, s, cpos[i], fn, xpos[foot], xmat[foot], sensors, tol, dist)
    return True


@numba.njit(cache=True, nogil=True)
def _foot_geom(g1: int, g2: int, geom_map: np.ndarray) -> int:  # pragma: no cover - compiled
    """The foot geom of a contact of a ground geom with a foot geom, else -1."""
    f1, f2 = geom_map[g1] == -1, geom_map[g2] == -1
    g = g2 if f1 and not f2 else g1 if f2 and not f1 else -1
    return g if g >= 0 and geom_map[g] >= 0 else -1
