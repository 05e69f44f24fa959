"""Checks before anything is simulated: everything a command will use, loaded and checked.

The command line validates its options with the command's own model
(:mod:`locoframe.commands`) and then calls the command's ``check`` (:func:`check_options` and
the checks of this module it needs) before it starts an engine: the backend and its settings,
the robot (spec and URDF), the gait, the controller with its parameters (reset once, which
reads a CPG network file), the indicators, the limits that involve several options and the
output folder. A problem is one :class:`~locoframe.errors.ConfigError` naming the file (the
``--config`` file for its keys, nothing for a flag; the robot, gait or network file for theirs),
the field, the bad value and what is allowed.
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from locoframe.backend import BackendSettings
from locoframe.config import validate
from locoframe.controller import Controller
from locoframe.controllers.sine import require_sine_roles, robot_gait_defaults
from locoframe.controllers.sine_gait import SineGait
from locoframe.errors import ConfigError, LocoframeError
from locoframe.perturbations.push import PushParams
from locoframe.registry import Registry, get_registry
from locoframe.robot import Robot, load_robot
from locoframe.session import resolve_gait
from locoframe.spec import RunSpec, engine_spec, run_spec

#: Longest simulated run a command accepts, s: an hour (hours of wall time on the slower
#: engines); longer is a typo, not an experiment.
MAX_RUN_S = 3600.0
#: Most gait cycles a run can hold: :data:`MAX_RUN_S` at the highest gait frequency (5 Hz,
#: :class:`~locoframe.controllers.sine_gait.SineGait`).
MAX_CYCLES = int(MAX_RUN_S * 5)
#: Controller parameters that also have their own option (walk: ``--form`` etc.).
CONTROLLER_OPTIONS = ("form", "network", "feedback_gains", "integrator")

T = TypeVar("T")


def check_options(cfg: Any, checks: Callable[[Registry, Robot, float], None] | None = None
                  ) -> None:
    """Load and check what a command will use (``cfg``: its validated options, with
    ``file_of(key)``): the engine and its settings, ``backends``, ``video``, the robot and
    its ``gaits``, then the command's own ``checks(registry, robot, timestep)``, then ``out``;
    raises :class:`ConfigError` at the first problem."""
    reg = get_registry()
    dt = 0.001
    if hasattr(cfg, "backend_settings"):
        dt = _backend_settings(reg, cfg).timestep
    elif hasattr(cfg, "backend"):  # robot gait: the engine only, at its own settings
        _named(cfg, "backend", lambda: reg.get("backends", cfg.backend))
    if getattr(cfg, "backends", None) is not None:  # compare, search, transfer, robot check
        _backends(reg, cfg)
    if getattr(cfg, "video", None) is not None:  # walk, render
        _video_file(cfg)
    if hasattr(cfg, "robot"):
        robot = _named(cfg, "robot", lambda: load_robot(reg.robot_path(cfg.robot)))
        if hasattr(cfg, "backend_settings"):  # as the runs have them: the robot's table too
            dt = _named(cfg, "backend_settings", lambda: engine_spec(
                cfg.backend, robot, cfg.backend_settings)).settings["timestep"]
        for key in ("gaits", "initial_gaits"):  # transfer, search: gait names or .toml paths
            for name in getattr(cfg, key, None) or []:
                _named(cfg, key, lambda n=name: resolve_gait(robot, n))
        if checks is not None:
            checks(reg, robot, dt)
    if getattr(cfg, "out", None) is not None:
        _out_folder(cfg)


def check_target(cfg: Any) -> None:
    """``robot check TARGET``: the robot loads (not yet on its engines)."""
    reg = get_registry()
    _named(cfg, "target", lambda: load_robot(reg.robot_path(cfg.target)))


def check_controlled(cfg: Any, reg: Registry, robot: Robot, dt: float,
                     gait: SineGait | None = None) -> SineGait:
    """The gait (``gait``: already parsed), the controller with its parameters and the
    indicators of ``cfg``; the gait."""
    if gait is None:
        gait = _named(cfg, "gait", lambda: resolve_gait(robot, cfg.gait))[1]
    _controller(reg, cfg, cfg.controller, None, robot, gait, dt)
    for name in getattr(cfg, "indicators", None) or []:
        _named(cfg, "indicators", lambda n=name: reg.get("indicators", n))
    return gait


def build_spec(cfg: Any, robot: Robot) -> RunSpec:
    """The :class:`~locoframe.spec.RunSpec` of ``cfg``'s runs on ``robot`` (loaded): the engine
    settings merged with the robot's table and validated, the gait parsed; its run uses it."""
    return _named(cfg, "gait", lambda: run_spec(
        backend=cfg.backend, robot=cfg.robot, gait=cfg.gait, controller=cfg.controller,
        controller_params=cfg.controller_parameters(), settings=cfg.backend_settings,
        model=robot))


