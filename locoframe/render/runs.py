"""Videos of recorded walks: the ``render RUN_DIR`` path, and the keys a video adds to a summary.

A walk records its frames with :class:`~locoframe.render.recording.PoseRecorder` (an observer
of the one episode loop); the picture is made after the run from the recording
(``locoframe walk --video``, :mod:`locoframe.commands.walk`). A run folder written by
``walk --out`` holds the recording as ``poses.npz`` and renders at any later time, on a
machine without the engine that ran it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from locoframe.render.recording import load_recording
from locoframe.render.video import RenderOptions, render_recordings


def video_keys(result: dict[str, Any]) -> dict[str, Any]:
    """The summary keys of a rendered video."""
    return {"video": result["video"], "video_frames": result["frames"],
            "render_ms_per_frame": result["render_ms_per_frame"]}


def render_runs(runs: Sequence[str | Path], video: Path, *,
                options: RenderOptions | None = None) -> dict[str, Any]:
    """Render recorded runs (folders written by ``walk --out``, or ``poses.npz`` files), one
    or several side by side."""
    recordings = [load_recording(r) for r in runs]
    rendered = render_recordings(recordings, video, options=options)
    return {"runs": [str(r) for r in runs],
            "backends": [r.meta.get("backend") for r in recordings],
            **video_keys(rendered), "size": rendered["size"]}


