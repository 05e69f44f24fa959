"""The thesis' open-loop sine gait (§2.2, eq. 2.2, Table 2.1), expressed on joint roles.

One sine per joint, alpha_i = A_i sin(omega t + phi_i) + c_i, with the thesis' symmetry:

* the right leg is the mirror image of the left leg half a cycle later. Mirroring keeps pitch
  angles and negates roll angles, so in the role convention (right-hand rotation about the body
  axes) the pitch joints of the two legs are in anti-phase and the roll joints move together;
  this is the thesis' "legs in anti-phase" for a robot whose two hip-roll axes are both +x;
* each lateral ankle follows the lateral hip with the opposite sign, which keeps the sole
  parallel to the ground; since both hip rolls are equal this is also the thesis' "lateral
  ankle = contralateral lateral hip";
* the lateral hip phase is fixed so that the left leg takes stance first and its offset is 0;
  the thesis prints pi/2 (text) or -pi (Table 2.1) for its own joint convention; in the role
  convention, left stance first means the hip roll starts at its minimum: phase -pi/2;
* the frontal hip offset is 0 (the thesis' HOAP-2; other robots may set it, within
  ±:data:`HIP_PITCH_OFFSET_MAX`: a robot whose standing posture bends the hips needs it);
  knee and frontal ankle have amplitude, phase and offset;
* the torso is pitched forward by a fixed angle (20 degrees);
* a start-up period ramps every joint linearly from the standing posture to the sines' values
  at t = 0 (bounded by one period).

Angles are radians; Table 2.1's degree bounds are converted below.
"""

from __future__ import annotations

import math
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from locoframe.config import load_model

DEG = math.pi / 180.0
HIP_ROLL_PHASE = -math.pi / 2  # left leg first, role convention
#: Table 2.1 bounds: parameter -> (low, high), rad (or Hz, s).
BOUNDS: dict[str, tuple[float, float]] = {
    "hip_roll.amplitude": (0.0, 20 * DEG),
    "hip_pitch.amplitude": (0.0, 60 * DEG),
    "hip_pitch.phase": (-math.pi / 2, math.pi / 2),
    "knee.amplitude": (0.0, 60 * DEG),
    "knee.phase": (-math.pi, math.pi),
    "knee.offset": (0.0, 30 * DEG),
    "ankle_pitch.amplitude": (0.0, 30 * DEG),
    "ankle_pitch.phase": (-math.pi, math.pi),
    "ankle_pitch.offset": (-30 * DEG, 30 * DEG),
}
#: Largest |hip_pitch.offset| a gait may set (not searched: a robot's spec gives it), rad.
HIP_PITCH_OFFSET_MAX = 30 * DEG
#: Largest |torso_pitch_rad| a gait may set, rad: the torso upright to horizontal; more is a
#: typo (degrees for radians), not a posture.
TORSO_PITCH_MAX = math.pi / 2
#: Order of the search vector (PSO): BOUNDS' keys, then the start-up fraction of a period.
SEARCH_KEYS = (*BOUNDS, "startup_fraction")


