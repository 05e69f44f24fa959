"""``walk``: one seeded run of a controller, summarised with the JSON contract's keys."""

from __future__ import annotations

from collections.abc import Sequence

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.experiments.episode import Observer, run_episode
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot


def run_walk(backend: Backend, robot: Robot, controller: Controller, *, gait: str,
             duration_s: float = 20.0, seed: int = 0,
             perturbations: Sequence[Perturbation] = (),
             observers: Sequence[Observer] = ()) -> dict:
    """Walk for ``duration_s`` (controller time, after settling) and summarise."""
    res = run_episode(backend, robot, controller, duration_s=duration_s, seed=seed,
                      perturbations=perturbations, observers=observers)
    out = {
        "backend": backend.name, "robot": robot.name, "controller": controller.name,
        "gait": gait, "sim_time_s": res.sim_time_s, "fell": res.fell,
        "fall_time_s": res.fall_time_s, "distance_m": res.distance_m,
        "forward_m": res.forward_m, "lateral_m": res.lateral_m, "steps": res.steps,
        "wall_time_s": res.wall_time_s, "steps_per_second": res.steps_per_second,
    }
    if res.diverged:  # a failed run: no numbers that could be mistaken for results
        out.update(error=res.diverged, failed=True, distance_m=None, forward_m=None,
                   lateral_m=None)
    return out
