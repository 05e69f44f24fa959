"""Reading MJCF (MuJoCo XML) robots into a :class:`~locoframe.model.tree.RobotModel`.

No engine is imported: the XML is read here, with what robot files use: ``<include>`` (a
cycle of includes is an error), ``<default>`` classes (``class``, ``childclass``,
inheritance), ``<compiler angle eulerseq meshdir assetdir autolimits>``, body orientations
as ``quat``, ``axisangle``, ``euler``, ``xyaxes`` or ``zaxis``, ``hinge`` joints (several
per body, away from the body origin), a ``freejoint`` on the root body, geoms (box, sphere,
cylinder, capsule, mesh; ``fromto``), explicit inertials (``diaginertia`` or
``fullinertia``) or, without one, the inertia of the body's geoms as MuJoCo computes it for
primitive shapes, and torque limits from the joint's ``actuatorfrcrange`` or its actuator
(``forcerange``, or a motor's ``ctrlrange`` × ``gear``).

A body with several joints becomes a chain of links named ``<body>`` for the last joint and
``<body>::<joint>`` before it (massless, geometry-free), so each link has one joint.
Geoms with ``contype = conaffinity = 0`` are visual: they never collide and are not geometry
here. Slide and ball joints, tendons and equality constraints are not supported (an error
names them).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path

import numpy as np

from locoframe.errors import ModelLoadError
from locoframe.model.assets import AssetRoots
from locoframe.model.geometry import Geom
from locoframe.model.tree import RobotModel, massless_inertial, topological
from locoframe.urdf import Box, Inertial, Joint, axis_rotation

#: Most ``<include>``s one model may inline (each file may be included more than once).
MAX_INCLUDES = 1000
_DEFAULTABLE = ("geom", "joint", "motor", "position", "general", "velocity", "mesh")


def _floats(text: str | None) -> np.ndarray | None:
    if text is None:
        return None
    return np.array([float(v) for v in text.split()], dtype=float)


def _quat_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


class _Reader:
    def __init__(self, path: Path, roots: AssetRoots | None = None):
        self.path = path
        self.roots = roots
        root = self._parse(path)
        if root.tag != "mujoco":
            raise ModelLoadError(f"{path}: root element is <{root.tag}>, expected <mujoco>")
        self._included = 0
        self._inline_includes(root, (path.resolve(),))
        self.root = root
        comp: dict[str, str] = {}
        for c in root.findall("compiler"):
            comp.update(c.attrib)
        self.degrees = comp.get("angle", "degree") == "degree"
        self.eulerseq = comp.get("eulerseq", "xyz")
        self.autolimits = comp.get("autolimits", "true") == "true"
        self.comp = comp
        self.defaults: dict[str, dict[str, dict[str, str]]] = {}
        self.parent_class: dict[str, str | None] = {}
        for d in root.findall("default"):
            self._read_default(d, None)
        self.meshes: dict[str, tuple[Path, np.ndarray]] = {}
        for m in root.findall("asset/mesh"):
            a = self._attrs(m, "mesh", m.get("class", "main"))
            if "file" not in a:
                raise ModelLoadError(f"{path}: <mesh {a.get('name')!r}> has no file (only "
                                     "mesh files are supported)")
            file = self.asset_file("mesh", "file", a["file"])
            name = a.get("name") or Path(a["file"]).stem
            self.meshes[name] = (file, _floats(a.get("scale", "1 1 1")))

    def asset_file(self, tag: str, attr: str, file: str) -> Path:
        """The file an asset's ``attr`` names, resolved as MuJoCo does (under the compiler's
        ``meshdir``/``texturedir``, else ``assetdir``, else beside the model), inside the
        roots if there are any; it must exist."""
        folder = self.comp.get(_ASSET_DIRS[tag]) or self.comp.get("assetdir") or ""
        ref = str(Path(folder) / file)
        src = self.path.parent / ref
        if self.roots is not None:
            src = self.roots.check(src, f"<{tag} {attr}>", ref, source=self.path)
        if not src.is_file():
            raise ModelLoadError(f"{self.path}: <{tag} {attr}> {ref!r} not found (looked for "
                                 f"{src})")
        return src.resolve()

    def _parse(self, path: Path) -> ET.Element:
        try:
            return ET.parse(path).getroot()
        except (OSError, ET.ParseError) as exc:
            raise ModelLoadError(f"{path}: cannot read MJCF: {exc}") from exc

    def _inline_includes(self, el: ET.Element, chain: tuple[Path, ...]) -> None:
        """Replace every ``<include file>`` below ``el`` by the children of that file's root
        (its own includes first), files relative to the main model's folder as in MuJoCo;
        ``chain``: the files being inlined, outermost first (a file in it is a cycle)."""
        for child in list(el):
            if child.tag != "include":
                self._inline_includes(child, chain)
                continue
            ref = child.get("file", "")
            file = self.path.parent / ref
            if self.roots is not None:
                file = self.roots.check(file, "<include file>", ref, source=chain[-1])
            if file.resolve() in chain:
                names = " -> ".join(p.name for p in (*chain, file.resolve()))
                raise ModelLoadError(f"{chain[-1]}: <include file={ref!r}> includes itself "
                                     f"({names}); an MJCF include may not form a cycle")
            self._included += 1
            if self._included > MAX_INCLUDES:
                raise ModelLoadError(f"{self.path}: more than {MAX_INCLUDES} <include>s")
            sub = self._parse(file)
            self._inline_includes(sub, (*chain, file.resolve()))
            i = list(el).index(child)
            el.remove(child)
            for k, s in enumerate(list(sub)):
                el.insert(i + k, s)

    def _read_default(self, d: ET.Element, parent: str | None) -> None:
        name = d.get("class", "main")
        self.parent_class[name] = parent
        self.defaults[name] = {c.tag: dict(c.attrib) for c in d if c.tag in _DEFAULTABLE}
        for sub in d.findall("default"):
            self._read_default(sub, name)

    def _attrs(self, el: ET.Element, tag: str, cls: str) -> dict[str, str]:
        chain = []
        c: str | None = cls if cls in self.defaults else "main"
        while c is not None:
            chain.append(self.defaults.get(c, {}).get(tag, {}))
            c = self.parent_class.get(c)
        out: dict[str, str] = {}
        for layer in reversed(chain):
            out.update(layer)
        out.update(el.attrib)
        return out

    def angle(self, v: float) -> float:
        return math.radians(v) if self.degrees else v

    def orientation(self, a: dict[str, str]) -> np.ndarray:
        if "quat" in a:
            return _quat_matrix(_floats(a["quat"]))
        if "axisangle" in a:
            v = _floats(a["axisangle"])
            return axis_rotation(v[:3] / np.linalg.norm(v[:3]), self.angle(v[3]))
        if "euler" in a:
            r = np.eye(3)
            for axis, ang in zip(self.eulerseq, _floats(a["euler"]), strict=True):
                e = np.eye(3)["xyzXYZ".index(axis) % 3]
                turn = axis_rotation(e, self.angle(ang))
                r = r @ turn if axis.islower() else turn @ r
            return r
        if "xyaxes" in a:
            v = _floats(a["xyaxes"])
            x = v[:3] / np.linalg.norm(v[:3])
            y = v[3:] - (v[3:] @ x) * x
            y /= np.linalg.norm(y)
            return np.column_stack([x, y, np.cross(x, y)])
        if "zaxis" in a:
            z = _floats(a["zaxis"])
            z = z / np.linalg.norm(z)
            ez = np.array([0.0, 0.0, 1.0])
            c = np.cross(ez, z)
            s = np.linalg.norm(c)
            if s < 1e-12:
                return np.eye(3) if z[2] > 0 else np.diag([1.0, -1.0, -1.0])
            return axis_rotation(c / s, math.atan2(s, ez @ z))
        return np.eye(3)


def _box_inertia(m: float, s: np.ndarray) -> np.ndarray:
    return m / 12 * np.diag([s[1] ** 2 + s[2] ** 2, s[0] ** 2 + s[2] ** 2, s[0] ** 2 + s[1] ** 2])


def _primitive_inertia(g: Geom, m: float) -> np.ndarray:
    """Inertia (3, 3) about the centre in the geom frame, as MuJoCo computes it."""
    if g.kind == "box":
        return _box_inertia(m, g.size)
    r = float(g.size[0])
    if g.kind == "sphere":
        return 0.4 * m * r * r * np.eye(3)
    h = float(g.size[1])
    if g.kind == "cylinder":
        ixx = m * (3 * r * r + h * h) / 12
        return np.diag([ixx, ixx, m * r * r / 2])
    if g.kind == "capsule":
        vs, vc = 4 / 3 * math.pi * r**3, math.pi * r * r * h
        ms, mc = m * vs / (vs + vc), m * vc / (vs + vc)
        ixx = mc * (3 * r * r + h * h) / 12 + ms * (0.4 * r * r + 0.375 * r * h + 0.25 * h * h)
        return np.diag([ixx, ixx, 0.4 * ms * r * r + 0.5 * mc * r * r])
    raise ModelLoadError(f"mesh geom {g.name!r}: give its body an <inertial>")


def _geom(rd: _Reader, a: dict[str, str], where: str) -> Geom | None:
    kind = a.get("type", "sphere")
    size = _floats(a.get("size", "0 0 0"))
    pos = _floats(a.get("pos", "0 0 0"))
    rot = rd.orientation(a)
    mesh = None
    if "fromto" in a and kind in ("capsule", "cylinder", "box", "ellipsoid"):
        ft = _floats(a["fromto"])
        p0, p1 = ft[:3], ft[3:]
        pos = (p0 + p1) / 2
        rot = rd.orientation({"zaxis": " ".join(map(str, p1 - p0))})
        size = np.array([size[0], np.linalg.norm(p1 - p0) / 2, *size[1:2]])
    if kind == "box":
        size = 2 * size[:3]
    elif kind == "sphere":
        size = size[:1]
    elif kind in ("capsule", "cylinder"):
        size = np.array([size[0], 2 * size[1]])
    elif kind == "mesh":
        if a.get("mesh") not in rd.meshes:
            raise ModelLoadError(f"{where}: unknown mesh {a.get('mesh')!r}")
        mesh, size = rd.meshes[a["mesh"]]
    elif kind == "plane":
        return None
    else:
        raise ModelLoadError(f"{where}: geom type {kind!r} is not supported (box, sphere, "
                             "cylinder, capsule, mesh)")
    return Geom(kind, pos, rot, size, mesh, a.get("name", ""))


def _inertial_of(rd: _Reader, body: ET.Element, geoms: list[tuple[Geom, dict]], where: str
                 ) -> Inertial | None:
    el = body.find("inertial")
    if el is not None:
        a = dict(el.attrib)
        mass = float(a.get("mass", "nan"))
        com = _floats(a.get("pos", "0 0 0"))
        if "fullinertia" in a:
            ixx, iyy, izz, ixy, ixz, iyz = _floats(a["fullinertia"])
            inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        elif "diaginertia" in a:
            r = rd.orientation(a)
            inertia = r @ np.diag(_floats(a["diaginertia"])) @ r.T
        else:
            raise ModelLoadError(f"{where}: <inertial> needs diaginertia or fullinertia")
        if not (math.isfinite(mass) and mass > 0):
            raise ModelLoadError(f"{where}: <inertial mass>: expected a finite number > 0 kg, "
                                 f"got {a.get('mass')!r}")
        return Inertial(mass, com, inertia)
    parts = []
    for g, a in geoms:
        if g.kind == "mesh":
            raise ModelLoadError(f"{where}: its mass would come from mesh {a.get('mesh')!r}; "
                                 "give the body an <inertial>")
        m = float(a["mass"]) if "mass" in a else float(a.get("density", "1000")) * g.volume()
        if m > 0:
            parts.append((g, m))
    if not parts:
        return None
    total = sum(m for _, m in parts)
    com = sum(m * g.xyz for g, m in parts) / total
    inertia = np.zeros((3, 3))
    for g, m in parts:
        d = g.xyz - com
        inertia += g.rot @ _primitive_inertia(g, m) @ g.rot.T + m * ((d @ d) * np.eye(3)
                                                                      - np.outer(d, d))
    return Inertial(total, com, inertia)


#: The elements that name a file, and the compiler directory MuJoCo resolves each in.
_ASSET_DIRS = {"mesh": "meshdir", "hfield": "meshdir", "skin": "meshdir",
               "texture": "texturedir"}
#: Their attributes that name a file (a cube texture may take its six faces from six files).
_FILE_ATTRS = {"file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"}


def self_contained(path: str | Path, rename: Callable[[Path], str],
                   roots: AssetRoots | None = None) -> ET.ElementTree:
    """The MJCF at ``path`` as one tree that needs no other XML: includes inlined, the
    compiler's asset directories dropped, every file it names (mesh, height field, skin,
    texture) resolved as MuJoCo does and renamed to ``rename(source)`` (a path relative to
    where the tree will be written). An asset without a name keeps the one MuJoCo gave it,
    its file's stem, so the geoms that refer to it still find it. With ``roots``, a file
    outside them is an error; so is any other element naming a file (``<model file>``,
    ``<flexcomp file>``: not copied)."""
    path = Path(path)
    rd = _Reader(path, roots)
    for c in rd.root.findall("compiler"):
        for key in ("meshdir", "texturedir", "assetdir"):
            c.attrib.pop(key, None)
    for el in rd.root.iter():
        attrs = [a for a in el.attrib if a.startswith("file")]
        if not attrs:
            continue
        if el.tag not in _ASSET_DIRS or not set(attrs) <= _FILE_ATTRS:
            raise ModelLoadError(f"{path}: <{el.tag} {' '.join(attrs)}>: a file robot init "
                                 "does not copy (it copies mesh, height-field, skin and "
                                 "texture files)")
        if "file" in el.attrib:
            el.set("name", el.get("name") or Path(el.get("file", "")).stem)
        for a in attrs:
            el.set(a, rename(rd.asset_file(el.tag, a, el.get(a, ""))))
    return ET.ElementTree(rd.root)


def read_mjcf(path: str | Path, roots: AssetRoots | None = None) -> RobotModel:
    """Parse an MJCF robot; anything unsupported raises :class:`ModelLoadError` naming it.
    With ``roots``, an include or mesh outside them is an error
    (:mod:`locoframe.model.assets`)."""
    path = Path(path)
    rd = _Reader(path, roots)
    wb = rd.root.find("worldbody")
    bodies = [] if wb is None else wb.findall("body")
    if len(bodies) != 1:
        raise ModelLoadError(f"{path}: expected one robot body under <worldbody>, found "
                             f"{len(bodies)}")
    for tag in ("tendon", "equality"):
        el = rd.root.find(tag)
        if el is not None and len(el):
            raise ModelLoadError(f"{path}: <{tag}> is not supported (closed chains, coupled "
                                 "joints); model the robot as a tree")
    links: list[str] = []
    inertials: dict[str, Inertial] = {}
    geoms: dict[str, tuple[Geom, ...]] = {}
    joints: list[Joint] = []
    anchors: dict[str, np.ndarray] = {}
    massless: list[str] = []
    notes: list[str] = []
    base_joint = None

    def visit(body: ET.Element, parent: str | None, cls: str) -> None:
        nonlocal base_joint
        name = body.get("name")
        where = f"{path}: body {name!r}"
        if not name:
            raise ModelLoadError(f"{path}: every <body> needs a name")
        cls = body.get("childclass", cls)
        pos = _floats(body.get("pos", "0 0 0"))
        rot = rd.orientation(body.attrib)
        gs = []
        for g in body.findall("geom"):
            a = rd._attrs(g, "geom", g.get("class", cls))
            geom = _geom(rd, a, where)
            if geom is not None:
                gs.append((geom, a))
        js = []
        for j in body:
            if j.tag == "freejoint" or (j.tag == "joint" and rd._attrs(
                    j, "joint", j.get("class", cls)).get("type") == "free"):
                if parent is not None:
                    raise ModelLoadError(f"{where}: a free joint below the root body")
                base_joint = "floating"
            elif j.tag == "joint":
                a = rd._attrs(j, "joint", j.get("class", cls))
                kind = a.get("type", "hinge")
                if kind != "hinge":
                    raise ModelLoadError(f"{where}: joint {a.get('name')!r} is {kind}; only "
                                         "hinge joints are supported")
                if not a.get("name"):
                    raise ModelLoadError(f"{where}: every hinge joint needs a name")
                js.append(a)
        inertial = _inertial_of(rd, body, gs, where)
        chain = [f"{name}::{a['name']}" for a in js[:-1]] + [name]
        prev = parent
        for k, link in enumerate(chain):
            links.append(link)
            if link == name:
                if inertial is None:
                    massless.append(name)
                inertials[link] = inertial or massless_inertial()
                geoms[link] = tuple(g for g, a in gs if not (
                    a.get("contype", "1") == "0" and a.get("conaffinity", "1") == "0"))
            else:
                inertials[link] = massless_inertial()
                geoms[link] = ()
            if prev is None:
                if js:
                    raise ModelLoadError(f"{where}: the root body has hinge joints; attach "
                                         "the robot by a free joint (or none)")
                prev = link
                continue
            if k < len(js):
                a = js[k]
                axis = _floats(a.get("axis", "0 0 1"))
                rng = _floats(a.get("range"))
                limited = a.get("limited", "auto")
                lim = rng is not None and (limited == "true" or (limited == "auto"
                                                                 and rd.autolimits))
                lo, hi = ((rd.angle(rng[0]), rd.angle(rng[1])) if lim else (-math.inf, math.inf))
                frc = _floats(a.get("actuatorfrcrange"))
                effort = float(np.max(np.abs(frc))) if frc is not None else math.inf
                jname = a["name"]
                joints.append(Joint(jname, "revolute" if lim else "continuous", prev, link,
                                    pos if k == 0 else np.zeros(3), rot if k == 0 else np.eye(3),
                                    axis / np.linalg.norm(axis), lo, hi, effort, math.inf))
                anchor = _floats(a.get("pos", "0 0 0"))
                if np.any(anchor):
                    anchors[jname] = anchor
            else:
                joints.append(Joint(f"{name}_fixed", "fixed", prev, link, pos, rot,
                                    np.array([1.0, 0, 0]), -math.inf, math.inf, math.inf,
                                    math.inf))
            prev = link
        for child in body.findall("body"):
            visit(child, name, cls)

    visit(bodies[0], None, "main")
    _actuator_limits(rd, joints)
    hinges = [j.name for j in joints if j.type != "fixed"]  # MuJoCo's qpos order
    keyframes = _keyframes(rd, hinges, base_joint == "floating", notes)
    if massless:
        notes.append(f"{len(massless)} body(ies) without mass get {massless_inertial().mass} kg")
    root, order = topological(path, tuple(links), joints)
    boxes = {n: tuple(Box(g.xyz, g.size) for g in gs
                      if g.kind == "box" and np.allclose(g.rot, np.eye(3)))
             for n, gs in geoms.items()}
    return RobotModel(path=path, name=rd.root.get("model", path.stem), links=tuple(links),
                      inertials=inertials, boxes=boxes, joints=tuple(order), root=root,
                      geoms=geoms, format="mjcf", base_joint=base_joint,
                      massless=tuple(massless), anchors=anchors, notes=tuple(notes),
                      keyframes=keyframes)


def _keyframes(rd: _Reader, hinges: list[str], free: bool, notes: list[str]
               ) -> tuple[tuple[str, dict[str, float]], ...]:
    """Every ``<keyframe><key qpos>`` as (name, hinge joint -> angle): qpos holds the free
    joint's 7 numbers first, then one angle (rad, whatever the compiler's unit) per hinge in
    body order. A key without ``qpos`` or of another length is left out (noted)."""
    out = []
    nq = 7 * free + len(hinges)
    for k, key in enumerate(rd.root.findall("keyframe/key")):
        name = key.get("name") or f"key {k}"
        try:
            qpos = _floats(key.get("qpos"))
        except ValueError:
            qpos = None
        if qpos is None or len(qpos) != nq or not np.all(np.isfinite(qpos)):
            if key.get("qpos") is not None:
                notes.append(f"keyframe {name!r}: qpos is not {nq} finite numbers (the free "
                             "joint's 7, then one per hinge): left out")
            continue
        out.append((name, dict(zip(hinges, (float(v) for v in qpos[7 * free:]), strict=True))))
    return tuple(out)


def _actuator_limits(rd: _Reader, joints: list[Joint]) -> None:
    """Joints without ``actuatorfrcrange`` take the torque limit of their actuator."""
    by_name = {j.name: i for i, j in enumerate(joints)}
    for act in rd.root.findall("actuator/*"):
        a = rd._attrs(act, act.tag, act.get("class", "main"))
        i = by_name.get(a.get("joint", ""))
        if i is None or math.isfinite(joints[i].effort):
            continue
        gear = abs(float((a.get("gear") or "1").split()[0]))
        if "forcerange" in a and a.get("forcelimited", "auto") != "false":
            effort = float(np.max(np.abs(_floats(a["forcerange"]))))
        elif act.tag == "motor" and "ctrlrange" in a:
            effort = float(np.max(np.abs(_floats(a["ctrlrange"])))) * gear
        else:
            continue
        j = joints[i]
        joints[i] = Joint(j.name, j.type, j.parent, j.child, j.xyz, j.rot, j.axis, j.lower,
                          j.upper, effort, j.velocity)
