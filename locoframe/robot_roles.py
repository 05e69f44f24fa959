"""Feet and joint roles of a robot model, for ``robot init`` (docs/robots.md §2).

* feet: the link with the lowest collision geometry, and the lowest link on the other side of
  the body in another branch of the tree;
* roles: the movable joints between the torso and each foot, by their axis in the torso
  frame at the standing posture and their place in the chain; joints both legs share are
  torso roles; every other joint keeps its own name as a role.

A joint whose axis lies within :data:`DECIDED_DEG` of a body axis is of that kind (x roll,
y pitch, z yaw). A tilted joint takes the kind of the nearest body axis if the next one is
at least :data:`CLEAR_DEG` further; else the chain decides if it can (the other kind is
already taken on its side of the knee); else the role is reported as not decided (taken from
the joint's name if that names one of the two kinds, else left to the user).
"""

from __future__ import annotations

import numpy as np

from locoframe.errors import ConfigError
from locoframe.model.tree import RobotModel
from locoframe.robot_package import slug
from locoframe.urdf import Joint

KINDS = ("roll", "pitch", "yaw")
BODY_AXES = {"roll": 0, "pitch": 1, "yaw": 2}
DECIDED_DEG = 25.0  # an axis this close to a body axis is of its kind
CLEAR_DEG = 20.0  # a tilted axis: the nearest body axis wins by at least this much
MOVABLE = ("revolute", "continuous")

Roles = dict[str, tuple[Joint, int]]


def free_key(taken: dict, key: str) -> str:
    """``key``, or ``key_2``, ``key_3`` ... if taken (two joints whose names give one slug keep
    a role each)."""
    k, n = key, 1
    while k in taken:
        n += 1
        k = f"{key}_{n}"
    return k


def world_axis(poses: dict, j: Joint) -> np.ndarray:
    """The joint's axis (3,) in the world (the root frame) at ``poses``."""
    _, r = poses[j.parent]
    return r @ j.rot @ j.axis


def chain(model: RobotModel, link: str) -> list[Joint]:
    """The joints from the root to ``link``."""
    parent = model.parent_joint()
    out = []
    while link in parent:
        out.append(parent[link])
        link = parent[link].parent
    return out[::-1]


def find_feet(model: RobotModel, q: dict[str, float]) -> dict[str, str]:
    """{"left": link, "right": link} (module docstring)."""
    poses = model.link_poses(q)
    low = {n: model.lowest_z(q, [n]) for n, g in model.geoms.items() if g}
    if not low:
        raise ConfigError("the model has no collision geometry: feet cannot be found",
                          file=str(model.path))
    first = min(low, key=low.get)
    first_chain = {j.name for j in chain(model, first)}
    side1 = poses[first][0][1]
    best = None
    for name, _z in sorted(low.items(), key=lambda kv: kv[1]):
        joints = chain(model, name)
        if not joints or joints[-1].name in first_chain or name == first:
            continue
        own = [j for j in joints if j.name not in first_chain]
        if not any(j.type in MOVABLE for j in own):
            continue
        if poses[name][0][1] * side1 < 0:
            best = name
            break
    if best is None:
        raise ConfigError(f"found one foot ({first!r}) but no second foot on the other side "
                          "of the body", file=str(model.path))
    left, right = (first, best) if side1 > 0 else (best, first)
    return {"left": left, "right": right}


def _degrees(a: np.ndarray) -> np.ndarray:
    """Angle (deg) between the axis line and each body axis."""
    return np.degrees(np.arccos(np.clip(np.abs(a), 0.0, 1.0)))


def _fmt(a: np.ndarray) -> list[float]:
    return np.round(a, 3).tolist()


