"""The backend conformance suite. A backend plugin runs it on its real engine from a short file:

    from locoframe.testing.conformance import BackendConformance

    class TestMyEngine(BackendConformance):
        backend_name = "myengine"
        # checks this engine truly cannot meet, with the measured value and the reason:
        expected_failures = {"I2_sway": "measured 3.1 mm: contact set flickers between steps"}

Keys of ``expected_failures``: ``masses``, ``coms_inertias``, ``base_velocity``, ``free_fall``,
``push_impulse``, ``servo_law``, ``velocity_servo`` (:mod:`locoframe.testing.servo_conformance`),
``link_pose``, ``contact_bodies``, ``I3_identity``,
``I3_still_foot``, the identity checks' names (``CHECK_NAMES``), the world checks'
(``incline_sticks``, ``incline_slides``, ``incline_static``:
:mod:`locoframe.testing.conformance_world`) and the capability checks' (``capability_<name>``:
:mod:`locoframe.testing.capability_conformance`).

Every check uses the shared tolerances (``locoframe.experiments.check.TOLERANCES`` and the
constants of :mod:`locoframe.testing.probes`); an expected failure is reported as XFAIL with its
reason, and is strict: if the engine starts passing, the suite says so.
"""

from __future__ import annotations

import json
import subprocess
import sys
from typing import ClassVar

import numpy as np
import pytest

from locoframe.backend import GRAVITY, Backend, CapabilityError, Snapshot
from locoframe.controllers.sine import SineController
from locoframe.experiments.check import run_check
from locoframe.experiments.check_scale import time_scale
from locoframe.perturbations.push import RandomPush
from locoframe.physics import com
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.run import IDENTITY_QUAT, hold, place_standing, run
from locoframe.testing.capability_conformance import CapabilityChecks
from locoframe.testing.conformance_world import WorldConformance
from locoframe.testing.probes import (  # noqa: F401  (make_backend, hoap2: for plugins' tests)
    CHECK_NAMES,
    DIGEST_SCRIPT,
    I3_ATOL,
    I3_STILL_ATOL,
    IMPULSE_RTOL,
    INERTIA_ATOL,
    MASS_RTOL,
    MOMENTUM_RTOL,
    POSE_ATOL,
    ROT_ATOL,
    SERVO_ATOL,
    SERVO_STEPS,
    WALK_S,
    WalkProbe,
    bundled_robots,
    expected_body_state,
    hoap2,
    i3_prediction,
    make_backend,
    make_backend_with,
    servo_check_posture,
    trajectory_digest,
    walk_gait,
    walk_push_n,
)
from locoframe.testing.servo_conformance import VelocityServoChecks


