"""Videos of walks: the ``walk --video`` / ``walk --side-by-side`` / ``render RUN_DIR`` paths.

A walk records its frames with :class:`~locoframe.render.recording.PoseRecorder` (an observer
of the one episode loop); the picture is made after the run from the recording. A run folder
written by ``walk --out`` holds the recording as ``poses.npz`` and renders at any later time,
on a machine without the engine that ran it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from locoframe.errors import ConfigError
from locoframe.perturbation import Perturbation
from locoframe.render.recording import DEFAULT_FPS, POSES_FILE, PoseRecorder, load_recording
from locoframe.render.video import RenderOptions, render_recordings


def finish_recording(recorder: PoseRecorder, summary: dict[str, Any], *,
                     out: Path | None = None, meta: dict[str, Any] | None = None
                     ) -> dict[str, Any]:
    """Store a walk's recording in its run folder ``out`` (if any); returns the summary keys
    to add (``poses``) and the recording."""
    rec = recorder.recording(fall_time_s=summary.get("fall_time_s") if summary.get("fell")
                             else None, meta={"gait": summary.get("gait"),
                                              "controller": summary.get("controller"),
                                              **(meta or {})})
    keys: dict[str, Any] = {}
    if out is not None:
        keys["poses"] = str(rec.save(Path(out) / POSES_FILE))
    return {"keys": keys, "recording": rec}


def video_keys(result: dict[str, Any]) -> dict[str, Any]:
    """The summary keys of a rendered video."""
    return {"video": result["video"], "video_frames": result["frames"],
            "render_ms_per_frame": result["render_ms_per_frame"]}


def walk_side_by_side(backends: Sequence[str], *, robot: str, controller: str,
                      gait: str | None, duration_s: float, seed: int,
                      video: str | Path | None, out: str | Path | None = None,
                      controller_params: dict[str, Any] | None = None,
                      settings: dict[str, dict[str, Any]] | None = None,
                      perturbations: Sequence[Perturbation] = (), fps: float = DEFAULT_FPS,
                      options: RenderOptions | None = None) -> dict[str, Any]:
    """The same walk (robot, gait, controller, seed, pushes) on each engine in turn, then one
    video with a pane per engine. ``settings``: backend name -> its settings."""
    from locoframe.experiments.walk import run_walk
    from locoframe.registry import get_registry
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


def render_runs(runs: Sequence[str | Path], video: Path, *,
                options: RenderOptions | None = None) -> dict[str, Any]:
    """Render recorded runs (folders written by ``walk --out``, or ``poses.npz`` files), one
    or several side by side."""
    recordings = [load_recording(r) for r in runs]
    rendered = render_recordings(recordings, video, options=options)
    return {"runs": [str(r) for r in runs],
            "backends": [r.meta.get("backend") for r in recordings],
            **video_keys(rendered), "size": rendered["size"]}


