"""The step plan under the names the engine plugins' tests use: :func:`run_episode` is
:func:`locoframe.run.run` on the ``step`` plan, the reference every other plan equals bit for
bit (docs/architecture.md §4)."""

from __future__ import annotations

from typing import Any

from locoframe.run import IDENTITY_QUAT, EpisodeResult, FallCheck, hold, place_standing, run

__all__ = ["IDENTITY_QUAT", "EpisodeResult", "FallCheck", "hold", "place_standing",
           "run_episode"]


def run_episode(*args: Any, **kwargs: Any) -> EpisodeResult:
    """:func:`locoframe.run.run` on the ``step`` plan."""
    return run(*args, stepping="step", **kwargs)
