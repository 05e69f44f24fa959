"""``locoframe compare``: stand, check and walk on several backends, side by side."""

from __future__ import annotations

from typing import Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import GAIT_HELP, CommandConfig, RobotOption, SeedOption
from locoframe.preflight import MAX_RUN_S

#: ``--backends`` of compare and transfer.
BACKENDS_HELP = "comma-separated (default: all installed)"


class CompareConfig(SeedOption, RobotOption, CommandConfig):
    """``compare``."""

    backends: list[str] | None = Field(None, min_length=1, description=BACKENDS_HELP)
    gait: str | None = Field(None, description=GAIT_HELP)
    controller: str = Field("sine", description="controller name")
    duration: float = Field(20.0, gt=0, le=MAX_RUN_S, description="walk seconds")


class Compare(Command):
    """One row per backend: its stand, check and walk."""

    name = "compare"
    help = "stand, check and walk on several backends, side by side"
    Config = CompareConfig

    def check(self, cfg: Any) -> None:
        from locoframe.preflight import check_controlled, check_options

        check_options(cfg, lambda reg, robot, dt: check_controlled(cfg, reg, robot, dt))

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.compare import run_compare

        return run_compare(cfg.backends, cfg.robot, gait=cfg.gait, controller=cfg.controller,
                           duration_s=cfg.duration, seed=cfg.seed)

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_comparison

        print_comparison(result)
