"""Reading real-world URDF files into a :class:`~locoframe.model.tree.RobotModel`.

On top of :mod:`locoframe.urdf` (whose inertial and joint checks it reuses), this reader takes:

* joints in any order (sorted parent-first);
* every collision shape: box, sphere, cylinder, capsule (the ``<capsule>`` extension) and mesh
  (its ``scale`` may be negative: a mirrored mesh), each with its full ``<origin xyz rpy>``;
* a ``world`` link joined to the base by a ``floating`` or ``fixed`` joint (the robot's root is
  then the base link; ``base_joint`` records the joint's type);
* a ``<mujoco>`` extension block (its ``<compiler meshdir>`` is one of the places meshes are
  looked for);
* mesh file names relative to the URDF, to the ``meshdir`` of the ``<mujoco>`` block, absolute,
  ``file://`` or ``package://pkg/...`` (found in a folder ``pkg`` next to or above the URDF, on
  ``ROS_PACKAGE_PATH``, or ``pkg`` being the URDF's own folder or one above it); given
  :class:`~locoframe.model.assets.AssetRoots` (``robot init``), only files inside them;
* links without ``<inertial>``, or with an all-zero one (``<mass value="0">`` and a zero
  ``<inertia>``: the way many URDFs mark a frame-only link) (listed in ``massless``; given
  :data:`MASSLESS_KG` everywhere);
* fixed joints with a zero ``<axis>`` (the axis of a fixed joint means nothing; it is read as
  x).
"""

from __future__ import annotations

import copy
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from locoframe.errors import ModelLoadError
from locoframe.model.assets import AssetRoots
from locoframe.model.geometry import Geom
from locoframe.model.tree import RobotModel, massless_inertial, topological
from locoframe.urdf import Box, Joint, _inertial, _joint, _vec, parse_urdf_root, rpy_matrix

WORLD = "world"


def mujoco_meshdir(root: ET.Element) -> str | None:
    """The ``meshdir`` (or ``assetdir``) of a URDF's ``<mujoco><compiler>`` block, if any."""
    for comp in root.findall("mujoco/compiler"):
        for key in ("meshdir", "assetdir"):
            if comp.get(key):
                return comp.get(key)
    return None


