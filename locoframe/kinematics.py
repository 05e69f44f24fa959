"""URDF forward kinematics of single links, cheap enough for the per-step path.

A chain is the list of URDF joints from the root link to one link, prepared once
(:func:`fk_chains`, packed into arrays: :class:`Chains`); :meth:`Chains.pose` and
:meth:`Chains.frames` then evaluate link frames from the root's pose and the joint angles with
Rodrigues' formula, compiled (numba: a few µs for a leg, against about 90 µs in numpy on the
development machine, docs/timing.md §3). Backends use it for ``link_pose`` where the engine's
own read is slow (docs/engines.md), and the conformance suite checks every engine against the
full :meth:`locoframe.urdf.UrdfModel.link_poses`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from locoframe.robot import Robot


class Chains:
    """The root-to-link joint chains of a robot's links, as arrays.

    Joint ``i`` of the packed list: ``role[i]`` (its index in the joint vector, -1: fixed),
    origin ``xyz[i]`` (3,) and, with J the origin's rotation and K the cross-product matrix of
    the axis, ``jrot[i]`` = J, ``jk[i]`` = J K, ``jk2[i]`` = J K² (3, 3): the child frame is
    rotated by J R(q) = J + sin q (J K) + (1 - cos q) (J K²). Link ``b``'s chain is joints
    ``start[b]:end[b]``, root first.
    """

    def __init__(self, chains: list[list[tuple[int | None, np.ndarray, np.ndarray, np.ndarray,
                                                np.ndarray]]]):
        joints = [j for chain in chains for j in chain]
        self.end = np.cumsum([len(c) for c in chains]).astype(np.int64)
        self.start = self.end - np.array([len(c) for c in chains], dtype=np.int64)
        self.role = np.array([-1 if r is None else r for r, *_ in joints], dtype=np.int64)
        self.xyz = np.array([j[1] for j in joints], dtype=float).reshape(-1, 3)
        self.jrot, self.jk, self.jk2 = (np.array([j[k] for j in joints], dtype=float)
                                        .reshape(-1, 3, 3) for k in (2, 3, 4))

    def pose(self, body: int, pos: np.ndarray, rot: np.ndarray,
             q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Link ``body``'s frame (3,), (3, 3) from the root's ``pos``, ``rot`` and ``q`` (nj,)."""
        out_p, out_r = np.empty((1, 3)), np.empty((1, 3, 3))
        self._run(np.array([body], dtype=np.int64), pos, rot, q, out_p, out_r)
        return out_p[0], out_r[0]

    def frames(self, bodies: np.ndarray, pos: np.ndarray, rot: np.ndarray,
               q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Frames (k, 3), (k, 3, 3) of links ``bodies`` (k,)."""
        bodies = np.asarray(bodies, dtype=np.int64)
        out_p, out_r = np.empty((len(bodies), 3)), np.empty((len(bodies), 3, 3))
        self._run(bodies, pos, rot, q, out_p, out_r)
        return out_p, out_r

    def _run(self, bodies, pos, rot, q, out_p, out_r) -> None:
        _chain_frames(bodies, self.start, self.end, self.role, self.xyz, self.jrot, self.jk,
                      self.jk2, np.asarray(pos, dtype=float), np.asarray(rot, dtype=float),
                      np.asarray(q, dtype=float), out_p, out_r)


def fk_chains(robot: Robot, names: tuple[str, ...]) -> Chains:
    """The chains of the links ``names`` (in that order) of ``robot``'s URDF."""
    urdf = robot.urdf
    if getattr(urdf, "anchors", {}):  # MJCF joints away from their body origin
        raise NotImplementedError("link_pose of a model with joint anchors: use the engine's")
    role = {j: i for i, j in enumerate(robot.joint_names)}
    parent_joint = {j.child: j for j in urdf.joints}
    chains = []
    for name in names:
        chain = []
        link = name
        while link in parent_joint:
            j = parent_joint[link]
            x, y, z = j.axis
            k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
            movable = j.type in ("revolute", "continuous")
            chain.append((role.get(j.name) if movable else None, j.xyz, j.rot, j.rot @ k,
                          j.rot @ k @ k))
            link = j.parent
        chains.append(chain[::-1])
    return Chains(chains)


@numba.njit(cache=True, nogil=True)
def _chain_frames(bodies, start, end, role, xyz, jrot, jk, jk2, pos, rot, q, out_p,
                  out_r) -> None:  # pragma: no cover - compiled
    """pos += rot @ xyz; rot = rot @ (J + sin q JK + (1 - cos q) JK²) along each chain."""
    m = np.empty((3, 3))
    nxt = np.empty((3, 3))
    for n in range(bodies.shape[0]):
        b = bodies[n]
        p0, p1, p2 = pos[0], pos[1], pos[2]
        r = rot.copy()
        for i in range(start[b], end[b]):
            p0 += r[0, 0] * xyz[i, 0] + r[0, 1] * xyz[i, 1] + r[0, 2] * xyz[i, 2]
            p1 += r[1, 0] * xyz[i, 0] + r[1, 1] * xyz[i, 1] + r[1, 2] * xyz[i, 2]
            p2 += r[2, 0] * xyz[i, 0] + r[2, 1] * xyz[i, 1] + r[2, 2] * xyz[i, 2]
            if role[i] < 0:
                m[:, :] = jrot[i]
            else:
                a = q[role[i]]
                s, c = math.sin(a), 1.0 - math.cos(a)
                for u in range(3):
                    for v in range(3):
                        m[u, v] = jrot[i, u, v] + s * jk[i, u, v] + c * jk2[i, u, v]
            for u in range(3):
                for v in range(3):
                    nxt[u, v] = r[u, 0] * m[0, v] + r[u, 1] * m[1, v] + r[u, 2] * m[2, v]
            r[:, :] = nxt
        out_p[n, 0], out_p[n, 1], out_p[n, 2] = p0, p1, p2
        out_r[n] = r
