"""The measurements behind the backend conformance suite (:mod:`locoframe.testing.conformance`):
its tolerances, the robots and gaits it runs on, and the walk probe that records a short pushed
walk for the kinematic and contact checks (docs/physics.md §2.4).
"""

from __future__ import annotations

import hashlib

import numpy as np

from locoframe.backend import GRAVITY, Backend, Snapshot
from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import SineGait
from locoframe.experiments.check import TOLERANCES
from locoframe.experiments.check_scale import HOAP2_MASS_KG
from locoframe.perturbations.push import RandomPush
from locoframe.physics import cop, fri, zmp
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.rotations import quat_to_matrix
from locoframe.run import run
from locoframe.session import load_backend, resolve_gait
from locoframe.urdf import UrdfModel

MASS_RTOL = 1e-9  # per-body masses equal the URDF's
POSE_ATOL = 1e-9  # m, body COMs at a known pose equal the URDF's forward kinematics
INERTIA_ATOL = 1e-12  # kg m^2
SERVO_ATOL = 1e-9  # N m, the engine's own applied joint torques against the servo law
#: Servo check: steps checked, and the target offsets (rad, toward the far side of each joint's
#: range, alternating): the larger saturates the stiff joints (HOAP-2: kp > 90 N m/rad at 9 N m),
#: the smaller leaves them below the limit; the check asserts that both happen.
SERVO_STEPS = 8
SERVO_OFFSETS = (0.1, 0.02)
#: It starts from the standing posture with every joint at least this far (rad) inside its
#: limits, and the joints must stay off their limits during it, so that no joint-limit
#: constraint adds to the torque the engine reports.
SERVO_START_MARGIN = 0.05
ROT_ATOL = 1e-9  # link frame rotation matrices, element-wise
#: The walk of the link-frame, contact-set and FRI checks: seconds after the settle, and the
#: random pushes during it (N), so that the push terms of FRI and ZMP are exercised too.
WALK_S = 3.0  # the HOAP-2's; other robots: times check.time_scale (their slower pendulum)
WALK_PUSH_N = 2.0  # the HOAP-2's; other robots: the same fraction of their weight
#: I3 (docs/physics.md §2) is algebraic: eq. 5.4 and the ZMP differ exactly by the stance
#: foot's own inertial terms, so the residual is rounding only (FRI ~ 0.1 m, 1e-16 relative).
I3_ATOL = 1e-9  # m
#: ... and with a stance foot that is nearly still (|v_f| < 1 cm/s, |ω_f| < 0.1 rad/s, single
#: support) those terms are small: FRI = CoP within the I2 tolerance of a dynamic sample.
I3_STILL_ATOL = 1e-3  # m
STILL_FOOT_V = 0.01  # m/s
STILL_FOOT_W = 0.1  # rad/s
#: Samples of the FRI checks need the normal load of a loaded stance (docs/physics.md §2.3).
MIN_LOAD_FRACTION = 0.2
MOMENTUM_RTOL = 1e-6  # free fall: COM velocity −g t per step
#: Push impulse: the body COM velocities that bracket the step are evaluated with the Jacobians
#: of q_k and q_{k+1}, which adds an O(dt |qd|^2) term once the push sets the body turning.
IMPULSE_RTOL = 1e-4
CHECK_NAMES = [t.name for t in TOLERANCES]

DIGEST_SCRIPT = """
import sys, json
from locoframe.testing.probes import trajectory_digest
print(json.dumps(trajectory_digest(sys.argv[1], sys.argv[2])))
"""


def make_backend(name: str, robot: Robot) -> Backend:
    """A loaded backend from the registry (entry point included), at the robot's own engine
    settings, as every experiment runs it (:func:`locoframe.session.load_backend`)."""
    return load_backend(name, robot)


def make_backend_with(name: str, robot: Robot, settings: dict) -> Backend:
    """:func:`make_backend` with ``settings`` over the robot's own (e.g. the servo model)."""
    return load_backend(name, robot, settings)


def hoap2() -> Robot:
    """The bundled HOAP-2."""
    return load_robot(get_registry().robot_path("hoap2"))


def walk_push_n(robot: Robot) -> float:
    """The walk probe's push, N: :data:`WALK_PUSH_N` for the HOAP-2, the same fraction of the
    weight for other robots."""
    return WALK_PUSH_N / HOAP2_MASS_KG * robot.mass if robot.name != "hoap2" else WALK_PUSH_N


