"""Every plan of a run gives the ``step`` plan's run bit for bit, on every installed engine
(result, perturbation log, samples, engine state), and the plan is chosen from what the parts
declare (docs/architecture.md §4). The rollout plans' identities at every place a chunk can end
are in the MuJoCo plugin's tests/test_rollout.py."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from locoframe.analysis.sampler import PoincareSampler
from locoframe.controllers.sine import SineController
from locoframe.errors import ConfigError
from locoframe.observer import Needs, Observer
from locoframe.perturbations.push import RandomPush
from locoframe.perturbations.sensor_noise import SensorNoise
from locoframe.render.recording import PoseRecorder
from locoframe.run import STEPPINGS, can_roll_out, plan_run, run
from locoframe.session import Session, make_controller, make_indicators, resolve_gait

from .conftest import installed_backends

BACKENDS = installed_backends()
FIELDS = ("sim_time_s", "fell", "fall_time_s", "forward_m", "lateral_m", "steps", "diverged",
          "perturbation_log")


@pytest.fixture(scope="module", params=BACKENDS)
def session(request) -> Session:
    return Session(request.param, "hoap2")


def _sine(session: Session) -> SineController:
    return make_controller("sine", session.robot, resolve_gait(session.robot, None)[1])


def _run(session: Session, push: dict, duration_s: float, stepping: str):
    robot, backend = session.robot, session.backend
    ctrl = _sine(session)
    sampler = PoincareSampler(robot, backend, make_indicators(None), start_s=0.5)
    poses = PoseRecorder(robot, backend, fps=25.0, overlays=False)
    res = run(backend, robot, ctrl, duration_s=duration_s, seed=3,
              perturbations=(RandomPush(push),), observers=[sampler, poses], stepping=stepping)
    state = (backend.time, *backend.base_pose(), *backend.joint_state())
    return res, sampler, ctrl, state


def _same(x, y) -> bool:
    return (x == y) or (isinstance(x, float) and math.isnan(x) and math.isnan(y))


@pytest.mark.parametrize("push", [{"force_n": 4.0, "start_s": 0.8},
                                  {"force_n": 60.0, "start_s": 1.0, "duration_s": (0.1, 0.1)}],
                         ids=["walks", "falls"])
def test_every_plan_is_the_step_plan(session, push) -> None:
    """A sampled, recorded, pushed sine walk on each plan that applies on this engine (all
    four on MuJoCo) against the step plan: every field, the samples, the phase the controller
    is left at; the blocks plan also leaves the engine where the step plan does (a rollout
    plan stops at the end of the chunk of a fall, docs/architecture.md §4)."""
    plans = ["step", "blocks"] + (["rollout", "rollout-blocks"]
                                  if can_roll_out(session.backend) else [])
    a, sa, ca, xa = _run(session, push, 3.0, "step")
    assert a.plan.stepping == "step"
    assert a.fell == (push["force_n"] > 10.0)  # both cases are exercised
    assert len(sa.rows) > 0
    for stepping in plans[1:]:
        b, sb, cb, xb = _run(session, push, 3.0, stepping)
        assert b.plan.stepping == stepping
        for f in FIELDS:
            assert _same(getattr(a, f), getattr(b, f)), (stepping, f)
        pd.testing.assert_frame_equal(sa.table(), sb.table(), check_exact=True)
        if stepping == "blocks" or not a.fell:
            assert ca.phase() == cb.phase()  # the controller is left at the last step's time
            for u, v in zip(xa, xb, strict=True):
                np.testing.assert_array_equal(u, v)


def test_the_plan_follows_the_declarations(session) -> None:
    """The fastest plan the parts allow, and why no faster one applies."""
    backend, robot = session.backend, session.robot
    rolls = can_roll_out(backend)
    sampler = PoincareSampler(robot, backend, [])
    fastest = "rollout-blocks" if rolls else "blocks"
    assert plan_run(backend, _sine(session)).stepping == fastest
    assert plan_run(backend, _sine(session), observers=[sampler],
                    perturbations=[RandomPush({}), SensorNoise({"sd": 0.1})]).stepping == fastest
    perpendicular = RandomPush({"direction": "perpendicular"})
    p = plan_run(backend, _sine(session), perturbations=[perpendicular])
    assert p.stepping == "blocks" and "acts on the engine" in p.why
    cpg = make_controller("cpg", robot, resolve_gait(robot, None)[1])
    p = plan_run(backend, cpg, observers=[sampler])
    assert p.stepping == "step" and "does not declare block_targets" in p.why

    class Plain:  # the two-method protocol: needs every step
        def before_step(self, t, backend, controller) -> None: ...

        def on_step(self, t, backend, controller) -> None: ...

    assert plan_run(backend, _sine(session), observers=[Plain()]).stepping == "step"

    class Targets(Observer):
        needs = Needs(targets=True, plan=True)

        def plan(self, t, controller):
            return False

    p = plan_run(backend, _sine(session), observers=[Targets()])
    assert p.stepping == ("rollout" if rolls else "step") and "watches the targets" in p.why
    with pytest.raises(ConfigError, match="stepping 'blocks' does not apply: observer Targets"):
        plan_run(backend, _sine(session), observers=[Targets()], stepping="blocks")
    with pytest.raises(ConfigError, match="allowed: " + ", ".join(STEPPINGS)):
        plan_run(backend, _sine(session), stepping="fast")


def test_a_subclass_that_changes_what_the_block_gives_is_stepped(session) -> None:
    """``block_targets`` and ``phase_ahead`` are not inherited: a sine subclass whose phase
    is NaN (the sampler then finds it from the contacts) or whose targets differ is not run
    from ``open_loop_block``, which gives the sine's own phases and targets, nor planned from
    its phase; one that declares them again is."""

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
        phase_ahead = block_targets = True

    gait = resolve_gait(session.robot, None)[1]
    assert SineController.block_targets
    assert not NoPhase.block_targets and not Louder.block_targets and Renamed.block_targets
    assert not NoPhase.phase_ahead and Renamed.phase_ahead and NoPhase.open_loop
    sampler = PoincareSampler(session.robot, session.backend, [])
    assert plan_run(session.backend, NoPhase({"gait": gait}), observers=[sampler]).stepping == (
        "step")
    for ctrl in (NoPhase({"gait": gait}), Louder({"gait": gait})):
        plan = plan_run(session.backend, ctrl)
        assert not plan.blocks, ctrl.name
    assert plan_run(session.backend, Renamed({"gait": gait})).blocks
    assert not make_controller("cpg", session.robot, gait).block_targets


def test_the_collector_is_paused_during_a_run_and_restored_after(session) -> None:
    """Every plan steps with the cyclic collector off and gives it back as it found it."""
    import gc

    seen: list[bool] = []

    class Watch:
        def before_step(self, t, backend, controller) -> None:
            seen.append(gc.isenabled())

        def on_step(self, t, backend, controller) -> None: ...

    robot = session.robot
    ctrl = _sine(session)
    assert gc.isenabled()
    run(session.backend, robot, ctrl, duration_s=0.05, seed=0, observers=[Watch()])
    assert seen and not any(seen) and gc.isenabled()
    gc.disable()
    try:
        run(session.backend, robot, ctrl, duration_s=0.05, seed=0)
        assert not gc.isenabled()  # left off when it was off
    finally:
        gc.enable()


def test_a_broken_declaration_ends_the_run_with_an_error_naming_the_part(session) -> None:
    """A perturbation that declares ``forces`` but reads the engine in ``apply``, run ahead
    through the rollout: one error naming it and what it used (never a silent wrong run)."""
    from locoframe.errors import LocoframeError
    from locoframe.perturbation import Perturbation

    if not can_roll_out(session.backend):
        pytest.skip(f"{session.backend.name} has no rollout")

    class ReadsTorso(Perturbation):
        name = "reads-torso"
        ahead = "forces"

        def reset(self, rng, backend, robot) -> None:
            self._body = backend.body_index(robot.spec.torso_link)

        def apply(self, t, backend) -> None:
            backend.link_pose(self._body)

    robot = session.robot
    assert plan_run(session.backend, _sine(session),
                    perturbations=[ReadsTorso()]).stepping == "rollout"
    with pytest.raises(LocoframeError, match=r"perturbation 'reads-torso' declares "
                       r"ahead='forces' but its apply used link_pose"):
        run(session.backend, robot, _sine(session), duration_s=0.1, seed=0,
            perturbations=[ReadsTorso()])
    res = run(session.backend, robot, _sine(session), duration_s=0.1, seed=0,
              perturbations=[ReadsTorso()], stepping="step")  # the step plan takes anything
    assert res.steps == 100 and res.plan.stepping == "step"


def test_a_batch_of_worlds_is_each_world_run_alone() -> None:
    """Four MuJoCo worlds (one backend each): three closed-loop CPG walks with load feedback,
    their own seeds and pushes, advanced in lockstep (one falls early and drops out), and a
    sine walk on its own plan; each result and each engine's final state are those of the
    world run alone on the step plan."""
    from locoframe.run import WorldRun, run_batch

    if "mujoco" not in BACKENDS:
        pytest.skip("the MuJoCo backend is not installed")
    sessions = [Session("mujoco", "hoap2") for _ in range(4)]
    gait = resolve_gait(sessions[0].robot, None)[1]

    def worlds() -> list[WorldRun]:
        out = []
        for i, s in enumerate(sessions[:3]):
            ctrl = make_controller("cpg", s.robot, gait, {"feedback_gains": (0.01, 0.01)})
            push = RandomPush({"force_n": 3.0, "start_s": 0.3 + 0.1 * i} if i != 1 else
                              {"force_n": 80.0, "start_s": 0.3, "pause_s": (0.0, 0.0),
                               "duration_s": (0.3, 0.3)})
            out.append(WorldRun(s.backend, s.robot, ctrl, seed=10 + i, perturbations=[push]))
        s = sessions[3]
        return [*out, WorldRun(s.backend, s.robot, _sine(s), seed=5)]

    try:
        got = run_batch(worlds(), duration_s=1.5, settle_s=0.2)
        got_state = [(s.backend.time, *s.backend.base_pose(), *s.backend.joint_state())
                     for s in sessions]
        assert [r.plan.stepping for r in got] == ["step"] * 3 + ["rollout-blocks"]
        assert got[1].fell and not got[0].fell  # the lockstep goes on without the fallen one
        for w, g, state in zip(worlds(), got, got_state, strict=True):
            want = run(w.backend, w.robot, w.controller, duration_s=1.5, seed=w.seed,
                       settle_s=0.2, perturbations=w.perturbations, stepping="step")
            for f in FIELDS:
                assert _same(getattr(want, f), getattr(g, f)), f
            if not want.fell:
                now = (w.backend.time, *w.backend.base_pose(), *w.backend.joint_state())
                for u, v in zip(now, state, strict=True):
                    np.testing.assert_array_equal(u, v)
        with pytest.raises(ConfigError, match="share a backend"):
            run_batch([worlds()[0], worlds()[0]], duration_s=0.1)
    finally:
        for s in sessions:
            s.close()
