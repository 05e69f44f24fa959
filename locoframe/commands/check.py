"""``locoframe check``: the physics identities on scripted motions (docs/physics.md §2)."""

from __future__ import annotations

from typing import Any

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import CommandConfig, EngineOptions


class CheckConfig(EngineOptions, CommandConfig):
    """``check``."""


class Check(Command):
    """Residuals of the physics identities against their tolerances, and ``passed``."""

    name = "check"
    help = "physics identities on scripted motions"
    Config = CheckConfig

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.check import run_check
        from locoframe.session import Session

        session = Session(cfg.backend, cfg.robot, cfg.backend_settings)
        try:
            return run_check(session.backend, session.robot)
        finally:
            session.close()

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_check

        print_check(result)

    def exit_status(self, result: dict[str, Any]) -> int:
        return 0 if result["passed"] else 1
