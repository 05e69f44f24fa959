"""``locoframe robot init MODEL --out DIR``: draft a robot package from a URDF or MJCF.

Every rule is in ``docs/robots.md`` §2; in short:

* torso = the model's root link (the IMU and the push point); if its origin stands lower than
  half the COM's height, the package's copy moves it to the root body's centre of mass
  (:mod:`locoframe.model.reframe`);
* feet and roles: :mod:`locoframe.robot_roles` (roles from the joint axes in the torso frame at
  the standing posture and their place in the chain; what they do not decide is reported);
  the sole rectangle = the footprint of the foot's geometry (the points within
  :data:`SOLE_BAND_M` of the lowest) in a sole frame whose axes are the world's at the
  standing posture; four load sensors at :data:`SENSOR_INSET` of each half-length;
* standing posture: :mod:`locoframe.robot_pose` (the files' keyframe or SRDF group state, else
  a slight crouch, the COM over the soles);
* gains: I = 1 / (M⁻¹)_ii at the standing posture (:mod:`locoframe.model.dynamics`),
  kp = min(kp_max, 0.3 I / (1 ms)²), kd = min(kd_max, 0.6 I / dt), dt the physics step
  (the largest of 1, 0.5, 0.25 ms whose ankle damping ratio is >= ANKLE_ZETA_MIN), with
  kp_max = KP_PER_MGH · M g h and kd_max = kp_max · 0.01 s (h the standing height of the COM
  above the soles: the HOAP-2's 300 and 3 scaled by its gravity stiffness M g h); then all kd
  (kp) are scaled down together until dt·λmax(M⁻¹Kd) <= 1 (dt²·λmax(M⁻¹Kp) <= 0.5);
* a foot whose collision geometry has a mesh collides as a box on its sole rectangle in the
  package's model (:mod:`locoframe.model.foot_boxes`);
* torque and velocity limits: the model's, else TAU_PER_MGH · M g h and 5 rad/s (noted);
* fall criterion: torso origin below half its standing height, or tilted more than 1 rad;
* engine settings: DART's contact CFM 1e-3 (:data:`ENGINES`); at a step below 1 ms CFM 1e-4
  and a contact error allowance of 0.1 mm (:data:`ENGINES_FINE_STEP`);
* inertias that no rigid body has are a load error, or repaired on request
  (:mod:`locoframe.model.inertia`);
* a CPG network over the leg roles (:mod:`locoframe.robot_cpg`).

What it cannot decide it says (``undecided``), every assumption is a note, and both are
comments in the spec.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.errors import ConfigError, LocoframeError, ModelLoadError
from locoframe.model import inertia as inertia_check
from locoframe.model import read_model
from locoframe.model.assets import AssetRoots
from locoframe.model.dynamics import free_joint_inertia, mass_matrix
from locoframe.model.foot_boxes import foot_boxes
from locoframe.model.lock import LOCK_MASS_FRACTION, light_joints
from locoframe.model.poses import file_standing_pose
from locoframe.model.reframe import shift_root
from locoframe.model.tree import RobotModel
from locoframe.robot_cpg import cpg_network_text
from locoframe.robot_package import Draft, check_out, slug, spec_text, write_package
from locoframe.robot_pose import center_com, crouch
from locoframe.robot_roles import Roles, assign_roles, find_feet
from locoframe.urdf import matrix_rpy

__all__ = ["Draft", "draft", "robot_init", "spec_text", "write_package"]

DT = 1e-3  # the step the stiffness rule is sized at (the HOAP-2's), s
#: Physics steps of a draft, largest first: the first whose closed-form ankle damping ratio
#: (:func:`ankle_damping_ratio`) reaches ANKLE_ZETA_MIN is every engine's ``timestep``. At
#: 1 ms the drafts that pass the check have 0.013-0.016, the H1's 0.0066, the H1-2's 0.0057.
TIMESTEPS = (1e-3, 5e-4, 2.5e-4)
ANKLE_ZETA_MIN = 0.01
SOLE_BAND_M = 5e-4  # footprint: geometry points this close to the lowest point, m
SENSOR_INSET = 0.75  # sensors at this fraction of the sole's half-length and half-width
HOAP2_MASS_KG = 7.15989
HOAP2_COM_HEIGHT_M = 0.27646  # the HOAP-2's COM above its soles, standing (robots/hoap2)
HOAP2_MGH = HOAP2_MASS_KG * GRAVITY * HOAP2_COM_HEIGHT_M
KP_PER_MGH = 300 / HOAP2_MGH  # the HOAP-2's kp cap over its M g h
TAU_PER_MGH = 9.0 / HOAP2_MGH  # the HOAP-2's torque limit over its M g h
DEFAULT_VELOCITY = 5.0  # rad/s
#: Bounds on the spectral radius of the explicit servo: dt·λmax(M⁻¹Kd), dt²·λmax(M⁻¹Kp).
KD_SPECTRAL = 1.0
KP_SPECTRAL = 0.5
#: A joint takes part in a mode when its eigenvector component is this share of the largest.
MODE_SHARE = 0.1
LOW_ROOT = 0.5  # a torso origin below this fraction of the COM height is moved to its COM
VERIFY_S = 3.0  # the verifying stand, s
#: Engine settings of every draft: DART's contact CFM. The plugin's 5e-3 (tuned on the HOAP-2,
#: docs/engines.md §4) lets the feet of heavier robots creep into the ground until they tip
#: over: the Booster T1 (32 kg) falls 36 s into the check's static scenario, the H1-2 (67 kg)
#: after 9 s; with 1e-3 both stand as on MuJoCo and PyBullet, and the HOAP-2 passes the check.
ENGINES = {"dart": {"contact_cfm": 1e-3}}
#: ... and at a step below 1 ms: there DART's CoP stands off the ground COM at 1e-3 (the H1
#: standing at 0.5 ms: 3.4 mm; at 1e-4: 0.15 mm), and the contact error allowance is 0.1 mm: a
#: landing foot digs in up to 0.4 mm, DART pushes it out at up to 1 mm/s, and that lifts the
#: other foot, resting a few µm deep at this CFM and step, out of contact for a step; its
#: ankle servo then whips the unloaded foot (the H1-2: 7 rad/s in one step, I1_push 2.4e-3 M g).
#: Digs below the allowance are left alone (docs/robots.md §6).
ENGINES_FINE_STEP = {"dart": {"contact_cfm": 1e-4, "contact_error_allowance": 1e-4}}
ENGINE_NAMES = ("dart", "mujoco", "pybullet")  # the bundled engines, given a draft's timestep


def _rpy(r: np.ndarray) -> list[float]:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz Ry Rx), rounded."""
    return [_clean(v) for v in matrix_rpy(r)]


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


