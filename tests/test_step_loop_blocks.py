"""The step loop's block path (an open-loop controller's targets drawn a second at a time,
observers' quiet steps skipped in bulk; docs/timing.md §3) gives the step-by-step loop's run
bit for bit on every installed engine: result, perturbation log, samples, engine state."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from locoframe.analysis.sampler import PoincareSampler
from locoframe.experiments import episode
from locoframe.perturbations.push import RandomPush
from locoframe.render.recording import PoseRecorder
from locoframe.session import Session, make_controller, make_indicators, resolve_gait

from .conftest import installed_backends

BACKENDS = installed_backends()
FIELDS = ("sim_time_s", "fell", "fall_time_s", "forward_m", "lateral_m", "steps", "diverged",
          "perturbation_log")


@pytest.fixture(scope="module", params=BACKENDS)
def session(request) -> Session:
    return Session(request.param, "hoap2")


def _run(session: Session, push: dict, duration_s: float):
    robot, backend = session.robot, session.backend
    ctrl = make_controller("sine", robot, resolve_gait(robot, None)[1])
    sampler = PoincareSampler(robot, backend, make_indicators(None), start_s=0.5)
    poses = PoseRecorder(robot, backend, fps=25.0, overlays=False)
    res = episode.run_episode(backend, robot, ctrl, duration_s=duration_s, seed=3,
                              perturbations=(RandomPush(push),), observers=[sampler, poses])
    state = (backend.time, *backend.base_pose(), *backend.joint_state())
    return res, sampler, ctrl, state


@pytest.mark.parametrize("push", [{"force_n": 4.0, "start_s": 0.8},
                                  {"force_n": 60.0, "start_s": 1.0, "duration_s": (0.1, 0.1)}],
                         ids=["walks", "falls"])
def test_block_path_is_the_step_by_step_loop(session, monkeypatch, push) -> None:
    loop = episode._StepLoop(session.backend, session.robot,
                             make_controller("sine", session.robot,
                                             resolve_gait(session.robot, None)[1]),
                             (RandomPush(push),),
                             [PoincareSampler(session.robot, session.backend, [])])
    assert loop.blocks_apply()  # else this would compare the step loop with itself
    blocks = _run(session, push, 3.0)
    monkeypatch.setattr(episode._StepLoop, "blocks_apply", lambda self: False)
    steps = _run(session, push, 3.0)
    (a, sa, ca, xa), (b, sb, cb, xb) = steps, blocks
    for f in FIELDS:
        x, y = getattr(a, f), getattr(b, f)
        assert (x == y) or (isinstance(x, float) and math.isnan(x) and math.isnan(y)), f
    assert a.fell == (push["force_n"] > 10.0)  # both cases are exercised
    pd.testing.assert_frame_equal(sa.table(), sb.table(), check_exact=True)
    assert len(sa.rows) > 0
    assert ca.phase() == cb.phase()  # the controller is left at the last step's time
    for u, v in zip(xa, xb, strict=True):
        np.testing.assert_array_equal(u, v)


def test_a_subclass_that_changes_what_the_block_gives_is_stepped(session) -> None:
    """A sine controller whose phase is NaN (the sampler then finds it from the contacts)
    or whose targets differ must not be run from ``open_loop_block``, which gives the sine's
    own phases and targets; a subclass that changes neither may be."""
    from locoframe.controller import draws_blocks
    from locoframe.controllers.sine import SineController

    class NoPhase(SineController):
        name = "no_phase"

        def phase(self) -> float:
            return float("nan")

    class Louder(SineController):
        name = "louder"

        def targets(self, t: float) -> np.ndarray:
            return 1.1 * super().targets(t)

    class Renamed(SineController):
        name = "renamed"

    gait = resolve_gait(session.robot, None)[1]
    assert not draws_blocks(NoPhase({"gait": gait}))
    assert not draws_blocks(Louder({"gait": gait}))
    assert draws_blocks(Renamed({"gait": gait}))
    assert not draws_blocks(make_controller("cpg", session.robot, gait))


def test_the_collector_is_paused_during_a_run_and_restored_after(session) -> None:
    """Both loops step with the cyclic collector off and give it back as they found it."""
    import gc

    from locoframe.experiments.open_loop import run_unobserved

    seen: list[bool] = []

    class Watch:
        def before_step(self, t, backend, controller) -> None:
            seen.append(gc.isenabled())

        def on_step(self, t, backend, controller) -> None: ...

    robot = session.robot
    ctrl = make_controller("sine", robot, resolve_gait(robot, None)[1])
    assert gc.isenabled()
    episode.run_episode(session.backend, robot, ctrl, duration_s=0.05, seed=0,
                        observers=[Watch()])
    assert seen and not any(seen) and gc.isenabled()
    gc.disable()
    try:
        run_unobserved(session.backend, robot, ctrl, duration_s=0.05, seed=0)
        assert not gc.isenabled()  # left off when it was off
    finally:
        gc.enable()
