"""Stability under perturbation (thesis §5.3–5.4): many pushed walks per force level.

Each run walks with random horizontal torso pushes of one force level (``RandomPush``: U(0.25,
0.75) s pushes, U(0, 2) s pauses, random direction, from ``start_s``), samples the indicators at
the Poincaré sections after the start-up, for up to ``cycles`` gait cycles (thesis: 20 steps =
10 cycles), and stops at a fall. Instability is the spread of each indicator component across all
runs of a force level at a section (std with ddof = 1, and n); the success level of a force is
the fraction of runs that did not fall (Table 5.1).

Runs are identified by (force index, run index) and seeded by ``SeedSequence([seed, k, r])``,
so results do not depend on the executor, the number of workers or the order in which runs
finish. Runs go through :mod:`locoframe.execution`: every finished run is in the run store the
moment it arrives, and rerunning the same command resumes (docs/execution.md). A run that went
wrong (the engine diverged, or the job raised) is recorded as failed with its reason and counted
apart: it is neither a fall nor a success.
"""

from __future__ import annotations

import json
from importlib.metadata import version
from pathlib import Path
from typing import Any

import pandas as pd

from locoframe.analysis.poincare import section_spread
from locoframe.analysis.sampler import PoincareSampler
from locoframe.errors import ConfigError
from locoframe.execution import (
    BatchProgress,
    Executor,
    JobError,
    RunStore,
    WorkerSpec,
    make_executor,
    run_seed,
)
from locoframe.execution.store import write_atomic
from locoframe.experiments.walk import run_walk
from locoframe.json_safe import json_safe
from locoframe.perturbations.push import RandomPush
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.session import Session, make_controller, make_indicators, resolve_gait


def pushed_walk(session: Session, job: dict[str, Any]) -> tuple[dict[str, Any], pd.DataFrame]:
    """One pushed walk (a job of the execution layer): (record, samples)."""
    spec, k, r, force = job["spec"], job["k"], job["r"], job["force"]
    robot, backend = session.robot, session.backend
    gait_name, gait = resolve_gait(robot, spec["gait"])
    ctrl = make_controller(spec["controller"], robot, gait, spec["controller_params"])
    sampler = PoincareSampler(robot, backend, make_indicators(spec["indicators"]),
                              start_s=spec["start_s"], max_cycles=spec["cycles"])
    push = RandomPush({"force_n": force, "start_s": spec["start_s"]})
    seed = run_seed(spec["seed"], k, r)
    summary = run_walk(backend, robot, ctrl, gait=gait_name, duration_s=spec["duration_s"],
                       seed=seed, perturbations=[push], observers=[sampler])
    samples = sampler.table(run=k * 100_000 + r)
    samples.insert(1, "force_n", force)
    record = {"force_index": k, "force_n": force, "run": r, "seed": seed,
              **{key: summary[key] for key in ("fell", "fall_time_s", "forward_m",
                                                "lateral_m", "sim_time_s")},
              "failed": bool(summary.get("failed", False)), "samples": len(samples)}
    if "error" in summary:
        record["error"] = summary["error"]
    return record, samples


def run_id(k: int, r: int) -> str:
    """The store id of run r at force index k."""
    return f"f{k:03d}-r{r:05d}"


def run_stability(out: Path, *, forces: list[float], runs: int, backend: str = "mujoco",
                  robot: str = "hoap2", controller: str = "sine", gait: str | None = None,
                  controller_params: dict[str, Any] | None = None,
                  settings: dict[str, Any] | None = None, indicators: list[str] | None = None,
                  start_s: float = 5.0, cycles: int = 10, frequency_hz: float | None = None,
                  seed: int = 0, workers: int | None = None, executor: str | Executor =
                  "processes", address: str | None = None, progress: bool = False
                  ) -> dict[str, Any]:
    """Run (or resume) the sweep; returns the summary also written to ``summary.json``."""
    if not forces or len(set(forces)) != len(forces):
        raise ConfigError(f"forces must be a non-empty list without repeats, got {forces}",
                          field="forces")
    spec = {"backend": backend, "robot": robot, "controller": controller, "gait": gait,
            "controller_params": controller_params or {}, "settings": settings or {},
            "indicators": indicators, "start_s": start_s, "cycles": cycles, "seed": seed,
            "forces": list(forces), "runs": runs}
    duration = start_s + cycles / (frequency_hz or _gait_frequency(spec)) + 0.5
    own = not isinstance(executor, Executor)
    ex = make_executor(executor, workers, address) if own else executor
    try:
        with RunStore(out, spec, ignore=("runs",)) as store:  # more runs: fine
            jobs = [{"spec": {**spec, "duration_s": duration}, "k": k, "r": r, "force": f}
                    for k, f in enumerate(forces) for r in range(runs)
                    if run_id(k, r) not in store.finished()]
            store.write_manifest(_manifest(spec, ex))
            _run_jobs(store, ex, WorkerSpec(backend, robot, settings or {}), jobs,
                      total=len(forces) * runs, progress=progress)
            store.write_manifest(_manifest(spec, ex))
            return summarise(store)
    finally:
        if own:
            ex.close()


