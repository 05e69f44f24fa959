"""``locoframe walk``: walk with a controller and a gait; sample, push, film (docs/usage.md)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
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
from locoframe.errors import ConfigError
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

    def renders(self) -> bool:
        """A walk renders only with ``--video``."""
        return self.video is not None


def _pushes(cfg: Any) -> list[Any]:
    from locoframe.perturbations.push import RandomPush

    return [RandomPush({"force_n": cfg.push})] if cfg.push > 0 else []


def _film(cfg: Any) -> Callable[[Any], dict[str, Any]] | None:
    """``--video FILE``: the recording of the walk rendered to that file (its summary keys)."""
    if not cfg.video:
        return None

    def film(recording: Any) -> dict[str, Any]:
        from locoframe.render.runs import video_keys
        from locoframe.render.video import render_recordings

        return video_keys(render_recordings([recording], Path(cfg.video),
                                            options=cfg.render_options()))

    return film


def walk_side_by_side(backends: Sequence[str], *, robot: str, controller: str,
                      gait: str | None, duration_s: float, seed: int,
                      video: str | Path | None, out: str | Path | None = None,
                      controller_params: dict[str, Any] | None = None,
                      settings: dict[str, dict[str, Any]] | None = None,
                      perturbations: Sequence[Any] = (), fps: float = 30.0,
                      options: Any = None) -> dict[str, Any]:
    """The same walk (robot, gait, controller, seed, pushes) on each engine in turn, then one
    video with a pane per engine. ``settings``: backend name -> its settings."""
    from locoframe.experiments.walk import run_walk
    from locoframe.registry import get_registry
    from locoframe.render.recording import PoseRecorder, finish_recording
    from locoframe.render.runs import video_keys
    from locoframe.render.video import render_recordings
    from locoframe.session import Session, make_controller, resolve_gait

    names = list(backends)
    if video is None:
        raise ConfigError("--side-by-side makes a video: give --video FILE.mp4 (or .gif)",
                          field="side_by_side")
    if out is not None:
        raise ConfigError("--side-by-side keeps no run folder: record each engine with "
                          "'walk --backend B --out DIR', then 'locoframe render DIR1 DIR2 ...'",
                          field="out")
    if len(names) < 2 or len(set(names)) != len(names):
        raise ConfigError(f"side by side needs two or more distinct engines (got {names})",
                          field="side_by_side")
    for name in names:  # every engine is there before the first one runs
        get_registry().get("backends", name)
    recordings, runs = [], []
    for name in names:
        session = Session(name, robot, (settings or {}).get(name))
        try:
            gait_name, sine = resolve_gait(session.robot, gait)
            ctrl = make_controller(controller, session.robot, sine, controller_params)
            recorder = PoseRecorder(session.robot, session.backend, fps=fps)
            summary = run_walk(session.backend, session.robot, ctrl, gait=gait_name,
                               duration_s=duration_s, seed=seed, perturbations=perturbations,
                               observers=[recorder]) | {"engine": session.backend.describe()}
        finally:
            session.close()
        recordings.append(finish_recording(recorder, summary)["recording"])
        runs.append(summary)
    rendered = render_recordings(recordings, video, options=options)
    return {"backends": names, "forward_m": [r["forward_m"] for r in runs],
            "fell": [r["fell"] for r in runs], "fall_time_s": [r["fall_time_s"] for r in runs],
            **video_keys(rendered), "size": rendered["size"], "runs": runs}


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
                perturbations=_pushes(cfg), film=_film(cfg), fps=cfg.fps)
        finally:
            session.close()

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_table

        print_table(self.name, {k: v for k, v in result.items()
                                if not (cfg.side_by_side and k == "runs")})

    def exit_status(self, result: dict[str, Any]) -> int:
        return 1 if result.get("failed") else 0
