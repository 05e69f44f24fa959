"""Recording a run for replay: root pose, joint angles, link frames and the stability points at a
fixed frame rate, taken by an episode observer while the run goes on; stored with the run
(``poses.npz``) and rendered afterwards (:mod:`locoframe.render.video`), never during it.

The observer reads the full snapshot only at frame steps (30 per simulated second by default,
one step in 33 at dt = 1 ms): ``prepare_snapshot()`` before the step, ``snapshot()`` after it, so
each frame describes the state at the *start* of its step (docs/timing.md §1), at controller time
``t = k dt``. Without overlays it reads only ``base_pose`` and ``joint_state``.

Nothing here imports an engine: a recording made on any backend replays on the renderer.
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from locoframe.analysis.support_polygon import convex_hull
from locoframe.backend import GRAVITY, Backend
from locoframe.controller import Controller
from locoframe.errors import ConfigError
from locoframe.execution.files import write_atomic
from locoframe.indicators.points import CMP, LOAD_FRACTION, ZMP, CoPContacts
from locoframe.observer import Needs, Observer
from locoframe.physics import com
from locoframe.render.recording_check import FORMAT, SHAPES, read_recording_file
from locoframe.robot import Robot

#: Frames per simulated second unless told otherwise.
DEFAULT_FPS = 30.0
#: File name of the recording inside a run folder.
POSES_FILE = "poses.npz"


@dataclass
class Recording:
    """Frames of one run. Shapes: f frames, nj joints, n bodies; world frame, SI units.

    Point overlays (``com``, ``cop``, ``zmp``, ``cmp``) are NaN where undefined (in flight, or
    recorded without overlays). The loaded contact points of frame i (normal force above
    :data:`~locoframe.indicators.points.LOAD_FRACTION` of the weight) are
    ``support_xy[support_start[i]:support_start[i + 1]]``; their convex hull, the support
    polygon, is :meth:`hull` (computed when drawn, not during the run). ``push_force`` is the
    sum of the external forces acting during the frame's step (zero: no push) and
    ``push_point`` the point of the first of them.
    """

    meta: dict[str, Any]  # backend, robot, robot_spec, fps, dt, body_names, joint_names, ...
    t: np.ndarray  # (f,) controller time, s
    base_pos: np.ndarray  # (f, 3) root link origin
    base_quat: np.ndarray  # (f, 4) wxyz
    q: np.ndarray  # (f, nj) joint convention, role order
    link_pos: np.ndarray  # (f, n, 3) link frame origins (NaN without overlays)
    link_rot: np.ndarray  # (f, n, 3, 3)
    com: np.ndarray  # (f, 3)
    cop: np.ndarray  # (f, 2)
    zmp: np.ndarray  # (f, 2)
    cmp: np.ndarray  # (f, 2)
    support_xy: np.ndarray  # (c, 2) loaded contact points, all frames
    support_start: np.ndarray  # (f + 1,) int
    push_force: np.ndarray  # (f, 3) N
    push_point: np.ndarray  # (f, 3)
    fall_time_s: float | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.t)

    @property
    def fps(self) -> float:
        """Frames per simulated second."""
        return float(self.meta["fps"])

    def hull(self, i: int) -> np.ndarray:
        """Support polygon (h, 2) of frame ``i``, CCW (empty in flight)."""
        return convex_hull(self.support_xy[self.support_start[i]:self.support_start[i + 1]])

    def save(self, path: str | Path) -> Path:
        """Write ``path`` (``.npz``, compressed), atomically (a temporary file renamed)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {**self.meta, "format": FORMAT, "fall_time_s": self.fall_time_s}
        arrays = {k: getattr(self, k) for k in _ARRAYS}
        buf = io.BytesIO()
        np.savez_compressed(buf, meta=np.array(json.dumps(meta)), **arrays)
        write_atomic(path, buf.getvalue())
        return path


_ARRAYS = tuple(SHAPES)


def load_recording(path: str | Path) -> Recording:
    """A recording written by :meth:`Recording.save`; ``path`` may be a run folder."""
    path = Path(path)
    if path.is_dir():
        path = path / POSES_FILE
    if not path.is_file():
        raise ConfigError(f"no recorded poses at {str(path)!r}: record the run with "
                          "'locoframe walk --out DIR' (it writes poses.npz there)")
    meta, arrays = read_recording_file(path)
    return Recording(meta=meta, fall_time_s=meta.get("fall_time_s"), **arrays)


