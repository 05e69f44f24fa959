"""The camera (OpenGL conventions, numpy only), the follow path and the ground it looks at.

One camera serves the engine's picture and the overlays: :class:`Camera` gives the view and
projection matrices PyBullet's renderer takes (column-major, 16 floats) and projects world points
to pixels with the same matrices, so a CoP drawn on the image lies where the renderer would put
it. The camera keeps a fixed orientation (relative to the robot's initial heading) and only
translates, following a smoothed path of the root link: the ground under every pixel is then a
fixed offset from the eye, and the ground grid is a few numpy operations per frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Colours (RGB, 0-255).
SKY_TOP = np.array([176, 196, 222], float)
SKY_HORIZON = np.array([228, 234, 242], float)
GROUND = np.array([214, 210, 200], float)
GRID_MINOR = np.array([180, 176, 168], float)
GRID_MAJOR = np.array([120, 116, 110], float)


@dataclass(frozen=True)
class CameraSpec:
    """Where the camera looks from, relative to the robot: distances in units of the robot's
    standing root height (``None``: the defaults below), angles in degrees; azimuth 0 looks at
    the robot's front, 90 at its left side (initial heading)."""

    azimuth_deg: float = 65.0
    elevation_deg: float = 24.0
    distance: float | None = None  # m; default 3.6 x the standing root height
    fov_deg: float = 45.0
    target_height: float | None = None  # m; default 0.75 x the standing root height
    smooth_s: float = 0.6  # width of the moving average of the followed path, s
    grid_m: float = 0.1  # minor grid spacing; every 10th line is a major line


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> np.ndarray:
    """OpenGL view matrix (4, 4), row-major."""
    f = target - eye
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """OpenGL projection matrix (4, 4), row-major, vertical field of view."""
    f = 1.0 / math.tan(math.radians(fov_deg) / 2)
    return np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                     [0, 0, -1, 0]])


def column_major(m: np.ndarray) -> list[float]:
    """A row-major (4, 4) as the 16 floats, column-major, PyBullet takes."""
    return [float(x) for x in m.T.reshape(16)]


def follow_path(base_pos: np.ndarray, fps: float, smooth_s: float) -> np.ndarray:
    """Centred moving average (f, 2) of the root's ground track (edges: shorter windows)."""
    xy = np.asarray(base_pos, float)[:, :2]
    if not len(xy):
        return xy
    xy = np.where(np.isfinite(xy), xy, np.nan)
    for k in range(2):  # a frame without a pose (NaN) takes the last good one
        col = xy[:, k]
        good = np.isfinite(col)
        if not good.any():
            col[:] = 0.0
            continue
        idx = np.where(good, np.arange(len(col)), 0)
        np.maximum.accumulate(idx, out=idx)
        col[:] = col[idx]
        col[: np.argmax(good)] = col[np.argmax(good)]
    half = max(0, round(smooth_s * fps / 2))
    if half == 0:
        return xy
    c = np.cumsum(np.vstack([np.zeros((1, 2)), xy]), axis=0)
    i = np.arange(len(xy))
    lo, hi = np.maximum(i - half, 0), np.minimum(i + half + 1, len(xy))
    return (c[hi] - c[lo]) / (hi - lo)[:, None]


