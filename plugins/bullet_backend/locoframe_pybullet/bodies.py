"""Per-body engine I/O: the COM state PyBullet reports, and the external forces written to it."""

from __future__ import annotations

import numpy as np

from locoframe_pybullet.engine import p


def read_bodies(client: int, rid: int, child_links: list[int], has_base: bool,
                base: tuple[float, ...] | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """COM (n, 3), inertial-frame quaternions (n, 4) xyzw, COM velocities (n, 3), (n, 3).

    ``child_links``: the PyBullet link indices of the bodies after the base; ``has_base``: the
    base is the first body. ``base``: the base row (COM position, quaternion, velocities) if
    already read. Only the COM (inertial) frames are used: getLinkStates' link frames ([4], [5])
    are composed in single precision by the client.
    """
    c = client
    states = p.getLinkStates(rid, child_links, computeLinkVelocity=1,
                             computeForwardKinematics=1, physicsClientId=c)
    rows = [(*s[0], *s[1], *s[6], *s[7]) for s in states]
    if has_base:
        if base is None:
            bpos, born = p.getBasePositionAndOrientation(rid, physicsClientId=c)
            bv, bw = p.getBaseVelocity(rid, physicsClientId=c)
            base = (*bpos, *born, *bv, *bw)
        rows.insert(0, base)
    a = np.array(rows)
    return a[:, 0:3], a[:, 3:7], a[:, 7:10], a[:, 10:13]


def write_forces(client: int, rid: int, links: list[int],
                 pending: list[tuple[int, np.ndarray, np.ndarray | None]]) -> np.ndarray:
    """Apply the ``pending`` forces (world frame) at their points, the COM by default.

    ``links``: the PyBullet link index of each body. Returns the points used (e, 3).
    """
    c = client
    points = []
    for body, force, point in pending:
        link = links[body]
        if point is None:
            if link < 0:
                point = np.array(p.getBasePositionAndOrientation(rid, physicsClientId=c)[0])
            else:
                point = np.array(p.getLinkState(rid, link, computeForwardKinematics=1,
                                                physicsClientId=c)[0])
        p.applyExternalForce(rid, link, force.tolist(), point.tolist(), p.WORLD_FRAME,
                             physicsClientId=c)
        points.append(point)
    return np.array(points)
