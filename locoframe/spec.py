"""A run's specification, resolved once: the engine settings merged and validated, the gait
parsed, before anything is simulated (docs/execution.md §2).

A command builds one :class:`RunSpec` (:func:`run_spec`) and hands it on as it is: to its
workers (each job carries it; a worker loads its backend with :attr:`EngineSpec.settings`), to
``manifest.json`` (:meth:`EngineSpec.describe`: the settings the runs used) and to its
summaries. The engine's settings are the robot's ``[engines.<backend>]`` table with the
command's ``settings`` over it (:func:`locoframe.session.engine_settings`), validated by the
backend's settings model once; the gait file is read and validated against the robot's bounds
once, not once per run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from locoframe.controllers.sine_gait import SineGait
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.session import engine_settings, resolve_gait


@dataclass(frozen=True)
class EngineSpec:
    """A backend and every one of its settings, as its runs' engines are given them."""

    backend: str
    #: Every field of the backend's settings model, validated (the robot's table merged in).
    settings: dict[str, Any]

    def describe(self) -> dict[str, Any]:
        """``manifest.json``'s ``engine``: backend, engine version and the settings."""
        cls = get_registry().get("backends", self.backend)
        return {"backend": cls.name, "engine_version": cls.engine_version(),
                "settings": dict(self.settings)}


@dataclass(frozen=True)
class RunSpec:
    """What every run of a batch on one backend and robot uses, resolved once."""

    engine: EngineSpec
    robot: str  # a registered name or a robot.toml path, as given
    gait_name: str
    gait: SineGait
    controller: str
    controller_params: dict[str, Any] = field(default_factory=dict)


def engine_spec(backend: str, robot: Robot, settings: dict[str, Any] | None = None
                ) -> EngineSpec:
    """The settings ``backend`` runs ``robot`` with (its ``[engines.<backend>]`` table, then
    ``settings``), validated; a bad value is a :class:`~locoframe.errors.ConfigError`."""
    checked = engine_settings(backend, robot, settings)
    return EngineSpec(get_registry().get("backends", backend).name, checked.model_dump())


def run_spec(*, backend: str, robot: str, gait: str | None, controller: str,
             controller_params: dict[str, Any] | None = None,
             settings: dict[str, Any] | None = None, model: Robot | None = None) -> RunSpec:
    """Load the robot (``model``: loaded already), parse its gait and resolve the engine
    settings: once per batch."""
    model = model or load_robot(get_registry().robot_path(robot))
    gait_name, sine = resolve_gait(model, gait)
    return RunSpec(engine_spec(backend, model, settings), robot, gait_name, sine, controller,
                   dict(controller_params or {}))


def engines_record(robot: str, settings: dict[str, dict[str, Any] | None]) -> dict[str, Any]:
    """``manifest.json``'s ``engine_settings`` for a batch on several backends: backend ->
    every setting its runs use (``settings``: backend -> the command's settings for it)."""
    model = load_robot(get_registry().robot_path(robot))
    return {"engine_settings": {b: engine_spec(b, model, s).settings
                                for b, s in settings.items()}}
