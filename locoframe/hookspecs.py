"""Plugin hooks. A plugin is a module with ``@hookimpl`` functions, registered under the
entry-point group ``locoframe``::

    # pyproject.toml of your distribution
    [project.entry-points.locoframe]
    my_plugin = "my_package.plugin"
    "backends.my_engine" = "my_engine.plugin"   # imported only when that backend is used

    # my_package/plugin.py
    from locoframe.hookspecs import hookimpl

    @hookimpl
    def locoframe_register_indicators():
        return [MyIndicator]          # classes, each with a unique class attribute ``name``

Every hook returns a list of classes (robots: a list of robot spec paths). Built-in plugins are
registered through exactly these hooks. Per-step calls are plain method calls, never hooks.
"""

from __future__ import annotations

from pathlib import Path

import pluggy

hookspec = pluggy.HookspecMarker("locoframe")
hookimpl = pluggy.HookimplMarker("locoframe")


@hookspec
def locoframe_register_backends() -> list[type]:
    """Backend classes (subclasses of :class:`locoframe.backend.Backend`)."""


@hookspec
def locoframe_register_controllers() -> list[type]:
    """Controller classes (subclasses of :class:`locoframe.controller.Controller`)."""


@hookspec
def locoframe_register_indicators() -> list[type]:
    """Indicator classes (subclasses of :class:`locoframe.indicator.Indicator`)."""


@hookspec
def locoframe_register_perturbations() -> list[type]:
    """Perturbation classes (subclasses of :class:`locoframe.perturbation.Perturbation`)."""


@hookspec
def locoframe_register_robots() -> list[Path]:
    """Paths of robot spec files (``robot.toml``); the robot's name is the spec's ``name``."""


@hookspec
def locoframe_register_optimizers() -> list[type]:
    """Optimizer classes (each with a ``name``)."""


@hookspec
def locoframe_register_executors() -> list[type]:
    """Executor classes (:class:`locoframe.execution.Executor`, each with a ``name``)."""


@hookspec
def locoframe_register_commands() -> list[type]:
    """Command classes (subclasses of :class:`locoframe.commands.base.Command`, each with a
    ``name``: ``locoframe NAME``; two words make a sub-command). docs/architecture.md."""


@hookspec
def locoframe_register_renderers() -> list[type]:
    """Renderer classes (subclasses of :class:`locoframe.renderer.Renderer`, each with a
    ``name``: ``--renderer NAME``)."""