class BackendConformance(WorldConformance, VelocityServoChecks, CapabilityChecks):
    """Subclass with ``backend_name`` (and ``expected_failures``) to run the suite."""

    backend_name: ClassVar[str]
    #: check -> reason (every robot), or "robot/check" -> reason (that robot only); each a
    #: strict xfail that states the measured value.
    expected_failures: ClassVar[dict[str, str]] = {}
    #: The gait of the walk checks, if the robot has it (see :func:`walk_gait`).
    walk_gait_name: ClassVar[str | None] = "starter"

    def _maybe_xfail(self, request: pytest.FixtureRequest, name: str) -> None:
        robot = request.getfixturevalue("robot").name
        reason = self.expected_failures.get(f"{robot}/{name}", self.expected_failures.get(name))
        if reason is not None:
            request.applymarker(pytest.mark.xfail(reason=reason, strict=True))

    @pytest.fixture(scope="class", params=[
        pytest.param(n, marks=() if n == "hoap2" else pytest.mark.slow) for n in bundled_robots()])
    @classmethod
    def robot(cls, request: pytest.FixtureRequest) -> Robot:
        return load_robot(get_registry().robot_path(request.param))

    @pytest.fixture(scope="class")
    @classmethod
    def backend(cls, robot: Robot) -> Backend:
        b = make_backend(cls.backend_name, robot)
        yield b
        b.close()

    @pytest.fixture(scope="class")
    @classmethod
    def check_report(cls, backend: Backend, robot: Robot) -> dict:
        return run_check(backend, robot)

    @pytest.fixture(scope="class")
    @classmethod
    def walk_probe(cls, backend: Backend, robot: Robot) -> WalkProbe:
        """A short walk (the robot's gait, sine controller, random pushes) under the probe."""
        # a robot with a slower pendulum walks k = time_scale times longer: its kinematics are
        # checked on every round(k)-th step, about as many steps as the HOAP-2's
        probe = WalkProbe(robot, backend, stride=max(1, round(time_scale(robot))))
        push = RandomPush({"force_n": walk_push_n(robot), "start_s": 0.5, "pause_s": (0.0, 0.3)})
        probe.duration_s = walk_s = WALK_S * time_scale(robot)
        probe.result = run(backend, robot,
                           SineController({"gait": walk_gait(robot, cls.walk_gait_name)}),
                           duration_s=walk_s, seed=3, perturbations=[push],
                           observers=[probe])
        return probe

    # -- loading -------------------------------------------------------------------------
    def test_masses_equal_urdf(self, request, backend: Backend, robot: Robot) -> None:
        self._maybe_xfail(request, "masses")
        place_standing(backend, robot)
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        urdf_mass = {k: v.mass for k, v in robot.urdf.inertials.items()}
        assert set(snap.body_names) == set(urdf_mass)
        got = dict(zip(snap.body_names, snap.bodies.mass, strict=True))
        for name, m in urdf_mass.items():
            assert got[name] == pytest.approx(m, rel=MASS_RTOL), name
        assert snap.bodies.mass.sum() == pytest.approx(robot.mass, rel=MASS_RTOL)

    def test_coms_and_inertias_equal_urdf(self, request, backend: Backend, robot: Robot) -> None:
        self._maybe_xfail(request, "coms_inertias")
        q = np.linspace(-0.2, 0.2, len(robot.roles))  # a non-trivial posture
        q = np.clip(q, robot.joint_lower, robot.joint_upper)
        base = np.array([0.1, -0.2, 1.0])
        backend.reset(q, base, IDENTITY_QUAT)
        backend.set_targets(q)
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        want = expected_body_state(robot.urdf, dict(zip(robot.joint_names, q, strict=True)),
                                   base)
        frames = robot.urdf.link_poses(dict(zip(robot.joint_names, q, strict=True)))
        assert snap.link_pos is not None and snap.link_rot is not None, "link frames missing"
        for i, name in enumerate(snap.body_names):
            c, inertia = want[name]
            np.testing.assert_allclose(snap.bodies.com[i], c, atol=POSE_ATOL, err_msg=name)
            np.testing.assert_allclose(snap.bodies.inertia[i], inertia, atol=INERTIA_ATOL,
                                       err_msg=name)
            np.testing.assert_allclose(snap.link_pos[i], base + frames[name][0], atol=POSE_ATOL,
                                       err_msg=name)
            np.testing.assert_allclose(snap.link_rot[i], frames[name][1], atol=1e-9,
                                       err_msg=name)

    def test_snapshot_shapes_and_dtypes(self, backend: Backend, robot: Robot) -> None:
        place_standing(backend, robot)
        hold(backend, robot.standing_joints, 0.2 - backend.dt)
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        n, nj, k = len(snap.body_names), len(robot.roles), len(snap.contacts.body)
        shapes = {"q": (nj,), "qd": (nj,), "tau": (nj,), "base_pos": (3,), "base_quat": (4,),
                  "base_lin_vel": (3,), "base_ang_vel": (3,)}
        for field, shape in shapes.items():
            arr = getattr(snap, field)
            assert arr.shape == shape and arr.dtype == np.float64, field
        b = snap.bodies
        for field, shape in {"mass": (n,), "com": (n, 3), "lin_vel": (n, 3), "ang_vel": (n, 3),
                             "inertia": (n, 3, 3), "lin_acc": (n, 3), "ang_acc": (n, 3)}.items():
            assert getattr(b, field).shape == shape and getattr(b, field).dtype == np.float64
        assert k >= 4, "standing on two soles gives at least four contacts"
        assert snap.contacts.position.shape == (k, 3) and snap.contacts.force.shape == (k, 3)
        np.testing.assert_allclose(np.linalg.norm(snap.contacts.normal, axis=1), 1.0, atol=1e-9)
        assert set(snap.contacts.body) <= {backend.body_index(f.link) for f in robot.spec.feet}
        assert snap.time == pytest.approx(0.2 - backend.dt, abs=1e-12)

    def test_base_velocity_is_the_next_steps_start(self, request, backend: Backend,
                                                   robot: Robot) -> None:
        """The cheap ``base_velocity()`` after a step = the next snapshot's start velocities."""
        self._maybe_xfail(request, "base_velocity")
        place_standing(backend, robot)
        backend.set_targets(robot.standing_joints + 0.05)
        hold(backend, robot.standing_joints + 0.05, 0.05)
        lin, ang = backend.base_velocity()
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        assert np.linalg.norm(lin) > 1e-4, "the motion must be visible"
        np.testing.assert_allclose(snap.base_lin_vel, lin, atol=1e-9)
        np.testing.assert_allclose(snap.base_ang_vel, ang, atol=1e-9)

    # -- dynamics ------------------------------------------------------------------------
    def test_free_fall(self, request, backend: Backend, robot: Robot) -> None:
        """COM: v_z = −g t per step, z within the first-order integrator bound g·dt·t/2."""
        self._maybe_xfail(request, "free_fall")
        backend.reset(robot.standing_joints, np.array([0.0, 0.0, 2.0]), IDENTITY_QUAT)
        backend.set_targets(robot.standing_joints)
        dt, z0, vz = backend.dt, None, []
        for k in range(300):
            backend.prepare_snapshot()
            backend.step()
            snap = backend.snapshot()
            g = com(snap)
            m = snap.bodies.mass
            v = (m[:, None] * snap.bodies.lin_vel).sum(0) / m.sum()
            z0 = g[2] if z0 is None else z0
            t = k * dt
            assert abs(v[2] + GRAVITY * t) <= MOMENTUM_RTOL * GRAVITY * max(t, dt), k
            assert abs(g[2] - (z0 - GRAVITY * t**2 / 2)) <= GRAVITY * dt * t / 2 + 1e-12, k
            vz.append(v[2])
        assert len(snap.contacts.body) == 0

    def test_push_impulse(self, request, backend: Backend, robot: Robot) -> None:
        """A one-step force F changes the momentum by (F − M g ẑ) dt."""
        self._maybe_xfail(request, "push_impulse")
        backend.reset(robot.standing_joints, np.array([0.0, 0.0, 2.0]), IDENTITY_QUAT)
        backend.set_targets(robot.standing_joints)
        torso = backend.body_index(robot.spec.torso_link)
        hold(backend, robot.standing_joints, 0.05)
        force = np.array([30.0, -20.0, 10.0])
        backend.apply_force(torso, force)
        backend.prepare_snapshot()
        backend.step()
        snap: Snapshot = backend.snapshot()
        m = snap.bodies.mass
        dp = (m[:, None] * snap.bodies.lin_acc).sum(0) * backend.dt
        want = (force - m.sum() * GRAVITY * np.array([0, 0, 1.0])) * backend.dt
        scale = np.linalg.norm(want)
        assert np.linalg.norm(dp - want) <= IMPULSE_RTOL * scale, (dp, want)
        assert len(snap.external.body) == 1 and snap.external.body[0] == torso
        np.testing.assert_allclose(snap.external.force[0], force)
        backend.prepare_snapshot()
        backend.step()  # the force lasts one step only
        snap = backend.snapshot()
        assert len(snap.external.body) == 0
        dp = (m[:, None] * snap.bodies.lin_acc).sum(0) * backend.dt
        want = np.array([0, 0, -m.sum() * GRAVITY * backend.dt])
        assert np.linalg.norm(dp - want) <= IMPULSE_RTOL * scale, (dp, want)

    def test_servo_law_with_clipping(self, request, backend: Backend, robot: Robot) -> None:
        """The joint torques the *engine* reports applying (``engine_joint_torques``, read from
        its own state) equal the servo law clip(kp (q* - q) - kd qd, ±tau_max) at the
        snapshot's q, qd, step after step, with saturated and unsaturated joints; and the
        snapshot's ``tau`` reports the same torques."""
        self._maybe_xfail(request, "servo_law")
        start, target = servo_check_posture(robot)
        place_standing(backend, robot)
        hold(backend, start, 0.2)
        backend.set_targets(target)
        saturated = np.zeros(len(robot.roles), dtype=bool)
        unsaturated = np.zeros(len(robot.roles), dtype=bool)
        lo, hi = robot.joint_lower, robot.joint_upper
        for k in range(SERVO_STEPS):
            backend.prepare_snapshot()
            backend.step()
            snap = backend.snapshot()
            try:
                applied = backend.engine_joint_torques()
            except CapabilityError as exc:
                pytest.fail(f"{exc}: the servo check needs the engine's own torque read "
                            "(or declare 'servo_law' in expected_failures)")
            assert np.all((snap.q > lo) & (snap.q < hi)), f"step {k}: a joint reached its limit"
            raw = robot.kp * (target - snap.q) - robot.kd * snap.qd  # the law, written out
            law = np.clip(raw, -robot.torque_limit, robot.torque_limit)
            np.testing.assert_allclose(applied, law, rtol=0, atol=SERVO_ATOL,
                                       err_msg=f"step {k}: engine torque against the law")
            np.testing.assert_allclose(snap.tau, applied, rtol=0, atol=SERVO_ATOL,
                                       err_msg=f"step {k}: snapshot tau against the engine's")
            saturated |= np.abs(raw) > robot.torque_limit
            unsaturated |= np.abs(raw) < robot.torque_limit
        assert saturated.any(), "some torques must be clipped"
        assert unsaturated.any(), "and some not"

    # -- during a walk ------------------------------------------------------------------
    def test_link_pose_is_the_urdf_kinematics_of_the_step_start(self, request,
                                                                 walk_probe: WalkProbe) -> None:
        """``link_pose(body)`` and ``link_frames(bodies)`` after each step = the URDF forward
        kinematics of the joint angles and root pose at that step's start (prepared steps: the
        snapshot's, which equal the reads before the step); the snapshot's link frames too."""
        self._maybe_xfail(request, "link_pose")
        probe = walk_probe
        # the probe must have watched a walk; a robot whose gait falls late in the probe's
        # pushed walk (ToddlerBot) still gives two thirds of it to compare
        assert probe.k >= 2 / 3 * probe.duration_s / probe.dt, \
            f"the walk ended after {probe.k} steps"
        assert probe.pre_state_err <= POSE_ATOL, probe.pre_state_err
        pos, rot = probe.link_pose_err
        assert pos <= POSE_ATOL and rot <= ROT_ATOL, f"link_pose: {pos:.3g} m, {rot:.3g}"
        pos, rot = probe.snapshot_frame_err
        assert pos <= POSE_ATOL and rot <= ROT_ATOL, f"snapshot frames: {pos:.3g} m, {rot:.3g}"

    def test_contact_bodies_are_the_contacts_bodies(self, request, walk_probe: WalkProbe) -> None:
        """``contact_bodies()`` = the bodies of ``contacts()`` at every step of the walk, which
        goes through flight-free single and double support (at least three contact sets)."""
        self._maybe_xfail(request, "contact_bodies")
        probe = walk_probe
        assert len(probe.contact_sets) >= 3, probe.contact_sets
        assert not probe.contact_mismatch, probe.contact_mismatch[:5]

    def test_i3_fri_minus_zmp_is_the_stance_foots_own_terms(self, request,
                                                             walk_probe: WalkProbe) -> None:
        """I3 on every loaded sample of the walk, each foot as the stance foot: FRI (eq. 5.4,
        push terms included) − ZMP equals the closed form in the foot's mass, acceleration
        and Ḣ (:func:`i3_prediction`)."""
        self._maybe_xfail(request, "I3_identity")
        residual = np.array(walk_probe.i3)
        assert residual.size >= 100, residual.size
        assert residual.max() <= I3_ATOL, f"max {residual.max():.3g} m"

    def test_i3_fri_is_the_cop_on_a_still_stance_foot(self, request,
                                                      walk_probe: WalkProbe) -> None:
        """Single support on a nearly still foot: its inertial terms vanish, FRI = CoP (the
        contact forces' CoP) within the dynamic I2 tolerance."""
        self._maybe_xfail(request, "I3_still_foot")
        gap = np.array(walk_probe.i3_still)
        assert gap.size >= 20, f"only {gap.size} still single-support samples"
        assert gap.max() <= I3_STILL_ATOL, f"max |FRI − CoP| {gap.max():.3g} m"

    # -- determinism ---------------------------------------------------------------------
    def test_deterministic_in_process(self, robot: Robot) -> None:
        a = trajectory_digest(self.backend_name, str(robot.spec_path))
        b = trajectory_digest(self.backend_name, str(robot.spec_path))
        assert a == b and a["pushes"] > 0

    def test_deterministic_fresh_process(self, robot: Robot) -> None:
        here = trajectory_digest(self.backend_name, str(robot.spec_path))
        out = subprocess.run([sys.executable, "-c", DIGEST_SCRIPT, self.backend_name,
                              str(robot.spec_path)], capture_output=True, text=True, check=True)
        assert json.loads(out.stdout.strip().splitlines()[-1]) == here

    # -- physics identities (docs/physics.md §2) -----------------------------------------
    @pytest.mark.parametrize("check", CHECK_NAMES)
    def test_identity(self, request, check_report: dict, check: str) -> None:
        self._maybe_xfail(request, check)
        c = check_report["checks"][check]
        relation = ">" if c["must_exceed"] else "<="
        assert c["passed"], (f"{check}: {c['statistic']} {c['field']} = {c['value']:.3g}, "
                             f"needs {relation} {c['bound']:.3g} over {c['samples']} samples")