def check_cpg_plot(cfg: Any, reg: Registry, robot: Robot, dt: float) -> None:
    """``cpg-plot``: the gait, the CPG with ``--form`` and ``--integrator``, the kick."""
    gait = _named(cfg, "gait", lambda: resolve_gait(robot, cfg.gait))[1]
    params = {k: getattr(cfg, k) for k in ("form", "integrator") if getattr(cfg, k) is not None}
    _kick(cfg, _controller(reg, cfg, "cpg", params, robot, gait, dt))


def check_walk(cfg: Any) -> None:
    """``walk``: something is sampled with ``--out``; a push can start within the walk."""
    if cfg.out is not None and cfg.sample_after >= cfg.duration:
        raise ConfigError(
            f"{cfg.sample_after!r} s is not before the end of the walk ({cfg.duration!r} s, "
            "duration): nothing would be sampled; allowed: 0 <= sample_after < duration",
            file=cfg.file_of("sample_after"), field="sample_after")
    _pushes_start(cfg)


def check_sweep(cfg: Any, gait: SineGait) -> None:
    """``stability``: the run length fits, the levels are given once (``--forces``, or
    ``--perturbation NAME --levels``) and are valid for the robot and the perturbation, and
    ``--set`` names perturbations and fields that exist with valid values."""
    from locoframe.experiments.perturbation_sweep import parse_set, sweep_spec
    from locoframe.experiments.stability import sweep_forces

    _run_length(cfg, gait)
    if (cfg.forces is None) == (cfg.levels is None):
        raise ConfigError("give the levels once: --forces (push, N) or --perturbation NAME "
                          "--levels", field="levels")
    if cfg.forces is not None and cfg.perturbation != "push":
        raise ConfigError(f"--forces are push levels; for {cfg.perturbation!r} give --levels",
                          field="forces")
    if cfg.forces is not None:
        _named(cfg, "forces", lambda: sweep_forces(cfg.forces, cfg.force_unit, cfg.robot))
    levels = cfg.forces if cfg.forces is not None else cfg.levels
    _named(cfg, "perturbation",
           lambda: sweep_spec(cfg.perturbation, levels, parse_set(cfg.set)))


def _pushes_start(cfg: Any) -> None:
    """``walk --push``: the walk must last past the earliest start of a push."""
    if cfg.push <= 0:
        return
    params = PushParams()
    first = params.start_s + params.pause_s[0]
    if cfg.duration <= first:
        raise ConfigError(
            f"--push {cfg.push!r} N: no push can start within the walk ({cfg.duration!r} s, "
            f"duration): pushes start at {params.start_s:g} s of walking, after a pause of "
            f"{params.pause_s[0]:g} to {params.pause_s[1]:g} s; allowed: duration > {first:g} s "
            "with --push", file=cfg.file_of("push"), field="push")


def check_search_task(cfg: Any, robot: Any) -> None:
    """``--task startup`` needs a gait and the robot's start-up postures; ``--gait`` is its.
    A gait search needs the robot's fixed gait values and bounds."""
    if cfg.task != "startup":
        if cfg.gait is not None:
            raise ConfigError("--gait names the gait of a start-up search; a gait search "
                              "(--task gait) finds the gait", file=cfg.file_of("gait"),
                              field="gait")
        require_sine_roles(robot)
        robot_gait_defaults(robot)
        return
    from locoframe.experiments.startup import postures

    _named(cfg, "gait", lambda: resolve_gait(robot, cfg.gait))
    postures(robot)


def _named(cfg: Any, key: str, load: Callable[[], T]) -> T:
    """``load()``; an error that names no file and no field gets ``key`` (and its file)."""
    try:
        return load()
    except ConfigError as exc:
        if exc.file or exc.field:
            raise
        raise ConfigError(exc.reason, file=cfg.file_of(key), field=key) from None
    except LocoframeError as exc:  # a broken or missing plugin
        raise ConfigError(str(exc), file=cfg.file_of(key), field=key) from None


def _backend_settings(reg: Registry, cfg: Any) -> BackendSettings:
    cls = _named(cfg, "backend", lambda: reg.get("backends", cfg.backend))
    try:
        return validate(cls.Settings, dict(cfg.backend_settings))
    except ConfigError as exc:
        field = f"backend_settings.{exc.field}" if exc.field else "backend_settings"
        raise ConfigError(f"backend {cfg.backend!r}: {exc.reason}",
                          file=cfg.file_of("backend_settings"), field=field) from None


def _backends(reg: Registry, cfg: Any) -> None:
    names = cfg.backends or []
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ConfigError(f"{', '.join(map(repr, repeated))} listed twice (got {names}); "
                          "allowed: distinct installed backends", file=cfg.file_of("backends"),
                          field="backends")
    for name in names:
        _named(cfg, "backends", lambda n=name: reg.get("backends", n))


