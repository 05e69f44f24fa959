"""Collision geometry of a link: boxes, spheres, cylinders, capsules and meshes, with rotation.

Each :class:`Geom` is placed in its link frame by ``xyz`` (3,) and ``rot`` (3, 3). The core
needs two things of it, without a physics engine: the lowest point of the robot at a posture
(to put it on the ground) and the footprint of a foot (its sole). Both come from
:meth:`Geom.points`, a set of points on the surface in the link frame that contains the lowest
point in any direction for boxes and meshes exactly and for round shapes to within
:data:`ROUND_TOL` (their lowest points along world −z are also computed exactly by
:meth:`Geom.lowest`). Mesh vertices are read with ``trimesh`` (STL, OBJ, DAE, PLY, ...), once.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from locoframe.errors import ModelLoadError

#: Round shapes are sampled with this many points per circle (the sagitta r (1 - cos(pi/n))
#: is below 0.2 % of the radius).
CIRCLE_POINTS = 48
ROUND_TOL = 1.0 - math.cos(math.pi / CIRCLE_POINTS)  # relative to the radius

KINDS = ("box", "sphere", "cylinder", "capsule", "mesh")


@dataclass(frozen=True)
class Geom:
    """One collision shape of a link.

    ``size``: box (sx, sy, sz) full lengths; sphere (r,); cylinder and capsule (r, length of
    the axis segment) along the geom's z axis; mesh: the scale (3,). ``mesh``: absolute path.
    """

    kind: str
    xyz: np.ndarray
    rot: np.ndarray
    size: np.ndarray
    mesh: Path | None = None
    name: str = ""
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def center(self) -> np.ndarray:
        """Centre (3,) in the link frame (the origin of the geom frame)."""
        return self.xyz

    def local_points(self) -> np.ndarray:
        """Surface points (k, 3) in the geom's own frame (see the module docstring)."""
        if "pts" not in self._cache:
            self._cache["pts"] = _shape_points(self)
        return self._cache["pts"]

    def points(self) -> np.ndarray:
        """Surface points (k, 3) in the link frame."""
        return self.xyz + self.local_points() @ self.rot.T

    def lowest(self, pos: np.ndarray, rot: np.ndarray) -> float:
        """Lowest world z of the shape when its link frame is at (pos (3,), rot (3, 3))."""
        r = rot @ self.rot
        c = pos + rot @ self.xyz
        if self.kind == "sphere":
            return float(c[2] - self.size[0])
        if self.kind in ("capsule", "cylinder"):
            radius, half = float(self.size[0]), float(self.size[1]) / 2
            axis_z = r[2, 2]
            ends = abs(axis_z) * half
            if self.kind == "capsule":
                return float(c[2] - ends - radius)
            return float(c[2] - ends - radius * math.sqrt(max(0.0, 1.0 - axis_z**2)))
        return float((c + self.local_points() @ r.T)[:, 2].min())

    def volume(self) -> float:
        """Volume, m^3 (meshes: the mesh's, which needs a closed mesh)."""
        s = self.size
        if self.kind == "box":
            return float(np.prod(s))
        if self.kind == "sphere":
            return 4 / 3 * math.pi * s[0] ** 3
        if self.kind == "cylinder":
            return math.pi * s[0] ** 2 * s[1]
        if self.kind == "capsule":
            return math.pi * s[0] ** 2 * s[1] + 4 / 3 * math.pi * s[0] ** 3
        return float(abs(_mesh(self.mesh).volume * np.prod(self.size)))  # scale may mirror


def _circle(radius: float, z: float) -> np.ndarray:
    a = np.linspace(0.0, 2 * math.pi, CIRCLE_POINTS, endpoint=False)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.full_like(a, z)])


def _sphere(radius: float, center_z: float = 0.0, hemi: int = 0) -> np.ndarray:
    """Points on a sphere (latitude rings and poles); ``hemi`` = +1/-1 keeps one half."""
    rings = []
    n = CIRCLE_POINTS // 2
    for k in range(1, n):
        lat = -math.pi / 2 + math.pi * k / n
        z = radius * math.sin(lat)
        if hemi and z * hemi < 0:
            continue
        rings.append(_circle(radius * math.cos(lat), center_z + z))
    poles = [[0, 0, center_z + radius], [0, 0, center_z - radius]]
    if hemi:
        poles = [poles[0] if hemi > 0 else poles[1]]
    return np.vstack([*rings, np.array(poles, float)])


