"""``locoframe report``: a stability sweep's report, or several sweeps compared."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import Cli, CommandConfig
from locoframe.errors import ConfigError


class ReportConfig(CommandConfig):
    """``report``: one sweep folder, or several side by side into ``out``."""

    dir: Annotated[list[str], Cli(positional=True)] = Field(
        description="the sweep's --out folder (several: compared)")
    out: str | None = Field(None, description="folder for comparison.html/.md/.json (several "
                                              "folders)")


class Report(Command):
    """``report.html`` and ``report.md`` of one folder, or the comparison of several."""

    name = "report"
    help = ("report.html and report.md of a stability sweep folder, or several sweeps side by "
            "side (--out)")
    group = "analyse"
    Config = ReportConfig

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        if len(cfg.dir) == 1:
            if cfg.out is not None:
                raise ConfigError("--out is for comparing several sweep folders; one folder's "
                                  "report is written into it", field="out")
            from locoframe.report import write_report

            return write_report(Path(cfg.dir[0]))
        if cfg.out is None:
            raise ConfigError(f"comparing {len(cfg.dir)} sweep folders needs --out FOLDER",
                              field="out")
        from locoframe.report_compare import write_comparison

        return write_comparison([Path(d) for d in cfg.dir], Path(cfg.out))

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from rich.markup import escape

        from locoframe.output import console

        console.print(f"wrote {escape(result['html'])} and {escape(result['md'])}")
