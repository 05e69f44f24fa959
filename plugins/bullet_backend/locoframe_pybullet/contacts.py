"""Decoding PyBullet's contact points into locoframe :class:`~locoframe.backend.Contacts`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoframe.backend import Contacts


def has_force(pt: tuple) -> bool:
    """Whether a ``getContactPoints`` point carries a force (normal or either friction)."""
    return pt[9] != 0.0 or pt[10] != 0.0 or pt[12] != 0.0


def decode_contacts(pts: Sequence[tuple], body_of_link: dict[int, int]) -> Contacts:
    """Robot–ground contacts from ``getContactPoints(bodyA=robot, bodyB=ground)``.

    Forces are those on the robot (world frame): normal force along the contact normal plus the
    two lateral friction forces; points without force are dropped. ``body_of_link`` maps
    PyBullet's link index to the snapshot's body index.
    """
    rows = [(pt[3], *pt[5], *pt[7], pt[9], pt[10], *pt[11], pt[12], *pt[13]) for pt in pts]
    if not rows:
        return Contacts.empty()
    a = np.array(rows)
    n = a[:, 4:7]
    force = a[:, 7:8] * n + a[:, 8:9] * a[:, 9:12] + a[:, 12:13] * a[:, 13:16]
    keep = np.any(force != 0.0, axis=1)
    if not keep.all():
        a, n, force = a[keep], n[keep], force[keep]
        if not len(a):
            return Contacts.empty()
    body = np.array([body_of_link[int(lk)] for lk in a[:, 0]], dtype=int)
    return Contacts(body, a[:, 1:4].copy(), n.copy(), force)
