"""Names to objects: a backend, a robot, a controller and its gait, from the registry.

A :class:`Session` is a factory (one backend with one robot loaded); the experiments in
:mod:`locoframe.experiments` take one and run on it. This module imports no experiment.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from locoframe.backend import Backend, BackendSettings
from locoframe.config import validate
from locoframe.controller import Controller
from locoframe.controllers.gait_bounds import gait_bounds
from locoframe.controllers.sine_gait import SineGait, load_gait
from locoframe.errors import ConfigError, UnknownNameError
from locoframe.indicator import Indicator
from locoframe.plugin_guard import describe, run_plugin_code
from locoframe.registry import KINDS, get_registry
from locoframe.robot import Robot, load_robot


def resolve_gait(robot: Robot, gait: str | None) -> tuple[str, SineGait]:
    """(name, gait) for a gait name of the robot, a .toml path, or None (the robot's default)."""
    path = gait_path(robot, gait)
    name = gait or robot.spec.default_gait or path.stem
    return (path.stem if name.endswith(".toml") else name), load_gait(path, gait_bounds(robot))


def gait_path(robot: Robot, gait: str | None) -> Path:
    """The file of a gait name of the robot, a .toml path, or None (the robot's default)."""
    if gait is None:
        if robot.spec.default_gait is None:
            raise ConfigError(f"robot {robot.name!r} has no default_gait; pass --gait",
                              file=str(robot.spec_path), field="default_gait")
        gait = robot.spec.default_gait
    if gait.endswith(".toml"):
        return Path(gait)
    path = robot.gaits_dir / f"{gait}.toml"
    if not path.is_file():
        raise UnknownNameError("gait", gait, robot.gait_names(),
                               hint=f"(gaits of robot {robot.name!r}, or a .toml path)")
    return path


def make_controller(name: str, robot: Robot, gait: SineGait | None,
                    extra: dict[str, Any] | None = None) -> Controller:
    """Controller ``name``; the gait is passed if the controller takes one."""
    cls = get_registry().get("controllers", name)
    params: dict[str, Any] = dict(extra or {})
    if "gait" in cls.Params.model_fields and gait is not None:
        params["gait"] = gait
    try:
        checked = validate(cls.Params, params)
    except ConfigError as exc:
        raise ConfigError(f"controller {name!r}: {exc}", field="controller_params") from None
    return cls(checked)


def make_indicators(names: list[str] | None) -> list[Indicator]:
    """Instances of the named indicators, or of every registered one."""
    reg = get_registry()
    names = names or sorted(reg.classes("indicators"))
    return [reg.get("indicators", n)() for n in names]


def engine_settings(backend: str, robot: Robot, settings: dict[str, Any] | None = None
                    ) -> BackendSettings:
    """The settings ``backend`` runs ``robot`` with: the robot's own (``[engines.<backend>]``
    in its spec) with ``settings`` over them, validated by the backend's settings model."""
    cls = get_registry().get("backends", backend)
    merged = {**robot.engine_settings(cls.name), **(settings or {})}
    try:
        return validate(cls.Settings, merged)
    except ConfigError as exc:
        raise ConfigError(f"backend {backend!r}: {exc} (see the engine's settings with "
                          f"'locoframe stand --backend {backend} --json')",
                          field="backend_settings") from None


def load_backend(backend: str, robot: Robot, settings: dict[str, Any] | None = None) -> Backend:
    """Backend ``backend`` with ``robot`` loaded, at :func:`engine_settings`."""
    out: Backend = get_registry().get("backends", backend)(
        engine_settings(backend, robot, settings))
    out.load(robot)
    return out


class Session:
    """One backend with one robot loaded."""

    def __init__(self, backend: str, robot: str, settings: dict[str, Any] | None = None):
        self.robot = load_robot(get_registry().robot_path(robot))
        self.backend: Backend = load_backend(backend, self.robot, settings)

    def close(self) -> None:
        """Release the engine."""
        self.backend.close()

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def plugin_table() -> dict[str, list[dict[str, Any]]]:
    """Everything registered, by kind, with distribution and version (``plugins --json``)."""
    reg = get_registry()
    out: dict[str, list[dict[str, Any]]] = {}
    for kind in KINDS:
        rows = []
        if kind == "robots":
            for name, path in sorted(reg.robots().items()):
                dist, version = reg.robot_distribution(path)
                rows.append({"name": name, "distribution": dist, "version": version,
                             "path": str(path)})
        else:
            for name, cls in sorted(reg.classes(kind).items()):
                dist, version = reg.distribution(cls)
                row = {"name": name, "distribution": dist, "version": version}
                if kind == "backends":  # listing must not fail on one backend
                    engine, exc = run_plugin_code(cls.engine_version)
                    row["engine_version"] = (engine if exc is None
                                             else f"unavailable ({describe(exc)})")
                    row["capabilities"] = cls.capabilities.as_dict()
                if kind == "perturbations" and getattr(cls, "level", None):  # sweepable
                    row.update(level=cls.level, unit=cls.unit)
                rows.append(row)
        out[kind] = rows
    out["broken"] = [b.row() for b in reg.broken()]  # {name, kind, distribution, error}
    return out
