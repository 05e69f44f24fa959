"""``locoframe/Walk-v0``: a biped walking on any engine, as a Gymnasium environment.

One env step is ``control_dt`` of simulated time (default 0.02 s: 20 physics steps at the
default 1 ms) of the run's episode (:class:`locoframe.run.Episode`, its ``step`` plan): the
env's controller gives the agent's targets (residual mode: the gait's plus the residual), then
the target filter, pushes, step, fall check. With a zero residual the env walks the same walk
as ``locoframe walk`` with the same seed, step for step (tests/test_gym.py).

Action (``Box(-1, 1, (n,), float32)``, n = the robot's roles in role order):

* ``controller=None`` (default): joint position targets, role convention, normalised to the
  joint ranges: ``target = mid + a * half_range`` per role, held for the env step (the target
  filter still rate-limits them as on every run);
* ``controller="sine"`` or ``"cpg"``: a residual on that gait's targets, evaluated every physics
  step: ``target = gait(t) + residual_scale * a * half_range``.

Observation (``Box``, float32, only what the robot's own sensors measure, read at the end of the
env step; bounds in :data:`OBS_LIMITS`, values clipped to them): joint angles (n) and
velocities (n), role order and convention; the eight foot load sensors (left front-left,
front-right, back-left, back-right, then right), N; the torso IMU: orientation (4, wxyz), gyro
(3, rad/s, torso frame), specific force (3, m/s², torso frame, velocity differenced over the env
step). ``env.unwrapped.observation_names`` names every entry.

Reward, per env step (weights in :class:`RewardWeights`):
``forward * v_forward + alive - action * mean(a²) - fall * [fell this step]``, v_forward the
root's displacement along the initial heading over the step divided by ``control_dt`` (m/s).
``info["reward_terms"]`` has each term.

Termination: the robot's fall criterion (:class:`~locoframe.run.FallCheck`,
checked after every physics step), the engine diverging, or an action with a NaN or Inf entry
(not stepped: the engine never sees it); the last two set ``info["diverged"]`` (the reason)
and pay the fall term, the action term counting a non-finite entry as |a| = 1, so the reward
stays finite. Truncation: ``duration_s`` of controller time.

``info``: ``t`` (controller time, s), ``forward_m``, ``lateral_m`` (from the start),
``pushes`` (the perturbations' log so far), ``reward_terms``; after ``reset`` also
``episode_seed``. With ``indicator_every=N`` (N >= 1), every N-th env step also carries the
stability indicators ``cop``, ``zmp``, ``cmp`` (ground points, m, world frame) and
``support_margin`` (signed distance of each to the support polygon, m, positive inside),
measured on the snapshot of that env step's last physics step (N = 5: 10 Hz at the default
``control_dt``, about the rate ``walk --out`` samples at). The default, 0, reads no snapshot:
one costs 0.5 to 1 ms, a quarter to a half of an env step's physics on MuJoCo
(``benchmarks/bench_gym.py``).

Seeding follows Gymnasium: ``reset(seed=s)`` seeds ``self.np_random``; each reset draws an
episode seed from it, and the episode is :func:`locoframe.run.run`'s with that seed
(controller and perturbation generators spawned from it the same way).

``render_mode="rgb_array"``: :class:`~locoframe.render.video.LiveRenderer` (the default
renderer, the same picture as ``walk --video``), ``render_size`` pixels.
"""

from __future__ import annotations

import copy
import math
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from pydantic import BaseModel, ConfigDict, Field

from locoframe.analysis.support_polygon import signed_distances, support_polygon
from locoframe.backend import GRAVITY
from locoframe.backend_core import MAX_ROOT_SPEED, MAX_SPEED
from locoframe.config import validate
from locoframe.controller import Controller, Observation
from locoframe.errors import ConfigError
from locoframe.indicators.points import LOAD_FRACTION
from locoframe.observer import Observer
from locoframe.perturbation import Perturbation
from locoframe.registry import get_registry
from locoframe.render.recording import frame_row, point_indicators, recording_from_rows
from locoframe.robot import Robot
from locoframe.rotations import yaw
from locoframe.run import Episode, place_standing
from locoframe.sensors import RobotSensors
from locoframe.session import Session, make_controller, resolve_gait