def _load(model_path: str | Path, roots: AssetRoots, repair_inertia: bool, notes: list[str]
          ) -> tuple[RobotModel, dict[str, np.ndarray]]:
    """The model, its bad inertias refused or (``repair_inertia``) repaired."""
    model = read_model(model_path, roots)
    notes.extend(model.notes)
    bad = inertia_check.bad_inertias(model)
    if not bad:
        return model, {}
    if not repair_inertia:
        raise inertia_check.refuse(model, bad)
    model, fixed, lines = inertia_check.repair(model)
    notes.extend(lines)
    return model, fixed


def _posture(model: RobotModel, roots: AssetRoots, srdf: Path | None, notes: list[str],
             undecided: list[str]) -> tuple[dict[str, float], str, dict[str, str], Roles]:
    """(standing joint angles, where they came from, feet, roles)."""
    q = {j.name: 0.0 for j in model.movable_joints}
    for j in model.movable_joints:  # the zero pose must be inside the limits
        if not j.lower <= 0.0 <= j.upper:
            q[j.name] = min(max(0.0, j.lower), j.upper)
            notes.append(f"joint {j.name!r}: 0 is outside its range; starts at {q[j.name]}")
    found = file_standing_pose(model, roots, srdf, notes)
    source = "the zero pose"
    if found:
        source = found[0]
        q.update(found[1])
    feet = find_feet(model, q)
    roles = assign_roles(model, q, feet, notes, undecided)
    if not found:
        bent = crouch(model, q, roles, notes)
        if bent is not None:
            q, source = bent, "the crouch rule"
    return q, source, feet, roles


