"""Decoding DART's collision result into locoframe :class:`~locoframe.backend.Contacts`."""

from __future__ import annotations

import numpy as np

from locoframe.backend import Contacts
from locoframe_dart.engine import dartpy


def decode_contacts(result: dartpy.collision.CollisionResult, shape_body: dict[int, int],
                    ground: frozenset[int]) -> Contacts:
    """Robot–ground contacts in ``result``, forces on the robot (world frame).

    ``shape_body`` maps ``id()`` of each robot shape to its body index; ``ground`` holds
    ``id()`` of the ground's shapes (the floor and the world's boxes). Contacts between other
    shapes are left out.
    """
    body, pos, normal, force = [], [], [], []
    for c in result.getContacts():
        s1 = id(c.collisionObject1.getShape())
        s2 = id(c.collisionObject2.getShape())
        if s2 in ground and s1 in shape_body:
            b, sign = shape_body[s1], 1.0
        elif s1 in ground and s2 in shape_body:
            b, sign = shape_body[s2], -1.0
        else:
            continue
        body.append(b)
        pos.append(c.point)
        normal.append(sign * c.normal)  # normal: object2 -> object1
        force.append(sign * c.force)  # force: on object1
    if not body:
        return Contacts.empty()
    return Contacts(np.array(body, int), np.array(pos, dtype=float),
                    np.array(normal, dtype=float), np.array(force, dtype=float))
