"""``locoframe walk``: walk with a controller and a gait; sample, push, film (docs/usage.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import (
    Cli,
    CommandConfig,
    ControlledOptions,
    VideoOptions,
    pair,
)
from locoframe.preflight import MAX_CYCLES, MAX_RUN_S
from locoframe.render.config import VideoFile


class WalkConfig(VideoOptions, ControlledOptions, CommandConfig):
    """``walk``."""

    duration: float = Field(20.0, gt=0, le=MAX_RUN_S, description="seconds")
    out: str | None = Field(None, description="sample indicators; write samples.parquet, "
                                              "run.json, plots")
    max_cycles: int | None = Field(None, gt=0, le=MAX_CYCLES,
                                   description="sample at most this many gait cycles")
    push: float = Field(0.0, ge=0, description="random torso pushes of this force, N")
    network: str | None = Field(None, description="CPG network file (cpg controller)")
    feedback_gains: Annotated[tuple[float, float] | None, Cli(parse=pair)] = Field(
        None, description="γl,γf (cpg controller)")
    integrator: str | None = Field(None, description="euler or rk4 (cpg controller)")
    form: str | None = Field(None, description="phase or cartesian (cpg controller)")
    video: VideoFile | None = Field(None, description="render the run to this .mp4 or .gif, "
                                                      "after the run")
    side_by_side: list[str] | None = Field(
        None, min_length=2, description="walk on each of these engines (comma-separated) and "
        "show them side by side in --video")
    fps: float = Field(30.0, gt=0, le=1000, description="video frames per simulated second")


def _pushes(cfg: Any) -> list[Any]:
    from locoframe.perturbations.push import RandomPush

    return [RandomPush({"force_n": cfg.push})] if cfg.push > 0 else []


class Walk(Command):
    """One walk (or one per engine with ``--side-by-side``): distance, fall, samples."""

    name = "walk"
    help = "walk with a controller and a gait"
    Config = WalkConfig

    def check(self, cfg: Any) -> None:
        from locoframe.preflight import check_controlled, check_options, check_walk

        def checks(reg: Any, robot: Any, dt: float) -> None:
            check_controlled(cfg, reg, robot, dt)
            check_walk(cfg)

        check_options(cfg, checks)

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        if cfg.side_by_side:
            from locoframe.render.runs import walk_side_by_side

            return walk_side_by_side(
                cfg.side_by_side, robot=cfg.robot, controller=cfg.controller, gait=cfg.gait,
                duration_s=cfg.duration, seed=cfg.seed, video=cfg.video, out=cfg.out,
                controller_params=cfg.controller_parameters(),
                settings={cfg.backend: cfg.backend_settings}, perturbations=_pushes(cfg),
                fps=cfg.fps, options=cfg.render_options())
        from locoframe.experiments.walk import walk
        from locoframe.session import Session

        session = Session(cfg.backend, cfg.robot, cfg.backend_settings)
        try:
            return walk(
                session, controller=cfg.controller, gait=cfg.gait, duration_s=cfg.duration,
                seed=cfg.seed, controller_params=cfg.controller_parameters(),
                out=Path(cfg.out) if cfg.out else None, indicators=cfg.indicators,
                sample_after_s=cfg.sample_after, max_cycles=cfg.max_cycles,
                perturbations=_pushes(cfg), video=Path(cfg.video) if cfg.video else None,
                fps=cfg.fps, video_options=cfg.render_options())
        finally:
            session.close()

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_table

        print_table(self.name, {k: v for k, v in result.items()
                                if not (cfg.side_by_side and k == "runs")})

    def exit_status(self, result: dict[str, Any]) -> int:
        return 1 if result.get("failed") else 0
