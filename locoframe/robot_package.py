"""The installable robot package ``robot init`` writes (docs/robots.md §2).

``DIR/pyproject.toml`` and ``DIR/locoframe_robot_<name>/`` with ``robot.toml``, ``model/``
(the model file and the files it names, flat in ``model/meshes/``; COLLADA meshes as STL),
``cpg_network.toml`` (:mod:`locoframe.robot_cpg`), the model's licence, ``plugin.py``,
``__init__.py``, ``gaits/`` and ``README.md``. What it guarantees (docs/security.md):

* every file the model names is resolved and checked against the model's roots
  (:mod:`locoframe.model.assets`) before anything is written;
* ``DIR`` must be new or empty, unless ``force`` (then files of the same names are replaced);
* nothing is written through a symlink, and a failure removes what this call created;
* every name written into TOML goes through :mod:`locoframe.toml_text`; the Python package and
  entry point use the robot's name only as a slug (lower-case letters, digits, ``_``), and the
  copied files' names keep only letters, digits, ``.``, ``_`` and ``-``.
"""

from __future__ import annotations

import os
import re
import shutil
import xml.etree.ElementTree as ET
from collections.abc import Callable
from contextlib import suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from locoframe.errors import ConfigError
from locoframe.execution.files import safe_file_name
from locoframe.model.assets import AssetRoots
from locoframe.model.foot_boxes import replace_foot_geometry
from locoframe.model.geometry import Geom, is_collada, mesh_stl
from locoframe.model.lock import lock_urdf
from locoframe.model.reframe import shift_root_xml
from locoframe.model.tree import RobotModel
from locoframe.toml_text import toml_comment, toml_key, toml_pair

_SLUG = re.compile(r"[a-z0-9_]+")
CPG_FILE = "cpg_network.toml"


@dataclass
class Draft:
    """What ``robot init`` decided, and what it could not."""

    model: RobotModel
    name: str
    torso: str
    feet: dict[str, dict[str, Any]]
    roles: dict[str, dict[str, Any]]
    standing: dict[str, float]
    fall: dict[str, float]
    standing_height: float  # of the torso origin above the ground, m
    com_height: float = 0.0  # of the COM above the soles, standing, m
    standing_source: str = "the zero pose"
    undecided: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    roots: AssetRoots | None = None  # where the model's files may come from
    assumed: dict[str, list[str]] = field(default_factory=dict)  # role -> fields not in the file
    inertias: dict[str, np.ndarray] = field(default_factory=dict)  # repaired, link frame
    root_shift: np.ndarray | None = None  # the torso origin's move in the copy, root frame
    license: Path | None = None  # the model's licence file, copied beside the spec
    cpg_network: str | None = None  # the CPG network file's text (robot_cpg)
    foot_boxes: dict[str, Geom] = field(default_factory=dict)  # mesh feet's boxes (foot_boxes)
    engines: dict[str, dict[str, Any]] = field(default_factory=dict)  # [engines.<backend>]
    locked: dict[str, float] = field(default_factory=dict)  # joint -> angle, fixed (lock)

    def summary(self) -> dict[str, Any]:
        """The JSON summary of ``robot init``."""
        return {"robot": self.name, "model": str(self.model.path), "format": self.model.format,
                "mass_kg": self.model.total_mass, "torso_link": self.torso,
                "feet": {s: f["link"] for s, f in self.feet.items()},
                "roles": {r: v["joint"] for r, v in self.roles.items()},
                "standing": self.standing, "standing_source": self.standing_source,
                "standing_height_m": self.standing_height, "com_height_m": self.com_height,
                "license": str(self.license) if self.license else None,
                "undecided": self.undecided, "notes": self.notes}


def slug(text: str) -> str:
    """``text`` as a name of lower-case letters, digits and ``_`` (never empty)."""
    return re.sub(r"[^a-z0-9_]+", "_", text.lower()).strip("_") or "robot"


def check_out(out: Path, force: bool) -> None:
    """Refuse an ``--out`` that is not a folder, or one that holds files (unless ``force``)."""
    if os.path.lexists(out) and not out.is_dir():
        raise ConfigError(f"{out} is not a folder; expected a new or empty folder for the "
                          "package", field="out")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise ConfigError(f"{out} is not empty; robot init writes a package only into a new "
                          "or empty folder (--force writes into it, replacing files of the "
                          "same names)", field="out")


@dataclass
class ModelCopy:
    """The package's copy of the model: its tree, file name, and the files it names
    (source -> name in ``model/meshes/``); COLLADA meshes are written as STL."""

    tree: ET.ElementTree
    name: str
    files: dict[Path, str]


