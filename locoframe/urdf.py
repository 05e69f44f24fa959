"""A small URDF reader: the kinematic tree, joint limits and inertials, and forward kinematics.

Enough for what the core needs without a physics engine: validating a robot spec against its
model, placing the robot on the ground (the lowest sole point at a posture) and the reference
masses, COMs and inertias that every backend is checked against.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from locoframe.errors import ModelLoadError


@dataclass(frozen=True)
class Inertial:
    """Mass (kg), COM (3,) in the link frame, inertia (3, 3) about the COM in the link frame."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class Box:
    """A collision box: centre (3,) in the link frame (no rotation), full size (3,)."""

    center: np.ndarray
    size: np.ndarray


@dataclass(frozen=True)
class Joint:
    """A URDF joint; origin is the child frame in the parent frame (xyz (3,), rotation (3, 3))."""

    name: str
    type: str
    parent: str
    child: str
    xyz: np.ndarray
    rot: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float
    effort: float
    velocity: float


@dataclass(frozen=True)
class UrdfModel:
    """A parsed URDF: links in file order, joints in file order (a tree rooted at ``root``)."""

    path: Path
    name: str
    links: tuple[str, ...]
    inertials: dict[str, Inertial]
    boxes: dict[str, tuple[Box, ...]]
    joints: tuple[Joint, ...]
    root: str

    @property
    def movable_joints(self) -> tuple[Joint, ...]:
        """Revolute and continuous joints, in file order."""
        return tuple(j for j in self.joints if j.type in ("revolute", "continuous"))

    def joint(self, name: str) -> Joint:
        """The joint called ``name``; ``KeyError`` if there is none."""
        for j in self.joints:
            if j.name == name:
                return j
        raise KeyError(name)

    @property
    def total_mass(self) -> float:
        """Sum of all link masses (kg)."""
        return sum(i.mass for i in self.inertials.values())

    def link_poses(self, q: dict[str, float]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """World pose (position (3,), rotation (3, 3)) of every link, root at the origin.

        ``q`` maps joint names to angles (rad); missing joints are at 0.
        """
        poses = {self.root: (np.zeros(3), np.eye(3))}
        for j in self.joints:  # URDF files list joints parent-first in practice; enforce it
            if j.parent not in poses:
                raise ModelLoadError(f"{self.path}: joint {j.name!r} comes before its parent link")
            p, r = poses[j.parent]
            rot = r @ j.rot
            if j.type in ("revolute", "continuous"):
                rot = rot @ axis_rotation(j.axis, q.get(j.name, 0.0))
            poses[j.child] = (p + r @ j.xyz, rot)
        return poses

    def com(self, q: dict[str, float]) -> np.ndarray:
        """Whole-body COM (3,) with the root link frame at the origin."""
        poses = self.link_poses(q)
        total = np.zeros(3)
        for link, inertial in self.inertials.items():
            p, r = poses[link]
            total += inertial.mass * (p + r @ inertial.com)
        return total / self.total_mass

    def box_corners(self, q: dict[str, float], link: str) -> np.ndarray:
        """Corners (8·nboxes, 3) of a link's collision boxes, root link frame at the origin."""
        p, r = self.link_poses(q)[link]
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        out = [p + (b.center + signs * b.size / 2) @ r.T for b in self.boxes.get(link, ())]
        return np.concatenate(out) if out else np.zeros((0, 3))


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix (3, 3) about a unit ``axis`` (3,) by ``angle`` (rad)."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw (fixed axes x, y, z) as a rotation matrix (3, 3)."""
    rx = axis_rotation(np.array([1.0, 0, 0]), rpy[0])
    ry = axis_rotation(np.array([0, 1.0, 0]), rpy[1])
    rz = axis_rotation(np.array([0, 0, 1.0]), rpy[2])
    return rz @ ry @ rx


def matrix_rpy(r: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw of a rotation matrix (3, 3), the inverse of :func:`rpy_matrix`
    (yaw 0 at the gimbal lock, pitch ±pi/2)."""
    pitch = math.asin(-max(-1.0, min(1.0, float(r[2, 0]))))
    if abs(r[2, 0]) < 1 - 1e-9:
        return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])
    return math.atan2(-r[1, 2], r[1, 1]), pitch, 0.0


def _vec(el: ET.Element | None, attr: str, default: str) -> np.ndarray:
    text = default if el is None else el.get(attr, default)
    return np.array([float(v) for v in text.split()], dtype=float)


def _inertial(path: Path, link: ET.Element) -> Inertial | None:
    el = link.find("inertial")
    if el is None:
        return None
    origin = el.find("origin")
    if origin is not None and np.any(_vec(origin, "rpy", "0 0 0")):
        rot = rpy_matrix(_vec(origin, "rpy", "0 0 0"))
    else:
        rot = np.eye(3)
    try:
        mass = float(el.find("mass").get("value"))
        i = el.find("inertia")
        ixx, ixy, ixz, iyy, iyz, izz = (float(i.get(k)) for k in
                                        ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
    except (AttributeError, TypeError, ValueError) as exc:
        raise ModelLoadError(f"{path}: link {link.get('name')!r}: bad <inertial>: {exc}") from exc
    where = f"{path}: link {link.get('name')!r}: <inertial>"
    if not (math.isfinite(mass) and mass > 0):
        raise ModelLoadError(f"{where} <mass value>: expected a finite number > 0 kg, got {mass!r}")
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    com = _vec(origin, "xyz", "0 0 0")
    if not (np.all(np.isfinite(inertia)) and np.all(np.isfinite(com)) and np.all(np.isfinite(rot))):
        raise ModelLoadError(f"{where}: <inertia> and <origin> must be finite numbers, got "
                             f"inertia {[ixx, ixy, ixz, iyy, iyz, izz]}, origin {com.tolist()}")
    return Inertial(mass, com, rot @ inertia @ rot.T)


def _boxes(path: Path, link: ET.Element) -> tuple[Box, ...]:
    out = []
    for col in link.findall("collision"):
        box = col.find("geometry/box")
        if box is not None:
            try:
                center, size = _vec(col.find("origin"), "xyz", "0 0 0"), _vec(box, "size", "0 0 0")
            except ValueError as exc:
                raise ModelLoadError(f"{path}: link {link.get('name')!r}: bad <collision> box: "
                                     f"{exc}") from exc
            if not (np.all(np.isfinite(center)) and size.shape == (3,) and np.all(size > 0)
                    and np.all(np.isfinite(size))):
                raise ModelLoadError(f"{path}: link {link.get('name')!r}: <collision> box: "
                                     f"expected a finite origin and three finite sizes > 0 m, "
                                     f"got origin {center.tolist()}, size {size.tolist()}")
            out.append(Box(center, size))
    return tuple(out)


def _joint(path: Path, el: ET.Element) -> Joint:
    name = el.get("name", "?")
    try:
        origin = el.find("origin")
        limit = el.find("limit")
        axis = _vec(el.find("axis"), "xyz", "1 0 0")
        _check_joint(path, name, el.get("type", "fixed"), origin, axis, limit)
        return Joint(
            name=name, type=el.get("type", "fixed"),
            parent=el.find("parent").get("link"), child=el.find("child").get("link"),
            xyz=_vec(origin, "xyz", "0 0 0"), rot=rpy_matrix(_vec(origin, "rpy", "0 0 0")),
            axis=axis / np.linalg.norm(axis),
            lower=float(limit.get("lower", -math.inf)) if limit is not None else -math.inf,
            upper=float(limit.get("upper", math.inf)) if limit is not None else math.inf,
            effort=float(limit.get("effort", math.inf)) if limit is not None else math.inf,
            velocity=float(limit.get("velocity", math.inf)) if limit is not None else math.inf,
        )
    except (AttributeError, TypeError, ValueError) as exc:
        raise ModelLoadError(f"{path}: joint {name!r} is malformed: {exc}") from exc


def _check_joint(path: Path, name: str, kind: str, origin: ET.Element | None,
                 axis: np.ndarray, limit: ET.Element | None) -> None:
    """Finite origin and axis, a non-zero axis, limits that are numbers (lower <= upper) and
    positive effort and velocity limits; else :class:`ModelLoadError` naming the attribute."""
    where = f"{path}: joint {name!r}"
    for attr in ("xyz", "rpy"):
        v = _vec(origin, attr, "0 0 0")
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise ModelLoadError(f"{where}: <origin {attr}>: expected three finite numbers, "
                                 f"got {v.tolist()}")
    if kind != "fixed" and (axis.shape != (3,) or not np.all(np.isfinite(axis))
                            or not np.any(axis)):
        raise ModelLoadError(f"{where}: <axis xyz>: expected a finite non-zero vector, "
                             f"got {axis.tolist()}")
    if limit is None or kind == "fixed":
        return
    got = {k: float(limit.get(k)) for k in ("lower", "upper", "effort", "velocity")
           if limit.get(k) is not None}
    for k, v in got.items():
        if math.isnan(v) or (k in ("effort", "velocity") and not v > 0):
            allowed = "a number > 0" if k in ("effort", "velocity") else "a number"
            raise ModelLoadError(f"{where}: <limit {k}>: expected {allowed}, got {v!r}")
    if got.get("lower", -math.inf) > got.get("upper", math.inf):
        raise ModelLoadError(f"{where}: <limit>: lower {got['lower']!r} > upper {got['upper']!r}")


def parse_urdf_root(path: Path) -> ET.Element:
    """The ``<robot>`` element of a URDF file; anything else raises :class:`ModelLoadError`."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ModelLoadError(f"{path}: cannot read URDF: {exc}") from exc
    if root.tag != "robot":
        raise ModelLoadError(f"{path}: root element is <{root.tag}>, expected <robot>")
    return root


def load_urdf(path: str | Path) -> UrdfModel:
    """Parse a URDF file; a file that does not parse raises :class:`ModelLoadError`."""
    path = Path(path)
    root = parse_urdf_root(path)
    links = tuple(el.get("name") for el in root.findall("link"))
    inertials = {}
    for el in root.findall("link"):
        inertial = _inertial(path, el)
        if inertial is not None:
            inertials[el.get("name")] = inertial
    joints = tuple(_joint(path, el) for el in root.findall("joint"))
    children = {j.child for j in joints}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise ModelLoadError(f"{path}: expected one root link, found {roots}")
    boxes = {el.get("name"): _boxes(path, el) for el in root.findall("link")}
    return UrdfModel(path, root.get("name", path.stem), links, inertials, boxes, joints, roots[0])
