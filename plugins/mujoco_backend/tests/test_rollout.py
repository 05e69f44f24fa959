"""Open-loop runs through ``mujoco.rollout`` give exactly the step loop's results (real MuJoCo)."""

from __future__ import annotations

import itertools
import math
from typing import ClassVar

import mujoco
import numpy as np
import pytest
from locoframe_mujoco.backend import MujocoBackend

from locoframe.controller import Controller, Observation
from locoframe.errors import LocoframeError
from locoframe.perturbation import Perturbation
from locoframe.perturbations.push import RandomPush
from locoframe.robot import Robot
from locoframe.run import EpisodeResult, hold, place_standing
from locoframe.session import make_controller, resolve_gait
from locoframe.testing.plans import run_episode, run_open_loop

FIELDS = ("sim_time_s", "fell", "fall_time_s", "forward_m", "lateral_m", "steps", "diverged",
          "perturbation_log")


def _sine(robot: Robot) -> Controller:
    return make_controller("sine", robot, resolve_gait(robot, None)[1])


def _assert_same(a: EpisodeResult, b: EpisodeResult) -> None:
    for f in FIELDS:
        x, y = getattr(a, f), getattr(b, f)
        if isinstance(x, float) and math.isnan(x):
            assert isinstance(y, float) and math.isnan(y), f
        else:
            assert x == y, f"{f}: step loop {x!r}, open loop {y!r}"


def _compare(backend, robot, *, push=None, chunk_s=1.0, **kw) -> tuple[EpisodeResult,
                                                                        EpisodeResult]:
    def perts():
        return (RandomPush(push),) if push else ()
    a = run_episode(backend, robot, _sine(robot), perturbations=perts(), **kw)
    b = run_open_loop(backend, robot, _sine(robot), perturbations=perts(), chunk_s=chunk_s,
                      **kw)
    assert b is not None
    _assert_same(a, b)
    return a, b


def test_walk_without_pushes_is_bit_identical(backend, robot) -> None:
    a = run_episode(backend, robot, _sine(robot), duration_s=4.0, seed=0)
    after = backend.time, backend.base_pose(), backend.joint_state()
    b = run_open_loop(backend, robot, _sine(robot), duration_s=4.0, seed=0)
    assert b is not None
    _assert_same(a, b)
    assert not a.fell and a.steps == 4000 and a.forward_m > 0.05
    # the engine is left exactly where the step loop leaves it
    assert backend.time == after[0]
    for x, y in zip(backend.base_pose() + backend.joint_state(), after[1] + after[2],
                    strict=True):
        np.testing.assert_array_equal(x, y)


def test_walk_with_pushes_is_bit_identical(backend, robot) -> None:
    a, _ = _compare(backend, robot, push={"force_n": 3.0, "start_s": 0.5}, duration_s=3.0,
                    seed=5)
    assert not a.fell and len(a.perturbation_log) == 2


def test_fall_is_bit_identical(backend, robot) -> None:
    a, _ = _compare(backend, robot, push={"force_n": 60.0, "start_s": 0.5}, duration_s=3.0,
                    seed=1)
    assert a.fell and a.diverged is None and a.steps < 3000


@pytest.mark.parametrize("place", ["mid", "last", "first", "one-step", "one-chunk"])
def test_fall_in_any_place_of_a_chunk(backend, robot, place: str) -> None:
    """Mid-chunk, at a chunk's last and first step, one step per chunk, one chunk in all: the
    chunk length is chosen from where the step loop's run falls."""
    kw = {"duration_s": 3.0, "seed": 1, "perturbations": ()}
    push = {"force_n": 60.0, "start_s": 0.5}
    ref = run_episode(backend, robot, _sine(robot), **{**kw, "perturbations": (RandomPush(push),)})
    assert ref.fell and ref.diverged is None
    fall_steps = round(ref.fall_time_s / backend.dt)  # the fall is at the end of this step
    chunk_steps = {"mid": fall_steps // 3 + 7, "last": fall_steps, "first": fall_steps - 1,
                   "one-step": 1, "one-chunk": 10_000}[place]
    a, _ = _compare(backend, robot, push=push, duration_s=3.0, seed=1,
                    chunk_s=chunk_steps * backend.dt)
    assert a.fall_time_s == ref.fall_time_s


