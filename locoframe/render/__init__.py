"""Video of any run on any engine: record link poses and stability points during the run
(:class:`PoseRecorder`, an episode observer), render them afterwards with PyBullet's TinyRenderer
(:func:`render_recordings`), one engine or several side by side.

Importing this package imports no engine; PyBullet is imported when the first frame is drawn.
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