def resolve_mesh(filename: str, urdf: Path, meshdir: str | None = None,
                 roots: AssetRoots | None = None, what: str = "<mesh filename>") -> Path:
    """The file a URDF ``<mesh filename>`` (or ``<texture filename>``) means (see the module
    docstring), resolved. With ``roots`` (``robot init``), a file outside them is a
    :class:`~locoframe.errors.ConfigError` naming ``what`` and ``filename``."""
    base = urdf.parent
    tried: list[tuple[Path, Path | None]] = []  # candidate, the ROS package folder it is in
    ref = filename
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    if filename.startswith("package://"):
        pkg, _, rest = filename[len("package://"):].partition("/")
        ros = [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        for folder in (base, *base.parents):
            if folder.name == pkg:
                tried.append((folder / rest, folder))
            tried.append((folder / pkg / rest, folder / pkg))
        tried += [(r / pkg / rest, r / pkg) for r in ros] + [(base / rest, None)]
    else:
        p = Path(filename)
        if p.is_absolute():
            tried.append((p, None))
        else:
            tried.append((base / p, None))
            if meshdir:
                tried.append((base / meshdir / p, None))
                tried.append((base / meshdir / p.name, None))
    for cand, package in tried:
        if cand.is_file():
            if roots is not None:
                return roots.check(cand, what, ref, source=urdf, package=package)
            return cand.resolve()
    raise ModelLoadError(f"{urdf}: {what} {ref!r} not found; looked in "
                         f"{', '.join(str(t) for t, _ in tried[:6])}")


def _zero_inertial(link: ET.Element) -> bool:
    """True if the link's ``<inertial>`` has mass 0 and a zero (or no) ``<inertia>``."""
    el = link.find("inertial")
    if el is None or el.find("mass") is None:
        return False
    try:
        mass = float(el.find("mass").get("value"))
        i = el.find("inertia")
        moments = [] if i is None else [float(i.get(k, "0")) for k in
                                        ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")]
    except (TypeError, ValueError):
        return False  # malformed: the inertial reader says what is wrong
    return mass == 0.0 and not any(moments)


def _read_joint(path: Path, el: ET.Element, unlimited: list[str]) -> Joint:
    """:func:`locoframe.urdf._joint`, with a fixed joint's zero ``<axis>`` read as x, and a
    ``<limit effort="0">`` or ``velocity="0"`` (how many URDFs mark an unactuated or unknown
    limit) read as no limit (the joint's name appended to ``unlimited``)."""
    limit = el.find("limit")
    zero = [k for k in ("effort", "velocity") if limit is not None and
            limit.get(k, "").strip() in ("0", "0.0", "0.", "-0", "-0.0")]
    if zero:
        el = copy.deepcopy(el)
        for k in zero:
            el.find("limit").attrib.pop(k)
        unlimited.append(el.get("name", "?"))
    axis = el.find("axis")
    if el.get("type", "fixed") == "fixed" and axis is not None:
        try:
            zero = not np.any(_vec(axis, "xyz", "1 0 0"))
        except ValueError:
            zero = False
        if zero:
            el = copy.deepcopy(el)
            el.remove(el.find("axis"))
    return _joint(path, el)


def _geoms(path: Path, link: ET.Element, meshdir: str | None, tag: str = "collision",
           roots: AssetRoots | None = None) -> tuple[Geom, ...]:
    out = []
    for k, col in enumerate(link.findall(tag)):
        geo = col.find("geometry")
        shape = None if geo is None or len(geo) == 0 else geo[0]
        where = f"{path}: link {link.get('name')!r}: <{tag}> {k}"
        if shape is None:
            raise ModelLoadError(f"{where}: no <geometry>")
        origin = col.find("origin")
        try:
            xyz, rpy = _vec(origin, "xyz", "0 0 0"), _vec(origin, "rpy", "0 0 0")
            mesh = None
            if shape.tag == "box":
                size = _vec(shape, "size", "")
                ok = size.shape == (3,)
            elif shape.tag == "sphere":
                size = np.array([float(shape.get("radius"))])
                ok = True
            elif shape.tag in ("cylinder", "capsule"):
                size = np.array([float(shape.get("radius")), float(shape.get("length"))])
                ok = True
            elif shape.tag == "mesh":
                size = _vec(shape, "scale", "1 1 1")
                if size.shape == (1,):
                    size = np.repeat(size, 3)
                ok = size.shape == (3,) and bool(shape.get("filename"))
                if ok:
                    mesh = resolve_mesh(shape.get("filename"), path, meshdir, roots,
                                        f"link {link.get('name')!r} <{tag}> <mesh filename>")
            else:
                raise ModelLoadError(f"{where}: unknown geometry <{shape.tag}>; known: box, "
                                     "sphere, cylinder, capsule, mesh")
        except (TypeError, ValueError) as exc:
            raise ModelLoadError(f"{where}: bad <{shape.tag}>: {exc}") from exc
        # a mesh may be mirrored (a negative scale, e.g. "1 -1 1" for the right-hand copy of a
        # left-hand mesh); every other size must be positive
        positive = np.all(size != 0) if shape.tag == "mesh" else np.all(size > 0)
        if not (ok and np.all(np.isfinite(size)) and positive
                and np.all(np.isfinite(xyz)) and np.all(np.isfinite(rpy)) and xyz.shape == (3,)
                and rpy.shape == (3,)):
            raise ModelLoadError(f"{where}: <{shape.tag}>: expected a finite origin and finite "
                                 f"sizes > 0 m (mesh scales: != 0), got origin {xyz.tolist()} "
                                 f"{rpy.tolist()}, size {size.tolist()}")
        out.append(Geom(shape.tag, xyz, rpy_matrix(rpy), size, mesh, col.get("name") or ""))
    return tuple(out)


def read_urdf(path: str | Path, roots: AssetRoots | None = None) -> RobotModel:
    """Parse a URDF file; a file that does not parse raises :class:`ModelLoadError`. With
    ``roots``, a mesh outside them is an error (:mod:`locoframe.model.assets`)."""
    path = Path(path)
    root = parse_urdf_root(path)
    meshdir = mujoco_meshdir(root)
    link_els = root.findall("link")
    names = [el.get("name") for el in link_els]
    if None in names or len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1} - {None})
        raise ModelLoadError(f"{path}: every <link> needs a unique name"
                             + (f" (repeated: {', '.join(dup)})" if dup else ""))
    notes: list[str] = []
    unlimited: list[str] = []
    joints = [_read_joint(path, el, unlimited) for el in root.findall("joint")]
    if unlimited:
        notes.append(f"{len(unlimited)} joint(s) with <limit effort=\"0\"> or velocity=\"0\", "
                     f"read as no limit: {', '.join(unlimited[:6])}"
                     + (" ..." if len(unlimited) > 6 else ""))
    _, order = topological(path, tuple(names), joints)
    base_joint = None
    world_el = next((el for el in link_els if el.get("name") == WORLD), None)
    if world_el is not None:
        from_world = [j for j in order if j.parent == WORLD]
        if len(from_world) != 1 or from_world[0].type not in ("floating", "fixed"):
            raise ModelLoadError(f"{path}: the 'world' link must have exactly one floating or "
                                 f"fixed joint to the robot's base; found "
                                 f"{[(j.name, j.type) for j in from_world]}")
        wj = from_world[0]
        if np.any(wj.xyz) or np.any(wj.rot != np.eye(3)):
            notes.append(f"the origin of joint {wj.name!r} (world -> {wj.child}) is ignored: "
                         "the robot is placed on the ground by its feet")
        base_joint = wj.type
        notes.append(f"link 'world' and its {wj.type} joint {wj.name!r} are left out; the base "
                     f"{wj.child!r} floats on every engine")
        order = [j for j in order if j is not wj]
        link_els = [el for el in link_els if el is not world_el]
        names = [n for n in names if n != WORLD]
    for j in order:
        if j.type in ("floating", "planar"):
            raise ModelLoadError(f"{path}: joint {j.name!r} is {j.type}; only the joint from a "
                                 "'world' link to the base may be floating")
    inertials, massless, zero_mass = {}, [], []
    for el in link_els:
        if _zero_inertial(el):
            zero_mass.append(el.get("name"))
            inertial = None
        else:
            inertial = _inertial(path, el)
        if inertial is None:
            massless.append(el.get("name"))
            inertial = massless_inertial()
        inertials[el.get("name")] = inertial
    if massless:
        notes.append(f"{len(massless)} link(s) without <inertial>"
                     + (f" (or with mass 0 and inertia 0: {len(zero_mass)})" if zero_mass else "")
                     + f" get {massless_inertial().mass} kg on every engine: "
                     f"{', '.join(massless[:8])}" + (" ..." if len(massless) > 8 else ""))
    geoms = {el.get("name"): _geoms(path, el, meshdir, roots=roots) for el in link_els}
    boxes = {n: tuple(Box(g.xyz, g.size) for g in gs
                      if g.kind == "box" and np.array_equal(g.rot, np.eye(3)))
             for n, gs in geoms.items()}
    root_link, order = topological(path, tuple(names), order)
    return RobotModel(path=path, name=root.get("name", path.stem), links=tuple(names),
                      inertials=inertials, boxes=boxes, joints=tuple(order), root=root_link,
                      geoms=geoms, format="urdf", base_joint=base_joint,
                      massless=tuple(massless), notes=tuple(notes))
