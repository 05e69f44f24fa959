"""``locoframe robot init MODEL --out DIR``: draft a robot package from a URDF or MJCF.

Every rule is in ``docs/robots.md``; in short:

* torso = the model's root link (the IMU and the push point);
* feet = the link with the lowest collision geometry at the end of each leg (the lowest point of
  the robot; then the lowest on the other side of the body, in another branch of the tree);
  the sole rectangle = the footprint of that link's geometry (the points within
  :data:`SOLE_BAND_M` of the lowest) in a sole frame whose axes are the world's at the
  standing posture (so it need not be the link frame); four load sensors at
  :data:`SENSOR_INSET` of each half-length;
* roles: the movable joints between the torso and each foot, classified by their axis in the
  world at the zero pose (x roll, y pitch, z yaw) and their order along the leg (hip yaw, hip
  roll, hip pitch, knee = the middle pitch joint, ankle pitch, ankle roll), joint names as
  hints where the axes do not decide; joints shared by both legs are torso roles
  (``torso_pitch``, ``torso_roll``, ``torso_yaw``); every other joint keeps its own name as a
  role. Sign = the sign of the joint's world axis on the role's body axis (x forward, y left, z up);
* gains: I = 1 / (M⁻¹)_ii at the standing posture (the inertia the joint sees with the rest of
  the robot free, :mod:`locoframe.model.dynamics`), kp = min(kp_max, 0.3 I / dt²),
  kd = min(kd_max, 0.6 I / dt), dt = 1 ms, with kp_max = 14.5 M g h and kd_max = kp_max · 0.01 s
  (M the mass, h the standing height of the torso origin: the HOAP-2's 300 and 3 scaled by its
  gravity stiffness M g h); then, since coupled joints make the explicit servo's stability a
  matter of the eigenvalues of M⁻¹K rather than its diagonal, all kd (kp) are scaled down
  together until dt·λmax(M⁻¹Kd) <= 1 (dt²·λmax(M⁻¹Kp) <= 0.5);
* torque and velocity limits: the model's (``effort``, ``velocity``; MJCF ``actuatorfrcrange``
  or actuator ranges), else 0.43 M g h and 5 rad/s (the HOAP-2's 9 N·m and 5 rad/s, scaled);
* standing posture: the zero pose, with both ankle pitches turned so that the ground COM lies
  over the middle of the two soles if it does not already lie within them;
* fall criterion: torso origin below half its standing height, or tilted more than 1 rad.

What it cannot decide it says (``undecided``), and the spec gets a comment there.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.errors import ConfigError
from locoframe.model import read_model
from locoframe.model.assets import AssetRoots
from locoframe.model.dynamics import free_joint_inertia, mass_matrix
from locoframe.model.tree import RobotModel
from locoframe.robot_package import check_out, slug, spec_text, write_package
from locoframe.urdf import Joint

__all__ = ["Draft", "draft", "robot_init", "spec_text", "write_package"]

DT = 1e-3
SOLE_BAND_M = 5e-4  # footprint: geometry points this close to the lowest point, m
SENSOR_INSET = 0.75  # sensors at this fraction of the sole's half-length and half-width
KP_PER_MGH = 300 / (7.15989 * GRAVITY * 0.295)  # the HOAP-2's kp cap over its M g h
TAU_PER_MGH = 9.0 / (7.15989 * GRAVITY * 0.295)  # the HOAP-2's torque limit over its M g h
DEFAULT_VELOCITY = 5.0  # rad/s
#: Bounds on the spectral radius of the explicit servo: dt·λmax(M⁻¹Kd), dt²·λmax(M⁻¹Kp).
KD_SPECTRAL = 1.0
KP_SPECTRAL = 0.5
BODY_AXES = {"roll": 0, "pitch": 1, "yaw": 2}
LEG_ORDER = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")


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
    standing_height: float
    undecided: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    roots: AssetRoots | None = None  # where the model's files may come from

    def summary(self) -> dict[str, Any]:
        """The JSON summary of ``robot init``."""
        return {"robot": self.name, "model": str(self.model.path), "format": self.model.format,
                "mass_kg": self.model.total_mass, "torso_link": self.torso,
                "feet": {s: f["link"] for s, f in self.feet.items()},
                "roles": {r: v["joint"] for r, v in self.roles.items()},
                "standing_height_m": self.standing_height,
                "undecided": self.undecided, "notes": self.notes}


def _free_key(taken: dict[str, Any], key: str) -> str:
    """``key``, or ``key_2``, ``key_3`` ... if taken (two joints whose names give one slug keep
    a role each)."""
    k, n = key, 1
    while k in taken:
        n += 1
        k = f"{key}_{n}"
    return k


def _world_axis(model: RobotModel, poses: dict, j: Joint) -> np.ndarray:
    _, r = poses[j.parent]
    return r @ j.rot @ j.axis


def _chain(model: RobotModel, link: str) -> list[Joint]:
    parent = model.parent_joint()
    out = []
    while link in parent:
        out.append(parent[link])
        link = parent[link].parent
    return out[::-1]


def _find_feet(model: RobotModel, q: dict[str, float], draft_notes: list[str]
               ) -> dict[str, str]:
    poses = model.link_poses(q)
    low = {n: model.lowest_z(q, [n]) for n, g in model.geoms.items() if g}
    if not low:
        raise ConfigError("the model has no collision geometry: feet cannot be found",
                          file=str(model.path))
    first = min(low, key=low.get)
    first_chain = {j.name for j in _chain(model, first)}
    side1 = poses[first][0][1]
    best = None
    for name, _z in sorted(low.items(), key=lambda kv: kv[1]):
        chain = _chain(model, name)
        if not chain or chain[-1].name in first_chain or name == first:
            continue
        own = [j for j in chain if j.name not in first_chain]
        if not any(j.type in ("revolute", "continuous") for j in own):
            continue
        if poses[name][0][1] * side1 < 0:
            best = name
            break
    if best is None:
        raise ConfigError(f"found one foot ({first!r}) but no second foot on the other side "
                          "of the body", file=str(model.path))
    left, right = (first, best) if side1 > 0 else (best, first)
    return {"left": left, "right": right}


def _leg_roles(model: RobotModel, q: dict[str, float], leg: list[Joint], prefix: str,
               undecided: list[str]) -> dict[str, tuple[Joint, int]]:
    """Leg joints (root to foot, this leg's own) -> {role: (joint, sign)}."""
    poses = model.link_poses(q)
    kinds: list[tuple[Joint, str, int]] = []
    for j in leg:
        a = _world_axis(model, poses, j)
        k = int(np.argmax(np.abs(a)))
        kind = ("roll", "pitch", "yaw")[k]
        if abs(a[k]) < 0.9:
            hint = next((w for w in ("roll", "pitch", "yaw") if w in j.name.lower()), None)
            undecided.append(f"joint {j.name!r}: axis {np.round(a, 3).tolist()} is not close "
                             f"to a body axis; taken as {hint or kind}"
                             + (" (from its name)" if hint else ""))
            kind = hint or kind
        kinds.append((j, kind, 1 if a[BODY_AXES[kind]] > 0 else -1))
    pitch = [x for x in kinds if x[1] == "pitch"]
    roll = [x for x in kinds if x[1] == "roll"]
    yaw = [x for x in kinds if x[1] == "yaw"]
    out: dict[str, tuple[Joint, int]] = {}
    if len(pitch) >= 3:
        knee = next((x for x in pitch if "knee" in x[0].name.lower()), pitch[len(pitch) // 2])
        i = pitch.index(knee)
        out["hip_pitch"] = pitch[i - 1][0], pitch[i - 1][2]
        out["knee"] = knee[0], knee[2]
        out["ankle_pitch"] = pitch[i + 1][0], pitch[i + 1][2]
        extra = [x for x in pitch if x not in (pitch[i - 1], knee, pitch[i + 1])]
    else:
        undecided.append(f"{prefix} leg: {len(pitch)} pitch joint(s), expected hip, knee and "
                         "ankle: map the pitch roles by hand")
        extra = pitch
    if roll:
        out["hip_roll"] = roll[0][0], roll[0][2]
        if len(roll) >= 2:
            out["ankle_roll"] = roll[-1][0], roll[-1][2]
        else:
            undecided.append(f"{prefix} leg: no ankle roll joint")
        extra += roll[1:-1]
    else:
        undecided.append(f"{prefix} leg: no roll joint (the sine gait needs hip and ankle roll)")
    if yaw:
        out["hip_yaw"] = yaw[0][0], yaw[0][2]
        extra += yaw[1:]
    for j, kind, sign in extra:
        out[_free_key(out, f"extra_{slug(j.name)}")] = j, sign
        undecided.append(f"{prefix} leg: joint {j.name!r} ({kind}) has no standard role")
    return {(f"{prefix}_{r}" if not r.startswith("extra_") else r[6:]): v
            for r, v in out.items()}


def _rpy(r: np.ndarray) -> list[float]:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz Ry Rx)."""
    pitch = math.asin(-max(-1.0, min(1.0, r[2, 0])))
    if abs(r[2, 0]) < 1 - 1e-9:
        roll, yaw = math.atan2(r[2, 1], r[2, 2]), math.atan2(r[1, 0], r[0, 0])
    else:
        roll, yaw = math.atan2(-r[1, 2], r[1, 1]), 0.0
    return [_clean(roll), _clean(pitch), _clean(yaw)]


def _clean(v: float, nd: int = 6) -> float:
    out = round(float(v), nd)
    return 0.0 if out == 0 else out


def _sole(model: RobotModel, q: dict[str, float], link: str, undecided: list[str]
          ) -> dict[str, Any]:
    poses = model.link_poses(q)
    p, r = poses[link]
    pts = model.world_points(q, link)
    zmin = pts[:, 2].min()
    foot = pts[pts[:, 2] <= zmin + SOLE_BAND_M]
    lo, hi = foot[:, :2].min(axis=0), foot[:, :2].max(axis=0)
    size = hi - lo
    if np.any(size < 0.01):
        band = pts[pts[:, 2] <= zmin + 0.25 * (pts[:, 2].max() - zmin)]
        lo2, hi2 = band[:, :2].min(axis=0), band[:, :2].max(axis=0)
        undecided.append(f"foot {link!r}: its lowest geometry touches the ground in a point or "
                         f"a line ({np.round(size * 1000, 1).tolist()} mm); the sole rectangle "
                         "is the footprint of its lower quarter instead: check it")
        lo, hi = np.minimum(lo, lo2), np.maximum(hi, hi2)
        size = np.maximum(hi - lo, 0.01)
    center_w = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, zmin])
    center = r.T @ (center_w - p)
    half = SENSOR_INSET * size / 2
    sensors = [[half[0], half[1]], [half[0], -half[1]], [-half[0], half[1]],
               [-half[0], -half[1]]]
    return {"link": link, "sole_center": [_clean(v) for v in center],
            "sole_size": [_clean(v) for v in size], "sole_rpy": _rpy(r.T),
            "sensors": [[_clean(x) for x in s] for s in sensors],
            "_world_rect": (lo, hi)}


def draft(model_path: str | Path, name: str | None = None,
          asset_roots: Iterable[str | Path] = ()) -> Draft:
    """Decide everything ``robot init`` can from the model; see the module docstring. The
    model may read files only inside its folder (its ROS package for ``package://`` paths)
    and ``asset_roots`` (:mod:`locoframe.model.assets`)."""
    roots = AssetRoots.of(model_path, asset_roots)
    model = read_model(model_path, roots)
    undecided: list[str] = []
    notes = list(model.notes)
    movable = [j for j in model.joints if j.type in ("revolute", "continuous")]
    zero = {j.name: 0.0 for j in movable}
    for j in movable:  # the zero pose must be inside the limits
        if not j.lower <= 0.0 <= j.upper:
            zero[j.name] = min(max(0.0, j.lower), j.upper)
            notes.append(f"joint {j.name!r}: 0 is outside its range; starts at {zero[j.name]}")
    feet = _find_feet(model, zero, notes)
    chains = {s: _chain(model, link) for s, link in feet.items()}
    shared = [j for j in chains["left"] if j in chains["right"]]
    roles: dict[str, tuple[Joint, int]] = {}
    poses = model.link_poses(zero)
    for j in shared:
        if j.type not in ("revolute", "continuous"):
            continue
        a = _world_axis(model, poses, j)
        kind = ("roll", "pitch", "yaw")[int(np.argmax(np.abs(a)))]
        role = f"torso_{kind}"
        if role in roles:
            role = slug(j.name)
        roles[_free_key(roles, role)] = j, 1 if a[BODY_AXES[kind]] > 0 else -1
    for side, prefix in (("left", "l"), ("right", "r")):
        own = [j for j in chains[side] if j not in shared and j.type in ("revolute",
                                                                         "continuous")]
        for role, v in _leg_roles(model, zero, own, prefix, undecided).items():
            roles[_free_key(roles, role)] = v
    used = {j.name for j, _ in roles.values()}
    for j in movable:
        if j.name not in used:
            roles[_free_key(roles, slug(j.name))] = j, 1
    # standing posture and height
    standing: dict[str, float] = {}
    q = dict(zero)
    soles = {s: _sole(model, q, link, undecided) for s, link in feet.items()}
    com = model.com(q)
    lo = np.minimum(*(soles[s]["_world_rect"][0] for s in soles))
    hi = np.maximum(*(soles[s]["_world_rect"][1] for s in soles))
    if not (lo[0] <= com[0] <= hi[0] and lo[1] <= com[1] <= hi[1]):
        mid = (lo + hi) / 2
        h = com[2] - model.lowest_z(q)
        turn = math.atan2(com[0] - mid[0], h)
        for side in "lr":
            role = f"{side}_ankle_pitch"
            if role in roles:
                j, sign = roles[role]
                q[j.name] = float(np.clip(q[j.name] + sign * turn, j.lower, j.upper))
        notes.append(f"the COM is {1000 * (com[0] - mid[0]):.1f} mm off the middle of the feet "
                     f"at the zero pose: the ankles pitch by {turn:.3f} rad")
        soles = {s: _sole(model, q, link, undecided) for s, link in feet.items()}
    for role, (j, sign) in roles.items():
        if q[j.name] != 0.0:
            standing[role] = _clean(sign * q[j.name])
    height = -model.lowest_z(q)
    # gains and limits
    names = [j.name for j, _ in roles.values()]
    inertia = free_joint_inertia(model, names, q)
    mass = model.total_mass
    mgh = mass * GRAVITY * height
    kp_max, tau_default = KP_PER_MGH * mgh, TAU_PER_MGH * mgh
    kps = np.minimum(kp_max, 0.3 * inertia / DT**2)
    kds = np.minimum(kp_max * 0.01, 0.6 * inertia / DT)
    # coupled joints: the explicit servo's stability is set by the eigenvalues of M^-1 K, not
    # by its diagonal; scale all gains down until dt lambda(M^-1 Kd) <= KD_SPECTRAL and
    # dt^2 lambda(M^-1 Kp) <= KP_SPECTRAL
    a = np.linalg.inv(mass_matrix(model, names, q))[6:, 6:]
    rho_d = float(np.max(np.linalg.eigvals(a @ np.diag(kds)).real)) * DT
    rho_p = float(np.max(np.linalg.eigvals(a @ np.diag(kps)).real)) * DT**2
    if rho_d > KD_SPECTRAL:
        kds *= KD_SPECTRAL / rho_d
        notes.append(f"servo damping scaled by {KD_SPECTRAL / rho_d:.3f} (coupled joints: "
                     f"dt λmax(M⁻¹Kd) was {rho_d:.3f})")
    if rho_p > KP_SPECTRAL:
        kps *= KP_SPECTRAL / rho_p
        notes.append(f"servo stiffness scaled by {KP_SPECTRAL / rho_p:.3f} (coupled joints: "
                     f"dt² λmax(M⁻¹Kp) was {rho_p:.3f})")
    role_out: dict[str, dict[str, Any]] = {}
    no_effort = []
    for (role, (j, sign)), kp, kd in zip(roles.items(), kps, kds, strict=True):
        tau = j.effort if math.isfinite(j.effort) else tau_default
        if not math.isfinite(j.effort):
            no_effort.append(j.name)
        role_out[role] = {"joint": j.name, "sign": sign, "kp": _sig(kp), "kd": _sig(kd),
                          "torque_limit": _sig(tau),
                          "velocity_limit": _sig(j.velocity if math.isfinite(j.velocity)
                                                 else DEFAULT_VELOCITY)}
    if no_effort:
        undecided.append(f"{len(no_effort)} joint(s) without a torque limit in the model get "
                         f"{tau_default:.3g} N·m (the HOAP-2's 9 N·m scaled by M g h): "
                         f"{', '.join(no_effort[:6])}{' ...' if len(no_effort) > 6 else ''}")
    weak = [r for r, v in role_out.items() if r.endswith(("ankle_pitch", "knee", "hip_pitch"))
            and v["torque_limit"] < 0.1 * mgh]
    if weak:
        undecided.append(f"torque limits of {', '.join(weak)} are below 0.1 M g h "
                         f"({0.1 * mgh:.3g} N·m): the robot may not hold a push")
    for key in ("torso_pitch",):
        if key not in role_out:
            notes.append(f"no {key} role: the sine gait leaves the torso as it stands")
    for f in soles.values():
        f.pop("_world_rect")
    fall = {"min_torso_height_m": _sig(0.5 * height), "max_tilt_rad": 1.0}
    robot = slug(name or model.name)
    if robot != (name or model.name):
        notes.append(f"robot name {name or model.name!r} written as {robot!r} (lower-case "
                     "letters, digits and _)")
    return Draft(model=model, name=robot, torso=model.root, feet=soles, roles=role_out,
                 standing=standing, fall=fall, standing_height=height, undecided=undecided,
                 notes=notes, roots=roots)


def _sig(v: float, digits: int = 4) -> float:
    if v == 0 or not math.isfinite(v):
        return float(v)
    return float(f"{v:.{digits}g}")


def robot_init(model: str | Path, out: str | Path, *, name: str | None = None,
               visual_meshes: bool = True, verify: bool = True, force: bool = False,
               asset_roots: Iterable[str | Path] = ()) -> dict[str, Any]:
    """Draft, write, and (if MuJoCo is installed) stand the robot on MuJoCo for 3 s. ``out``
    must be new or empty unless ``force``; the model's files must lie inside its roots
    (:func:`draft`). Every check comes before anything is written."""
    check_out(Path(out), force)
    d = draft(model, name, asset_roots)
    spec = write_package(d, out, visual_meshes=visual_meshes, force=force)
    result = d.summary() | {"spec": str(spec), "package": str(Path(out))}
    if verify:
        result["mujoco_stand"] = _verify_stand(spec)
        if result["mujoco_stand"].get("fell"):
            d.undecided.append("the standing posture falls on MuJoCo: set [standing] by hand")
            result["undecided"] = d.undecided
    return result


def _verify_stand(spec: Path) -> dict[str, Any]:
    from locoframe.errors import LocoframeError
    from locoframe.registry import get_registry

    try:
        get_registry().get("backends", "mujoco")
    except LocoframeError:
        return {"skipped": "the mujoco backend is not installed"}
    from locoframe.experiments.stand import run_stand
    from locoframe.session import Session

    try:
        with Session("mujoco", str(spec)) as s:
            res = run_stand(s.backend, s.robot, duration_s=3.0)
    except Exception as exc:  # report, do not fail the draft
        return {"error": f"{type(exc).__name__}: {exc}", "fell": True}
    return {k: res.get(k) for k in ("fell", "base_height_m", "normal_force_n", "weight_n",
                                    "failed", "error") if k in res}