def plan_model_copy(model: RobotModel, roots: AssetRoots, visual_meshes: bool,
                    inertias: dict[str, np.ndarray] | None = None,
                    root_shift: np.ndarray | None = None,
                    foot_boxes: dict[str, Geom] | None = None,
                    locked: dict[str, float] | None = None) -> ModelCopy:
    """Resolve and check every file the model names (nothing is written); the copy's tree
    names each by its place in ``model/meshes/`` (a ``.dae`` as its ``.stl``), holds
    ``inertias`` (link -> inertia (3, 3) about the COM in the link frame) in place of the
    file's, ``foot_boxes`` (link -> box) as the only collision geometry of those links
    (:mod:`locoframe.model.foot_boxes`), and has its root origin moved by ``root_shift``
    (:mod:`locoframe.model.reframe`), and the ``locked`` joints (name -> standing angle) fixed
    (:mod:`locoframe.model.lock`; URDF)."""
    tree, name, files = _copy_tree(model, roots, visual_meshes)
    if locked:
        lock_urdf(tree, model, locked)
    _set_inertias(tree, model.format, inertias or {})
    replace_foot_geometry(tree, model.format, foot_boxes or {})
    if root_shift is not None:
        shift_root_xml(tree, model.format, model.root, root_shift)
    return ModelCopy(tree, name, files)


def _copy_tree(model: RobotModel, roots: AssetRoots, visual_meshes: bool
               ) -> tuple[ET.ElementTree, str, dict[Path, str]]:
    from locoframe.model.mjcf_reader import self_contained
    from locoframe.model.urdf_reader import mujoco_meshdir, resolve_mesh

    files: dict[Path, str] = {}

    def rename(src: Path) -> str:
        if src not in files:
            own = Path(safe_file_name(src.name))
            own = own.with_suffix(".stl") if is_collada(src) else own
            files[src] = _mesh_name(src, set(files.values()), own.name)
        return f"meshes/{files[src]}"

    name = safe_file_name(model.path.name)
    if model.format == "mjcf":  # one file (includes inlined), its assets in meshes/
        return self_contained(model.path, rename, roots), name, files
    tree = ET.parse(model.path)
    root = tree.getroot()
    meshdir = mujoco_meshdir(root)
    for comp in root.findall("mujoco/compiler"):
        for key in ("meshdir", "assetdir", "texturedir"):
            comp.attrib.pop(key, None)
    places = [(f"link {link.get('name')!r} ", link) for link in root.findall("link")]
    for link in root.findall("link"):
        for vis in link.findall("visual"):
            if not visual_meshes and vis.find("geometry/mesh") is not None:
                link.remove(vis)
    places += [("", mat) for mat in root.findall("material")]
    for where, el in places:
        for ref in el.iter():
            if ref.tag in ("mesh", "texture") and "filename" in ref.attrib:
                src = resolve_mesh(ref.get("filename"), model.path, meshdir, roots,
                                   f"{where}<{ref.tag} filename>")
                ref.set("filename", rename(src))
    return tree, name, files


def _set_inertias(tree: ET.ElementTree, fmt: str, inertias: dict[str, np.ndarray]) -> None:
    """Write ``inertias`` into the copy: a URDF ``<inertia>`` in its ``<inertial><origin>``
    frame, an MJCF ``<inertial fullinertia>`` in the body frame (its orientation dropped)."""
    from locoframe.urdf import _vec, rpy_matrix

    tag = "body" if fmt == "mjcf" else "link"
    els = {el.get("name"): el for el in tree.getroot().iter(tag)}
    for link, inertia in inertias.items():
        el = els[link].find("inertial")
        if fmt == "mjcf":
            for key in ("quat", "axisangle", "euler", "xyaxes", "zaxis", "diaginertia"):
                el.attrib.pop(key, None)
            i = inertia
            el.set("fullinertia", " ".join(repr(float(v)) for v in (
                i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])))
            continue
        r = rpy_matrix(_vec(el.find("origin"), "rpy", "0 0 0"))
        i = r.T @ inertia @ r
        for k, (a, b) in {"ixx": (0, 0), "iyy": (1, 1), "izz": (2, 2), "ixy": (0, 1),
                          "ixz": (0, 2), "iyz": (1, 2)}.items():
            el.find("inertia").set(k, repr(float(i[a, b])))


def _mesh_name(src: Path, taken: set[str], own: str) -> str:
    """A file name in the flat ``model/meshes/`` for ``src`` (whose own safe name is
    ``own``), unique among ``taken``: ``own``, else prefixed with its folders (two meshes
    called ``base_link.STL`` in ``torso/`` and ``gripper/`` become ``base_link.STL`` and
    ``gripper_base_link.STL``), else numbered."""
    lower = {t.lower() for t in taken}
    name = own
    for folder in src.parents:
        if name.lower() not in lower:
            return name
        if not folder.name:
            break
        name = f"{slug(folder.name)}_{name}"
    k = 2
    while f"{k}_{own}".lower() in lower:
        k += 1
    return f"{k}_{own}"