def test_fall_mid_chunk_keeps_only_pushes_before_it(backend, robot) -> None:
    """Pushes drawn for the rest of the chunk after the fall are not in the log."""
    push = {"force_n": 60.0, "start_s": 0.5, "pause_s": (0, 0.1), "duration_s": (0.05, 0.1)}
    a = run_episode(backend, robot, _sine(robot), duration_s=3.0, seed=2,
                    perturbations=(RandomPush(push),))
    drawn = RandomPush(push)
    b = run_open_loop(backend, robot, _sine(robot), duration_s=3.0, seed=2, chunk_s=3.0,
                      perturbations=(drawn,))
    assert b is not None
    _assert_same(a, b)
    assert a.fell and len(drawn.log()) > len(b.perturbation_log)  # drawn past the fall


def test_divergence_is_reported_like_the_step_loop(backend, robot) -> None:
    a, _ = _compare(backend, robot, push={"force_n": 1e10, "start_s": 0.5}, duration_s=3.0,
                    seed=0)
    assert a.diverged and a.fell and math.isnan(a.forward_m)


def test_other_open_loop_controllers_and_pushes(backend, robot) -> None:
    """The scripted sway under a constant push (one force every step)."""
    from locoframe.controllers.scripted import Sway
    from locoframe.perturbations.push import ConstantPush

    kw = {"duration_s": 1.5, "seed": 4}
    a = run_episode(backend, robot, Sway(), perturbations=(ConstantPush({"force_n": (2, 1, 0)}),),
                    **kw)
    b = run_open_loop(backend, robot, Sway(),
                      perturbations=(ConstantPush({"force_n": (2, 1, 0)}),), chunk_s=0.4, **kw)
    assert b is not None
    _assert_same(a, b)


def test_zero_duration(backend, robot) -> None:
    _compare(backend, robot, duration_s=0.0, seed=0)


# -- the backend method ------------------------------------------------------------------------

def _start(backend: MujocoBackend, robot: Robot) -> None:
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.2)


def _inputs(backend: MujocoBackend, robot: Robot, n: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n)[:, None] * backend.dt
    targets = robot.standing_joints + 0.05 * np.sin(2 * np.pi * t + np.arange(len(robot.roles)))
    forces = np.zeros((n, len(backend.body_names), 3))
    torso = backend.body_index(robot.spec.torso_link)
    forces[50:120, torso] = [4.0, -2.5, 0.0]
    forces[80:200, 3] = [0.0, 1.5, 0.5]
    forces[-1, torso] = [1.0, 0.0, 0.0]
    return targets, forces


def test_rollout_equals_the_step_loop_and_continues_like_it(backend, robot) -> None:
    n = 300
    targets, forces = _inputs(backend, robot, n)
    _start(backend, robot)
    ref = []
    for i in range(n):
        backend.set_targets(targets[i])
        for b in np.flatnonzero(forces[i].any(axis=1)):
            backend.apply_force(int(b), forces[i, b])
        backend.step()
        ref.append(backend.base_pose())
    backend.prepare_snapshot()
    backend.step()
    ref_next = backend.snapshot()
    ref_time = backend.time
    _start(backend, robot)
    pos, quat = backend.open_loop_rollout(targets, forces)
    np.testing.assert_array_equal(pos, np.array([p for p, _ in ref]))
    np.testing.assert_array_equal(quat, np.array([q for _, q in ref]))
    np.testing.assert_array_equal(backend.applied_forces.force, forces[-1, forces[-1].any(1)])
    backend.prepare_snapshot()
    backend.step()
    snap = backend.snapshot()
    assert backend.time == ref_time
    for f in ("q", "qd", "tau", "base_pos", "base_quat"):
        np.testing.assert_array_equal(getattr(snap, f), getattr(ref_next, f), err_msg=f)
    np.testing.assert_array_equal(snap.contacts.force, ref_next.contacts.force)


