"""``locoframe pick``: the best gait of a search that walks a longer horizon."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import Cli, CommandConfig, SeedOption, WorkersOption
from locoframe.preflight import MAX_RUN_S


class PickConfig(WorkersOption, SeedOption, CommandConfig):
    """``pick``."""

    dir: Annotated[str, Cli(positional=True)] = Field(description="the search's --out folder")
    duration: float = Field(60.0, gt=0, le=MAX_RUN_S, description="re-check horizon, s")
    top: int = Field(10, ge=1, description="best distinct candidates re-checked")
    out: str | None = Field(None, description="gait file to write (default "
                                              "DIR/picked-<duration>s.toml)")
    name: str | None = Field(None, description="the gait's name (default: the file's stem)")
    force: bool = Field(False, description="replace the gait file if it exists")


class Pick(Command):
    """Re-walk the search's best distinct candidates; write the best that does not fall."""

    name = "pick"
    help = "the best gait of a search that walks a longer horizon"
    group = "analyse"
    Config = PickConfig

    def check(self, cfg: Any) -> None:
        """Nothing before the run: pick reads its folder and says what is missing."""

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.gait_pick import pick_gait

        return pick_gait(Path(cfg.dir), duration_s=cfg.duration, top=cfg.top, seed=cfg.seed,
                         out=Path(cfg.out) if cfg.out else None, name=cfg.name,
                         workers=cfg.workers, command=how.command_line(), force=cfg.force)

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_pick

        print_pick(result)
