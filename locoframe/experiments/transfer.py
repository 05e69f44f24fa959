"""``transfer``: every gait walked open loop on every engine (the Table 2.2 equivalent per
engine, and the cross-engine transfer matrix), through the execution layer.

Each cell is one seeded sine walk of ``duration_s``: forward distance, mean speed over the time
walked, and fall time (None: no fall). A cell whose engine diverged is marked failed.
"""

from __future__ import annotations

import contextlib
import re
from pathlib import Path
from typing import Any

from locoframe.errors import ConfigError
from locoframe.execution import (
    Executor,
    JobError,
    RunStore,
    WorkerSpec,
    counted,
    make_executor,
)
from locoframe.experiments.records import TransferRecord
from locoframe.experiments.resume import robot_inputs, versions
from locoframe.experiments.walk import run_walk
from locoframe.json_safe import json_safe
from locoframe.registry import get_registry
from locoframe.session import Session, make_controller, resolve_gait
from locoframe.spec import engines_record


def walk_gait(session: Session, job: dict[str, Any]) -> dict[str, Any]:
    """One open-loop walk of a gait (a job of the execution layer)."""
    name, gait = resolve_gait(session.robot, job["gait"])
    ctrl = make_controller("sine", session.robot, gait)
    s = run_walk(session.backend, session.robot, ctrl, gait=name, duration_s=job["duration_s"],
                 seed=job["seed"])
    out = {k: s.get(k) for k in ("forward_m", "lateral_m", "fell", "fall_time_s", "sim_time_s",
                                 "failed", "error")}
    walked = s["sim_time_s"] or 0.0
    out["speed_m_s"] = (s["forward_m"] / walked) if s.get("forward_m") is not None and walked \
        else None
    out["frequency_hz"] = gait.frequency_hz
    return out


def run_transfer(gaits: list[str], *, backends: list[str] | None = None, robot: str = "hoap2",
                 duration_s: float = 60.0, seed: int = 0, out: Path | None = None,
                 executor: str | Executor = "processes", workers: int | None = None,
                 address: str | None = None, provenance: dict[str, Any] | None = None
                 ) -> dict[str, Any]:
    """``{"robot", "duration_s", "gaits", "backends", "table": {gait: {backend: cell}}}``;
    ``provenance``: more of this command for ``manifest.json``."""
    names = backends or sorted(get_registry().classes("backends"))
    ids = [cell_id(g, names[0]) for g in gaits]
    if len(set(ids)) != len(ids):
        same = sorted({g for g, i in zip(gaits, ids, strict=True) if ids.count(i) > 1})
        raise ConfigError(f"gaits {', '.join(same)} would share one record (repeated, or "
                          "paths that differ only in punctuation); give each gait once",
                          field="gaits")
    cells = [(g, b) for g in gaits for b in names]
    table: dict[str, dict[str, Any]] = {g: {} for g in gaits}
    config = {"gaits": gaits, "backends": names, "robot": robot, "duration_s": duration_s,
              "seed": seed}
    engines = engines_record(robot, {b: None for b in names}) if out is not None else {}
    own = not isinstance(executor, Executor)
    ex = make_executor(executor, workers, address) if own else executor
    try:
        opened = (RunStore(out, config, inputs=robot_inputs(robot, gaits=gaits),
                           record=TransferRecord)
                  if out is not None else contextlib.nullcontext())
        with opened as store, (counted(lambda: len(store.finished()), len(cells))
                               if store is not None else contextlib.nullcontext()):
            if store is not None:
                store.write_manifest({**versions(names), **engines, **ex.describe(),
                                      **(provenance or {})})
            done = store.finished() if store is not None else set()
            for g, b in cells:  # resumed: finished cells from the store
                if cell_id(g, b) in done:
                    table[g][b] = {k: v for k, v in store.record(cell_id(g, b)).items()
                                   if k not in ("run_id", "has_samples")}
            todo = [(g, b) for g, b in cells if cell_id(g, b) not in done]
            jobs = [(WorkerSpec(b, robot), {"gait": g, "duration_s": duration_s, "seed": seed})
                    for g, b in todo]
            for i, result in ex.run_batch(walk_gait, jobs):
                g, b = todo[i]
                if isinstance(result, JobError):
                    result = {"failed": True, "error": result.error}
                table[g][b] = json_safe({"gait": g, "backend": b, **result})
                if store is not None:
                    store.add(cell_id(g, b), table[g][b])
            if store is not None:
                store.write_manifest({**versions(names), **engines, **ex.describe(),
                                      **(provenance or {})})
    finally:
        if own:
            ex.close()
    return {**config, "table": table}


def cell_id(gait: str, backend: str) -> str:
    """The store id of one (gait, engine) cell: the gait as given (a name, or a path without
    its ``.toml``), characters other than letters, digits, ``.``, ``_``, ``-`` as ``_``."""
    key = str(Path(gait).with_suffix("")) if gait.endswith(".toml") else gait
    return f"{re.sub(r'[^A-Za-z0-9._-]+', '_', key).strip('_')}--{backend}"
