"""Writing a sampled run to disk: ``samples.parquet``, ``run.json`` and plots."""

from __future__ import annotations

import json
from importlib.metadata import version
from pathlib import Path
from typing import Any

from locoframe.analysis.plots import plot_sections
from locoframe.analysis.poincare import section_spread
from locoframe.analysis.sampler import PoincareSampler, describe_indicators
from locoframe.execution.files import refuse_links, write_atomic, write_table
from locoframe.json_safe import json_safe

__all__ = ["json_safe", "write_run"]


def write_run(out: Path, summary: dict[str, Any], config: dict[str, Any],
              sampler: PoincareSampler, *, run: int = 0) -> dict[str, Any]:
    """Write the samples, the run record (summary, configuration, versions, spread) and plots."""
    if out.is_dir():
        refuse_links(out, ("plots",))
    out.mkdir(parents=True, exist_ok=True)
    samples = sampler.table(run)
    write_table(out / "samples.parquet", samples)
    spread = section_spread(samples) if len(samples) else samples
    plots = plot_sections(samples, out / "plots") if len(samples) else []
    record = {
        "summary": summary,
        "config": config,
        "versions": {"locoframe": version("locoframe"),
                     "engine": summary.get("engine", {}).get("engine_version")},
        "indicators": describe_indicators(sampler.indicators),
        "samples": len(samples),
        "gait_frame": sampler.gait_frame() is not None,
        "spread": spread.to_dict(orient="records"),
        "plots": [str(p.relative_to(out)) for p in plots],
    }
    write_atomic(out / "run.json", json.dumps(json_safe(record), indent=2))
    return record
