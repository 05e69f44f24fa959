"""The rollout memo reuses a push-free stretch exactly, and only when it may (real MuJoCo)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from locoframe_mujoco.backend import MujocoBackend
from locoframe_mujoco.rollout_memo import INTEGRATION

from locoframe.analysis.sampler import PoincareSampler
from locoframe.perturbations.push import RandomPush
from locoframe.robot import Robot
from locoframe.session import make_controller, make_indicators, resolve_gait
from locoframe.testing.plans import run_episode, run_open_loop


@pytest.fixture()
def backend(robot: Robot) -> MujocoBackend:
    be = MujocoBackend()  # a fresh one per test: an empty memo
    be.load(robot)
    return be


def _sine(robot: Robot):
    return make_controller("sine", robot, resolve_gait(robot, None)[1])


def _memo(backend: MujocoBackend):
    return backend.rollout_runner.memo


def _data_now(backend: MujocoBackend) -> dict[str, np.ndarray]:
    """Everything of MjData a reader may look at after a run: the integration state and the
    fields derived in the last step (contacts, constraint forces, kinematics)."""
    m, d = backend.model, backend.data
    state = np.empty(mujoco.mj_stateSize(m, INTEGRATION))
    mujoco.mj_getState(m, d, state, INTEGRATION)
    return {"state": state, "xpos": d.xpos.copy(), "xmat": d.xmat.copy(),
            "qacc": d.qacc.copy(), "ncon": np.array([d.ncon]),
            "contact_pos": d.contact.pos[:d.ncon].copy(),
            "efc_force": d.efc_force[:d.nefc].copy(), "sensordata": d.sensordata.copy()}


def _walk(backend, robot, **kw):
    return run_open_loop(backend, robot, _sine(robot), duration_s=3.0, seed=0, **kw)


def test_a_repeated_walk_is_reused_and_ends_in_the_same_data(backend, robot) -> None:
    """The second identical walk is served from the memo: its result and the engine's data
    afterwards equal the first's bit for bit, and both equal the step loop's result."""
    first = _walk(backend, robot)
    after_first = _data_now(backend)
    memo = _memo(backend)
    assert memo.hits == 0 and memo.misses == 4  # the settle, then three 1 s chunks
    second = _walk(backend, robot)
    assert memo.hits == 4
    after_second = _data_now(backend)
    for name, value in after_first.items():
        assert np.array_equal(value, after_second[name]), name
    backend.forget_rollouts()
    third = _walk(backend, robot)
    assert memo.hits == 4 and third.forward_m == first.forward_m  # computed afresh
    loop = run_episode(backend, robot, _sine(robot), duration_s=3.0, seed=0)
    for res in (first, second):
        assert (res.forward_m, res.lateral_m, res.steps, res.fell) == (
            loop.forward_m, loop.lateral_m, loop.steps, loop.fell)


def test_a_model_changed_in_place_is_not_reused(backend, robot) -> None:
    """The key covers the model itself: the same state and targets on a model changed in
    place (the same object) is another key, and the walk on it is computed afresh."""
    _walk(backend, robot)
    memo = _memo(backend)
    targets = np.zeros((5, backend.model.nu))
    before = memo.key(backend.data, 0, targets)
    assert memo.key(backend.data, 0, targets) == before
    backend.model.geom_friction[:, 0] *= 0.9
    assert memo.key(backend.data, 0, targets) != before
    hits = memo.hits
    _walk(backend, robot)
    assert memo.hits == hits


def test_pushed_stretches_are_not_stored_and_the_prefix_is(backend, robot) -> None:
    """A pushed run stores only stretches before its first push; a second run with other
    pushes reuses its push-free start (the first 2 s), with the step loop's samples."""
    def pushed(seed, runner):
        sampler = PoincareSampler(robot, backend, make_indicators(None), start_s=2.0,
                                  max_cycles=2)
        res = runner(backend, robot, _sine(robot), duration_s=5.0, seed=seed,
                     perturbations=(RandomPush({"force_n": 2.0, "start_s": 2.0}),),
                     observers=[sampler])
        return res, sampler.table()

    a, ta = pushed(1, run_open_loop)
    memo = _memo(backend)
    first_push = round(a.perturbation_log[0]["t_s"] / backend.dt)  # a step of the run
    settle = round(0.5 / backend.dt)  # run_open_loop's default settle, stored as well
    assert a.perturbation_log and settle < memo._steps <= settle + first_push
    b, tb = pushed(2, run_open_loop)
    assert memo.hits >= 3  # the settle, [0, 1) s and [1, 2) s at least
    c, tc = pushed(2, run_episode)
    assert (b.forward_m, b.steps, b.perturbation_log) == (c.forward_m, c.steps,
                                                           c.perturbation_log)
    assert tb.equals(tc) and not ta.equals(tb)
