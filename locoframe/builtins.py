"""locoframe's own plugins, registered through the same hooks as third-party ones."""

from __future__ import annotations

from pathlib import Path

from locoframe.hookspecs import hookimpl


@hookimpl
def locoframe_register_robots() -> list[Path]:
    """The bundled robots (``robots/<name>/robot.toml`` in the source tree)."""
    from locoframe.robot import bundled_specs

    return bundled_specs()


@hookimpl
def locoframe_register_controllers() -> list[type]:
    """Sine (eq. 2.2) and the CPG (thesis ch. 4, load feedback §5.5)."""
    from locoframe.controllers.cpg import CpgController
    from locoframe.controllers.sine import SineController

    return [SineController, CpgController]


@hookimpl
def locoframe_register_indicators() -> list[type]:
    """The thesis' indicators (§5.2) and the support margins."""
    from locoframe.indicators.body import (
        ControllerState,
        FootLoads,
        Gyro,
        Posture,
        TorsoAcceleration,
    )
    from locoframe.indicators.margins import SupportMargins
    from locoframe.indicators.points import CMP, FRI, ZMP, CoM, CoPContacts, CoPSensors, GroundCoM

    return [CoM, GroundCoM, CoPContacts, CoPSensors, ZMP, FRI, CMP, Posture, Gyro,
            TorsoAcceleration, FootLoads, SupportMargins, ControllerState]


@hookimpl
def locoframe_register_perturbations() -> list[type]:
    """Random torso pushes (thesis §5.3), inclines, slippery floors, obstacles, sensor noise
    and delay (docs/perturbations.md)."""
    from locoframe.perturbations.friction import Friction
    from locoframe.perturbations.push import ConstantPush, RandomPush
    from locoframe.perturbations.sensor_delay import SensorDelay
    from locoframe.perturbations.sensor_noise import SensorNoise
    from locoframe.perturbations.slope import Slope
    from locoframe.perturbations.terrain import Terrain

    return [RandomPush, ConstantPush, Slope, Friction, Terrain, SensorNoise, SensorDelay]


@hookimpl
def locoframe_register_optimizers() -> list[type]:
    """The thesis' PSO and CMA-ES (``cma``)."""
    from locoframe.optimize.cmaes import CMAES
    from locoframe.optimize.pso import PSO

    return [PSO, CMAES]


@hookimpl
def locoframe_register_executors() -> list[type]:
    """Serial, local processes, Ray (docs/execution.md §1)."""
    from locoframe.execution.executors import ProcessExecutor, SerialExecutor
    from locoframe.execution.ray_executor import RayExecutor

    return [SerialExecutor, ProcessExecutor, RayExecutor]


@hookimpl
def locoframe_register_commands() -> list[type]:
    """The ``locoframe`` commands (docs/usage.md), one module each in :mod:`locoframe.commands`."""
    from locoframe.commands import builtin_commands

    return builtin_commands()