def test_replay_path_equals_the_rollout(backend, robot) -> None:
    """The fallback used when the screen distrusts a chunk gives the same steps."""
    n = 200
    targets, forces = _inputs(backend, robot, n)
    _start(backend, robot)
    m, d = backend.model, backend.data
    state0 = np.empty(mujoco.mj_stateSize(m, int(mujoco.mjtState.mjSTATE_FULLPHYSICS)))
    mujoco.mj_getState(m, d, state0, int(mujoco.mjtState.mjSTATE_FULLPHYSICS))
    warm0, k0 = d.qacc_warmstart.copy(), backend.steps
    warnings0 = [w.number for w in d.warning]
    ask = np.r_[np.arange(0, n, 7), 14]  # a step asked twice (two observers): two answers
    pos, quat, touching = backend.open_loop_rollout(targets, forces, contacts_after=ask)
    qpos, t = d.qpos.copy(), backend.time
    pos2, quat2, touching2 = backend.rollout_runner._replay(backend, state0, warm0, warnings0,
                                                            k0, targets, forces, ask)
    assert touching2 == touching and len(touching) == len(ask) and any(touching)
    np.testing.assert_array_equal(pos2, pos)
    np.testing.assert_array_equal(quat2, quat)
    np.testing.assert_array_equal(d.qpos, qpos)
    assert backend.time == t


def test_zero_steps_change_nothing(backend, robot) -> None:
    _start(backend, robot)
    before, t = backend.data.qpos.copy(), backend.time
    pos, quat = backend.open_loop_rollout(np.empty((0, len(robot.roles))),
                                          np.empty((0, len(backend.body_names), 3)))
    assert pos.shape == (0, 3) and quat.shape == (0, 4)
    np.testing.assert_array_equal(backend.data.qpos, before)
    assert backend.time == t


# -- not applicable ----------------------------------------------------------------------------

class _ReadsObservation(Controller):
    """Holds the start posture, but looks at the joint angles (not open loop)."""

    name = "test-reads-obs"

    def reset(self, robot, rng, *, dt, q0) -> None:
        self._q0 = q0

    def step(self, t: float, obs: Observation) -> np.ndarray:
        return self._q0 + 0.0 * obs.q


class _ClaimsOpenLoop(_ReadsObservation):
    open_loop: ClassVar[bool] = True


class _PushAtPoint(Perturbation):
    name = "test-push-at-point"

    def reset(self, rng, backend, robot) -> None:
        self._body = backend.body_index(robot.spec.torso_link)

    def apply(self, t: float, backend) -> None:
        backend.apply_force(self._body, np.array([1.0, 0, 0]), np.array([0.0, 0.0, 0.3]))


def test_closed_loop_controllers_get_none(backend, robot) -> None:
    assert run_open_loop(backend, robot, _ReadsObservation(), duration_s=0.1, seed=0) is None
    cpg = make_controller("cpg", robot, resolve_gait(robot, None)[1],
                          {"feedback_gains": (0.5, 0.5)})
    assert run_open_loop(backend, robot, cpg, duration_s=0.1, seed=0) is None


def test_a_false_open_loop_claim_is_an_error(backend, robot) -> None:
    with pytest.raises(LocoframeError, match="read the observation"):
        run_open_loop(backend, robot, _ClaimsOpenLoop(), duration_s=0.1, seed=0)


def test_forces_at_a_point_get_none(backend, robot) -> None:
    assert run_open_loop(backend, robot, _sine(robot), duration_s=0.1, seed=0,
                         perturbations=(_PushAtPoint(),)) is None


def _sampled(backend, robot, runner, *, push, duration_s, seed):
    from locoframe.analysis.sampler import PoincareSampler
    from locoframe.session import make_indicators

    sampler = PoincareSampler(robot, backend, make_indicators(None), start_s=1.0, max_cycles=3)
    res = runner(backend, robot, _sine(robot), duration_s=duration_s, seed=seed,
                 perturbations=(RandomPush(push),), observers=[sampler])
    return res, sampler