#: Observation bounds per block (low, high): beyond them a reading is clipped. Joint speeds
#: and the gyro cannot pass them without the divergence rule ending the episode first
#: (docs/engines.md §1).
OBS_LIMITS = {"q": (-2 * math.pi, 2 * math.pi), "qd": (-MAX_SPEED, MAX_SPEED),
              "foot_loads": (0.0, 1.0e4), "orientation": (-1.0, 1.0),
              "gyro": (-MAX_ROOT_SPEED, MAX_ROOT_SPEED), "accel": (-1.0e4, 1.0e4)}


class EnvOptions(BaseModel):
    """The env's numbers; each field's description says what is allowed."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    control_dt: float = Field(gt=0, description="a finite number of seconds, at least the "
                              "physics step")
    duration_s: float = Field(gt=0, description="a finite number of seconds > 0 (controller "
                              "time)")
    settle_s: float = Field(ge=0, description="a finite number of seconds >= 0")
    residual_scale: float = Field(ge=0, description="a finite number >= 0")
    indicator_every: int = Field(ge=0, strict=True, description="an integer >= 0 (env steps "
                                 "between indicator readings; 0: none)")


def _options(**values: Any) -> EnvOptions:
    """The env's numbers validated; an error names the field, the value and what is allowed."""
    try:
        return validate(EnvOptions, values)
    except ConfigError as exc:
        allowed = EnvOptions.model_fields[exc.field].description if exc.field else None
        raise ConfigError(f"{exc.reason}; allowed: {allowed}", field=exc.field) from None


class RewardWeights(BaseModel):
    """The reward's weights (documented in the module docstring)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    forward: float = 10.0  # per m/s of forward root velocity
    alive: float = 0.05  # per env step not fallen
    action: float = 0.01  # per unit of mean squared action
    fall: float = 1.0  # once, on the step the robot falls (or the engine diverges)


def _perturbations(spec: Any) -> list[Perturbation]:
    """``None``, a registered name, ``{"name": ..., **params}``, an instance, or a list."""
    if spec is None:
        return []
    if isinstance(spec, (list, tuple)):
        return [p for s in spec for p in _perturbations(s)]
    if isinstance(spec, Perturbation):
        return [spec]
    reg = get_registry()
    if isinstance(spec, str):
        return [reg.get("perturbations", spec)()]
    if isinstance(spec, dict) and "name" in spec:
        params = {k: v for k, v in spec.items() if k != "name"}
        return [reg.get("perturbations", spec["name"])(params)]
    raise ConfigError(f"perturbation {spec!r}: expected a name, {{'name': ..., params}}, a "
                      "Perturbation or a list of them", field="perturbation")


class AgentTargets(Controller):
    """The env's controller, closed loop: the agent's role targets ``role`` (set before each
    env step), or in residual mode the gait controller's targets plus ``residual``."""

    name = "agent"

    def __init__(self, gait: Controller | None):
        super().__init__({})
        self.gait = gait
        self.role: np.ndarray | None = None
        self.residual: np.ndarray | None = None

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Reset the gait controller (residual mode)."""
        self._buf = np.empty(len(robot.roles))
        if self.gait is not None:
            self.gait.reset(robot, rng, dt=dt, q0=q0)

    def step(self, t: float, obs: Observation) -> np.ndarray:
        """The agent's targets, or the gait's plus the residual."""
        if self.gait is None:
            return self.role  # type: ignore[return-value] - set by the env before stepping
        return np.add(self.gait.step(t, obs), self.residual, out=self._buf)

    def state(self) -> dict[str, float]:
        """The gait controller's state (residual mode)."""
        return self.gait.state() if self.gait is not None else {}

    def phase(self) -> float:
        """The gait controller's phase (residual mode), else NaN."""
        return self.gait.phase() if self.gait is not None else math.nan


