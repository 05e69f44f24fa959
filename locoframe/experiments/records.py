"""What the experiment commands store, as pydantic models (docs/execution.md §2, docs/stability.md
§1): the run records of a sweep, a search and a transfer; a sweep's ``summary.json``, a gain
grid's ``grid.json`` and a search's ``config.json`` as their readers (``report``, ``pick``) use
them. A stored file is checked against its model before anything reads it: a run file that does
not validate is done again, any other is one error naming it. Other keys are allowed (older and
newer files carry more or fewer); the ones named here are the ones read.
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import Field, ValidationInfo, model_validator

from locoframe.execution.schemas import RunRecord, Stored

Number = float | None


class StabilityRecord(RunRecord):
    """One pushed walk of a sweep, ``runs/f<k>-r<r>.json``: force level ``k`` of the sweep's
    ``forces``, run ``r``; a failed run (diverged, or its job raised) has ``fell`` None."""

    SAMPLE_COLUMNS: ClassVar[frozenset[str]] = frozenset(
        {"run", "force_n", "time", "cycle", "section", "indicator", "component", "value"})

    force_index: int = Field(ge=0)
    force_n: float
    run: int = Field(ge=0)
    seed: int = Field(ge=0)
    failed: bool
    fell: bool | None
    fall_time_s: Number = None
    steps_walked: Number = Field(None, ge=0)
    pushes: int = Field(0, ge=0)
    push_s: float = Field(0.0, ge=0)

    @model_validator(mode="after")
    def _is_its_run(self, info: ValidationInfo) -> StabilityRecord:
        if self.run_id != f"f{self.force_index:03d}-r{self.run:05d}":
            raise ValueError(f"force_index {self.force_index} and run {self.run} are not run "
                             f"{self.run_id!r}")
        if not self.failed and self.fell is None:
            raise ValueError("a run that did not fail must say whether it fell")
        forces = ((info.context or {}).get("config") or {}).get("forces")
        if forces is not None and (self.force_index >= len(forces)
                                   or forces[self.force_index] != self.force_n):
            raise ValueError(f"force_n {self.force_n} is not force level {self.force_index} of "
                             f"the sweep's forces {forces}")
        return self


class SearchRecord(RunRecord):
    """One evaluation of a search, ``runs/i<iteration>-p<particle>[-<engine>].json``."""

    iteration: int = Field(ge=0)
    particle: int = Field(ge=0)
    backend: str
    fitness: float
    x: list[float] | None = None  # absent when the job raised
    failed: bool = False

    @model_validator(mode="after")
    def _is_its_run(self) -> SearchRecord:
        stem = f"i{self.iteration:05d}-p{self.particle:03d}"
        if self.run_id not in (stem, f"{stem}-{self.backend}"):
            raise ValueError(f"iteration {self.iteration}, particle {self.particle} and backend "
                             f"{self.backend!r} are not run {self.run_id!r}")
        return self


class TransferRecord(RunRecord):
    """One cell of a transfer, ``runs/<gait>--<engine>.json``."""

    gait: str
    backend: str
    failed: bool | None = None
    forward_m: Number = None
    fell: bool | None = None
    fall_time_s: Number = None
    speed_m_s: Number = None

    @model_validator(mode="after")
    def _walked(self) -> TransferRecord:
        if not self.failed and (self.forward_m is None or self.fell is None):
            raise ValueError("a cell that did not fail needs forward_m and fell")
        return self


class SearchConfigFile(Stored):
    """A search's ``config.json`` as ``pick`` and the start-up report read it."""

    backend: str
    robot: str
    frequency_hz: float = Field(gt=0)
    particles: int = Field(ge=1)
    iterations: int = Field(ge=0)
    horizon_s: float = Field(gt=0)
    seed: int = Field(ge=0)
    amplitude_scale: float
    settings: dict[str, Any] = Field(default_factory=dict)
    backends: list[str] | None = None
    gait: str | None = None
    servo: Literal["pd", "velocity-limited"] | None = None
    protocol: str | None = None
    fitness_rule: str | None = None


class _SuccessRow(Stored):
    force_n: float
    runs: int = Field(ge=0)
    failed: int = Field(ge=0)
    falls: int | None = None
    steps_fraction: Number
    steps_fraction_ci: list[Number] = Field(min_length=2, max_length=2)
    no_fall: Number
    no_fall_ci: list[Number] = Field(min_length=2, max_length=2)


class _LevelRow(Stored):
    level: float
    force_n: Number
    force_ci: list[Number] = Field(min_length=2, max_length=2)
    censored: bool
    last_at_or_above: Number = None


class _QualityRow(Stored):
    rank: int
    indicator: str
    component: str
    section: float
    auc_within_force: Number = None
    auc_lower: Number = None
    pairs_within_force: int = 0
    auc_pooled: Number = None
    spearman_rho: Number = None
    levels: int = 0
    spread_ratio: Number = None


class _PushRow(Stored):
    force_n: float
    runs: int = Field(ge=0)
    pushes_per_run: Number = None
    push_s_per_run: Number = None


class SweepSummary(Stored):
    """A sweep's ``summary.json`` as the report reads it (docs/stability.md §1)."""

    backend: str
    robot: str
    gait: str
    controller: str
    forces: list[float] = Field(min_length=1)
    runs: int = Field(ge=0)
    failed: int = Field(ge=0)
    success: list[_SuccessRow]
    success_levels: dict[str, Number] = Field(default_factory=dict)
    success_levels_detail: list[_LevelRow] = Field(default_factory=list)
    success_levels_no_fall_detail: list[_LevelRow] = Field(default_factory=list)
    indicator_quality: list[_QualityRow] = Field(default_factory=list)
    pushes: list[_PushRow] = Field(default_factory=list)
    notes: list[str] = Field(default_factory=list)


class _GridPair(Stored):
    gamma_l: float
    gamma_f: float
    success_levels: dict[str, Number]
    mcnemar_p: Number = None
    only_open_loop_fell: int = 0
    only_feedback_fell: int = 0
    steps_diff: Number = None
    steps_diff_ci: list[Number] = Field(min_length=2, max_length=2)


class GainGrid(Stored):
    """A gain grid's ``grid.json`` as the report reads it."""

    levels: list[float]
    pairs: list[_GridPair]
    open_loop: dict[str, Any] = Field(default_factory=dict)