def _low_root(model: RobotModel, q: dict[str, float], notes: list[str]
              ) -> tuple[RobotModel, np.ndarray | None]:
    """The model with its torso origin moved to the root body's COM (the robot's if the root
    has no mass) if it stands lower than LOW_ROOT of the COM height, and the move."""
    lowest = model.lowest_z(q)
    com_h = model.com(q)[2] - lowest
    origin_h = -lowest
    if origin_h >= LOW_ROOT * com_h:
        return model, None
    root = model.root
    c = (model.inertials[root].com.copy() if root not in model.massless else model.com(q))
    where = (f"{origin_h:.3f} m above the soles, below half the COM's {com_h:.3f} m"
             if origin_h > 0 else f"{-origin_h:.3f} m below the soles")
    notes.append(f"the torso origin ({root!r}) stands {where}: the package's model puts it at the "
                 f"{'torso' if root not in model.massless else 'robot'}'s centre of mass, "
                 f"{np.round(c, 4).tolist()} in the {root!r} frame (the same robot; the fall "
                 "height and the IMU are measured there)")
    return shift_root(model, c), c


def _gains(model: RobotModel, roles: Roles, q: dict[str, float], mgh: float,
           notes: list[str], dt: float = DT) -> tuple[np.ndarray, np.ndarray]:
    """(kp, kd) per role (module docstring) for the physics step ``dt``: kp sized at
    :data:`DT` whatever ``dt`` (a smaller step buys damping, not stiffness)."""
    names = [j.name for j, _ in roles.values()]
    inertia = free_joint_inertia(model, names, q)
    kp_max = KP_PER_MGH * mgh
    kps = np.minimum(kp_max, 0.3 * inertia / DT**2)
    kds = np.minimum(kp_max * 0.01, 0.6 * inertia / dt)
    # coupled joints: the explicit servo's stability is set by the eigenvalues of M^-1 K, not
    # by its diagonal; scale the gains of the joints of each mode above the bound until
    # dt lambda(M^-1 Kd) <= KD_SPECTRAL and dt^2 lambda(M^-1 Kp) <= KP_SPECTRAL
    a = np.linalg.inv(mass_matrix(model, names, q))[6:, 6:]
    for gains, bound, power, what in ((kds, KD_SPECTRAL, 1, "damping"),
                                      (kps, KP_SPECTRAL, 2, "stiffness")):
        rho, scale = _mode_scaling(a, gains, bound, dt**power)
        if rho > bound:
            gains *= scale
            scaled = [n for n, s in zip(names, scale, strict=True) if s < 1.0]
            sym = "dt λmax(M⁻¹Kd)" if power == 1 else "dt² λmax(M⁻¹Kp)"
            notes.append(f"servo {what} of {len(scaled)} coupled joint(s) scaled by "
                         f"{scale.min():.3f} to {scale[scale < 1].max():.3f} ({sym} was "
                         f"{rho:.3f}; the joints of the modes above {bound:g}): "
                         f"{_listed(scaled)}")
    return kps, kds


def ankle_damping_ratio(model: RobotModel, roles: Roles, q: dict[str, float],
                        kps: np.ndarray, kds: np.ndarray) -> float | None:
    """Damping ratio of the stance rocking on the ankle pitch servos, in closed form: the body
    a point mass M at the COM height h above the ankle axes on both servos,
    ζ = Σkd / (2 √((Σkp − M g h) M h²)) (``benchmarks/stance_decay.py`` measures it); None
    without two ankle pitch roles or with Σkp <= M g h."""
    names = list(roles)
    ankles = [r for r in ("l_ankle_pitch", "r_ankle_pitch") if r in roles]
    if len(ankles) < 2:
        return None
    joint = roles[ankles[0]][0]
    pos, rot = model.link_poses(q)[joint.child]
    axis_z = float((pos + rot @ model.anchors.get(joint.name, np.zeros(3)))[2])
    m, h = model.total_mass, float(model.com(q)[2]) - axis_z
    kp = sum(float(kps[names.index(r)]) for r in ankles)
    kd = sum(float(kds[names.index(r)]) for r in ankles)
    k_net = kp - m * GRAVITY * h
    if h <= 0 or k_net <= 0:
        return None
    return kd / (2 * math.sqrt(k_net * m * h * h))