def _controller(reg: Registry, cfg: Any, name: str, params: dict[str, Any] | None,
                robot: Robot, gait: SineGait, dt: float) -> Controller:
    """The controller, its parameters validated and reset once on ``robot`` (no engine)."""
    cls = _named(cfg, "controller", lambda: reg.get("controllers", name))
    origin: dict[str, str] = {}  # parameter -> the option (field) it came from
    if params is None:
        params = dict(getattr(cfg, "controller_params", {}))
        origin = {k: f"controller_params.{k}" for k in params}
        for key in CONTROLLER_OPTIONS:
            if getattr(cfg, key, None) is not None:
                params[key], origin[key] = getattr(cfg, key), key
    origin = {k: origin.get(k, k) for k in params}

    def fail(exc: ConfigError) -> ConfigError:
        top, _, rest = (exc.field or "").partition(".")
        field = origin.get(top, "controller_params") + (f".{rest}" if rest else "")
        return ConfigError(f"controller {name!r}: {exc.reason}",
                           file=cfg.file_of(field.split(".")[0]), field=field)

    takes = sorted(set(cls.Params.model_fields) - {"gait"})
    for key, value in params.items():
        if key not in takes:
            raise ConfigError(f"controller {name!r} has no parameter {key!r} (got {value!r}); "
                              f"its parameters: {', '.join(takes) or '(none)'}",
                              file=cfg.file_of(origin[key].split(".")[0]), field=origin[key])
    if "gait" in cls.Params.model_fields:
        params = {**params, "gait": gait}
    try:
        ctrl = cls(validate(cls.Params, params))
    except ConfigError as exc:
        raise fail(exc) from None
    try:
        ctrl.reset(robot, np.random.default_rng(0), dt=dt, q0=robot.standing_roles)
    except ConfigError as exc:
        if exc.file:  # the network file, the robot spec: they name themselves
            raise
        raise fail(exc) from None
    return ctrl


def _kick(cfg: Any, ctrl: Controller) -> None:
    if cfg.kick is None:
        return
    role, t, _ = cfg.kick
    nodes = list(getattr(ctrl, "nodes", ()))
    if role not in nodes:
        close = difflib.get_close_matches(role, nodes, n=1)
        hint = f". Did you mean {close[0]!r}?" if close else ""
        raise ConfigError(f"unknown oscillator role {role!r} (got {list(cfg.kick)}); the "
                          f"network's roles: {', '.join(nodes)}{hint}",
                          file=cfg.file_of("kick"), field="kick")
    if t >= cfg.duration:
        raise ConfigError(f"kick time {t!r} s is not within the plot (0 to {cfg.duration!r} s, "
                          "duration)", file=cfg.file_of("kick"), field="kick")


def _run_length(cfg: Any, gait: SineGait) -> None:
    """Start-up plus the sampled cycles must fit in :data:`MAX_RUN_S`."""
    length = cfg.sample_after + cfg.cycles / gait.frequency_hz
    if length > MAX_RUN_S:
        most = max(0, math.floor((MAX_RUN_S - cfg.sample_after) * gait.frequency_hz))
        raise ConfigError(
            f"{cfg.cycles} cycles at {gait.frequency_hz:g} Hz after {cfg.sample_after:g} s of "
            f"start-up make a {length:.6g} s run; the cap is {MAX_RUN_S:g} s: at most {most} "
            "cycles", file=cfg.file_of("cycles"), field="cycles")


def _video_file(cfg: Any) -> None:
    """``video`` is a file that can be written (nothing is created here)."""
    path = Path(cfg.video).absolute()
    if path.is_dir():
        raise ConfigError(f"{cfg.video!r} is a folder; expected the video file to write "
                          "(e.g. walk.mp4)", file=cfg.file_of("video"), field="video")
    _writable_parent(cfg, "video", path.parent, f"the video {cfg.video!r}")


def _out_folder(cfg: Any) -> None:
    """``out`` is a folder, or one that can be created (nothing is created here)."""
    path = Path(cfg.out).absolute()
    file = cfg.file_of("out")
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{cfg.out!r} is a file; expected a folder (existing, or one that can "
                          "be created)", file=file, field="out")
    _writable_parent(cfg, "out", path, f"the folder {cfg.out!r}")


def _writable_parent(cfg: Any, key: str, folder: Path, what: str) -> None:
    """``folder`` (absolute), which holds ``what`` (option ``key``), exists and is writable,
    or can be created."""
    existing = next(p for p in (folder, *folder.parents) if p.exists())
    file = cfg.file_of(key)
    if not existing.is_dir():
        raise ConfigError(f"cannot create {what}: {str(existing)!r} is a file", file=file,
                          field=key)
    if not os.access(existing, os.W_OK | os.X_OK):
        raise ConfigError(f"cannot write {what}: {str(existing)!r} is not writable", file=file,
                          field=key)
