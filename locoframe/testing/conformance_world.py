"""Conformance checks on the world (docs/physics.md §5): an engine's incline and friction.

:class:`WorldConformance` is mixed into :class:`~locoframe.testing.conformance.BackendConformance`
(every engine runs it, on the HOAP-2). The incline is the ``slope`` perturbation's: gravity
tilted in the ground frame.

* Stick–slip, on the robot's own feet (the backend holds one robot, so the "box" is the robot
  standing still on its soles, servos holding the standing posture): with the floor's μ = 0.05,
  an incline of tan θ = 0.6 μ holds it (it moves at most :data:`STICK_M` in 1 s), one of
  tan θ = 1.6 μ makes it slide down with the closed-form acceleration g (sin θ − μ cos θ)
  (within :data:`SLIDE_RTOL`). The angles stay below the HOAP-2's tipping angle (about 8°).
* Standing on a 5° incline, the static identities with the shared tolerances of
  ``locoframe.experiments.check.TOLERANCES``: force balance (I1), CoP = ZMP (I2) and
  CoP = ground CoM projected along gravity (I4) in the floor's contact plane; and the flat-ground
  form of I4 (G_xy) fails there, so the check can tell.

Keys of ``expected_failures``: ``incline_sticks``, ``incline_slides``, ``incline_static``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.backend import Backend
from locoframe.controllers.scripted import HoldPosture
from locoframe.experiments.check import (
    STATIC_SETTLE_S,
    TOLERANCES,
    WINDOW_S,
    ResidualObserver,
    ScenarioRun,
    evaluate,
)
from locoframe.experiments.check_scale import time_scale
from locoframe.perturbations.slope import Slope
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.run import hold, place_standing, run
from locoframe.session import load_backend
from locoframe.world import GRAVITY, World

STICK_MU = 0.05  # floor friction of the stick-slip checks
STICK_M = 5e-3  # m, most the robot may move in 1 s below the threshold (soft contacts creep)
SLIDE_RTOL = 0.1  # its acceleration down the incline above it, against g (sin θ − μ cos θ)
STATIC_DEG = 5.0  # incline of the static identities
SETTLE_S, MEASURE_S = 0.2, 1.0  # s, stick-slip: after the first contact, then measured


def slide(backend: Backend, robot: Robot, mu: float, tan_theta: float
          ) -> tuple[float, float, float]:
    """Standing, servos holding, on the incline tan θ with the floor's μ: displacement (m) and
    mean acceleration (m/s², both along the incline's downhill direction, −x) over
    :data:`MEASURE_S` after :data:`SETTLE_S`, and the closed-form acceleration."""
    deg = math.degrees(math.atan(tan_theta))
    backend.set_world(World(friction=mu).incline(deg))
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, SETTLE_S)
    p0, v0 = backend.base_pose()[0][0], backend.base_velocity()[0][0]
    hold(backend, robot.standing_joints, MEASURE_S)
    p1, v1 = backend.base_pose()[0][0], backend.base_velocity()[0][0]
    th = math.atan(tan_theta)
    return p0 - p1, (v0 - v1) / MEASURE_S, GRAVITY * (math.sin(th) - mu * math.cos(th))


def incline_static(backend: Backend, robot: Robot, angle_deg: float) -> dict[str, dict]:
    """The check's static scenario on an incline: the static checks of ``TOLERANCES``."""
    k = time_scale(robot)
    window = WINDOW_S * k
    observer = ResidualObserver(robot, window_s=window, wait_for_decay=True)
    res = run(backend, robot, HoldPosture(), duration_s=k * STATIC_SETTLE_S + window,
              seed=0, settle_s=0.0, perturbations=[Slope({"angle_deg": angle_deg})],
              observers=[observer])
    scenario = ScenarioRun(observer.samples, 0.0, res.fell, None, observer.settled_s)
    return {t.name: evaluate(t, scenario) for t in TOLERANCES if t.scenario == "static"}


class WorldConformance:
    """The world checks; needs ``backend_name`` and ``_maybe_xfail`` (BackendConformance)."""

    @pytest.fixture(scope="class")
    @classmethod
    def world_backend(cls) -> tuple[Backend, Robot]:
        robot = load_robot(get_registry().robot_path("hoap2"))
        b = load_backend(cls.backend_name, robot)  # type: ignore[attr-defined]
        yield b, robot
        b.close()

    def _xfail(self, request: pytest.FixtureRequest, name: str) -> None:
        reason = self.expected_failures.get(name)  # type: ignore[attr-defined]
        if reason is not None:
            request.applymarker(pytest.mark.xfail(reason=reason, strict=True))

    def test_incline_below_friction_threshold_holds(self, request, world_backend) -> None:
        self._xfail(request, "incline_sticks")
        moved, _, _ = slide(*world_backend, STICK_MU, 0.6 * STICK_MU)
        assert abs(moved) <= STICK_M, f"moved {moved:.4g} m down the incline (max {STICK_M})"

    def test_incline_above_friction_threshold_slides(self, request, world_backend) -> None:
        self._xfail(request, "incline_slides")
        moved, acc, want = slide(*world_backend, STICK_MU, 1.6 * STICK_MU)
        assert moved > 10 * STICK_M, f"moved only {moved:.4g} m"
        assert acc == pytest.approx(want, rel=SLIDE_RTOL), (acc, want)

    def test_incline_static_identities(self, request, world_backend) -> None:
        self._xfail(request, "incline_static")
        backend, robot = world_backend
        checks = incline_static(backend, robot, STATIC_DEG)
        failed = {n: c["value"] for n, c in checks.items() if not c["passed"]}
        assert not failed, failed
        # the flat-ground ground CoM (G_xy) is off by about h tan θ there
        snap = _static_snapshot(backend, robot)
        from locoframe.physics import com, cop

        flat = float(np.linalg.norm(cop(snap) - com(snap)[:2]))
        bound = next(t.bound for t in TOLERANCES if t.name == "I4_static_cop_gcom")
        assert flat > 10 * bound, flat


def _static_snapshot(backend: Backend, robot: Robot):
    """A snapshot of the robot standing on the incline after the static check (still)."""
    backend.prepare_snapshot()
    backend.step()
    return backend.snapshot()
