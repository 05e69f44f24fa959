"""What the run store's files must hold (docs/execution.md §2): pydantic models, checked when
a folder is opened. Each model allows keys it does not name, so that a command's records can
carry their own fields; the commands' record models (:mod:`locoframe.experiments.records`)
derive from :class:`RunRecord`. Strict: a stored ``"3"`` is not the number 3.
"""

from __future__ import annotations

from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, model_validator


class Stored(BaseModel):
    """Base of the stored files' models: strict types, other keys allowed."""

    model_config = ConfigDict(extra="allow", strict=True)


class RunRecord(Stored):
    """One run file, ``runs/<id>.json``: its id (the file's name) and whether a samples table
    ``runs/<id>.parquet`` goes with it. The validation context gives ``run_id`` (from the
    file name) and ``config`` (the folder's configuration)."""

    #: Columns the samples table must have (subclasses name theirs).
    SAMPLE_COLUMNS: ClassVar[frozenset[str]] = frozenset()

    run_id: str
    has_samples: bool

    @model_validator(mode="after")
    def _named_by_its_file(self, info: ValidationInfo) -> RunRecord:
        stem = (info.context or {}).get("run_id")
        if stem is not None and self.run_id != stem:
            raise ValueError(f"holds run {self.run_id!r}, but its file is named for {stem!r}")
        return self


class InputFile(Stored):
    """An input file of a batch as recorded in ``config.json``: where it was, its content."""

    file: str
    sha256: str = Field(pattern=r"^[0-9a-f]{64}$")


class StoredConfig(Stored):
    """``config.json``: the batch's configuration (any keys) and the hashes of its input
    files by role (``inputs``)."""

    inputs: dict[str, InputFile] = Field(default_factory=dict)


class Provenance(Stored):
    """One command's entry in ``manifest.json``: the versions that made (part of) the runs."""

    locoframe_version: str | None = None
    engines: dict[str, str | None] = Field(default_factory=dict)
    engine: dict[str, Any] | None = None


class Manifest(Provenance):
    """``manifest.json``: the configuration, every command's provenance in order (the latest
    one also at the top level, for its readers) and the runs finished."""

    config: dict[str, Any] = Field(default_factory=dict)
    provenance: list[Provenance] = Field(default_factory=list)
    runs_finished: int | None = Field(None, ge=0)


class SearchState(Stored):
    """``state.json`` of a search: the optimiser's resumable state. Only the outer shape is
    checked here (every optimiser has these); the optimiser's ``restore`` reads its own
    fields, and an error there names the file too (:mod:`locoframe.experiments.gait_search`)."""

    iteration: int = Field(ge=0)
    g_best: list[float]
    g_fit: float | None
