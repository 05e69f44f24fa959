"""``locoframe render``: a video of runs recorded with ``walk --out``, several side by side."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import Cli, CommandConfig, VideoOptions
from locoframe.render.config import VideoFile


class RenderConfig(VideoOptions, CommandConfig):
    """``render``."""

    runs: Annotated[list[str], Cli(positional=True)] = Field(
        min_length=1, description="run folders (walk --out) or their poses.npz")
    video: VideoFile = Field(description="the .mp4 or .gif to write")


class Render(Command):
    """Render recorded runs to one video (one pane per run)."""

    name = "render"
    help = "video of runs recorded with walk --out; several side by side"
    group = "analyse"
    Config = RenderConfig

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.render.runs import render_runs

        return render_runs(cfg.runs, Path(cfg.video), options=cfg.render_options())
