"""The Robot interface: a robot spec (TOML, validated) plus its URDF model.

A spec names the torso link (push point, IMU), the two feet (link, sole rectangle, four load
sensors), semantic joint roles mapped to model joints with a sign, servo gains and limits per
joint, the standing posture and the fall criterion. Gaits and controllers speak in roles.

Role convention: a role's positive direction is the right-hand rotation about the robot's body
axes (x forward, y left, z up) at the zero pose; ``role_angle = sign * joint_angle``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from locoframe.config import load_model
from locoframe.errors import ConfigError, ModelLoadError
from locoframe.model import engine_model_path, read_model
from locoframe.urdf import UrdfModel

Vec2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]
Size2 = Annotated[list[Annotated[float, Field(gt=0)]], Field(min_length=2, max_length=2)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class JointRoleSpec(_Strict):
    """One role: the model joint it drives, the sign, and its servo."""

    joint: str = Field(description="joint name in the URDF")
    sign: Literal[1, -1] = Field(1, description="role angle = sign * joint angle")
    kp: float = Field(gt=0, description="servo stiffness, N·m/rad")
    kd: float = Field(ge=0, description="servo damping, N·m·s/rad")
    torque_limit: float = Field(9.0, gt=0, description="servo torque limit, N·m")
    velocity_limit: float = Field(5.0, gt=0, description="target rate limit, rad/s")


class FootSpec(_Strict):
    """A foot: its link, the sole rectangle and four load sensors."""

    side: Literal["left", "right"]
    link: str = Field(description="foot link name in the URDF")
    sole_center: Vec3 = Field(description="centre of the sole's bottom face in the link frame, m")
    sole_size: Size2 = Field(description="sole length (x) and width (y), m")
    sensors: Annotated[list[Vec2], Field(min_length=4, max_length=4)] = Field(
        description="load sensor (x, y) in the sole frame, m: front-left, front-right, "
        "back-left, back-right")
    sole_rpy: Vec3 = Field([0.0, 0.0, 0.0], description="sole frame orientation in the link "
                           "frame (URDF roll-pitch-yaw, rad): x forward, y left, z up out of "
                           "the sole; default: the link frame's axes")

    @property
    def sole_rot(self) -> np.ndarray:
        """(3, 3) sole frame axes in the link frame (columns x, y, z)."""
        from locoframe.urdf import rpy_matrix

        return rpy_matrix(np.asarray(self.sole_rpy, float))

    @model_validator(mode="after")
    def _sensors_on_sole(self) -> FootSpec:
        half = np.asarray(self.sole_size) / 2
        for k, s in enumerate(self.sensors):
            if np.any(np.abs(s) > half + 1e-12):
                raise ValueError(f"sensor {k} at {s} lies outside the sole ±{half.tolist()}")
        fl, fr, bl, br = (np.asarray(s) for s in self.sensors)
        if not (fl[0] > bl[0] and fr[0] > br[0] and fl[1] > fr[1] and bl[1] > br[1]):
            raise ValueError("sensors must be ordered front-left, front-right, back-left, "
                             f"back-right; got {self.sensors}")
        return self


class FallSpec(_Strict):
    """The robot has fallen when the torso origin drops below a height or tilts too far."""

    min_torso_height_m: float = Field(gt=0)
    max_tilt_rad: float = Field(gt=0, le=math.pi)


class RobotFile(_Strict):
    """The robot spec file (``robot.toml``)."""

    name: str
    description: str = ""
    model: str = Field(description="URDF or MJCF path, relative to the spec file")
    torso_link: str
    feet: Annotated[list[FootSpec], Field(min_length=2, max_length=2)]
    joints: dict[str, JointRoleSpec] = Field(description="role name -> joint")
    standing: dict[str, float] = Field(default_factory=dict, description="role -> angle, rad")
    fall: FallSpec
    default_gait: str | None = None
    cpg_network: str | None = Field(None, description="CPG structure file, relative")
    engines: dict[str, dict[str, Any]] = Field(
        default_factory=dict, description="backend name -> settings for this robot (contact "
        "softness, solver iterations, ...); the user's settings override them")
    gait: dict[str, Any] = Field(
        default_factory=dict, description="sine gait defaults for this robot: torso_pitch_rad, "
        "hip_pitch_offset_rad, bounds (parameter -> [low, high]) or bounds_scale")
    startup_postures: dict[str, dict[str, float]] = Field(
        default_factory=dict, description="name -> role -> angle added to the standing "
        "posture, rad: the postures of the start-up search (thesis §4.4.2)")
    servo: Literal["pd", "velocity-limited"] = Field(
        "pd", description="servo model (docs/servo_and_gaits.md §11): pd, the compliant "
        "clip(kp (q* - q) - kd qd, ±tau_max); velocity-limited, the Webots position-controlled "
        "motor: velocity clip(servo_gain (q* - q), ±velocity_limit) within ±torque_limit")
    servo_gain: float = Field(10.0, gt=0, description="velocity-limited servo: the position "
                              "error's gain P, 1/s (Webots' default controlPID P)")

    @model_validator(mode="after")
    def _feet_sides(self) -> RobotFile:
        if sorted(f.side for f in self.feet) != ["left", "right"]:
            raise ValueError("feet must be one left and one right foot")
        return self


@dataclass(frozen=True)
class Robot:
    """A loaded robot: its spec, its URDF, and per-role arrays in role order (``roles``)."""

    spec: RobotFile
    spec_path: Path
    urdf: UrdfModel

    @property
    def name(self) -> str:
        """The robot's name."""
        return self.spec.name

    @property
    def directory(self) -> Path:
        """The folder holding the spec, model and gaits."""
        return self.spec_path.parent

    @property
    def urdf_path(self) -> Path:
        """Absolute path of the model file (URDF or MJCF) as the spec names it."""
        return (self.directory / self.spec.model).resolve()

    @property
    def model_format(self) -> str:
        """``"urdf"`` or ``"mjcf"``."""
        return getattr(self.urdf, "format", "urdf")

    @cached_property
    def engine_model_path(self) -> Path:
        """The file engines load: the URDF normalised for them, or the MJCF
        (:mod:`locoframe.model.engine_file`)."""
        return engine_model_path(self.urdf)

    @cached_property
    def engine_urdf_path(self) -> Path:
        """The URDF engines without an MJCF reader load: the URDF normalised for them, or the
        URDF of an MJCF model (:mod:`locoframe.model.engine_file`)."""
        from locoframe.model.engine_file import engine_urdf

        return engine_urdf(self.urdf)

    def engine_settings(self, backend: str) -> dict[str, Any]:
        """The spec's settings for ``backend`` (``[engines.<backend>]``), possibly empty."""
        return dict(self.spec.engines.get(backend, {}))

    @cached_property
    def roles(self) -> tuple[str, ...]:
        """Role names in spec order; every per-joint array follows this order."""
        return tuple(self.spec.joints)

    @cached_property
    def role_index(self) -> dict[str, int]:
        """Role name -> index into the per-joint arrays."""
        return {r: i for i, r in enumerate(self.roles)}

    @cached_property
    def joint_names(self) -> tuple[str, ...]:
        """Model joint names, role order."""
        return tuple(s.joint for s in self.spec.joints.values())

    def _per_role(self, attr: str) -> np.ndarray:
        return np.array([getattr(s, attr) for s in self.spec.joints.values()], dtype=float)

    @cached_property
    def sign(self) -> np.ndarray:
        """(n,) role angle = sign * joint angle."""
        return self._per_role("sign")

    @cached_property
    def kp(self) -> np.ndarray:
        """(n,) servo stiffness, N·m/rad."""
        return self._per_role("kp")

    @cached_property
    def kd(self) -> np.ndarray:
        """(n,) servo damping, N·m·s/rad."""
        return self._per_role("kd")

    @cached_property
    def torque_limit(self) -> np.ndarray:
        """(n,) servo torque limit, N·m."""
        return self._per_role("torque_limit")

    @cached_property
    def velocity_limit(self) -> np.ndarray:
        """(n,) target rate limit, rad/s."""
        return self._per_role("velocity_limit")

    @cached_property
    def joint_lower(self) -> np.ndarray:
        """(n,) lower joint limit (joint convention), rad."""
        return np.array([self.urdf.joint(j).lower for j in self.joint_names])

    @cached_property
    def joint_upper(self) -> np.ndarray:
        """(n,) upper joint limit (joint convention), rad."""
        return np.array([self.urdf.joint(j).upper for j in self.joint_names])

    @cached_property
    def standing_roles(self) -> np.ndarray:
        """(n,) standing posture in role convention, rad."""
        return np.array([self.spec.standing.get(r, 0.0) for r in self.roles])

    @cached_property
    def standing_joints(self) -> np.ndarray:
        """(n,) standing posture in joint convention, rad."""
        return self.sign * self.standing_roles

    def foot(self, side: str) -> FootSpec:
        """The left or right foot."""
        return next(f for f in self.spec.feet if f.side == side)

    @property
    def mass(self) -> float:
        """Total mass from the URDF, kg."""
        return self.urdf.total_mass

    def standing_base_height(self) -> float:
        """Height of the root link origin that puts the lowest point of the collision
        geometry (any shape, any link) on z = 0 at the standing posture, m."""
        q = dict(zip(self.joint_names, self.standing_joints, strict=True))
        lowest = getattr(self.urdf, "lowest_z", None)
        if lowest is None:  # a plain UrdfModel: its unrotated boxes
            corners = [self.urdf.box_corners(q, f.link) for f in self.spec.feet]
            return float(-np.concatenate(corners)[:, 2].min())
        z = lowest(q)
        if not np.isfinite(z):
            raise ConfigError("the model has no collision geometry to stand on",
                              file=str(self.spec_path), field="model")
        return float(-z)

    @property
    def gaits_dir(self) -> Path:
        """Folder of the robot's gait files."""
        return self.directory / "gaits"

    def gait_names(self) -> list[str]:
        """Names of the shipped gaits."""
        return sorted(p.stem for p in self.gaits_dir.glob("*.toml"))