def _timestep_gains(model: RobotModel, roles: Roles, q: dict[str, float], mgh: float,
                    notes: list[str]) -> tuple[float, np.ndarray, np.ndarray]:
    """(dt, kp, kd): the largest of :data:`TIMESTEPS` at which the explicit servo gives the
    stance's ankles a damping ratio of at least :data:`ANKLE_ZETA_MIN` (the smallest if none
    does; noted when it is not 1 ms) and the gains at it."""
    tried: list[str] = []
    for dt in TIMESTEPS:
        step_notes: list[str] = []
        kps, kds = _gains(model, roles, q, mgh, step_notes, dt)
        zeta = ankle_damping_ratio(model, roles, q, kps, kds)
        if zeta is None or zeta >= ANKLE_ZETA_MIN or dt == TIMESTEPS[-1]:
            break
        tried.append(f"{zeta:.4f} at {dt * 1e3:g} ms")
    notes.extend(step_notes)
    if dt != DT:
        reach = "reaches" if zeta >= ANKLE_ZETA_MIN else "still below"
        notes.append(f"physics step {dt * 1e3:g} ms on every engine ([engines.*] timestep): "
                     f"the ankle servos' damping ratio is {', '.join(tried)} (the explicit "
                     f"servo's kd is bounded by the foot's inertia / dt) and {zeta:.4f} at "
                     f"{dt * 1e3:g} ms, {reach} {ANKLE_ZETA_MIN:g}")
    return dt, kps, kds


def _mode_scaling(a: np.ndarray, gains: np.ndarray, bound: float, dt_power: float
                  ) -> tuple[float, np.ndarray]:
    """(dt_power·λmax(a·diag(gains)) before, per-joint scale (n,)): while the largest
    eigenvalue is above ``bound``, the gains of the joints taking part in its mode (|v_i| at
    least :data:`MODE_SHARE` of the largest component of its eigenvector) are scaled by
    bound / λ; the joints of the other modes keep theirs."""
    scale = np.ones_like(gains)
    first = None
    for _ in range(100):
        w, v = np.linalg.eig(a @ np.diag(gains * scale))
        i = int(np.argmax(w.real))
        rho = float(w.real[i]) * dt_power
        first = rho if first is None else first
        if rho <= bound * (1 + 1e-9):
            break
        part = np.abs(v[:, i].real)
        scale = np.where(part >= MODE_SHARE * part.max(), scale * bound / rho, scale)
    return first, scale


def _lock(model: RobotModel, roles: Roles, q: dict[str, float], feet: list[str],
          notes: list[str]) -> tuple[Roles, dict[str, float]]:
    """(roles without the joints fixed, joint -> standing angle of each joint fixed): the
    light joints off the legs (:mod:`locoframe.model.lock`), in a URDF model."""
    light = light_joints(model, [j.name for j, _ in roles.values()], feet)
    if not light:
        return roles, {}
    share = f"{LOCK_MASS_FRACTION:.1%} of the robot's mass"
    if model.format != "urdf":
        notes.append(f"{len(light)} joint(s) off the legs move less than {share} and keep "
                     f"their servos (an MJCF model's joints are not fixed): {_listed(light)}")
        return roles, {}
    notes.append(f"{len(light)} joint(s) off the legs moving less than {share} fixed at "
                 f"their standing angle in the package's model: {_listed(light)}")
    kept = {r: (j, sign) for r, (j, sign) in roles.items() if j.name not in light}
    return kept, {name: float(q.get(name, 0.0)) for name in light}


def _listed(names: list[str]) -> str:
    return f"{', '.join(names[:6])}{' ...' if len(names) > 6 else ''}"


