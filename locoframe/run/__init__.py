"""The episode: one entry point, :func:`run`, for every run of every command.

A run is planned once, before it steps (:func:`plan_run`, from what the controller, the
perturbations and the observers declare; docs/architecture.md §4), then stepped on that plan:
the engine's rollout (:mod:`locoframe.run.rollout`) or the step loop
(:class:`locoframe.run.episode.Episode`, which the Gymnasium env also drives step by step).
The plan is recorded in the result (``EpisodeResult.plan``). A batch of independent worlds
runs through :func:`run_batch` (closed-loop ones in lockstep, :mod:`locoframe.run.batch`).

    res = run(backend, robot, controller, duration_s=10.0, seed=0)
    res.plan.stepping  # "rollout-blocks" for the sine gait on MuJoCo, "step" for the CPG
"""

from __future__ import annotations

from locoframe.run.batch import WorldRun, run_batch
from locoframe.run.entry import run
from locoframe.run.episode import (
    BLOCK_S,
    IDENTITY_QUAT,
    Episode,
    EpisodeResult,
    FallCheck,
    has_fallen,
    hold,
    place_standing,
)
from locoframe.run.plan import STEPPINGS, RunPlan, can_roll_out, plan_run

__all__ = ["BLOCK_S", "IDENTITY_QUAT", "STEPPINGS", "Episode", "EpisodeResult", "FallCheck",
           "RunPlan", "WorldRun", "can_roll_out", "has_fallen", "hold", "place_standing",
           "plan_run", "run", "run_batch"]