class Camera:
    """A camera of fixed orientation that translates with ``target``; ``width`` x ``height``."""

    def __init__(self, spec: CameraSpec, width: int, height: int, *, heading: float,
                 scale: float):
        self.spec, self.width, self.height = spec, width, height
        self.distance = spec.distance if spec.distance is not None else 3.6 * scale
        self.target_z = spec.target_height if spec.target_height is not None else 0.75 * scale
        az = heading + math.radians(spec.azimuth_deg)
        el = math.radians(spec.elevation_deg)
        self.offset = self.distance * np.array([math.cos(el) * math.cos(az),
                                                math.cos(el) * math.sin(az), math.sin(el)])
        self.near, self.far = 0.02 * self.distance, 40.0 * self.distance
        self.proj = perspective(spec.fov_deg, width / height, self.near, self.far)
        self.proj_list = column_major(self.proj)
        self._ground_rays()
        self.move(np.zeros(2))

    def move(self, xy: np.ndarray) -> None:
        """Look at ground point ``xy`` (at the target height)."""
        self.target = np.array([xy[0], xy[1], self.target_z])
        self.eye = self.target + self.offset
        self.view = look_at(self.eye, self.target, np.array([0.0, 0.0, 1.0]))
        self.view_list = column_major(self.view)
        self._pv = self.proj @ self.view

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates (k, 2) of world points (k, 3), and which lie in front (k,)."""
        p = np.asarray(points, float).reshape(-1, 3)
        clip = np.c_[p, np.ones(len(p))] @ self._pv.T
        w = clip[:, 3]
        front = w > 1e-9
        safe = np.where(front, w, 1.0)
        ndc = clip[:, :2] / safe[:, None]
        px = np.c_[(ndc[:, 0] + 1) * 0.5 * self.width, (1 - ndc[:, 1]) * 0.5 * self.height]
        return px, front

    def _ground_rays(self) -> None:
        """Per pixel: where its ray meets z = 0 relative to the eye (float32), how far the
        ground moves per pixel along x and along y (for anti-aliased lines), fog, and the sky."""
        w, h = self.width, self.height
        tan = math.tan(math.radians(self.spec.fov_deg) / 2)
        u = ((np.arange(w) + 0.5) / w * 2 - 1) * tan * w / h
        v = (1 - (np.arange(h) + 0.5) / h * 2) * tan
        uu, vv = np.meshgrid(u, v)
        view = look_at(self.offset, np.zeros(3), np.array([0.0, 0.0, 1.0]))
        rot = view[:3, :3].T  # camera axes in world: columns right, up, back
        d = (uu[..., None] * rot[:, 0] + vv[..., None] * rot[:, 1] - rot[:, 2])
        dz = d[..., 2]
        eye_z = self.offset[2] + self.target_z
        down = dz < -1e-9
        t = np.where(down, -eye_z / np.where(down, dz, -1.0), 0.0)
        rng = t * np.linalg.norm(d, axis=-1)
        self._ground = down & (rng < 30 * self.distance)
        t = np.where(self._ground, t, 0.0)
        gx, gy = t * d[..., 0], t * d[..., 1]
        self._gx, self._gy = gx.astype(np.float32), gy.astype(np.float32)

        def per_pixel(g: np.ndarray) -> np.ndarray:  # |change of g| to the next pixel, m
            du = np.abs(np.diff(g, axis=1, append=g[:, -1:]))
            dv = np.abs(np.diff(g, axis=0, append=g[-1:, :]))
            return np.maximum(np.maximum(du, dv), 1e-6).astype(np.float32)

        self._fpx, self._fpy = per_pixel(gx), per_pixel(gy)
        self._fog = np.clip((rng / self.distance - 3.0) / 20.0, 0.0, 1.0).astype(np.float32)
        self._fog[~self._ground] = 1.0
        up = np.clip(vv / tan * 0.5 + 0.5, 0, 1)[..., None]
        self._sky = np.ascontiguousarray((SKY_HORIZON * (1 - up) + SKY_TOP * up).astype(np.float32))

    def _lines(self, g: np.ndarray, fp: np.ndarray, spacing: float, width: float) -> np.ndarray:
        """Coverage (h, w) in [0, 1] of grid lines every ``spacing`` m across ``g``, about
        ``width`` pixels wide, faded out where they would be closer than a few pixels."""
        x = g * np.float32(1.0 / spacing) + np.float32(0.5)
        x -= np.floor(x)
        x -= np.float32(0.5)
        np.abs(x, out=x)  # distance to the nearest line, in spacings
        x *= np.float32(spacing)
        x /= fp  # ... in pixels
        np.subtract(np.float32(width), x, out=x)
        np.clip(x, 0.0, 1.0, out=x)
        x *= np.clip(np.float32(1.5) - fp / np.float32(0.2 * spacing), 0.0, 1.0)
        return x

    def ground(self, shade: np.ndarray | None = None, robot: np.ndarray | None = None,
               mask: np.ndarray | None = None) -> np.ndarray:
        """The frame (h, w, 3) uint8: sky, ground with its grid darkened by ``shade`` (h, w)
        where given, and the ``robot`` picture (h, w, 3) over it where ``mask`` (h, w)."""
        gx, gy = self.ground_xy()
        s = self.spec.grid_m
        minor = np.maximum(self._lines(gx, self._fpx, s, 1.0), self._lines(gy, self._fpy, s, 1.0))
        major = np.maximum(self._lines(gx, self._fpx, 10 * s, 1.6),
                           self._lines(gy, self._fpy, 10 * s, 1.6))
        out = np.empty((self.height, self.width, 3), np.uint8)
        fog = self._fog
        for c in range(3):  # planar: contiguous (h, w) operations, one channel at a time
            a = minor * np.float32(GRID_MINOR[c] - GROUND[c])
            a += np.float32(GROUND[c])
            a += major * (np.float32(GRID_MAJOR[c]) - a)
            if shade is not None:
                a *= shade
            a += fog * (self._sky[..., c] - a)
            if robot is not None:
                np.copyto(a, robot[..., c], where=mask)
            out[..., c] = a
        return out

    def ground_xy(self) -> tuple[np.ndarray, np.ndarray]:
        """Ground x, y (h, w) under each pixel (zero where a pixel sees the sky)."""
        return self._gx + np.float32(self.eye[0]), self._gy + np.float32(self.eye[1])
