"""Frames and videos from recordings: the robot (a renderer plugin), the ground grid, soft
shadows and the overlays, one pane per recording side by side, encoded to MP4 (imageio +
imageio-ffmpeg, whose wheel carries its own ffmpeg) or GIF (Pillow).

Overlays are drawn over the picture with the camera's own matrices
(:meth:`locoframe.render.camera.Camera.project`), so they stay visible under a foot:

* the support polygon (green), the CoP (red dot), the ZMP (blue ring) and the CMP (purple
  diamond) on the ground, from the recorded snapshot of each frame (``locoframe.physics`` via the
  indicators of :mod:`locoframe.indicators.points`);
* an orange arrow ending at the point of application while a push acts, its length
  :data:`PUSH_M_PER_N` per newton;
* controller time, forward distance from the start (along the initial heading), the engine's
  name, and the fall once it has happened.

Everything here runs after a run, from its recording: never inside a sweep's workers.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from locoframe.errors import ConfigError, EngineNotInstalledError
from locoframe.render.camera import Camera, CameraSpec, follow_path
from locoframe.render.recording import Recording
from locoframe.robot import Robot, load_robot
from locoframe.rotations import yaw

#: Push arrow length per newton of push, in units of the robot's standing root height.
PUSH_M_PER_N = 0.2
#: Default pane size, pixels (even numbers: H.264 in yuv420p needs them).
DEFAULT_SIZE = (320, 240)
VIDEO_SUFFIXES = (".mp4", ".gif")
#: The default renderer: PyBullet's TinyRenderer (locoframe-pybullet).
DEFAULT_RENDERER = "tiny"
#: What a renderer needs in the environment before its engine is imported: MuJoCo chooses its
#: GL platform at import (docs/engines.md §2).
RENDERER_ENVIRONMENT = {"mujoco": {"MUJOCO_GL": "egl"}}

_COP, _ZMP, _CMP = (220, 40, 40), (30, 90, 225), (150, 60, 185)
_SUPPORT = (20, 150, 70)
_PUSH = (245, 140, 0)
_TEXT = (30, 30, 35)


@dataclass
class RenderOptions:
    """Pane size, camera and what to draw."""

    width: int = DEFAULT_SIZE[0]
    height: int = DEFAULT_SIZE[1]
    camera: CameraSpec = field(default_factory=CameraSpec)
    overlays: bool = True
    shadows: bool = True
    text: bool = True
    #: a registered renderer (:mod:`locoframe.renderer`): ``tiny`` (PyBullet's TinyRenderer, no
    #: GPU or system library) or ``mujoco`` (MuJoCo's own through EGL: docs/engines.md §2)
    renderer: str = DEFAULT_RENDERER

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            v = getattr(self, name)
            if not (isinstance(v, int) and 16 <= v <= 4096 and v % 2 == 0):
                raise ConfigError(f"{name} {v!r} must be an even number of pixels in "
                                  "[16, 4096] (H.264 needs even sizes)", field="size")


def _font(size: int) -> Any:
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: the bitmap font
        return ImageFont.load_default()


class PaneRenderer:
    """Frames of one recording; the robot's scene may be shared between panes."""

    def __init__(self, recording: Recording, robot: Robot, scene: Any, options: RenderOptions,
                 *, label: str | None = None):
        self.rec, self.robot, self.scene, self.opt = recording, robot, scene, options
        self.label = label if label is not None else str(recording.meta.get("backend", ""))
        self.scale = robot.standing_base_height()
        quat0 = recording.base_quat[0] if len(recording) else np.array([1.0, 0, 0, 0])
        self.heading = yaw(quat0)
        self.start = recording.base_pos[0] if len(recording) else np.zeros(3)
        self.camera = Camera(options.camera, options.width, options.height,
                             heading=self.heading, scale=self.scale)
        self.path = follow_path(recording.base_pos, recording.fps, options.camera.smooth_s)
        self.feet = [(robot.foot(s).link, robot.foot(s)) for s in ("left", "right")]
        self.font = _font(max(9, options.height // 22))
        self.small = _font(max(8, options.height // 28))
        self.seconds = 0.0  # wall time spent in frame()
        self.frames = 0  # frames rendered

    def __len__(self) -> int:
        return len(self.rec)

    def frame(self, i: int) -> np.ndarray:
        """Frame ``i`` (h, w, 3) uint8."""
        t0 = time.perf_counter()
        rec, cam, opt = self.rec, self.camera, self.opt
        cam.move(self.path[i])
        self.scene.pose(rec.q[i], rec.base_pos[i], rec.base_quat[i])
        rgb, mask = self.scene.image(opt.width, opt.height, cam)
        shade = self._shadow(*cam.ground_xy(), i) if opt.shadows else None
        out = cam.ground(shade, rgb, mask)
        if opt.overlays or opt.text:
            out = self._overlay(out, i)
        self.seconds += time.perf_counter() - t0
        self.frames += 1
        return out

    def _shadow(self, gx: np.ndarray, gy: np.ndarray, i: int) -> np.ndarray:
        """Soft shadows (h, w) in (0, 1]: under each sole and under the root link, computed on
        the pixel rectangle each one can reach."""
        shade = np.ones_like(gx, dtype=np.float32)
        s = self.scale
        blobs = []
        for link, foot in self.feet:
            pos, rot = self.scene.link_frame(link)
            centre = pos + rot @ np.asarray(foot.sole_center, float)
            height = max(0.0, float(centre[2]))
            ax = rot[:2, 0] / max(np.linalg.norm(rot[:2, 0]), 1e-9)
            half = np.asarray(foot.sole_size, float) / 2 + 0.3 * height
            blobs.append((centre[:2], ax, half, 0.45 * math.exp(-height / (0.2 * s))))
        base = self.rec.base_pos[i]
        if np.isfinite(base).all():
            blobs.append((base[:2], np.array([1.0, 0.0]), np.array([0.35, 0.35]) * s, 0.18))
        h, w = shade.shape
        for centre, ax, half, dark in blobs:
            r = 2.5 * float(half.max())
            corners = np.array([[centre[0] + a, centre[1] + b, 0.0]
                                for a in (-r, r) for b in (-r, r)])
            px, front = self.camera.project(corners)
            if not front.all():
                continue
            x0, y0 = np.floor(px.min(axis=0)).astype(int)
            x1, y1 = np.ceil(px.max(axis=0)).astype(int) + 1
            x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
            if x0 >= x1 or y0 >= y1:
                continue
            dx = gx[y0:y1, x0:x1] - np.float32(centre[0])
            dy = gy[y0:y1, x0:x1] - np.float32(centre[1])
            u = (dx * np.float32(ax[0]) + dy * np.float32(ax[1])) * np.float32(1 / half[0])
            v = (dy * np.float32(ax[0]) - dx * np.float32(ax[1])) * np.float32(1 / half[1])
            e = u * u + v * v
            e *= e
            e *= np.float32(-0.7)
            np.exp(e, out=e)
            e *= np.float32(-dark)
            e += np.float32(1.0)
            shade[y0:y1, x0:x1] *= e
        return shade

    def _overlay(self, frame: np.ndarray, i: int) -> np.ndarray:
        from PIL import Image, ImageDraw

        rec, cam, opt = self.rec, self.camera, self.opt
        img = Image.fromarray(frame)
        draw = ImageDraw.Draw(img, "RGBA")
        r = max(2.5, opt.height / 80)
        if opt.overlays and rec.meta.get("overlays", True):
            hull = rec.hull(i)
            if len(hull) >= 2:
                px, front = cam.project(np.c_[hull, np.zeros(len(hull))])
                if front.all():
                    pts = [tuple(p) for p in px]
                    if len(pts) >= 3:
                        draw.polygon(pts, fill=(*_SUPPORT, 70))
                    draw.line([*pts, pts[0]], fill=(*_SUPPORT, 235), width=2)
            for point, colour, shape in ((rec.cop[i], _COP, "dot"), (rec.zmp[i], _ZMP, "ring"),
                                         (rec.cmp[i], _CMP, "diamond")):
                if not np.isfinite(point).all():
                    continue
                px, front = cam.project(np.array([point[0], point[1], 0.0]))
                if not front[0]:
                    continue
                x, y = px[0]
                if shape == "dot":
                    draw.ellipse((x - r, y - r, x + r, y + r), fill=(*colour, 255))
                elif shape == "ring":
                    q = r * 1.5
                    draw.ellipse((x - q, y - q, x + q, y + q), outline=(*colour, 255), width=2)
                else:
                    q = r * 1.3
                    draw.polygon([(x, y - q), (x + q, y), (x, y + q), (x - q, y)],
                                 fill=(*colour, 230))
            force = rec.push_force[i]
            mag = float(np.linalg.norm(force))
            if mag > 0:
                head = rec.push_point[i]
                tail = head - force / mag * PUSH_M_PER_N * self.scale * mag
                px, front = cam.project(np.array([tail, head]))
                if front.all():
                    self._arrow(draw, px[0], px[1], max(2, opt.height // 90))
                    draw.text(tuple(px[0] + np.array([3.0, -14.0])), f"{mag:.1f} N",
                              fill=(*_PUSH, 255), font=self.small)
        if opt.text:
            self._text(draw, i)
            legend, at = self._legend()
            img.paste(legend, at, legend)
        return np.asarray(img)

    def _arrow(self, draw: Any, tail: np.ndarray, head: np.ndarray, width: int) -> None:
        d = head - tail
        n = float(np.hypot(*d))
        if n < 1:
            return
        u = d / n
        size = min(0.4 * n, 4.0 * width + 4)
        base = head - u * size
        perp = np.array([-u[1], u[0]]) * size * 0.5
        draw.line([tuple(tail), tuple(base)], fill=(*_PUSH, 255), width=width)
        draw.polygon([tuple(head), tuple(base + perp), tuple(base - perp)], fill=(*_PUSH, 255))

    def _text(self, draw: Any, i: int) -> None:
        rec, opt = self.rec, self.opt
        t = float(rec.t[i])
        pos = rec.base_pos[i]
        c, s = math.cos(self.heading), math.sin(self.heading)
        d = pos[:2] - self.start[:2]
        forward = c * d[0] + s * d[1]
        pad = max(3, opt.height // 60)
        draw.text((pad, pad), f"t {t:5.2f} s   x {forward:+.3f} m", fill=(*_TEXT, 255),
                  font=self.font)
        fell = rec.fall_time_s
        if fell is not None and i == len(rec) - 1:
            draw.text((pad, pad + opt.height // 14), f"fell at {fell:.2f} s",
                      fill=(200, 20, 20, 255), font=self.font)

    def _legend(self) -> tuple[Any, tuple[int, int]]:
        """The pane's static text (the engine's name, the legend) as one RGBA image covering
        the pane, drawn once."""
        if getattr(self, "_legend_img", None) is None:
            from PIL import Image, ImageDraw

            opt = self.opt
            layer = Image.new("RGBA", (opt.width, opt.height), (0, 0, 0, 0))
            draw = ImageDraw.Draw(layer)
            pad = max(3, opt.height // 60)
            if self.label:
                box = draw.textbbox((0, 0), self.label, font=self.font)
                draw.text((opt.width - pad - (box[2] - box[0]), pad), self.label,
                          fill=(*_TEXT, 255), font=self.font)
            if opt.overlays and self.rec.meta.get("overlays", True):
                x, y = pad, opt.height - pad - opt.height // 24
                r = max(2.5, opt.height / 90)
                for name, colour in (("CoP", _COP), ("ZMP", _ZMP), ("CMP", _CMP),
                                     ("support", _SUPPORT)):
                    draw.ellipse((x, y + 1, x + 2 * r, y + 1 + 2 * r), fill=(*colour, 255))
                    draw.text((x + 2 * r + 2, y - 2), name, fill=(*_TEXT, 255), font=self.small)
                    x += 2 * r + 6 + draw.textlength(name, font=self.small)
            box = layer.getbbox() or (0, 0, 1, 1)
            self._legend_img, self._legend_at = layer.crop(box), (box[0], box[1])
        return self._legend_img, self._legend_at


class Scenes:
    """One scene per robot spec, made by the registered renderer ``renderer`` (a plugin kind:
    :mod:`locoframe.renderer`) and shared by the panes that show that robot."""

    def __init__(self, renderer: str = DEFAULT_RENDERER) -> None:
        from locoframe.registry import get_registry

        self.renderer = renderer
        self._maker = get_registry().get("renderers", renderer)()
        self._scenes: dict[str, Any] = {}

    def get(self, robot: Robot) -> Any:
        key = str(robot.spec_path)
        if key not in self._scenes:
            self._scenes[key] = self._maker.scene(robot)
        return self._scenes[key]

    def close(self) -> None:
        for scene in self._scenes.values():
            scene.close()
        self._scenes.clear()
        self._maker.close()


def recording_robot(rec: Recording) -> Robot:
    """The installed robot a recording names (``meta.robot``). The spec path the recording
    also stores is not followed: a recording is untrusted input (docs/security.md §1)."""
    from locoframe.registry import get_registry

    name = str(rec.meta.get("robot"))
    robots = get_registry().robots()
    if name not in robots:
        raise ConfigError(f"the recording's robot {name!r} is not installed (installed: "
                          f"{', '.join(sorted(robots))}); install its package "
                          "(pip install -e DIR of 'locoframe robot init') to render it",
                          field="meta.robot")
    robot = load_robot(robots[name])
    joints, own = list(rec.meta.get("joint_names", robot.joint_names)), list(robot.joint_names)
    if joints != own:
        raise ConfigError(f"the recording's {len(joints)} joints are not robot {robot.name!r}'s "
                          f"{len(own)} in its order (first: {joints[:1]} vs {own[:1]})",
                          field="meta.joint_names")
    return robot


def side_by_side(panes: Sequence[PaneRenderer], stride: int = 1) -> Iterator[np.ndarray]:
    """Frames 0, stride, 2 stride, ... with the panes next to each other; a shorter recording
    (a fall) holds its last frame. Every recording must have the same frame rate."""
    rates = {round(p.rec.fps, 9) for p in panes}
    if len(rates) > 1:
        raise ConfigError(f"recordings with different frame rates ({sorted(rates)}) cannot be "
                          "shown side by side", field="fps")
    n = max(len(p) for p in panes)
    cache: dict[int, np.ndarray] = {}
    for i in range(0, n, stride):
        row = []
        for k, pane in enumerate(panes):
            j = min(i, len(pane) - 1)
            if j < i and k in cache:
                row.append(cache[k])
                continue
            frame = pane.frame(j)
            cache[k] = frame
            row.append(frame)
        if len(row) == 1:
            yield row[0]
            continue
        frame = np.concatenate(row, axis=1)
        for k in range(1, len(row)):  # a thin line between panes
            frame[:, k * row[0].shape[1]] = 90
        yield frame


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float) -> int:
    """Encode ``frames`` (h, w, 3) uint8 to ``path`` (.mp4: H.264, yuv420p; .gif); returns the
    number of frames written."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in VIDEO_SUFFIXES:
        raise ConfigError(f"video file {str(path)!r}: expected a {' or '.join(VIDEO_SUFFIXES)} "
                          "file name", field="video")
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".gif":
        return _write_gif(path, frames, fps)
    try:
        import imageio.v2 as imageio
    except ImportError as exc:
        raise EngineNotInstalledError("MP4 output needs imageio and imageio-ffmpeg: "
                                      "pip install 'locoframe[video]'") from exc
    count = 0
    writer = imageio.get_writer(str(path), format="FFMPEG", mode="I", fps=fps, codec="libx264",
                                pixelformat="yuv420p", macro_block_size=2, quality=7,
                                ffmpeg_log_level="error")
    try:
        for frame in frames:
            writer.append_data(frame)
            count += 1
    finally:
        writer.close()
    return count


def gif_stride(fps: float) -> int:
    """Every how many frames a GIF keeps one: at most 25 per second (browsers slow faster GIFs
    down)."""
    return max(1, math.ceil(fps / 25.0 - 1e-9))


def _write_gif(path: Path, frames: Iterable[np.ndarray], fps: float) -> int:
    """GIF through Pillow (an adaptive palette per frame), ``fps`` frames per second."""
    from PIL import Image

    images = [Image.fromarray(f).quantize(colors=128, method=Image.Quantize.MEDIANCUT)
              for f in frames]
    if not images:
        raise ConfigError("no frames to write", field="video")
    images[0].save(path, save_all=True, append_images=images[1:], loop=0,
                   duration=round(1000 / fps), optimize=False)
    return len(images)


def render_recordings(recordings: Sequence[Recording], path: str | Path, *,
                      options: RenderOptions | None = None,
                      labels: Sequence[str] | None = None) -> dict[str, Any]:
    """Render one recording, or several side by side, to ``path``; returns frames, size,
    frame rate and the measured render cost per frame (ms, encoding excluded)."""
    if not recordings:
        raise ConfigError("nothing to render: no recording given", field="runs")
    options = options or RenderOptions()
    empty = [k for k, r in enumerate(recordings) if len(r) == 0]
    if empty:
        raise ConfigError(f"recording {empty[0]} has no frames", field="runs")
    scenes = Scenes(options.renderer)
    try:
        panes = []
        for k, rec in enumerate(recordings):
            robot = recording_robot(rec)
            panes.append(PaneRenderer(rec, robot, scenes.get(robot), options,
                                      label=None if labels is None else labels[k]))
        fps = recordings[0].fps
        stride = gif_stride(fps) if Path(path).suffix.lower() == ".gif" else 1
        wall = time.perf_counter()
        count = write_video(path, side_by_side(panes, stride), fps / stride)
        wall = time.perf_counter() - wall
    finally:
        scenes.close()
    rendered = sum(p.frames for p in panes)
    render_s = sum(p.seconds for p in panes)
    return {"video": str(path), "frames": count, "fps": fps / stride,
            "size": [options.width * len(panes), options.height], "panes": len(panes),
            "render_ms_per_frame": 1000 * render_s / max(rendered, 1),
            "wall_s": wall}


def render_frame(recording: Recording, i: int = -1, *,
                 options: RenderOptions | None = None) -> np.ndarray:
    """One frame (h, w, 3) uint8 of a recording (default: the last)."""
    options = options or RenderOptions()
    scenes = Scenes(options.renderer)
    try:
        robot = recording_robot(recording)
        pane = PaneRenderer(recording, robot, scenes.get(robot), options)
        return pane.frame(i % len(recording))
    finally:
        scenes.close()


class LiveRenderer:
    """Frames of a running simulation, one at a time (a Gymnasium env's ``render()``): the
    camera follows the root with an exponential filter of ``options.camera.smooth_s``."""

    def __init__(self, robot: Robot, options: RenderOptions | None = None, *,
                 label: str = "", fps: float = 30.0):
        self.robot, self.options, self.label, self.fps = robot, options or RenderOptions(), \
            label, fps
        self._scenes = Scenes(self.options.renderer)
        self.scene = self._scenes.get(robot)
        self._pane: PaneRenderer | None = None
        self._xy: np.ndarray | None = None

    def reset(self, first: Recording) -> None:
        """A new episode starting from the (one-frame) recording ``first``."""
        self._pane = PaneRenderer(first, self.robot, self.scene, self.options, label=self.label)
        self._xy = None

    def frame(self, rec: Recording, dt: float) -> np.ndarray:
        """The picture of the one-frame recording ``rec``, ``dt`` s after the previous one."""
        if self._pane is None:
            self.reset(rec)
        pane = self._pane
        pane.rec = rec
        xy = rec.base_pos[0, :2]
        if not np.isfinite(xy).all():
            xy = self._xy if self._xy is not None else np.zeros(2)
        if self._xy is None:
            self._xy = xy.copy()
        else:
            a = min(1.0, dt / max(self.options.camera.smooth_s / 2, 1e-9))
            self._xy = self._xy + a * (xy - self._xy)
        pane.path = self._xy[None, :]
        return pane.frame(0)

    def close(self) -> None:
        """Release the renderer's scenes."""
        self._scenes.close()