@pytest.mark.parametrize(("force", "duration_s", "chunk_s"), [(2.0, 6.0, 1.0), (8.0, 8.0, 0.7)])
def test_sampled_pushed_walk_is_bit_identical(backend, robot, force, duration_s, chunk_s):
    """Poincaré sampling in the open-loop runner: the samples of the step loop, bit for bit.

    The sections and their ±5-step contact windows run in the step loop, the stretches between
    through ``mujoco.rollout``; an 8 N push makes the run fall mid-chunk (the log replay)."""
    push = {"force_n": force, "start_s": 1.0}
    a, sa = _sampled(backend, robot, run_episode, push=push, duration_s=duration_s, seed=3)

    def fast(*args, **kw):
        return run_open_loop(*args, chunk_s=chunk_s, **kw)

    b, sb = _sampled(backend, robot, fast, push=push, duration_s=duration_s, seed=3)
    assert b is not None
    _assert_same(a, b)
    ta, tb = sa.table(), sb.table()
    assert len(ta) > 100
    assert ta.equals(tb)
    assert sa.midstance["left"] and len(sa.midstance["left"]) == len(sb.midstance["left"])
    if force == 8.0:
        assert a.fell and a.steps < duration_s * 1000


def test_unplannable_observer_means_the_step_loop(backend, robot) -> None:
    class Watch:
        def on_step(self, t, backend, controller):
            pass

        def before_step(self, t, backend, controller):
            pass

    assert run_open_loop(backend, robot, _sine(robot), duration_s=0.1, seed=0,
                         observers=[Watch()]) is None


def test_walk_runs_through_the_rollout_with_the_step_loop_result(backend, robot,
                                                                 monkeypatch) -> None:
    """``run_walk`` without observers or pushes takes the rollout, and reports what the step
    loop reports."""
    from locoframe.experiments.walk import run_walk, walk_summary

    want = walk_summary(run_episode(backend, robot, _sine(robot), duration_s=2.0, seed=3),
                        backend, robot, _sine(robot), gait="g")
    calls = []
    real = backend.open_loop_rollout
    monkeypatch.setattr(backend, "open_loop_rollout", lambda *a: calls.append(1) or real(*a))
    got = run_walk(backend, robot, _sine(robot), gait="g", duration_s=2.0, seed=3)
    assert len(calls) > 1  # the probe, then the chunks
    for key in ("sim_time_s", "fell", "fall_time_s", "forward_m", "lateral_m", "steps"):
        assert got[key] == want[key], key


def test_contacts_after_the_steps_equal_the_step_loops(backend, robot) -> None:
    """``contacts_after``: the floor-contact bodies after each asked step of a rollout are
    those ``contact_bodies()`` reads after the same step in the step loop, over a 3 s walk
    (feet lift and land: the set changes many times), with the same poses."""
    gait = resolve_gait(robot, None)[1]
    ctrl = make_controller("sine", robot, gait)
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.5)
    ctrl.reset(robot, np.random.default_rng(0), dt=backend.dt,
               q0=robot.sign * backend.joint_state()[0])
    n, nb = 3000, len(backend.body_names)
    targets = np.array([robot.sign * ctrl.step(i * backend.dt, None) for i in range(n)])
    want, poses = [], []
    for q in targets:
        backend.set_targets(q)
        backend.step()
        want.append(backend.contact_bodies())
        poses.append(backend.base_pose()[0])
    assert len(set(want)) >= 3 and sum(a != b for a, b in itertools.pairwise(want)) > 10
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, 0.5)
    ask = np.arange(n)
    pos, _, got = backend.open_loop_rollout(targets, np.zeros((n, nb, 3)), contacts_after=ask)
    assert got == want
    assert np.array_equal(pos, np.array(poses))
    assert backend.open_loop_rollout(targets[:0], np.zeros((0, nb, 3)),
                                     contacts_after=ask[:0])[2] == []
