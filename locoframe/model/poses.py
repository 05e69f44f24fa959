"""Standing postures a robot's files name: MJCF keyframes and SRDF group states.

``robot init`` stands a robot in the posture its makers gave it when there is one
(docs/robots.md §2):

* an MJCF ``<keyframe><key>`` named ``home``, ``stand`` or ``standing`` (in that order), else
  the file's first key (:attr:`~locoframe.model.tree.RobotModel.keyframes`);
* an SRDF ``<group_state>`` named ``half_sitting`` or ``standing``, from the SRDF given with
  ``--srdf`` or found beside a URDF: ``<stem>.srdf`` in the URDF's folder or in ``../srdf/``,
  else the only ``.srdf`` file of those folders. A found SRDF outside the model's roots
  (:mod:`locoframe.model.assets`; the ROS package holding it counts) is not read (a note
  says where it is).

Joints the posture does not name stand at 0; names the model does not have are noted.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from locoframe.errors import ConfigError, ModelLoadError
from locoframe.model.assets import AssetRoots
from locoframe.model.tree import RobotModel

KEYFRAME_NAMES = ("home", "stand", "standing")
SRDF_NAMES = ("half_sitting", "standing")


def find_srdf(model: Path, roots: AssetRoots, notes: list[str]) -> Path | None:
    """The SRDF beside a URDF (see the module docstring), or None."""
    folders = [model.parent, model.parent.parent / "srdf"]
    found = [f / f"{model.stem}.srdf" for f in folders if (f / f"{model.stem}.srdf").is_file()]
    if not found:
        found = [p for f in folders if f.is_dir() for p in sorted(f.glob("*.srdf"))]
        if len(found) != 1:
            return None
    package = next((f for f in found[0].parents if (f / "package.xml").is_file()), None)
    try:
        return roots.check(found[0], "SRDF", str(found[0]), package=package)
    except ConfigError:
        notes.append(f"SRDF {found[0]} lies outside the model's roots and was not read "
                     "(--asset-root DIR or --srdf FILE reads it)")
        return None


def read_srdf(path: Path) -> list[tuple[str, dict[str, float]]]:
    """Every ``<group_state>`` of an SRDF as (name, joint -> value)."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ModelLoadError(f"{path}: cannot read the SRDF: {exc}") from exc
    out = []
    for k, gs in enumerate(root.iter("group_state")):
        name = gs.get("name") or f"group_state {k}"
        values: dict[str, float] = {}
        for j in gs.findall("joint"):
            try:
                v = [float(x) for x in j.get("value", "").split()]
            except ValueError:
                v = []
            if not j.get("name") or not v or not all(math.isfinite(x) for x in v):
                raise ModelLoadError(f"{path}: <group_state name={name!r}> <joint "
                                     f"name={j.get('name')!r} value={j.get('value')!r}>: "
                                     "expected a joint name and finite values")
            # a joint of several values (a floating root's 7) is no revolute joint: nan
            values[j.get("name")] = v[0] if len(v) == 1 else math.nan
        out.append((name, values))
    return out


def _pick(poses: list[tuple[str, dict[str, float]]], names: tuple[str, ...],
          first: bool) -> tuple[str, dict[str, float]] | None:
    by_name = dict(poses)
    for n in names:
        if n in by_name:
            return n, by_name[n]
    return poses[0] if first and poses else None


def file_standing_pose(model: RobotModel, roots: AssetRoots, srdf: Path | None,
                       notes: list[str]) -> tuple[str, dict[str, float]] | None:
    """(where it came from, movable joint -> angle) of the posture the files name, or None.
    Angles outside a joint's range are moved to the nearest limit (noted)."""
    if model.format == "mjcf":
        picked = _pick(list(model.keyframes), KEYFRAME_NAMES, first=True)
        where = picked and f"MJCF keyframe {picked[0]!r}"
    else:
        srdf = srdf or find_srdf(model.path, roots, notes)
        states = read_srdf(srdf) if srdf else []
        picked = _pick(states, SRDF_NAMES, first=False)
        where = picked and f"SRDF {srdf.name} group state {picked[0]!r}"
        if srdf and not picked:
            notes.append(f"SRDF {srdf.name}: no group state named "
                         f"{' or '.join(SRDF_NAMES)} (it has "
                         f"{', '.join(n for n, _ in states) or 'none'}): not used")
    if not picked:
        return None
    joints = {j.name: j for j in model.movable_joints}
    pose: dict[str, float] = {}
    unknown = sorted(set(picked[1]) - set(joints))
    if unknown:
        notes.append(f"{where} names joints the model has no movable joint of: "
                     f"{', '.join(unknown[:6])}{' ...' if len(unknown) > 6 else ''} (ignored)")
    for name, v in picked[1].items():
        if name not in joints:
            continue
        j = joints[name]
        if math.isnan(v):
            raise ModelLoadError(f"{where}: joint {name!r} has several values; a revolute "
                                 "joint takes one")
        pose[name] = min(max(v, j.lower), j.upper)
        if pose[name] != v:
            notes.append(f"{where}: joint {name!r} at {v} rad is outside its range "
                         f"[{j.lower}, {j.upper}]: {pose[name]} rad")
    return where, pose
