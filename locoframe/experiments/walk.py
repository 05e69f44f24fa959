"""``walk``: one seeded run of a controller, summarised with the JSON contract's keys."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.observer import Observer
from locoframe.perturbation import Perturbation
from locoframe.render.recording import DEFAULT_FPS, PoseRecorder, Recording, finish_recording
from locoframe.robot import Robot
from locoframe.run import EpisodeResult, run
from locoframe.session import Session, make_controller, make_indicators, resolve_gait


def run_walk(backend: Backend, robot: Robot, controller: Controller, *, gait: str,
             duration_s: float = 20.0, seed: int = 0,
             perturbations: Sequence[Perturbation] = (),
             observers: Sequence[Observer] = ()) -> dict:
    """Walk for ``duration_s`` (controller time, after settling) and summarise, on the plan
    its parts allow (:func:`locoframe.run.plan_run`; every plan gives the same result)."""
    res = run(backend, robot, controller, duration_s=duration_s, seed=seed,
              perturbations=perturbations, observers=observers)
    return walk_summary(res, backend, robot, controller, gait=gait)


def walk_summary(res: EpisodeResult, backend: Backend, robot: Robot, controller: Controller,
                 *, gait: str) -> dict:
    """The JSON contract's keys for one episode's result."""
    out = {
        "backend": backend.name, "robot": robot.name, "controller": controller.name,
        "gait": gait, "sim_time_s": res.sim_time_s, "fell": res.fell,
        "fall_time_s": res.fall_time_s, "distance_m": res.distance_m,
        "forward_m": res.forward_m, "lateral_m": res.lateral_m, "steps": res.steps,
        "wall_time_s": res.wall_time_s, "steps_per_second": res.steps_per_second,
        "plan": res.plan.stepping if res.plan is not None else None,
    }
    if res.diverged:  # a failed run: no numbers that could be mistaken for results
        out.update(error=res.diverged, failed=True, distance_m=None, forward_m=None,
                   lateral_m=None)
    return out


#: The roles whose trajectories ``walk --out`` plots (thesis Figs. 2.4–2.7: the left leg).
LEG_ROLES = ("l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll")


def walk(session: Session, *, controller: str, gait: str | None, duration_s: float, seed: int,
         controller_params: dict[str, Any] | None = None, out: Path | None = None,
         indicators: list[str] | None = None, sample_after_s: float = 5.0,
         max_cycles: int | None = None, perturbations: list | None = None,
         film: Callable[[Recording], dict[str, Any]] | None = None,
         fps: float | None = None) -> dict:
    """The ``walk`` summary; with ``out``, indicators sampled and written there too, and the
    frames recorded for replay (``poses.npz``, :mod:`locoframe.render`); with ``film``, the
    recording handed to it after the run (``walk --video`` renders it; the keys it returns
    join the summary)."""
    robot, backend = session.robot, session.backend
    gait_name, sine = resolve_gait(robot, gait)
    ctrl = make_controller(controller, robot, sine, controller_params)
    observers, sampler, joints = [], None, None
    if out is not None:  # the sampler and plots import pandas and matplotlib: only here
        from locoframe.analysis.sampler import PoincareSampler
        from locoframe.analysis.search_plots import TrajectoryRecorder

        sampler = PoincareSampler(robot, backend, make_indicators(indicators),
                                  start_s=sample_after_s, max_cycles=max_cycles)
        joints = TrajectoryRecorder(robot, [r for r in LEG_ROLES if r in robot.role_index])
        observers += [sampler, joints]
    recorder = None
    if out is not None or film is not None:  # frames for replay, at a fixed rate
        recorder = PoseRecorder(robot, backend, fps=fps or DEFAULT_FPS)
        observers.append(recorder)
    summary = run_walk(backend, robot, ctrl, gait=gait_name, duration_s=duration_s, seed=seed,
                       observers=observers, perturbations=perturbations or []) | {
                           "engine": backend.describe()}
    recording = None
    if recorder is not None:
        finished = finish_recording(recorder, summary, out=out)
        summary.update(finished["keys"])
        recording = finished["recording"]
    if sampler is not None:
        config = {"backend": backend.describe(), "robot": robot.name,
                  "robot_spec": str(robot.spec_path), "controller": ctrl.describe(),
                  "gait": gait_name, "duration_s": duration_s, "seed": seed,
                  "sample_after_s": sample_after_s, "max_cycles": max_cycles,
                  "perturbations": [{"name": p.name, **p.params.model_dump()}
                                    for p in perturbations or []]}
        from locoframe.experiments.record import write_run

        record = write_run(out, summary, config, sampler)
        if joints is not None and joints.roles and joints.t:
            (out / "plots").mkdir(parents=True, exist_ok=True)
            joints.plot(out / "plots" / "joints.png",
                        title=f"{gait_name} on {backend.name}: commanded vs measured")
        summary["samples"] = record["samples"]
        summary["out"] = str(out)
    if film is not None and recording is not None and len(recording):  # from the recording
        summary.update(film(recording))
    return summary
