"""``locoframe robot gait``: find a default gait that walks (docs/servo_and_gaits.md §10)."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import ROBOT_HELP, Cli, CommandConfig, SeedOption, WorkersOption
from locoframe.preflight import MAX_RUN_S


class GaitBudget(WorkersOption, SeedOption):
    """The engine and budget of a gait search (``robot gait``; ``robot init --gait`` reads
    them from its ``--config`` file): those left out take
    :class:`~locoframe.experiments.robot_gait.Budget`'s defaults."""

    backend: str = Field("mujoco", description="physics engine")
    frequency: float | None = Field(None, gt=0, le=5, description="Hz (default: the HOAP-2's "
                                    "0.75 Hz at equal Froude number)")
    particles: int | None = Field(None, ge=2, description="swarm size (default 16)")
    iterations: int | None = Field(None, ge=1, description="PSO iterations (default 10)")
    top: int | None = Field(None, ge=1, description="best candidates pick re-walks "
                                                    "(default 10)")
    duration: float | None = Field(None, gt=0, le=MAX_RUN_S, description="search and pick "
                                   "horizon, s (default 20)")


class RobotGaitConfig(GaitBudget, CommandConfig):
    """``robot gait``."""

    target: Annotated[str, Cli(positional=True)] = Field(description=ROBOT_HELP)
    out: str | None = Field(None, description="keep the search in this folder (resumes; "
                                              "default: a temporary one)")
    name: str | None = Field(None, description="the gait's name (default "
                                               "<backend>-<frequency>hz)")
    force: bool = Field(False, description="replace the gait file and the robot's "
                                           "default_gait")


class RobotGait(Command):
    """The search and pick of a default gait; exit status 1 when no candidate walks."""

    name = "robot gait"
    help = "find a default gait that walks (docs/servo_and_gaits.md §10)"
    group = "robots"
    Config = RobotGaitConfig

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.robot_gait import gait_command

        return gait_command(cfg, cfg.target, how.command_line())[0]

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        """Printed by :func:`~locoframe.experiments.robot_gait.gait_command`."""

    def exit_status(self, result: dict[str, Any]) -> int:
        return 0 if result["picked"] else 1
