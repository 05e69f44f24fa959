"""``locoframe robot check``: stand and check a robot on every installed engine."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.compare import BACKENDS_HELP
from locoframe.commands.options import ROBOT_HELP, Cli, CommandConfig


class RobotCheckConfig(CommandConfig):
    """``robot check``."""

    target: Annotated[str, Cli(positional=True)] = Field(description=ROBOT_HELP)
    backends: list[str] | None = Field(None, min_length=1, description=BACKENDS_HELP)


class RobotCheck(Command):
    """The robot's stand and physics check on each engine, and ``passed``."""

    name = "robot check"
    help = "stand and check on every installed engine"
    group = "robots"
    Config = RobotCheckConfig

    def check(self, cfg: Any) -> None:
        from locoframe.preflight import check_options, check_target

        check_options(cfg)
        check_target(cfg)

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.robot_check import check_robot

        return check_robot(cfg.target, cfg.backends)

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.experiments.robot_check import report_lines
        from locoframe.output import print_table

        print("\n".join(report_lines(result)))
        print_table("robot check", {"robot": result["robot"], "passed": result["passed"]})

    def exit_status(self, result: dict[str, Any]) -> int:
        return 0 if result["passed"] else 1