def _run_jobs(store: RunStore, ex: Executor, worker: WorkerSpec, jobs: list[dict[str, Any]],
              *, total: int, progress: bool) -> None:
    """Run ``jobs``, writing each result to the store as it arrives."""
    with BatchProgress(total, total - len(jobs), enabled=progress, label="pushed walks") as bar:
        for i, result in ex.map_unordered(pushed_walk, [(worker, j) for j in jobs]):
            job = jobs[i]
            rid = run_id(job["k"], job["r"])
            if isinstance(result, JobError):
                record = {"force_index": job["k"], "force_n": job["force"], "run": job["r"],
                          "seed": run_seed(job["spec"]["seed"], job["k"], job["r"]),
                          "failed": True, "fell": None, "error": result.error}
                store.add(rid, record)
            else:
                record, samples = result
                store.add(rid, record, samples)
            bar.advance(failed=bool(record.get("failed")))


def _manifest(spec: dict[str, Any], ex: Executor) -> dict[str, Any]:
    """Versions, engine settings and executor for ``manifest.json``."""
    cls = get_registry().get("backends", spec["backend"])
    return {"locoframe_version": version("locoframe"), "engine": {
        "backend": cls.name, "engine_version": cls.engine_version(),
        "settings": cls.Settings.model_validate(spec["settings"]).model_dump()},
        **ex.describe()}


def _gait_frequency(spec: dict[str, Any]) -> float:
    robot = load_robot(get_registry().robot_path(spec["robot"]))
    return resolve_gait(robot, spec["gait"])[1].frequency_hz


def summarise(store: RunStore) -> dict[str, Any]:
    """Success level per force, spread per (force, indicator, component, section); on disk too.

    Failed runs (diverged or raised) are counted per force and left out of the success level.
    A sweep whose runs produced no samples still writes its tables, and says why.
    """
    out = store.out
    records = store.records()
    rows, notes = [], []
    for f in store.config["forces"]:
        at = [r for r in records if r["force_n"] == f]
        valid = [r for r in at if not r.get("failed")]
        falls = sum(bool(r["fell"]) for r in valid)
        rows.append({"force_n": f, "runs": len(valid), "failed": len(at) - len(valid),
                     "success": 1.0 - falls / len(valid) if valid else None})
    success = pd.DataFrame(rows)
    success.to_csv(out / "success.csv", index=False)
    frames = [store.samples(r["run_id"]) for r in store.records() if r.get("has_samples")]
    frames = [f for f in frames if f is not None and len(f)]
    if frames:
        samples = pd.concat(frames, ignore_index=True)
        samples.to_parquet(out / "samples.parquet", index=False)
        spread = pd.concat([section_spread(g).assign(force_n=f)
                            for f, g in samples.groupby("force_n")], ignore_index=True)
        spread.to_parquet(out / "spread.parquet", index=False)
    else:
        notes.append("no run produced samples (every run fell or failed before sampling "
                     "began, or none ran): no spread table")
    failed_total = int(success["failed"].sum())
    if failed_total:
        notes.append(f"{failed_total} run(s) failed (engine diverged or the job raised); see "
                     "their records in runs/ and the 'failed' column of success.csv")
    summary = {"out": str(out), "runs": len(records), "failed": failed_total,
               "success": success.to_dict(orient="records"), "notes": notes}
    write_atomic(out / "summary.json", json.dumps(json_safe(summary), indent=2))
    return summary
