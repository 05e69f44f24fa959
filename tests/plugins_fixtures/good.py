"""A working third-party plugin: one indicator, and one whose name ``clash`` also takes."""

from __future__ import annotations

import numpy as np

from locoframe.hookspecs import hookimpl
from locoframe.indicator import Indicator


class GoodIndicator(Indicator):
    """Always zero."""

    name = "fixture_good"
    components = ("x",)

    def measure(self, snap, robot, controller_state) -> np.ndarray:
        return np.zeros(1)


class DupA(GoodIndicator):
    """Named like ``clash.DupB``: neither distribution comes first, so both are broken."""

    name = "fixture_dup"


@hookimpl
def locoframe_register_indicators() -> list[type]:
    return [GoodIndicator, DupA]
