"""``locoframe transfer``: every gait open loop on every engine (the Table 2.2 equivalent)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.compare import BACKENDS_HELP
from locoframe.commands.options import CommandConfig, ExecutorOptions, RobotOption, SeedOption
from locoframe.preflight import MAX_RUN_S


class TransferConfig(ExecutorOptions, SeedOption, RobotOption, CommandConfig):
    """``transfer``."""

    gaits: list[str] = Field(min_length=1, description="gait names or .toml paths")
    backends: list[str] | None = Field(None, min_length=1, description=BACKENDS_HELP)
    duration: float = Field(60.0, gt=0, le=MAX_RUN_S, description="walk seconds")
    out: str | None = Field(None, description="folder for the table's run store (resumes)")


class Transfer(Command):
    """Distance, speed and fall time of each gait on each engine."""

    name = "transfer"
    help = "every gait open loop on every engine: distance, speed, fall time"
    Config = TransferConfig

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.transfer import run_transfer

        return run_transfer(cfg.gaits, backends=cfg.backends, robot=cfg.robot,
                            duration_s=cfg.duration, seed=cfg.seed,
                            out=Path(cfg.out) if cfg.out else None, executor=cfg.executor,
                            workers=cfg.workers, address=cfg.address,
                            provenance=how.provenance())

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_transfer

        print_transfer(result)