def _shape_points(g: Geom) -> np.ndarray:
    s = g.size
    if g.kind == "box":
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        return signs * s / 2
    if g.kind == "sphere":
        return _sphere(float(s[0]))
    if g.kind == "cylinder":
        return np.vstack([_circle(float(s[0]), -s[1] / 2), _circle(float(s[0]), s[1] / 2)])
    if g.kind == "capsule":
        return np.vstack([_sphere(float(s[0]), s[1] / 2, +1), _sphere(float(s[0]), -s[1] / 2, -1)])
    if g.kind == "mesh":
        return mesh_vertices(g.mesh) * s
    raise ModelLoadError(f"unknown geometry kind {g.kind!r}; known: {', '.join(KINDS)}")


@lru_cache(maxsize=256)
def _mesh(path: Path):
    try:
        import trimesh
    except ImportError as exc:  # a dependency of locoframe; only a broken install lacks it
        raise ModelLoadError("reading mesh geometry needs the 'trimesh' package "
                             "(pip install trimesh)") from exc
    try:
        mesh = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:
        hint = (" (COLLADA needs the 'pycollada' package: pip install pycollada)"
                if is_collada(path) and isinstance(exc, ImportError) else "")
        raise ModelLoadError(f"{path}: cannot read the mesh: {exc}{hint}") from exc
    if not hasattr(mesh, "vertices") or len(mesh.vertices) == 0:
        raise ModelLoadError(f"{path}: the mesh has no vertices")
    if is_collada(path):
        scale, rot = collada_frame(path)
        mesh.apply_transform(np.block([[scale * rot, np.zeros((3, 1))],
                                       [np.zeros((1, 3)), np.ones((1, 1))]]))
    return mesh


def is_collada(path: Path) -> bool:
    """A COLLADA (``.dae``) file, by its name."""
    return Path(path).suffix.lower() == ".dae"


#: COLLADA ``<up_axis>`` -> the rotation that turns it into z up (the robot's frame).
_UP = {"Z_UP": np.eye(3), "Y_UP": np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
       "X_UP": np.array([[0.0, 0, -1], [0, 1, 0], [1, 0, 0]])}


def collada_frame(path: Path) -> tuple[float, np.ndarray]:
    """(metres per unit, rotation (3, 3) to z up) of a COLLADA file's ``<asset>``: its
    ``<unit meter>`` and ``<up_axis>`` (trimesh reads the vertices in the file's own units and
    axes; the COLLADA specification, and the ROS tools, apply both)."""
    import xml.etree.ElementTree as ET

    scale, up = 1.0, "Z_UP"
    try:
        for _, el in ET.iterparse(path, events=("end",)):
            tag = el.tag.rsplit("}", 1)[-1]
            if tag == "unit":
                scale = float(el.get("meter", "1"))
            elif tag == "up_axis":
                up = (el.text or "Z_UP").strip()
            elif tag == "asset":
                break
    except (OSError, ET.ParseError, ValueError) as exc:
        raise ModelLoadError(f"{path}: cannot read the COLLADA <asset>: {exc}") from exc
    if not (math.isfinite(scale) and scale > 0) or up not in _UP:
        raise ModelLoadError(f"{path}: COLLADA <unit meter={scale!r}> <up_axis>{up}: expected "
                             f"a unit > 0 and one of {', '.join(_UP)}")
    return scale, _UP[up]


def mesh_stl(path: Path) -> bytes:
    """A mesh file as binary STL, in metres and z up (how ``robot init`` gives MuJoCo, which
    reads no COLLADA, the same mesh as the other engines)."""
    return _mesh(path).export(file_type="stl")


@lru_cache(maxsize=256)
def mesh_vertices(path: Path) -> np.ndarray:
    """The vertices (k, 3) of a mesh file's convex hull (its own units, unscaled)."""
    mesh = _mesh(path)
    v = np.asarray(mesh.vertices, dtype=float)
    if len(v) > 64:
        # the hull only thins the vertices (the same extremes, lowest point and bounds); a flat
        # mesh has none, and trimesh's hull needs scipy: then every vertex is kept
        with contextlib.suppress(Exception):
            v = np.asarray(mesh.convex_hull.vertices, dtype=float)
    return v


def lowest_point(geoms: tuple[Geom, ...], pos: np.ndarray, rot: np.ndarray) -> float:
    """Lowest world z of several shapes of one link at (pos, rot); +inf if there are none."""
    return min((g.lowest(pos, rot) for g in geoms), default=math.inf)
