"""The ``locoframe`` commands, one module each: its config model (the options), its run and
its output (:class:`~locoframe.commands.base.Command`). They are registered through
``locoframe_register_commands`` like a plugin's (:mod:`locoframe.builtins`)."""

from __future__ import annotations


def builtin_commands() -> list[type]:
    """locoframe's own command classes."""
    from locoframe.commands.check import Check
    from locoframe.commands.compare import Compare
    from locoframe.commands.cpg_plot import CpgPlot
    from locoframe.commands.pick import Pick
    from locoframe.commands.plugins import Plugins
    from locoframe.commands.render import Render
    from locoframe.commands.report import Report
    from locoframe.commands.robot_check import RobotCheck
    from locoframe.commands.robot_gait import RobotGait
    from locoframe.commands.robot_init import RobotInit
    from locoframe.commands.search import Search
    from locoframe.commands.stability import Stability
    from locoframe.commands.stand import Stand
    from locoframe.commands.transfer import Transfer
    from locoframe.commands.walk import Walk

    return [Plugins, Stand, Walk, Check, Compare, Search, Stability, Transfer, Report, Pick,
            Render, CpgPlot, RobotInit, RobotCheck, RobotGait]