def _knee_index(kinds: list[str | None], leg: list[Joint]) -> int | None:
    pitch = [i for i, k in enumerate(kinds) if k == "pitch"]
    if len(pitch) < 3:
        return None
    return next((i for i in pitch if "knee" in leg[i].name.lower()), pitch[len(pitch) // 2])


def _classify(leg: list[Joint], axes: list[np.ndarray], prefix: str, notes: list[str],
              undecided: list[str]) -> list[str | None]:
    """Each joint's kind (module docstring), None where nothing decides it."""
    kinds: list[str | None] = []
    ties: dict[int, tuple[str, str]] = {}
    for i, (j, a) in enumerate(zip(leg, axes, strict=True)):
        deg = _degrees(a)
        order = np.argsort(deg)
        near, second = KINDS[order[0]], KINDS[order[1]]
        if deg[order[0]] <= DECIDED_DEG:
            kinds.append(near)
        elif deg[order[1]] - deg[order[0]] >= CLEAR_DEG:
            kinds.append(near)
            notes.append(f"joint {j.name!r}: axis {_fmt(a)} is {deg[order[0]]:.0f}° from the "
                         f"{near} axis, {deg[order[1]]:.0f}° from the {second} axis: {near}")
        else:
            kinds.append(None)
            ties[i] = (near, second)
    knee = _knee_index(kinds, leg)
    by_axis = list(kinds)  # only what the axes decided counts for the chain
    for i, pair in ties.items():
        above = knee is None or i < knee
        side = [k for m, k in enumerate(by_axis) if k and (knee is None or (m < knee) == above)]
        free = [k for k in pair if k not in side]
        j, deg = leg[i], _degrees(axes[i])
        tilt = (f"joint {j.name!r}: axis {_fmt(axes[i])} is {deg[BODY_AXES[pair[0]]]:.0f}° "
                f"from the {pair[0]} axis and {deg[BODY_AXES[pair[1]]]:.0f}° from the "
                f"{pair[1]} axis")
        if len(free) == 1:
            kinds[i] = free[0]
            taken = next(k for k in pair if k != free[0])
            notes.append(f"{tilt}: {free[0]}, since its side of the knee has a {taken} "
                         "joint already")
            continue
        hint = next((w for w in pair if w in j.name.lower()), None)
        kinds[i] = hint
        undecided.append(f"{prefix} leg: {tilt}: the axes do not decide its role; "
                         + (f"taken as {hint} from its name (a {hint} command also turns it "
                            f"about the {next(k for k in pair if k != hint)} axis)" if hint
                            else "it keeps its own name as a role: map it by hand"))
    return kinds


def _ends(joints: list, hip: str, ankle: str | None, typed: list, knee: int | None,
          prefix: str, out: Roles, undecided: list[str]) -> list:
    """Give the first of ``joints`` above the knee the ``hip`` role and (``ankle``) the last
    below it the ``ankle`` role (without a knee: the first and the last); a role without a
    joint goes in ``undecided``; the joints left are returned."""
    def above(x) -> bool:
        return knee is not None and typed.index(x) < knee

    ups = joints if knee is None else [x for x in joints if above(x)]
    downs = joints[1:] if knee is None else [x for x in joints if not above(x)]
    taken = []
    if ups:
        out[hip] = ups[0][0], ups[0][2]
        taken.append(ups[0])
    if ankle and downs:
        out[ankle] = downs[-1][0], downs[-1][2]
        taken.append(downs[-1])
    for role, have in ((hip, ups), (ankle, downs)):
        if role and not have:
            undecided.append(f"{prefix} leg: no {role.replace('_', ' ')} joint")
    return [x for x in joints if x not in taken]


def leg_roles(leg: list[Joint], axes: list[np.ndarray], prefix: str, notes: list[str],
              undecided: list[str]) -> Roles:
    """A leg's own movable joints (root to foot) and their axes -> {role: (joint, sign)}."""
    kinds = _classify(leg, axes, prefix, notes, undecided)
    typed = [(j, k, 1 if k is None or axes[i][BODY_AXES[k]] > 0 else -1)
             for i, (j, k) in enumerate(zip(leg, kinds, strict=True))]
    pitch = [x for x in typed if x[1] == "pitch"]
    roll = [x for x in typed if x[1] == "roll"]
    yaw = [x for x in typed if x[1] == "yaw"]
    out: Roles = {}
    extra = [x for x in typed if x[1] is None]
    knee = _knee_index(kinds, leg)
    if knee is not None:
        i = pitch.index(typed[knee])
        for role, x in (("hip_pitch", pitch[i - 1]), ("knee", pitch[i]),
                        ("ankle_pitch", pitch[i + 1])):
            out[role] = x[0], x[2]
        extra += [x for x in pitch if x not in (pitch[i - 1], pitch[i], pitch[i + 1])]
    else:
        undecided.append(f"{prefix} leg: {len(pitch)} pitch joint(s), expected hip, knee and "
                         "ankle: map the pitch roles by hand")
        extra += pitch
    extra += _ends(roll, "hip_roll", "ankle_roll", typed, knee, prefix, out, undecided)
    extra += _ends(yaw, "hip_yaw", None, typed, knee, prefix, out, [])  # yaw is optional
    for j, kind, sign in extra:
        out[free_key(out, f"extra_{slug(j.name)}")] = j, sign
        if kind is not None:
            undecided.append(f"{prefix} leg: joint {j.name!r} ({kind}) has no standard role")
    return {(f"{prefix}_{r}" if not r.startswith("extra_") else r[6:]): v
            for r, v in out.items()}


def assign_roles(model: RobotModel, q: dict[str, float], feet: dict[str, str],
                 notes: list[str], undecided: list[str]) -> Roles:
    """Every movable joint's role and sign at the posture ``q`` (module docstring)."""
    poses = model.link_poses(q)
    chains = {s: chain(model, link) for s, link in feet.items()}
    shared = [j for j in chains["left"] if j in chains["right"]]
    roles: Roles = {}
    for j in shared:
        if j.type not in MOVABLE:
            continue
        a = world_axis(poses, j)
        kind = KINDS[int(np.argmax(np.abs(a)))]
        role = f"torso_{kind}"
        if role in roles:
            role = slug(j.name)
        roles[free_key(roles, role)] = j, 1 if a[BODY_AXES[kind]] > 0 else -1
    for side, prefix in (("left", "l"), ("right", "r")):
        own = [j for j in chains[side] if j not in shared and j.type in MOVABLE]
        axes = [world_axis(poses, j) for j in own]
        for role, v in leg_roles(own, axes, prefix, notes, undecided).items():
            roles[free_key(roles, role)] = v
    used = {j.name for j, _ in roles.values()}
    for j in model.joints:
        if j.type in MOVABLE and j.name not in used:
            roles[free_key(roles, slug(j.name))] = j, 1
    return roles

