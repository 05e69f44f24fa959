"""``locoframe plugins``: every registered plugin, by kind, and the broken ones."""

from __future__ import annotations

from typing import Any

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import CommandConfig


class PluginsConfig(CommandConfig):
    """``plugins``."""


class Plugins(Command):
    """List the registered plugins (``--json``: one list of rows per kind, plus ``broken``)."""

    name = "plugins"
    help = "list registered plugins"
    group = "plugins"
    Config = PluginsConfig

    def check(self, cfg: Any) -> None:
        """Nothing to load: listing reports broken plugins instead of failing."""

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.session import plugin_table

        return plugin_table()

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_plugins

        print_plugins(result)
