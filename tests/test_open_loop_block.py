"""The rollout plan's block draws equal the step-by-step draws bit for bit: the sine
controller's targets and phases, the target filter, the random pushes, the observers' quiet
steps (docs/timing.md §3). The end-to-end identity with the step loop is in the MuJoCo plugin's
tests/test_rollout.py."""

from __future__ import annotations

import numpy as np
import pytest

from locoframe.analysis.sampler import PoincareSampler
from locoframe.controller import Observation
from locoframe.perturbations.push import RandomPush
from locoframe.registry import get_registry
from locoframe.render.recording import PoseRecorder
from locoframe.run.rollout import _ForceRecorder
from locoframe.servo import TargetFilter
from locoframe.session import Session, make_controller, make_indicators, resolve_gait

DT = 1e-3


@pytest.fixture(scope="module")
def session() -> Session:
    names = sorted(get_registry().classes("backends"))
    if not names:
        pytest.skip("no backend installed")
    return Session(names[0], "hoap2")


def _sine(session: Session):
    robot = session.robot
    ctrl = make_controller("sine", robot, resolve_gait(robot, None)[1])
    ctrl.reset(robot, np.random.default_rng(0), dt=DT, q0=robot.standing_roles)
    return ctrl


def test_sine_block_is_step_and_phase(session) -> None:
    """Over the start-up ramp and two periods, rows of the block are ``step(t)`` and the
    phases ``phase()`` after it, as bits."""
    ctrl = _sine(session)
    ts = np.arange(0, 4000) * DT
    rows, phases = ctrl.open_loop_block(ts)
    obs = Observation(None)
    for i in range(len(ts)):
        t = i * DT
        q = ctrl.step(t, obs)
        assert np.array_equal(rows[i], q) and phases[i] == ctrl.phase(), i


def test_filter_block_is_calls_in_order(session) -> None:
    robot = session.robot
    rng = np.random.default_rng(1)
    role = robot.standing_roles + rng.normal(0, 0.3, (500, len(robot.roles)))
    a, b = (TargetFilter(robot, DT, robot.standing_joints) for _ in range(2))
    out = np.empty_like(role)
    b.block(role, out)
    for i in range(len(role)):
        assert np.array_equal(a(role[i]), out[i]), i


@pytest.mark.parametrize("params", [{"force_n": 3.0, "start_s": 0.3},
                                    {"force_n": 0.0, "start_s": 0.0},
                                    {"force_n": 2.0, "start_s": 0.0, "pause_s": (0.0, 0.0),
                                     "duration_s": (0.001, 0.002)}])
def test_push_block_is_apply_per_step(session, params) -> None:
    """The same forces, random draws and log, in blocks of uneven length (pushes that start
    and end inside a block, several changes within one step)."""
    backend, robot = session.backend, session.robot
    pushes = []
    for _ in range(2):
        p = RandomPush(params)
        p.reset(np.random.default_rng(5), backend, robot)
        pushes.append(p)
    nb = len(backend.body_names)
    n = 5000
    want = np.zeros((n, nb, 3))
    rec = _ForceRecorder(backend, nb)
    for i in range(n):
        rec.draw([pushes[0]], i * DT, want[i])
    got = np.zeros((n, nb, 3))
    for a, b in ((0, 700), (700, 701), (701, 3333), (3333, n)):
        assert pushes[1].apply_block(np.arange(a, b) * DT, got[a:b])
    assert np.array_equal(want, got)
    assert pushes[0].log() == pushes[1].log()
    assert pushes[0]._rng.random() == pushes[1]._rng.random()  # the same draws were taken


def _observed(observer, t: float) -> None:
    """What ``on_step`` changes in the plan's state, without a physics step: the recorder's
    own on_step (it reads the standing robot), the sampler's step count (its samples need a
    stepped engine, and do not feed back into its plans)."""
    if isinstance(observer, PoseRecorder):
        observer.on_step(t, observer.backend, None)
    else:
        observer._step += 1
        observer._pending = []


def _plan_each(observer, ctrl, ts) -> list[bool]:
    obs, wants = Observation(None), []
    for i, t in enumerate(ts):
        ctrl.step(float(t), obs)
        w = observer.plan(float(i * DT), ctrl)
        wants.append(w)
        if not w:
            observer.skip_step()
        else:
            _observed(observer, float(t))
    return wants


def _plan_quiet(observer, ctrl, ts) -> list[bool]:
    obs, wants = Observation(None), []
    _, phases = ctrl.open_loop_block(ts)
    i = 0
    while i < len(ts):
        q = observer.quiet(ts[i:], phases[i:])
        if q:
            observer.skip_quiet(ts[i:i + q], phases[i:i + q])
            wants += [False] * q
            i += q
            continue
        ctrl.step(float(ts[i]), obs)
        w = observer.plan(float(ts[i]), ctrl)
        wants.append(w)
        if not w:
            observer.skip_step()
        else:
            _observed(observer, float(ts[i]))
        i += 1
    return wants


@pytest.mark.parametrize("kind", ["sampler", "poses"])
def test_quiet_steps_are_the_plans_that_say_false(session, kind) -> None:
    """Skipping the quiet stretches in bulk gives every step the answer of ``plan`` and
    leaves the observer in the same state."""
    robot, backend = session.robot, session.backend
    if kind == "sampler":
        make = lambda: PoincareSampler(robot, backend, make_indicators(None),  # noqa: E731
                                       start_s=1.0, max_cycles=3)
    else:
        make = lambda: PoseRecorder(robot, backend, fps=30.0, overlays=False)  # noqa: E731
    ts = np.arange(0, 8000) * DT
    a, b = make(), make()
    wa = _plan_each(a, _sine(session), ts)
    wb = _plan_quiet(b, _sine(session), ts)
    assert wa == wb and 50 < sum(bool(w) for w in wa) < len(ts) // 2
    for k, v in vars(a).items():  # the plain state: counters, last phase, due flags
        if isinstance(v, float | int | bool) and not isinstance(v, np.ndarray):
            assert getattr(b, k) == v or (v != v and getattr(b, k) != getattr(b, k)), k
    if kind == "sampler":
        da, db = a.detector, b.detector
        assert (da.cycles, da.last_phase, da.next_target) == (
            db.cycles, db.last_phase, db.next_target)
