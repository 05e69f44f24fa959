"""Names to objects: a backend, a robot, a controller and its gait, from the registry.

The command line and the Python API both go through :class:`Session`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from locoframe.analysis.sampler import PoincareSampler
from locoframe.backend import Backend
from locoframe.config import validate
from locoframe.controller import Controller
from locoframe.controllers.sine_gait import SineGait, load_gait
from locoframe.errors import ConfigError, UnknownNameError
from locoframe.experiments.check import run_check
from locoframe.experiments.record import write_run
from locoframe.experiments.stand import run_stand
from locoframe.experiments.walk import run_walk
from locoframe.indicator import Indicator
from locoframe.registry import KINDS, get_registry
from locoframe.robot import Robot, load_robot


def resolve_gait(robot: Robot, gait: str | None) -> tuple[str, SineGait]:
    """(name, gait) for a gait name of the robot, a .toml path, or None (the robot's default)."""
    if gait is None:
        if robot.spec.default_gait is None:
            raise ConfigError(f"robot {robot.name!r} has no default_gait; pass --gait",
                              file=str(robot.spec_path), field="default_gait")
        gait = robot.spec.default_gait
    if gait.endswith(".toml"):
        return Path(gait).stem, load_gait(gait)
    path = robot.gaits_dir / f"{gait}.toml"
    if not path.is_file():
        raise UnknownNameError("gait", gait, robot.gait_names(),
                               hint=f"(gaits of robot {robot.name!r}, or a .toml path)")
    return gait, load_gait(path)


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


class Session:
    """One backend with one robot loaded."""

    def __init__(self, backend: str, robot: str, settings: dict[str, Any] | None = None):
        reg = get_registry()
        self.robot = load_robot(reg.robot_path(robot))
        cls = reg.get("backends", backend)
        try:
            checked = validate(cls.Settings, settings or {})
        except ConfigError as exc:
            raise ConfigError(f"backend {backend!r}: {exc} (see the engine's settings with "
                              f"'locoframe stand --backend {backend} --json')",
                              field="backend_settings") from None
        self.backend: Backend = cls(checked)
        self.backend.load(self.robot)

    def stand(self, *, duration_s: float) -> dict:
        """The ``stand`` summary."""
        return run_stand(self.backend, self.robot, duration_s=duration_s) | {
            "engine": self.backend.describe()}

    def walk(self, *, controller: str, gait: str | None, duration_s: float, seed: int,
             controller_params: dict[str, Any] | None = None, out: Path | None = None,
             indicators: list[str] | None = None, sample_after_s: float = 5.0,
             max_cycles: int | None = None, perturbations: list | None = None) -> dict:
        """The ``walk`` summary; with ``out``, indicators sampled and written there too."""
        gait_name, sine = resolve_gait(self.robot, gait)
        ctrl = make_controller(controller, self.robot, sine, controller_params)
        observers, sampler = [], None
        if out is not None:
            sampler = PoincareSampler(self.robot, self.backend, make_indicators(indicators),
                                      start_s=sample_after_s, max_cycles=max_cycles)
            observers.append(sampler)
        summary = run_walk(self.backend, self.robot, ctrl, gait=gait_name,
                           duration_s=duration_s, seed=seed, observers=observers,
                           perturbations=perturbations or []) | {
                               "engine": self.backend.describe()}
        if sampler is not None:
            config = {"backend": self.backend.describe(), "robot": self.robot.name,
                      "robot_spec": str(self.robot.spec_path), "controller": ctrl.describe(),
                      "gait": gait_name, "duration_s": duration_s, "seed": seed,
                      "sample_after_s": sample_after_s, "max_cycles": max_cycles,
                      "perturbations": [{"name": p.name, **p.params.model_dump()}
                                        for p in perturbations or []]}
            record = write_run(out, summary, config, sampler)
            summary["samples"] = record["samples"]
            summary["out"] = str(out)
        return summary

    def check(self) -> dict:
        """The ``check`` report."""
        return run_check(self.backend, self.robot)

    def close(self) -> None:
        """Release the engine."""
        self.backend.close()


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
                if kind == "backends":
                    row["engine_version"] = cls.engine_version()
                rows.append(row)
        out[kind] = rows
    out["broken"] = [{"name": k, "error": v} for k, v in sorted(reg.broken.items())]
    return out