class _NewFiles:
    """Creates folders and files, never through a symlink, and remembers what it created so
    that a failure removes exactly that. An existing file is replaced only with ``force``."""

    def __init__(self, force: bool):
        self.force = force
        self.created: list[Path] = []

    def folders(self, path: Path) -> None:
        """``path`` and its missing parents (``path`` itself may be a symlink to a folder:
        the ``--out`` the user named)."""
        missing = []
        while not os.path.lexists(path):
            missing.append(path)
            path = path.parent
        for p in reversed(missing):
            self.folder(p)

    def folder(self, path: Path) -> None:
        """A folder inside the package (an existing one must not be a symlink)."""
        if path.is_symlink():
            raise ConfigError(f"{path} is a symlink; robot init writes only inside --out",
                              field="out")
        if path.is_dir():
            return
        path.mkdir()
        self.created.append(path)

    def open(self, path: Path) -> BinaryIO:
        """A new file at ``path`` (with ``force``, an existing file or symlink is removed
        first, so the write never reaches a link's target)."""
        if os.path.lexists(path):
            if not self.force or (path.is_dir() and not path.is_symlink()):
                raise ConfigError(f"{path} exists; robot init does not overwrite it",
                                  field="out")
            path.unlink()
        fh = open(path, "xb")  # noqa: SIM115 - the caller closes it
        self.created.append(path)
        return fh

    def write(self, path: Path, text: str) -> None:
        with self.open(path) as fh:
            fh.write(text.encode())

    def rewrite(self, path: Path, text: str) -> None:
        """Replace a file this object wrote."""
        assert path in self.created
        path.unlink()
        self.created.remove(path)
        self.write(path, text)

    def copy(self, src: Path, path: Path) -> None:
        with open(src, "rb") as fin, self.open(path) as fout:
            shutil.copyfileobj(fin, fout)

    def copy_mesh(self, src: Path, path: Path) -> None:
        """A mesh file; a COLLADA one as binary STL (:func:`~locoframe.model.geometry.mesh_stl`)."""
        if not is_collada(src):
            self.copy(src, path)
            return
        with self.open(path) as fout:
            fout.write(mesh_stl(src))

    def remove(self) -> None:
        """Remove what was created, newest first."""
        for p in reversed(self.created):
            with suppress(OSError):
                p.rmdir() if p.is_dir() and not p.is_symlink() else p.unlink()


def write_package(d: Draft, out: str | Path, *, visual_meshes: bool = True,
                  license_file: str | Path | None = None, force: bool = False,
                  verify: Callable[[Path], None] | None = None) -> Path:
    """Write the installable robot package into ``out`` (module docstring); returns the spec
    path. ``license_file`` (default: the draft's) is copied beside the spec. ``verify(spec)``
    runs once it is written; an error before, while writing or in ``verify`` leaves nothing
    of it behind."""
    out = Path(out)
    if not _SLUG.fullmatch(d.name):
        raise ConfigError(f"robot name {d.name!r}: expected lower-case letters, digits and _",
                          field="name")
    check_out(out, force)
    copy = plan_model_copy(d.model, d.roots or AssetRoots.of(d.model.path), visual_meshes,
                           d.inertias, d.root_shift, d.foot_boxes, d.locked)
    license_file = license_file or d.license
    pkg = f"locoframe_robot_{d.name}"
    root = out / pkg
    files = _NewFiles(force)
    try:
        files.folders(out)
        for folder in (root, root / "model", root / "gaits"):
            files.folder(folder)
        if copy.files:
            files.folder(root / "model" / "meshes")
        for src, name in copy.files.items():
            files.copy_mesh(src, root / "model" / "meshes" / name)
        files.write(root / "model" / copy.name, ET.tostring(
            copy.tree.getroot(), encoding="unicode", xml_declaration=True))
        files.write(root / "gaits" / ".keep", "")
        if d.cpg_network:
            files.write(root / CPG_FILE, d.cpg_network + "\n")
        spec = root / "robot.toml"
        files.write(spec, spec_text(d, f"model/{copy.name}") + "\n")
        files.write(root / "__init__.py", f'"""The {d.name} robot for locoframe."""\n')
        files.write(root / "plugin.py", _plugin_text(d.name))
        files.write(out / "pyproject.toml", _pyproject_text(d.name, pkg))
        if license_file:
            files.copy(Path(license_file), root / safe_file_name(Path(license_file).name))
        files.write(root / "README.md", _readme_text(d, out))
        if verify is not None:
            said = len(d.undecided)
            verify(spec)
            if len(d.undecided) != said:  # what the verification found goes in too
                files.rewrite(spec, spec_text(d, f"model/{copy.name}") + "\n")
                files.rewrite(root / "README.md", _readme_text(d, out))
    except BaseException as exc:
        files.remove()
        if isinstance(exc, OSError):
            raise ConfigError(f"cannot write the package into {out}: {exc}",
                              field="out") from exc
        raise
    return spec


