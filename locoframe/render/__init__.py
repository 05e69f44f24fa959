"""Video of any run on any engine: record link poses and stability points during the run
(:class:`PoseRecorder`, an episode observer), render them afterwards with a registered renderer
(:func:`render_recordings`; :mod:`locoframe.renderer`: PyBullet's TinyRenderer by default), one
engine or several side by side.

Importing this package imports no engine: the renderer's plugin is imported when the first
scene is made.
"""

from locoframe.render.camera import CameraSpec
from locoframe.render.recording import (
    DEFAULT_FPS,
    POSES_FILE,
    PoseRecorder,
    Recording,
    load_recording,
)
from locoframe.render.video import RenderOptions, render_frame, render_recordings

__all__ = ["DEFAULT_FPS", "POSES_FILE", "CameraSpec", "PoseRecorder", "Recording",
           "RenderOptions", "load_recording", "render_frame", "render_recordings"]
