"""The Indicator interface: a stability measurement from a snapshot (thesis chapter 5).

An indicator names its components and says whether a real robot could compute it
(``observable``: CoP from the load sensors yes, FRI no). ``position`` marks indicators whose
first two components are ground-plane points, decomposed in the gait reference frame by analysis.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np

from locoframe.backend import Snapshot
from locoframe.robot import Robot


class Indicator(ABC):
    """``measure`` returns one value per name in ``components`` (NaN where undefined)."""

    name: ClassVar[str]
    components: ClassVar[tuple[str, ...]]
    observable: ClassVar[bool] = False
    position: ClassVar[bool] = False

    def reset(self, robot: Robot, body_names: tuple[str, ...]) -> None:  # noqa: B027
        """Prepare for a run (e.g. look up body indices)."""

    @abstractmethod
    def measure(self, snap: Snapshot, robot: Robot,
                controller_state: dict[str, Any]) -> np.ndarray:
        """Values (len(components),) for one snapshot."""
