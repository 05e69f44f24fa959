"""The model file the engines load: the robot's URDF, normalised so every engine reads the same.

Engines differ in what they accept in a URDF (ENGINE_NOTES): MuJoCo rejects a floating joint from
a ``world`` link and resolves meshes through the ``<mujoco>`` block's ``meshdir`` (and strips
their paths by default), DART and PyBullet give links without ``<inertial>`` 1 kg and MuJoCo
0 kg, MuJoCo fuses links on fixed joints into their parent. When a URDF needs any of that,
:func:`engine_urdf` writes a copy (content-addressed, in the user's cache folder, written
atomically, so parallel workers share it) in which:

* the ``world`` link and its joint are gone (the base floats on every engine);
* joints are listed parent-first;
* every link has an ``<inertial>`` (:data:`~locoframe.model.tree.MASSLESS_KG` where it had
  none or an all-zero one), so per-body and total masses agree on every engine;
* ``<visual>`` and top-level ``<material>`` elements are dropped (nothing renders from this
  copy, visual geometry must never collide, and a texture path relative to the model would
  mean another file beside the copy);
* mesh file names are absolute; the ``<mujoco><compiler>`` block loses ``meshdir`` and
  ``assetdir`` and gains ``strippath="false"`` and ``fusestatic="false"`` (one MuJoCo body per
  URDF link, like the other engines).

A URDF that needs none of it is loaded as it is (the bundled HOAP-2). An MJCF model gets the
URDF of :mod:`locoframe.model.mjcf_urdf`, cached the same way, for the engines that do not read
MJCF.
"""

from __future__ import annotations

import copy
import hashlib
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from locoframe.model.tree import MASSLESS_INERTIA, MASSLESS_KG, RobotModel
from locoframe.model.urdf_reader import WORLD, mujoco_meshdir, resolve_mesh


def cache_dir() -> Path:
    """``$LOCOFRAME_CACHE``, else ``$XDG_CACHE_HOME/locoframe``, else ``~/.cache/locoframe``."""
    env = os.environ.get("LOCOFRAME_CACHE")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "locoframe"


def _needs_copy(root: ET.Element, model: RobotModel) -> bool:
    names = [el.get("name") for el in root.findall("link")]
    if WORLD in names or model.massless:
        return True
    if any(el.find("geometry/mesh") is not None for el in root.iter("visual")):
        return True
    meshes = [m.get("filename", "") for m in root.iter("mesh")]
    if any(not Path(f).is_absolute() for f in meshes) and (
            mujoco_meshdir(root) or any(f.startswith(("package://", "file://")) for f in meshes)):
        return True
    if meshes and root.find("mujoco") is None:
        return True  # MuJoCo strips mesh paths unless told not to
    seen = {model.root}
    for j in root.findall("joint"):
        if j.find("parent").get("link") not in seen:
            return True  # out of order
        seen.add(j.find("child").get("link"))
    fuse = [c.get("fusestatic") for c in root.findall("mujoco/compiler")]
    return any(j.get("type") == "fixed" for j in root.findall("joint")) and "false" not in fuse


def engine_urdf(model: RobotModel) -> Path:
    """The URDF the engines should load for ``model``: a URDF model itself or a normalised copy
    (see the module docstring), an MJCF model's URDF (:mod:`locoframe.model.mjcf_urdf`)."""
    if model.format == "mjcf":
        from locoframe.model.mjcf_urdf import mjcf_urdf_text

        return _cached(model.path.stem, mjcf_urdf_text(model))
    root = ET.parse(model.path).getroot()
    if not _needs_copy(root, model):
        return model.path
    out = ET.Element("robot", {"name": root.get("name", model.name)})
    mj = root.find("mujoco")
    mj = copy.deepcopy(mj) if mj is not None else ET.Element("mujoco")
    comp = mj.find("compiler")
    if comp is None:
        comp = ET.SubElement(mj, "compiler")
    for key in ("meshdir", "assetdir", "texturedir"):
        comp.attrib.pop(key, None)
    comp.set("strippath", "false")
    comp.set("fusestatic", "false")
    comp.set("discardvisual", "true")
    out.append(mj)
    meshdir = mujoco_meshdir(root)
    links = {el.get("name"): el for el in root.findall("link")}
    for name in model.links:
        el = copy.deepcopy(links[name])
        for vis in el.findall("visual"):
            el.remove(vis)
        if name in model.massless:  # no <inertial>, or an all-zero one
            for old in el.findall("inertial"):
                el.remove(old)
            inertial = ET.SubElement(el, "inertial")
            ET.SubElement(inertial, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
            ET.SubElement(inertial, "mass", {"value": repr(MASSLESS_KG)})
            ET.SubElement(inertial, "inertia", {
                "ixx": repr(MASSLESS_INERTIA), "iyy": repr(MASSLESS_INERTIA),
                "izz": repr(MASSLESS_INERTIA), "ixy": "0", "ixz": "0", "iyz": "0"})
        for mesh in el.iter("mesh"):
            mesh.set("filename", str(resolve_mesh(mesh.get("filename"), model.path, meshdir)))
        out.append(el)
    joints = {el.get("name"): el for el in root.findall("joint")}
    for j in model.joints:
        out.append(copy.deepcopy(joints[j.name]))
    for extra in root:
        if extra.tag not in ("link", "joint", "mujoco", "material"):
            out.append(copy.deepcopy(extra))
    ET.indent(out)
    return _cached(model.path.stem, ET.tostring(out, encoding="unicode") + "\n")


def _cached(stem: str, text: str) -> Path:
    """``text`` as ``<cache>/models/<stem>-<digest>.urdf``, written once, atomically."""
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    folder = cache_dir() / "models"
    target = folder / f"{stem}-{digest}.urdf"
    if not target.is_file():
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, target)
    return target