def bundled_specs() -> list[Path]:
    """The ``robot.toml`` of every robot that ships with locoframe (``robots/<name>/``)."""
    from importlib.resources import files

    return sorted(Path(str(files("locoframe.bundled_robots"))).glob("*/robot.toml"))


def load_robot(spec_path: str | Path) -> Robot:
    """Load and cross-check a robot spec and its URDF; bad input raises :class:`ConfigError`."""
    spec_path = Path(spec_path).resolve()
    spec = load_model(RobotFile, spec_path)
    model = (spec_path.parent / spec.model).resolve()
    if not model.is_file():
        raise ConfigError(f"model file {str(model)!r} does not exist", file=str(spec_path),
                          field="model")
    try:
        urdf = read_model(model)
    except ModelLoadError as exc:
        raise ConfigError(str(exc), file=str(spec_path), field="model") from exc
    _cross_check(spec, spec_path, urdf)
    return Robot(spec, spec_path, urdf)


def _cross_check(spec: RobotFile, path: Path, urdf: UrdfModel) -> None:
    """Every link and joint the spec names exists in the model, and postures are in range."""
    file = str(path)
    links = set(urdf.links)
    for field, link in [("torso_link", spec.torso_link),
                        *((f"feet.{i}.link", f.link) for i, f in enumerate(spec.feet))]:
        if link not in links:
            raise ConfigError(f"link {link!r} is not in {urdf.path.name} (links: "
                              f"{', '.join(sorted(links))})", file=file, field=field)
    movable = {j.name: j for j in urdf.movable_joints}
    used: dict[str, str] = {}
    for role, js in spec.joints.items():
        if js.joint not in movable:
            raise ConfigError(f"joint {js.joint!r} is not a movable joint of {urdf.path.name} "
                              f"(joints: {', '.join(sorted(movable))})",
                              file=file, field=f"joints.{role}.joint")
        if js.joint in used:
            raise ConfigError(f"joint {js.joint!r} is mapped by both {used[js.joint]!r} and "
                              f"{role!r}", file=file, field=f"joints.{role}.joint")
        used[js.joint] = role
    unmapped = sorted(set(movable) - set(used))
    if unmapped:
        raise ConfigError(f"movable joints without a role: {', '.join(unmapped)}", file=file,
                          field="joints")
    for role, angle in spec.standing.items():
        if role not in spec.joints:
            raise ConfigError(f"unknown role {role!r}; roles: {', '.join(spec.joints)}",
                              file=file, field=f"standing.{role}")
        j = movable[spec.joints[role].joint]
        q = spec.joints[role].sign * angle
        if not j.lower <= q <= j.upper:
            raise ConfigError(f"{angle!r} rad is outside the joint range "
                              f"[{j.lower}, {j.upper}] (joint convention)",
                              file=file, field=f"standing.{role}")
