"""``locoframe stand``: stand still; static balance (docs/usage.md)."""

from __future__ import annotations

from typing import Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import CommandConfig, EngineOptions
from locoframe.preflight import MAX_RUN_S


class StandConfig(EngineOptions, CommandConfig):
    """``stand``."""

    duration: float = Field(3.0, gt=0, le=MAX_RUN_S, description="seconds")


class Stand(Command):
    """Stand the robot still for ``--duration`` s; forces and points of the last 0.5 s."""

    name = "stand"
    help = "stand still; static balance"
    Config = StandConfig

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.stand import stand
        from locoframe.session import Session

        session = Session(cfg.backend, cfg.robot, cfg.backend_settings)
        try:
            return stand(session, duration_s=cfg.duration)
        finally:
            session.close()

    def exit_status(self, result: dict[str, Any]) -> int:
        return 1 if result.get("failed") else 0