class Sine(BaseModel):
    """One joint's sine: amplitude (rad), phase (rad), offset (rad); all three required (a
    missing one is an error naming it, never a silent 0)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    amplitude: float = Field(ge=0)
    phase: float
    offset: float


class HipPitchSine(Sine):
    """The frontal hip: amplitude and phase; the offset is 0 unless given (a gait
    parameter, |offset| <= HIP_PITCH_OFFSET_MAX)."""

    offset: float = 0.0


class HipRollSine(HipPitchSine):
    """The lateral hip: amplitude only; phase and offset are fixed (0, may be left out)."""

    phase: float = 0.0


class SineGait(BaseModel):
    """A gait file (``robots/<robot>/gaits/<name>.toml``)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    name: str = "unnamed"
    description: str = ""
    frequency_hz: float = Field(gt=0, le=5)
    startup_s: float = Field(ge=0, description="linear ramp from standing, at most one period")
    torso_pitch_rad: float = Field(20 * DEG, description="fixed forward torso pitch, within "
                                   "±TORSO_PITCH_MAX")
    hip_roll: HipRollSine = Field(description="lateral hip: amplitude only (phase, offset fixed)")
    hip_pitch: HipPitchSine = Field(description="frontal hip: amplitude and phase (offset fixed 0)")
    knee: Sine
    ankle_pitch: Sine

    @field_validator("torso_pitch_rad")
    @classmethod
    def _torso_pitch_in_range(cls, v: float) -> float:
        if abs(v) > TORSO_PITCH_MAX:
            raise ValueError(f"outside [-{TORSO_PITCH_MAX:.6g}, {TORSO_PITCH_MAX:.6g}] rad (a lean "
                             "of at most 90 degrees forward or back)")
        return v

    @model_validator(mode="after")
    def _in_bounds(self, info: ValidationInfo) -> SineGait:
        # the robot's bounds when validated for one (context "bounds", gait_bounds.py), else
        # Table 2.1's
        given = (info.context or {}).get("bounds")
        for key, (lo, hi) in (given or BOUNDS).items():
            joint, attr = key.split(".")
            value = getattr(getattr(self, joint), attr)
            if not lo - 1e-12 <= value <= hi + 1e-12:
                where = "the robot's gait bounds" if given else "Table 2.1's range"
                raise ValueError(f"{key} = {value!r} is outside {where} "
                                 f"[{lo:.6g}, {hi:.6g}]")
        if abs(self.hip_pitch.offset) > HIP_PITCH_OFFSET_MAX + 1e-12:
            raise ValueError(f"hip_pitch.offset = {self.hip_pitch.offset!r} is outside "
                             f"[-{HIP_PITCH_OFFSET_MAX:.6g}, {HIP_PITCH_OFFSET_MAX:.6g}]")
        for key in ("hip_roll.phase", "hip_roll.offset"):
            joint, attr = key.split(".")
            if getattr(getattr(self, joint), attr) != 0.0:
                raise ValueError(f"{key} is fixed by the thesis (0 in the file; the hip roll "
                                 "phase is applied by the controller)")
        if self.startup_s > 1.0 / self.frequency_hz + 1e-12:
            raise ValueError(f"startup_s = {self.startup_s} exceeds one period "
                             f"({1.0 / self.frequency_hz} s)")
        return self

    @property
    def omega(self) -> float:
        """Angular frequency, rad/s."""
        return 2 * math.pi * self.frequency_hz

    def role_sines(self) -> dict[str, tuple[float, float, float]]:
        """Role -> (amplitude, phase, offset) of the periodic part, role convention."""
        out: dict[str, tuple[float, float, float]] = {}
        a_roll = self.hip_roll.amplitude
        for side, shift in (("l", 0.0), ("r", math.pi)):
            out[f"{side}_hip_roll"] = (a_roll, HIP_ROLL_PHASE, 0.0)
            out[f"{side}_ankle_roll"] = (a_roll, HIP_ROLL_PHASE + math.pi, 0.0)  # = -hip roll
            for joint in ("hip_pitch", "knee", "ankle_pitch"):
                s: Sine = getattr(self, joint)
                phase = math.remainder(s.phase + shift, 2 * math.pi)
                out[f"{side}_{joint}"] = (s.amplitude, phase, s.offset)
        return out

    def to_vector(self) -> list[float]:
        """The search vector (order ``SEARCH_KEYS``)."""
        vec = [getattr(getattr(self, k.split(".")[0]), k.split(".")[1]) for k in BOUNDS]
        return [*vec, self.startup_s * self.frequency_hz]

    @classmethod
    def from_vector(cls, x: list[float], *, frequency_hz: float, name: str = "candidate",
                    torso_pitch_rad: float = 20 * DEG,
                    hip_pitch_offset_rad: float = 0.0,
                    bounds: dict[str, tuple[float, float]] | None = None) -> SineGait:
        """Inverse of :meth:`to_vector` (values kept at full precision); the fixed values
        (torso pitch, hip-pitch offset) and ``bounds`` are the robot's (``[gait]`` in its spec,
        :func:`locoframe.controllers.gait_bounds.gait_bounds`; default Table 2.1)."""
        joints: dict[str, dict[str, float]] = {}
        for key, value in zip(BOUNDS, x, strict=False):
            joint, attr = key.split(".")
            joints.setdefault(joint, {})[attr] = float(value)
        if hip_pitch_offset_rad:
            joints["hip_pitch"]["offset"] = float(hip_pitch_offset_rad)
        data = {"name": name, "frequency_hz": frequency_hz, "torso_pitch_rad": torso_pitch_rad,
                "startup_s": float(x[len(BOUNDS)]) / frequency_hz, **joints}
        return cls.model_validate(data, context={"bounds": bounds})


def load_gait(path: str | Path, bounds: dict[str, tuple[float, float]] | None = None
              ) -> SineGait:
    """Read and validate a gait file, against a robot's ``bounds`` if given (else Table
    2.1's)."""
    return load_model(SineGait, path, context={"bounds": bounds})