def bundled_robots() -> list[str]:
    """Names of the robots that ship with locoframe (``robots/``), the HOAP-2 first: the suite
    runs on each."""
    from locoframe.robot import bundled_specs

    names = [load_robot(p).name for p in bundled_specs()]
    return sorted(names, key=lambda n: (n != "hoap2", n))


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


def servo_check_posture(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """Start posture and servo targets (nj,), (nj,) of the servo check: the standing joints
    :data:`SERVO_START_MARGIN` inside their limits, and from there the two
    :data:`SERVO_OFFSETS`, alternately, toward the far side of each joint's range."""
    lo, hi = robot.joint_lower, robot.joint_upper
    q = np.clip(robot.standing_joints, lo + SERVO_START_MARGIN, hi - SERVO_START_MARGIN)
    offset = np.where(np.arange(len(q)) % 2 == 0, *SERVO_OFFSETS)
    return q, q + np.where(hi - q >= q - lo, offset, -offset)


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
    res = run(backend, robot, SineController({"gait": demo_gait()}), duration_s=1.5,
              seed=7, perturbations=[push], observers=[Recorder()])
    return {"digest": h.hexdigest(), "steps": res.steps, "pushes": len(res.perturbation_log)}


def walk_gait(robot: Robot, name: str | None = None) -> SineGait:
    """The probe walk's gait: the robot's gait ``name`` if it has one, else its default gait
    (else the small :func:`demo_gait`). The walk checks need both single-support phases within
    ``WALK_S``: the HOAP-2's default ``robust-0.75hz`` keeps both feet down on DART, so the suite
    asks for ``starter`` (``BackendConformance.walk_gait_name``)."""
    if name is not None and name in robot.gait_names():
        return resolve_gait(robot, name)[1]
    if robot.spec.default_gait is None:
        return demo_gait()
    return resolve_gait(robot, None)[1]


def urdf_frames(robot: Robot, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray
                ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """World link frames (position (3,), rotation (3, 3)) by the URDF's forward kinematics at
    joint angles ``q`` (nj,) and root pose (3,), (4,) wxyz."""
    r = quat_to_matrix(np.asarray(base_quat, float) / np.linalg.norm(base_quat))
    poses = robot.urdf.link_poses(dict(zip(robot.joint_names, q, strict=True)))
    return {name: (base_pos + r @ pos, r @ rot) for name, (pos, rot) in poses.items()}


def i3_prediction(snap: Snapshot, foot: int, fri_xy: np.ndarray) -> np.ndarray:
    """FRI − ZMP (2,) by identity I3 (docs/physics.md §2), from the stance foot's own terms:
    x: [Ḣ_fy − m_f((x_f − FRI_x) a_fz − z_f a_fx)] / F_z,
    y: −[Ḣ_fx + m_f((y_f − FRI_y) a_fz − z_f a_fy)] / F_z,
    Ḣ_f = I_f ω̇_f + ω_f × I_f ω_f, F_z = Σ m_i (a_iz + g) − F_ez the dynamics' normal force."""
    b = snap.bodies
    m, (x, y, z), a = b.mass[foot], b.com[foot], b.lin_acc[foot]
    inertia, w = b.inertia[foot], b.ang_vel[foot]
    hdot = inertia @ b.ang_acc[foot] + np.cross(w, inertia @ w)
    fz = float((b.mass * (b.lin_acc[:, 2] + GRAVITY)).sum() - snap.external.force[:, 2].sum())
    return np.array([hdot[1] - m * ((x - fri_xy[0]) * a[2] - z * a[0]),
                     -(hdot[0] + m * ((y - fri_xy[1]) * a[2] - z * a[1]))]) / fz


class WalkProbe:
    """Episode observer of the walk checks.

    Every step: ``contact_bodies()`` against the bodies of ``contacts()``. Every ``stride``-th
    step (every step on the HOAP-2 and the ToddlerBot, every other on TALOS, whose walk is
    1.92 times as long): each body's
    ``link_pose`` against the URDF forward kinematics of the joint angles and root pose at the
    step's start (the instant ``contacts()`` refers to). Every other of those is prepared
    (``prepare_snapshot`` in ``before_step``): then the kinematics are those of the snapshot's
    pre-step state, which must equal what the cheap reads said before the step, its link frames
    are checked too, and identity I3 is evaluated for each foot.
    """

    def __init__(self, robot: Robot, backend: Backend, stride: int = 1):
        """``stride``: the kinematics and snapshot checks on every ``stride``-th step only
        (the contact sets on every step)."""
        self.robot, self.stride = robot, stride
        self.feet = [backend.body_index(f.link) for f in robot.spec.feet]
        self.weight = robot.mass * GRAVITY
        self.dt = backend.dt
        self.k = 0
        self.prepared_steps = 0
        self.contact_sets: set[frozenset[int]] = set()
        self.contact_mismatch: list[tuple[int, list[int], list[int]]] = []
        self.link_pose_err = [0.0, 0.0]  # max position (m), rotation (element) error
        self.snapshot_frame_err = [0.0, 0.0]
        self.pre_state_err = 0.0  # snapshot's q, base pose against the reads before the step
        self.i3: list[float] = []  # |(FRI − ZMP) − I3 prediction|, m
        self.i3_still: list[float] = []  # |FRI − CoP| with the stance foot nearly still, m
        self._prepared = False

    def before_step(self, t: float, backend: Backend, controller) -> None:
        """Record the state the coming step starts from; prepare every other step."""
        q, _ = backend.joint_state()
        pos, quat = backend.base_pose()
        self._pre = (np.array(q, float), np.array(pos, float), np.array(quat, float))
        self._prepared = self.k % (2 * self.stride) == 0
        if self._prepared:
            backend.prepare_snapshot()

    def on_step(self, t: float, backend: Backend, controller) -> None:
        """Compare the step just taken with its references."""
        k = self.k
        self.k += 1
        full = frozenset(int(b) for b in backend.contacts().body)
        cheap = frozenset(backend.contact_bodies())
        self.contact_sets.add(full)
        if cheap != full:
            self.contact_mismatch.append((k, sorted(cheap), sorted(full)))
        if k % self.stride:
            return
        q, pos, quat = self._pre
        snap = backend.snapshot() if self._prepared else None
        if snap is not None:
            self.prepared_steps += 1
            self.pre_state_err = max(self.pre_state_err, float(np.abs(snap.q - q).max()),
                                     float(np.abs(snap.base_pos - pos).max()),
                                     float(np.abs(snap.base_quat - quat).max()))
            q, pos, quat = snap.q, snap.base_pos, snap.base_quat
        want = urdf_frames(self.robot, q, pos, quat)
        many = backend.link_frames(np.arange(len(backend.body_names)))  # (n, 3), (n, 3, 3)
        for i, name in enumerate(backend.body_names):
            p, r = backend.link_pose(i)
            _max_into(self.link_pose_err, p - want[name][0], r - want[name][1])
            _max_into(self.link_pose_err, many[0][i] - want[name][0], many[1][i] - want[name][1])
            if snap is not None and snap.link_pos is not None:
                _max_into(self.snapshot_frame_err, snap.link_pos[i] - want[name][0],
                          snap.link_rot[i] - want[name][1])
        if snap is not None:
            self._fri_checks(snap)

    def _fri_checks(self, snap: Snapshot) -> None:
        b = snap.bodies
        fz = (b.mass * (b.lin_acc[:, 2] + GRAVITY)).sum() - snap.external.force[:, 2].sum()
        if fz < MIN_LOAD_FRACTION * self.weight:
            return
        z = zmp(snap)
        for foot in self.feet:
            f = fri(snap, foot)
            self.i3.append(float(np.linalg.norm((f - z) - i3_prediction(snap, foot, f))))
        c = snap.contacts
        touching = {int(body) for body in c.body}
        if len(touching) == 1 and touching <= set(self.feet) and c.force[:, 2].sum() > 0:
            foot = touching.pop()
            if (np.linalg.norm(b.lin_vel[foot]) < STILL_FOOT_V
                    and np.linalg.norm(b.ang_vel[foot]) < STILL_FOOT_W):
                self.i3_still.append(float(np.linalg.norm(fri(snap, foot) - cop(snap))))


def _max_into(acc: list[float], dpos: np.ndarray, drot: np.ndarray) -> None:
    acc[0] = max(acc[0], float(np.abs(dpos).max()))
    acc[1] = max(acc[1], float(np.abs(drot).max()))
