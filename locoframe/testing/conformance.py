"""The backend conformance suite. A backend plugin runs it on its real engine from a short file:

    from locoframe.testing.conformance import BackendConformance

    class TestMyEngine(BackendConformance):
        backend_name = "myengine"
        # checks this engine truly cannot meet, with the measured value and the reason:
        expected_failures = {"I2_sway": "measured 3.1 mm: contact set flickers between steps"}

Every check uses the shared tolerances (``locoframe.experiments.check.TOLERANCES`` and the
constants below); an expected failure is reported as XFAIL with its reason, and is strict: if the
engine starts passing, the suite says so.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from typing import ClassVar

import numpy as np
import pytest

from locoframe.backend import GRAVITY, Backend, Snapshot
from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import SineGait
from locoframe.experiments.check import TOLERANCES, run_check
from locoframe.experiments.episode import IDENTITY_QUAT, hold, place_standing, run_episode
from locoframe.perturbations.push import RandomPush
from locoframe.physics import com
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.servo import servo_torque
from locoframe.urdf import UrdfModel

MASS_RTOL = 1e-9  # per-body masses equal the URDF's
POSE_ATOL = 1e-9  # m, body COMs at a known pose equal the URDF's forward kinematics
INERTIA_ATOL = 1e-12  # kg m^2
SERVO_ATOL = 1e-9  # N m
MOMENTUM_RTOL = 1e-6  # free fall: COM velocity −g t per step
#: Push impulse: the body COM velocities that bracket the step are evaluated with the Jacobians
#: of q_k and q_{k+1}, which adds an O(dt |qd|^2) term once the push sets the body turning.
IMPULSE_RTOL = 1e-4
CHECK_NAMES = [t.name for t in TOLERANCES]

_SCRIPT = """
import sys, json
from locoframe.testing.conformance import trajectory_digest
print(json.dumps(trajectory_digest(sys.argv[1], sys.argv[2])))
"""


def make_backend(name: str, robot: Robot) -> Backend:
    """A loaded backend from the registry (entry point included)."""
    backend = get_registry().get("backends", name)()
    backend.load(robot)
    return backend


def hoap2() -> Robot:
    """The bundled HOAP-2."""
    return load_robot(get_registry().robot_path("hoap2"))


def expected_body_state(urdf: UrdfModel, q: dict[str, float], base: np.ndarray):
    """URDF forward kinematics: link name -> (COM (3,), world inertia (3, 3)) at a base offset."""
    out = {}
    for link, (p, r) in urdf.link_poses(q).items():
        inertial = urdf.inertials.get(link)
        if inertial is not None:
            out[link] = (base + p + r @ inertial.com, r @ inertial.inertia @ r.T)
    return out


def demo_gait() -> SineGait:
    """A small gait used to move the robot in determinism checks (need not walk)."""
    return SineGait(frequency_hz=1.0, startup_s=0.5, hip_roll={"amplitude": 0.06},
                    hip_pitch={"amplitude": 0.1, "phase": 0.3},
                    knee={"amplitude": 0.15, "phase": 1.0, "offset": 0.2},
                    ankle_pitch={"amplitude": 0.05, "phase": -0.5, "offset": -0.05})


def trajectory_digest(backend_name: str, robot_spec: str) -> dict:
    """SHA-256 of the joint and root trajectory of a seeded 1.5 s walk with pushes."""
    robot = load_robot(robot_spec)
    backend = make_backend(backend_name, robot)
    h = hashlib.sha256()

    class Recorder:
        def before_step(self, t, b, c):
            pass

        def on_step(self, t, b, c):
            q, qd = b.joint_state()
            pos, quat = b.base_pose()
            for a in (q, qd, pos, quat):
                h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())

    push = RandomPush({"force_n": 3.0, "start_s": 0.2, "pause_s": (0.0, 0.3)})
    res = run_episode(backend, robot, SineController({"gait": demo_gait()}), duration_s=1.5,
                      seed=7, perturbations=[push], observers=[Recorder()])
    return {"digest": h.hexdigest(), "steps": res.steps, "pushes": len(res.perturbation_log)}


class BackendConformance:
    """Subclass with ``backend_name`` (and ``expected_failures``) to run the suite."""

    backend_name: ClassVar[str]
    expected_failures: ClassVar[dict[str, str]] = {}

    def _maybe_xfail(self, request: pytest.FixtureRequest, name: str) -> None:
        if name in self.expected_failures:
            request.applymarker(pytest.mark.xfail(reason=self.expected_failures[name],
                                                  strict=True))

    @pytest.fixture(scope="class")
    @classmethod
    def robot(cls) -> Robot:
        return hoap2()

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
        self._maybe_xfail(request, "servo_law")
        place_standing(backend, robot)
        hold(backend, robot.standing_joints, 0.1)
        offsets = np.where(np.arange(len(robot.roles)) % 2 == 0, 0.5, -0.02)
        target = robot.standing_joints + offsets
        backend.set_targets(target)
        for _ in range(5):
            backend.prepare_snapshot()
            backend.step()
            snap = backend.snapshot()
            want = servo_torque(target, snap.q, snap.qd, robot.kp, robot.kd, robot.torque_limit)
            np.testing.assert_allclose(snap.tau, want, atol=SERVO_ATOL)
        assert np.any(np.abs(snap.tau) == robot.torque_limit), "some torques must be clipped"
        assert np.any(np.abs(snap.tau) < robot.torque_limit), "and some not"

    # -- determinism ---------------------------------------------------------------------
    def test_deterministic_in_process(self, robot: Robot) -> None:
        a = trajectory_digest(self.backend_name, str(robot.spec_path))
        b = trajectory_digest(self.backend_name, str(robot.spec_path))
        assert a == b and a["pushes"] > 0

    def test_deterministic_fresh_process(self, robot: Robot) -> None:
        here = trajectory_digest(self.backend_name, str(robot.spec_path))
        out = subprocess.run([sys.executable, "-c", _SCRIPT, self.backend_name,
                              str(robot.spec_path)], capture_output=True, text=True, check=True)
        assert json.loads(out.stdout.strip().splitlines()[-1]) == here

    # -- physics identities (ERRATA §2) --------------------------------------------------
    @pytest.mark.parametrize("check", CHECK_NAMES)
    def test_identity(self, request, check_report: dict, check: str) -> None:
        self._maybe_xfail(request, check)
        c = check_report["checks"][check]
        relation = ">" if c["must_exceed"] else "<="
        assert c["passed"], (f"{check}: {c['statistic']} {c['field']} = {c['value']:.3g}, "
                             f"needs {relation} {c['bound']:.3g} over {c['samples']} samples")