def _joint_table(roles: Roles, kps: np.ndarray, kds: np.ndarray, mgh: float,
                 notes: list[str], undecided: list[str]
                 ) -> tuple[dict[str, dict[str, Any]], dict[str, list[str]]]:
    """The ``[joints.*]`` tables and, per role, the fields assumed (not in the model)."""
    tau_default = TAU_PER_MGH * mgh
    out: dict[str, dict[str, Any]] = {}
    assumed: dict[str, list[str]] = {}
    no_effort, no_velocity = [], []
    for (role, (j, sign)), kp, kd in zip(roles.items(), kps, kds, strict=True):
        if not math.isfinite(j.effort):
            no_effort.append(j.name)
            assumed.setdefault(role, []).append("torque_limit")
        if not math.isfinite(j.velocity):
            no_velocity.append(j.name)
            assumed.setdefault(role, []).append("velocity_limit")
        out[role] = {"joint": j.name, "sign": sign, "kp": _sig(kp), "kd": _sig(kd),
                     "torque_limit": _sig(j.effort if math.isfinite(j.effort) else tau_default),
                     "velocity_limit": _sig(j.velocity if math.isfinite(j.velocity)
                                            else DEFAULT_VELOCITY)}
    if no_effort:
        notes.append(f"assumed: {len(no_effort)} joint(s) without a torque limit in the model "
                     f"get {tau_default:.3g} N·m (the HOAP-2's 9 N·m scaled by M g h): "
                     f"{_listed(no_effort)}")
    if no_velocity:
        notes.append(f"assumed: {len(no_velocity)} joint(s) without a velocity limit in the "
                     f"model get {DEFAULT_VELOCITY} rad/s (the HOAP-2's): "
                     f"{_listed(no_velocity)}")
    weak = [r for r, v in out.items() if r.endswith(("ankle_pitch", "knee", "hip_pitch"))
            and v["torque_limit"] < 0.1 * mgh]
    if weak:
        undecided.append(f"torque limits of {', '.join(weak)} are below 0.1 M g h "
                         f"({0.1 * mgh:.3g} N·m): the robot may not hold a push")
    return out, assumed


def draft(model_path: str | Path, name: str | None = None,
          asset_roots: Iterable[str | Path] = (), *, srdf: str | Path | None = None,
          repair_inertia: bool = False) -> Draft:
    """Decide everything ``robot init`` can from the model; see the module docstring. The
    model may read files only inside its folder (its ROS package for ``package://`` paths)
    and ``asset_roots`` (:mod:`locoframe.model.assets`); ``srdf``: the SRDF whose group
    state gives the standing posture (default: one found beside a URDF)."""
    roots = AssetRoots.of(model_path, asset_roots)
    if srdf is not None and not Path(srdf).is_file():
        raise ConfigError(f"{str(srdf)!r} is not a file; expected the robot's SRDF",
                          field="srdf")
    undecided: list[str] = []
    notes: list[str] = []
    model, repaired = _load(model_path, roots, repair_inertia, notes)
    q, source, feet, roles = _posture(model, roots, Path(srdf) if srdf else None, notes,
                                      undecided)
    model, shift = _low_root(model, q, notes)
    soles = {s: _sole(model, q, link, undecided) for s, link in feet.items()}
    centred = center_com(model, q, roles, [f["_world_rect"] for f in soles.values()], notes)
    if centred is not q:
        q = centred
        soles = {s: _sole(model, q, link, undecided) for s, link in feet.items()}
    roles, locked = _lock(model, roles, q, list(feet.values()), notes)
    standing = {role: _clean(sign * q[j.name]) for role, (j, sign) in roles.items()
                if q[j.name] != 0.0}
    height = -model.lowest_z(q)
    com_height = float(model.com(q)[2]) + height
    mgh = model.total_mass * GRAVITY * com_height
    dt, kps, kds = _timestep_gains(model, roles, q, mgh, notes)
    role_out, assumed = _joint_table(roles, kps, kds, mgh, notes, undecided)
    if "torso_pitch" not in role_out:
        notes.append("no torso_pitch role: the sine gait leaves the torso as it stands")
    for f in soles.values():
        f.pop("_world_rect")
    boxes = foot_boxes(model, q, list(soles.values()), notes)
    fall = {"min_torso_height_m": _sig(0.5 * height), "max_tilt_rad": 1.0}
    robot = slug(name or model.name)
    if robot != (name or model.name):
        notes.append(f"robot name {name or model.name!r} written as {robot!r} (lower-case "
                     "letters, digits and _)")
    network = cpg_network_text(set(role_out), robot)
    if network is None:
        notes.append("no CPG network: a leg has no hip pitch, knee or ankle pitch role "
                     "(--controller cpg needs --network FILE)")
    license_file = roots.license()
    if license_file is None:
        notes.append(f"no LICENSE, LICENCE or COPYING file found beside {model.path.name} (or "
                     "above it, up to its ROS package or --asset-root): the package has none; "
                     "check the model's licence")
    return Draft(model=model, name=robot, torso=model.root, feet=soles, roles=role_out,
                 standing=standing, fall=fall, standing_height=height, com_height=com_height,
                 standing_source=source, undecided=undecided, notes=notes, roots=roots,
                 assumed=assumed, inertias=repaired, root_shift=shift, license=license_file,
                 cpg_network=network, foot_boxes=boxes, locked=locked,
                 engines=_engines(dt))


