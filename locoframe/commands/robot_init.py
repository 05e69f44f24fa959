"""``locoframe robot init``: draft an installable robot package from a URDF or MJCF
(docs/robots.md); ``--gait`` then runs ``robot gait`` on the new spec."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import Cli, CommandConfig, in_files_only
from locoframe.commands.robot_gait import GaitBudget, RobotGaitConfig


class RobotInitConfig(in_files_only(GaitBudget), CommandConfig):  # type: ignore[misc]
    """``robot init``; ``--gait`` takes its engine and budget from the ``--config`` file."""

    model: Annotated[str, Cli(positional=True)] = Field(
        description="the robot's URDF or MJCF file")
    out: str = Field(description="folder for the package (pip install DIR)")
    name: str | None = Field(None, description="robot name (default: the model's)")
    visual_meshes: bool = Field(True, description="leave visual meshes out of the copy")
    verify: bool = Field(True, description="do not stand the draft on MuJoCo")
    force: bool = Field(False, description="write into a non-empty --out, replacing files of "
                                           "the same names")
    asset_root: Annotated[list[str], Cli(repeat=True, metavar="DIR")] = Field(
        default_factory=list, description="a folder the model's meshes, textures and "
        "includes may also come from (default: only the model's folder; repeatable)")
    srdf: str | None = Field(None, description="the SRDF whose half_sitting or standing group "
                             "state is the standing posture (default: one beside the URDF)")
    repair_inertia: bool = Field(
        False, description="raise each invalid inertia's smallest principal moment so that "
        "A + B >= C, and say what changed (default: refuse the model)")
    gait: bool = Field(False, description="then find a default gait (robot gait, its default "
                                          "budget)")


class RobotInit(Command):
    """The drafted package, its notes and undecided points, and its stand on MuJoCo."""

    name = "robot init"
    help = "draft an installable robot package from a URDF or MJCF"
    group = "robots"
    Config = RobotInitConfig

    def check(self, cfg: Any) -> None:
        """The ``--out`` folder; robot init reads and checks its model itself."""
        from locoframe.preflight import check_options

        check_options(cfg)

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.robot_init import robot_init

        result = robot_init(cfg.model, cfg.out, name=cfg.name,
                            visual_meshes=cfg.visual_meshes, verify=cfg.verify,
                            force=cfg.force, asset_roots=cfg.asset_root, srdf=cfg.srdf,
                            repair_inertia=cfg.repair_inertia)
        if not cfg.json_output:  # before the gait search, which prints its own
            _print_init(result)
        if not cfg.gait:
            return result
        from locoframe.experiments.robot_gait import gait_command

        given = {k: getattr(cfg, k) for k in GaitBudget.model_fields}
        budget = RobotGaitConfig.model_validate({**given, "target": result["spec"],
                                                 "json": cfg.json_output, "force": cfg.force})
        found, _ = gait_command(budget, result["spec"], how.command_line(), own=False)
        return result | {"gait": found}

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        """Printed by :meth:`run`, before a ``--gait`` search."""

    def exit_status(self, result: dict[str, Any]) -> int:
        """1 when ``--gait`` found no gait that walks."""
        return 1 if "gait" in result and not result["gait"]["picked"] else 0


def _print_init(result: dict[str, Any]) -> None:
    print(f"robot {result['robot']!r}: package in {result['package']}, spec {result['spec']}")
    for key in ("notes", "undecided"):
        for line in result[key]:
            print(f"{'NOT DECIDED' if key == 'undecided' else 'note'}: {line}")
    for backend, res in result["stand"].items():
        print(f"stand on {backend} ({result['standing_source']}): "
              f"{'FELL' if res.get('fell') else 'stood'} {res}")
    print(f"next: pip install {result['package']} && locoframe robot check {result['robot']}")