def spec_text(d: Draft, model_ref: str) -> str:
    """The drafted ``robot.toml``."""
    m = d.model
    desc = f"{m.name}: {len(d.roles)} joints, {m.total_mass:.3f} kg (drafted by robot init)"
    lines = [toml_comment(f"Robot spec drafted by `locoframe robot init` from {m.path.name}; "
                          "the rules are in docs/robots.md."),
             *(toml_comment(f"NOT DECIDED: {u}") for u in d.undecided),
             *(toml_comment(f"note: {n}") for n in d.notes),
             toml_pair("name", d.name), toml_pair("description", desc),
             toml_pair("model", model_ref), toml_pair("torso_link", d.torso),
             *([toml_pair("cpg_network", CPG_FILE)] if d.cpg_network else []), "",
             "# fall: the torso origin below half its standing height, or tilted more than 1 rad",
             "[fall]", *(toml_pair(k, v) for k, v in d.fall.items()), ""]
    for side in ("left", "right"):
        f = d.feet[side]
        lines += ["# sole: the footprint of the foot's lowest collision geometry, sole frame = "
                  "world axes standing", "[[feet]]", toml_pair("side", side)]
        lines += [toml_pair(k, f[k]) for k in ("link", "sole_center", "sole_size", "sole_rpy",
                                               "sensors")]
        lines.append("")
    lines += [toml_comment(f"standing posture: {d.standing_source}"), "[standing]",
              *(toml_pair(k, v) for k, v in d.standing.items()), ""]
    lines += ["# gains: I = 1/(M^-1)_ii standing, kp = min(kp_max, 0.3 I/dt^2), "
              "kd = min(kd_max, 0.6 I/dt), dt = 1 ms"]
    for role, v in d.roles.items():
        assumed = d.assumed.get(role, ())
        lines += [f"[joints.{toml_key(role)}]",
                  *(toml_pair(k, x) + ("  # not in the model: assumed (docs/robots.md §2)"
                                       if k in assumed else "") for k, x in v.items()), ""]
    for backend, settings in d.engines.items():
        lines += ["# engine settings for this robot (docs/robots.md §2)",
                  f"[engines.{toml_key(backend)}]",
                  *(toml_pair(k, x) for k, x in settings.items()), ""]
    return "\n".join(lines)


def _plugin_text(name: str) -> str:
    return (f'"""Registers the {name} robot spec with locoframe."""\n\n'
            "from pathlib import Path\n\nfrom locoframe.hookspecs import hookimpl\n\n\n"
            "@hookimpl\ndef locoframe_register_robots() -> list[Path]:\n"
            f'    """The {name} robot spec."""\n'
            '    return [Path(__file__).parent / "robot.toml"]\n')


def _pyproject_text(name: str, pkg: str) -> str:
    data: list[tuple[str, dict[str, Any]]] = [
        ("build-system", {"requires": ["setuptools>=77"],
                          "build-backend": "setuptools.build_meta"}),
        ("project", {"name": pkg.replace("_", "-"), "version": "0.1.0",
                     "description": f"The {name} robot for locoframe (drafted by robot init)",
                     "requires-python": ">=3.10", "dependencies": ["locoframe"]}),
        ("project.entry-points.locoframe", {name: f"{pkg}.plugin"}),
        ("tool.setuptools", {"packages": [pkg]}),
        ("tool.setuptools.package-data", {pkg: ["robot.toml", CPG_FILE, "model/*", "model/meshes/*",
                                                "gaits/*", "*.md", "LICENSE*"]})]
    return "\n".join(f"[{table}]\n" + "".join(toml_pair(k, v) + "\n" for k, v in kv.items())
                     for table, kv in data)


def _readme_text(d: Draft, out: Path) -> str:
    def line(text: str) -> str:
        return " ".join(str(text).splitlines())

    return "\n".join([
        f"# {d.name} for locoframe", "",
        line(f"Drafted by `locoframe robot init {d.model.path.name}`. Install with "
             f"`pip install {out}`; then `locoframe robot check {d.name}`."), "",
        "## What robot init could not decide", "",
        *(f"- {line(u)}" for u in d.undecided or ["(nothing)"]), "", "## Notes", "",
        *(f"- {line(n)}" for n in d.notes or ["(none)"]), ""])