class PoseRecorder(Observer):
    """Episode observer: one frame every ``1 / fps`` simulated seconds, from step 0 on; it
    plans its steps and counts its quiet ones (:class:`~locoframe.observer.Needs`).

    ``overlays=False`` reads only the root pose and joint angles (no snapshot): enough to show
    the robot, not the CoP/ZMP/CMP, support polygon or pushes.
    """

    needs = Needs(plan=True, quiet=True)

    def __init__(self, robot: Robot, backend: Backend, *, fps: float = DEFAULT_FPS,
                 overlays: bool = True):
        if not (math.isfinite(fps) and fps > 0):
            raise ConfigError(f"frame rate {fps!r} must be a positive number of frames per s",
                              field="fps")
        self.robot, self.backend, self.overlays = robot, backend, overlays
        self.dt = backend.dt
        self.fps = fps
        self._every = 1.0 / fps
        self._indicators = point_indicators(robot, backend.body_names)
        self._f_min = LOAD_FRACTION * robot.mass * GRAVITY
        self._rows: list[dict[str, Any]] = []
        self._next_k = 0
        self._frame = 0
        self._due = False

    def _k(self, t: float) -> int:
        return round(t / self.dt)

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Ask for a snapshot of a frame step."""
        self._due = self._k(t) >= self._next_k
        if self._due and self.overlays:
            backend.prepare_snapshot()

    def plan(self, t: float, controller: Controller) -> bool:
        """``before_step`` without the backend (the rollout plans): is this a frame step?"""
        self._due = self._k(t) >= self._next_k
        return self._due

    def before_step_planned(self, backend: Backend) -> None:
        """The backend half of ``before_step`` for a frame step."""
        if self.overlays:
            backend.prepare_snapshot()

    def skip_step(self) -> None:
        """A step that is not a frame step ran without the step loop."""

    def quiet(self, ts: np.ndarray, phases: np.ndarray) -> int:
        """How many of the coming steps (times ``ts`` (m,)) are not frame steps."""
        due = np.flatnonzero(np.round(ts / self.dt) >= self._next_k)
        return int(due[0]) if due.size else len(ts)

    def skip_quiet(self, ts: np.ndarray, phases: np.ndarray) -> None:
        """Steps that :meth:`quiet` counted: no frame."""
        self._due = False

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Record the frame (the state at the start of the step just taken)."""
        if not self._due:
            return
        self._due = False
        self._frame += 1
        self._next_k = round(self._frame * self._every / self.dt)
        if self.overlays:
            self._rows.append(self._from_snapshot(t, backend))
        else:
            pos, quat = backend.base_pose()  # after the step: at most one dt late
            self._rows.append({"t": t, "base_pos": pos.copy(), "base_quat": quat.copy(),
                               "q": backend.joint_state()[0].copy()})

    def _from_snapshot(self, t: float, backend: Backend) -> dict[str, Any]:
        return frame_row(t, backend.snapshot(), self.robot, self._indicators, self._f_min)

    def recording(self, *, fall_time_s: float | None = None,
                  meta: dict[str, Any] | None = None) -> Recording:
        """The frames so far as a :class:`Recording`."""
        return recording_from_rows(self._rows, self.robot, self.backend, fps=self.fps,
                                   overlays=self.overlays, fall_time_s=fall_time_s, meta=meta)


def point_indicators(robot: Robot, body_names: tuple[str, ...]) -> list[Any]:
    """The CoP, ZMP and CMP indicators (:mod:`locoframe.indicators.points`), reset."""
    out = [CoPContacts(), ZMP(), CMP()]
    for ind in out:
        ind.reset(robot, body_names)
    return out


def frame_row(t: float, snap: Any, robot: Robot, indicators: list[Any], f_min: float
              ) -> dict[str, Any]:
    """One frame from a snapshot: poses, CoM, CoP, ZMP, CMP, the contact points with a normal
    force above ``f_min`` (N), the external force."""
    cop, zmp, cmp = (ind.measure(snap, robot, {}) for ind in indicators)
    c = snap.contacts
    fn = (c.force * c.normal).sum(axis=1) if len(c.body) else np.zeros(0)
    e = snap.external
    force = e.force.sum(axis=0) if len(e.body) else np.zeros(3)
    point = e.point[0] if len(e.body) else np.zeros(3)
    return {"t": t, "base_pos": snap.base_pos.copy(), "base_quat": snap.base_quat.copy(),
            "q": np.array(snap.q), "link_pos": snap.link_pos, "link_rot": snap.link_rot,
            "com": com(snap), "cop": np.asarray(cop, float), "zmp": np.asarray(zmp, float),
            "cmp": np.asarray(cmp, float), "support": c.position[fn > f_min, :2],
            "push_force": force, "push_point": np.array(point, float)}


def recording_from_rows(rows: list[dict[str, Any]], robot: Robot, backend: Backend, *,
                        fps: float, overlays: bool, fall_time_s: float | None = None,
                        meta: dict[str, Any] | None = None) -> Recording:
    """A :class:`Recording` of frame rows (:func:`frame_row`, or poses only)."""
    n = len(backend.body_names)
    f, nj = len(rows), len(robot.joint_names)
    nan3 = np.full(3, np.nan)
    nan2 = np.full(2, np.nan)

    def stack(key: str, empty: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
        if not rows:
            return np.zeros((0, *shape))
        values = [r.get(key) for r in rows]
        return np.array([empty if v is None else v for v in values],
                        dtype=float).reshape(f, *shape)

    support = [r.get("support", np.zeros((0, 2))) for r in rows]
    starts = np.concatenate([[0], np.cumsum([len(h) for h in support])]).astype(np.int64)
    info = {"backend": backend.name, "engine": backend.describe(),
            "robot": robot.name, "robot_spec": str(robot.spec_path),
            "fps": fps, "dt": backend.dt, "overlays": overlays,
            "body_names": list(backend.body_names),
            "joint_names": list(robot.joint_names),
            "feet": [robot.foot(s).link for s in ("left", "right")],
            "torso_link": robot.spec.torso_link, **(meta or {})}
    return Recording(
        meta=info, t=np.array([r["t"] for r in rows], float),
        base_pos=stack("base_pos", nan3, (3,)), base_quat=stack("base_quat", np.zeros(4), (4,)),
        q=stack("q", np.zeros(nj), (nj,)),
        link_pos=stack("link_pos", np.full((n, 3), np.nan), (n, 3)),
        link_rot=stack("link_rot", np.full((n, 3, 3), np.nan), (n, 3, 3)),
        com=stack("com", nan3, (3,)), cop=stack("cop", nan2, (2,)),
        zmp=stack("zmp", nan2, (2,)), cmp=stack("cmp", nan2, (2,)),
        support_xy=(np.concatenate(support).reshape(-1, 2) if support else np.zeros((0, 2))),
        support_start=starts, push_force=stack("push_force", np.zeros(3), (3,)),
        push_point=stack("push_point", np.zeros(3), (3,)), fall_time_s=fall_time_s)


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
