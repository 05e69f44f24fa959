"""``locoframe cpg-plot``: CPG outputs against the sine targets, and phase locking."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import GAIT_HELP, Cli, CommandConfig, RobotOption
from locoframe.preflight import MAX_RUN_S


def parse_kick(text: str) -> tuple[str, float, float]:
    """``"role,time_s,dphi"``."""
    try:
        role, t, dphi = text.split(",")
        return role.strip(), float(t), float(dphi)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected 'role,time_s,dphi', got {text!r}") from None


class CpgPlotConfig(RobotOption, CommandConfig):
    """``cpg-plot``."""

    out: str = Field(description="folder for the PNGs")
    gait: str | None = Field(None, description=GAIT_HELP)
    duration: float = Field(10.0, gt=0, le=MAX_RUN_S, description="seconds")
    kick: Annotated[tuple[str, Annotated[float, Field(ge=0)], float] | None,
                    Cli(parse=parse_kick)] = Field(
        None, description="role,time_s,dphi: a phase kick to show recovery")
    form: str | None = Field(None, description="phase or cartesian")
    integrator: str | None = Field(None, description="euler or rk4")


class CpgPlot(Command):
    """PNGs of the CPG's outputs for a gait (and its recovery from a phase kick)."""

    name = "cpg-plot"
    help = "CPG outputs against the sine targets, and phase locking"
    group = "analyse"
    Config = CpgPlotConfig

    def check(self, cfg: Any) -> None:
        from locoframe.preflight import check_cpg_plot, check_options

        check_options(cfg, lambda reg, robot, dt: check_cpg_plot(cfg, reg, robot, dt))

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.cpg_plots import plot_cpg
        from locoframe.registry import get_registry
        from locoframe.robot import load_robot
        from locoframe.session import resolve_gait

        robot = load_robot(get_registry().robot_path(cfg.robot))
        name, gait = resolve_gait(robot, cfg.gait)
        params = {k: getattr(cfg, k) for k in ("form", "integrator")
                  if getattr(cfg, k) is not None}
        paths = plot_cpg(Path(cfg.out), robot, gait, duration_s=cfg.duration, kick=cfg.kick,
                         params=params)
        return {"robot": robot.name, "gait": name, "plots": [str(p) for p in paths]}