def _engines(dt: float) -> dict[str, dict[str, Any]]:
    """``[engines.<backend>]``: :data:`ENGINES` at 1 ms, else :data:`ENGINES_FINE_STEP` and
    ``timestep`` on every bundled engine."""
    if dt == DT:
        return {b: dict(s) for b, s in ENGINES.items()}
    return {b: {**ENGINES_FINE_STEP.get(b, {}), "timestep": dt} for b in ENGINE_NAMES}


def _sig(v: float, digits: int = 4) -> float:
    if v == 0 or not math.isfinite(v):
        return float(v)
    return float(f"{v:.{digits}g}")


def robot_init(model: str | Path, out: str | Path, *, name: str | None = None,
               visual_meshes: bool = True, verify: bool = True, force: bool = False,
               asset_roots: Iterable[str | Path] = (), srdf: str | Path | None = None,
               repair_inertia: bool = False) -> dict[str, Any]:
    """Draft, write, and (``verify``) stand the robot for 3 s on every installed engine that
    reads its format. ``out`` must be new or empty unless ``force``; the model's files must
    lie inside its roots (:func:`draft`). Every check on the model comes before anything is
    written; an engine that cannot load the package's model is a :class:`ModelLoadError`,
    and the package is removed."""
    check_out(Path(out), force)
    d = draft(model, name, asset_roots, srdf=srdf, repair_inertia=repair_inertia)
    stands: dict[str, dict[str, Any]] = {}

    def stand_everywhere(spec: Path) -> None:
        from locoframe.experiments.robot_check import standing_disagreements

        stands.update(_verify_stand(spec, d))
        for backend, res in stands.items():
            if res.get("fell"):
                why = res.get("error") or f"torso at {res.get('base_height_m', math.nan):.3f} m"
                d.undecided.append(f"the standing posture ({d.standing_source}) falls on "
                                   f"{backend} within {VERIFY_S:g} s ({why}): set [standing] "
                                   "by hand")
        d.undecided.extend(standing_disagreements(stands))

    spec = write_package(d, out, visual_meshes=visual_meshes, force=force,
                         verify=stand_everywhere if verify else None)
    return d.summary() | {"spec": str(spec), "package": str(Path(out)), "stand": stands}


def _verify_stand(spec: Path, d: Draft) -> dict[str, dict[str, Any]]:
    """Backend -> the verifying stand's result, on every installed backend that reads the
    model's format. A backend that cannot load the package is a :class:`ModelLoadError`."""
    from locoframe.experiments.stand import run_stand
    from locoframe.registry import get_registry
    from locoframe.session import Session

    out: dict[str, dict[str, Any]] = {}
    for backend, cls in sorted(get_registry().classes("backends").items()):
        if d.model.format not in cls.model_formats:
            continue
        try:
            with Session(backend, str(spec)) as s:
                res = run_stand(s.backend, s.robot, duration_s=VERIFY_S)
        except (ModelLoadError, ConfigError) as exc:
            raise ModelLoadError(f"{d.model.path}: {backend} cannot load the drafted package "
                                 f"(nothing was written): {exc}") from exc
        except LocoframeError as exc:  # the engine diverged: report, the draft stays
            res = {"failed": True, "error": f"{type(exc).__name__}: {exc}", "fell": True}
        out[backend] = {k: res.get(k) for k in ("fell", "base_height_m", "normal_force_n",
                                                "weight_n", "failed", "error") if k in res}
    return out
