"""Takes names: ``fixture_dup`` (also ``good``'s) and ``sine`` (built-in; the built-in wins)."""

from __future__ import annotations

from locoframe.controllers.sine import SineController
from locoframe.hookspecs import hookimpl
from plugins_fixtures.good import GoodIndicator


class DupB(GoodIndicator):
    name = "fixture_dup"


class MySine(SineController):
    name = "sine"


@hookimpl
def locoframe_register_indicators() -> list[type]:
    return [DupB, GoodIndicator]  # GoodIndicator again: the same class twice is no clash


@hookimpl
def locoframe_register_controllers() -> list[type]:
    return [MySine]
