"""Inertias that no rigid body can have, and the opt-in repair ``robot init`` offers.

A rigid body's principal moments A <= B <= C satisfy the triangle inequality A + B >= C (each
moment is a sum over the mass of squared distances to two of the three axes), and a body that
moves needs them > 0. MuJoCo refuses a model that breaks either ("inertia must satisfy
A + B >= C", "mass and inertia of moving bodies must be larger than mjMINVAL"); upstream
models sometimes do (rounded CAD exports: Romeo's arms). :func:`bad_inertias` lists them; with
``--repair-inertia``, :func:`repair` raises every moment to at least
:data:`~locoframe.model.tree.MASSLESS_INERTIA` and the smallest to C − B (plus :data:`MARGIN`
of C, so that round-off in the engines' own diagonalisation keeps it valid), keeping the
principal axes, mass and centre of mass.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from locoframe.errors import ModelLoadError
from locoframe.model.tree import MASSLESS_INERTIA, RobotModel
from locoframe.urdf import Inertial

MARGIN = 1e-6  # relative to the largest moment
TOLERANCE = 1e-12  # round-off allowed in A + B >= C, relative to C


def _principal(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    moments, axes = np.linalg.eigh((inertia + inertia.T) / 2)
    return moments, axes


def _moving(model: RobotModel) -> set[str]:
    """The links MuJoCo gives degrees of freedom: the root and each movable joint's child."""
    return {model.root} | {j.child for j in model.joints
                           if j.type in ("revolute", "continuous", "prismatic")}


def bad_inertias(model: RobotModel) -> dict[str, np.ndarray]:
    """Link -> its principal moments (3,), ascending, for every link whose inertia breaks the
    triangle inequality (beyond round-off: :data:`TOLERANCE` of C), or that moves and has a
    moment <= 0 (MuJoCo's two checks; a fixed link may have none)."""
    moving = _moving(model)
    out = {}
    for link, inertial in model.inertials.items():
        moments, _ = _principal(inertial.inertia)
        if (moments[0] + moments[1] < moments[2] * (1 - TOLERANCE)
                or (link in moving and moments[0] <= 0)):
            out[link] = moments
    return out


def repair(model: RobotModel) -> tuple[RobotModel, dict[str, np.ndarray], list[str]]:
    """(the model with every bad inertia repaired, link -> repaired inertia (3, 3) in the
    link frame, what changed, one line a link)."""
    inertials = dict(model.inertials)
    fixed: dict[str, np.ndarray] = {}
    lines = []
    for link, old in bad_inertias(model).items():
        moments, axes = _principal(inertials[link].inertia)
        new = np.maximum(moments, MASSLESS_INERTIA)
        new[0] = max(new[0], new[2] - new[1] + MARGIN * new[2])
        inertia = axes @ np.diag(new) @ axes.T
        fixed[link] = inertia
        inertials[link] = Inertial(inertials[link].mass, inertials[link].com, inertia)
        lines.append(f"link {link!r}: inertia repaired (--repair-inertia): principal moments "
                     f"{_fmt(old)} kg m² -> {_fmt(new)} (each at least {MASSLESS_INERTIA:g}, "
                     "the smallest raised so that A + B >= C)")
    return replace(model, inertials=inertials), fixed, lines


def refuse(model: RobotModel, bad: dict[str, np.ndarray]) -> ModelLoadError:
    """The load error for a model with bad inertias (the first few named)."""
    where = "body" if model.format == "mjcf" else "link"
    parts = [f"{where} {link!r} <inertial>: principal moments {_fmt(m)} kg m²"
             for link, m in list(bad.items())[:3]]
    more = f" and {len(bad) - 3} more" if len(bad) > 3 else ""
    return ModelLoadError(
        f"{model.path}: {'; '.join(parts)}{more}: not a rigid body's inertia (the moments "
        "A <= B <= C need A + B >= C, and > 0 on a link that moves; MuJoCo refuses the "
        "model). --repair-inertia raises each smallest moment to C - B and says what it "
        "changed")


def _fmt(m: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in m) + "]"