class _SnapshotAt(Observer):
    """Prepares the snapshot of the physics step that starts at controller time ``at``."""

    at = -1.0

    def before_step(self, t: float, backend: Any, controller: Controller) -> None:
        """Prepare the snapshot of the chosen step."""
        if t == self.at:
            backend.prepare_snapshot()


class WalkEnv(gym.Env):
    """The walking robot as a Gymnasium env (see the module docstring)."""

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, backend: str = "mujoco", robot: str = "hoap2", gait: str | None = None,
                 controller: str | None = None, perturbation: Any = None, *,
                 controller_params: dict[str, Any] | None = None,
                 backend_settings: dict[str, Any] | None = None, control_dt: float = 0.02,
                 duration_s: float = 20.0, settle_s: float = 0.5, residual_scale: float = 0.2,
                 reward_weights: dict[str, float] | None = None, indicator_every: int = 0,
                 render_mode: str | None = None, render_size: tuple[int, int] = (320, 240)):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode {render_mode!r}; allowed: None or 'rgb_array'",
                              field="render_mode")
        self.render_mode = render_mode
        opts = _options(control_dt=control_dt, duration_s=duration_s, settle_s=settle_s,
                        residual_scale=residual_scale, indicator_every=indicator_every)
        self.session = Session(backend, robot, backend_settings)
        self.robot, self.backend = self.session.robot, self.session.backend
        r, b = self.robot, self.backend
        self.dt = b.dt
        self.frame_skip = round(opts.control_dt / self.dt)
        if self.frame_skip < 1:
            self.session.close()
            raise ConfigError(f"control_dt {control_dt!r} s is below the physics step "
                              f"{self.dt!r} s; allowed: at least the physics step",
                              field="control_dt")
        self.control_dt = self.frame_skip * self.dt
        self.n_steps = round(opts.duration_s / self.dt)
        self.settle_s, self.residual_scale = opts.settle_s, opts.residual_scale
        self.weights = RewardWeights.model_validate(reward_weights or {})
        self.indicator_every = opts.indicator_every
        # controller (residual mode) and its gait
        self.controller = None
        self.gait_name = None
        if controller is not None:
            self.gait_name, sine = resolve_gait(r, gait)
            self.controller = make_controller(controller, r, sine, controller_params)
        elif gait is not None or controller_params:
            raise ConfigError("gait and controller_params need a controller (the residual "
                              "mode): controller='sine' or 'cpg'", field="controller")
        self.perturbations = _perturbations(perturbation)
        # action: role targets normalised to the joint ranges (role convention)
        lo, hi = r.sign * r.joint_lower, r.sign * r.joint_upper
        self._lo, self._hi = np.minimum(lo, hi), np.maximum(lo, hi)
        self._mid, self._half = (self._lo + self._hi) / 2, (self._hi - self._lo) / 2
        nj = len(r.roles)
        self.action_space = spaces.Box(-1.0, 1.0, (nj,), np.float32)
        blocks = [("q", nj), ("qd", nj), ("foot_loads", 8), ("orientation", 4), ("gyro", 3),
                  ("accel", 3)]
        low = np.concatenate([np.full(k, OBS_LIMITS[name][0]) for name, k in blocks])
        high = np.concatenate([np.full(k, OBS_LIMITS[name][1]) for name, k in blocks])
        self.observation_space = spaces.Box(low.astype(np.float32), high.astype(np.float32),
                                            dtype=np.float32)
        self._obs_low64 = self.observation_space.low.astype(float)
        self._obs_high64 = self.observation_space.high.astype(float)
        self._obs_buf = np.empty(self.observation_space.shape)
        self._sign = r.sign
        sides = [f"{s}_{c}" for s in ("left", "right")
                 for c in ("front_left", "front_right", "back_left", "back_right")]
        self.observation_names = (
            [f"q.{role}" for role in r.roles] + [f"qd.{role}" for role in r.roles]
            + [f"load.{s}" for s in sides] + [f"imu.orientation.{c}" for c in "wxyz"]
            + [f"imu.gyro.{c}" for c in "xyz"] + [f"imu.accel.{c}" for c in "xyz"])
        self._indicators = point_indicators(r, b.body_names)
        self._f_min = LOAD_FRACTION * r.mass * GRAVITY
        self._renderer = None
        self._render_size = render_size
        self._k = 0
        self._done = True
        self._row: dict[str, Any] | None = None
        place_standing(b, r)  # a pose for render() before the first reset

    # -- Gymnasium API ------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Stand, settle ``settle_s``, start the controller and perturbations."""
        super().reset(seed=seed)
        episode_seed = int(self.np_random.integers(2**63 - 1))
        r, b = self.robot, self.backend
        self.diverged: str | None = None
        self._agent = AgentTargets(self.controller)
        self._snap = _SnapshotAt()
        observers = [self._snap] if self.indicator_every > 0 or self.render_mode else []
        self._episode = Episode(b, r, self._agent, perturbations=self.perturbations,
                                observers=observers)
        failed = self._episode.start(seed=episode_seed, settle_s=self.settle_s)
        if failed is not None:  # nothing to walk from
            raise ConfigError(f"the robot does not stand on {b.name}: {failed.diverged}")
        self._start, quat0 = self._episode.start_pose
        self._start = self._start.copy()
        heading = yaw(quat0)
        self._cos, self._sin = math.cos(heading), math.sin(heading)
        self._sensors = RobotSensors(b, r)  # the policy's view (its own IMU differencing)
        self._k = 0
        self._env_steps = 0
        self._done = False
        self._forward = self._lateral = 0.0
        self._row = None
        self._start_row = self._pose_row()
        if self._renderer is not None:
            self._renderer.reset(self._frame_recording(self._start_row))
        return self._observation(), {"t": 0.0, "forward_m": 0.0, "lateral_m": 0.0,
                                     "episode_seed": episode_seed}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """``control_dt`` of simulated time with this action."""
        if self._done:
            raise gym.error.ResetNeeded("call reset() before step() (the episode has ended)")
        a = np.array(action, dtype=float).reshape(self.action_space.shape)
        bad = ~np.isfinite(a)
        if bad.any():  # ends the episode like a diverged engine, without stepping it
            roles = [str(r) for r in np.array(self.robot.roles)[bad]]
            more = f" and {len(roles) - 3} more" if len(roles) > 3 else ""
            self.diverged = (f"the action was NaN or Inf ({', '.join(roles[:3])}{more}): the "
                             "step was not taken")
            a[bad] = 1.0  # the action term counts them at the bound, |a| = 1
        np.minimum(np.maximum(a, -1.0, out=a), 1.0, out=a)  # np.clip without its wrapper
        b, agent, perts, dt = self.backend, self._agent, self.perturbations, self.dt
        if self.controller is not None:
            agent.residual = self.residual_scale * self._half * a
        else:
            agent.role = self._mid + self._half * a
        self._env_steps += 1
        every = self.indicator_every
        measure = every > 0 and self._env_steps % every == 0
        snap_at = self.frame_skip - 1 if (measure or self.render_mode) else -1
        self._snap.at = (self._k + snap_at) * dt if snap_at >= 0 else -1.0
        fell = False
        k = self._k
        if self.diverged is None:
            ep = self._episode
            ep.steps(self.frame_skip)
            fell = ep.fell_at is not None
            if ep.diverged is not None:
                self.diverged = ep.diverged
                k = ep.k - 1  # the diverged step is not taken
            else:
                k = ep.k
        steps = k - self._k
        self._k = k
        self._row = None
        diverged = self.diverged is not None
        terminated = fell or diverged
        truncated = not terminated and k >= self.n_steps
        self._done = terminated or truncated
        # reward
        w = self.weights
        if diverged:
            v_forward = 0.0
        else:
            d = b.base_pose()[0][:2] - self._start[:2]
            forward = self._cos * d[0] + self._sin * d[1]
            self._lateral = -self._sin * d[0] + self._cos * d[1]
            v_forward = (forward - self._forward) / (steps * dt) if steps else 0.0
            self._forward = forward
        terms = {"forward": w.forward * v_forward, "alive": 0.0 if terminated else w.alive,
                 "action": -w.action * float(a.dot(a)) / len(a),
                 "fall": -w.fall if terminated else 0.0}
        reward = float(sum(terms.values()))
        info: dict[str, Any] = {"t": k * dt, "forward_m": float(self._forward),
                                "lateral_m": float(self._lateral), "reward_terms": terms,
                                "pushes": (copy.deepcopy([e for p in perts for e in p.log()])
                                           if perts else [])}
        if diverged:
            info["diverged"] = self.diverged
        elif snap_at >= 0 and steps == self.frame_skip:
            snap = b.snapshot()
            if self.render_mode is not None:
                self._row = frame_row((k - 1) * dt, snap, self.robot, self._indicators,
                                      self._f_min)
            if measure:
                info.update(self._indicator_info(snap))
        return (self._observation() if not diverged else self._last_obs.copy(), reward,
                terminated, truncated, info)

    def render(self) -> np.ndarray | None:
        """The current state as an RGB image (h, w, 3) uint8 (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            gym.logger.warn("render() without a render_mode: pass render_mode='rgb_array'")
            return None
        if self._renderer is None:
            from locoframe.render.video import LiveRenderer, RenderOptions

            w, h = self._render_size
            self._renderer = LiveRenderer(self.robot, RenderOptions(width=w, height=h),
                                          label=self.backend.name)
            start = getattr(self, "_start_row", None)
            if start is not None:
                self._renderer.reset(self._frame_recording(start))
        row = self._row if self._row is not None else self._pose_row()
        return self._renderer.frame(self._frame_recording(row), self.control_dt)

    def close(self) -> None:
        """Release the engine and the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if getattr(self, "session", None) is not None:
            self.session.close()
            self.session = None

    # -- helpers ------------------------------------------------------------------------
    def _observation(self) -> np.ndarray:
        """The sensors' readings into one preallocated vector, clipped to the space."""
        s, out, n = self._sensors, self._obs_buf, len(self.robot.roles)
        q, qd = self.backend.joint_state()
        np.multiply(self._sign, q, out=out[:n])
        np.multiply(self._sign, qd, out=out[n:2 * n])
        out[2 * n:2 * n + 8] = s.foot_loads().reshape(8)
        imu = s.imu()
        out[2 * n + 8:2 * n + 12] = imu["orientation"]
        out[2 * n + 12:2 * n + 15] = imu["gyro"]
        out[2 * n + 15:] = imu["accel"]
        np.minimum(np.maximum(out, self._obs_low64, out=out), self._obs_high64, out=out)
        if not math.isfinite(float(out.sum())):  # a NaN reading (never seen): zero
            out[~np.isfinite(out)] = 0.0
        obs = out.astype(np.float32)
        self._last_obs = obs
        return obs.copy()

    def _indicator_info(self, snap: Any) -> dict[str, Any]:
        """CoP, ZMP, CMP (the indicators of :mod:`locoframe.indicators.points`) and their
        signed distances to the support polygon."""
        cop, zmp, cmp = (np.array(ind.measure(snap, self.robot, {}), float)
                         for ind in self._indicators)
        c = snap.contacts
        fn = (c.force * c.normal).sum(axis=1) if len(c.body) else np.zeros(0)
        hull = support_polygon(c.position, fn, self._f_min)
        points = np.array([cop, zmp, cmp])
        margins = np.full(3, np.nan)
        finite = np.isfinite(points).all(axis=1)
        if len(hull) and finite.any():
            margins[finite] = signed_distances(points[finite], hull)
        return {"cop": cop, "zmp": zmp, "cmp": cmp,
                "support_margin": {"cop": float(margins[0]), "zmp": float(margins[1]),
                                   "cmp": float(margins[2])}}

    def _pose_row(self) -> dict[str, Any]:
        pos, quat = self.backend.base_pose()
        return {"t": self._k * self.dt, "base_pos": pos.copy(), "base_quat": quat.copy(),
                "q": self.backend.joint_state()[0].copy()}

    def _frame_recording(self, row: dict[str, Any]) -> Any:
        return recording_from_rows([row], self.robot, self.backend, fps=1 / self.control_dt,
                                   overlays="cop" in row)
