"""Stability under perturbation (thesis §5.3–5.4): many pushed walks per force level.

Each run walks with random horizontal torso pushes of one force level (``RandomPush``: U(0.25,
0.75) s pushes, U(0, 2) s pauses, random direction, from ``start_s``), samples the indicators at
the Poincaré sections after the start-up, for up to ``cycles`` gait cycles (thesis: 20 steps =
10 cycles), and stops at a fall. Instability is the spread of each indicator component across all
runs of a force level at a section (std with ddof = 1, and n); the success level of a force is
the fraction of runs that did not fall (Table 5.1).

Runs are identified by (force index, run index) and seeded by that id, so results do not depend
on the number of workers or on the order in which runs finish. Every finished run is written at
once (``runs/<id>.parquet`` and a line of ``runs.jsonl``); rerunning the same command skips the
runs already on disk, so an interrupted sweep resumes and loses at most the runs in flight.
"""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import pandas as pd

from locoframe.analysis.poincare import section_spread
from locoframe.analysis.sampler import PoincareSampler
from locoframe.experiments.record import json_safe
from locoframe.experiments.resume import check_same_config
from locoframe.perturbations.push import RandomPush

_WORKER: dict[str, Any] = {}


def _init(spec: dict[str, Any]) -> None:
    from locoframe.session import Session, make_controller, resolve_gait

    session = Session(spec["backend"], spec["robot"], spec["settings"])
    gait_name, gait = resolve_gait(session.robot, spec["gait"])
    _WORKER.update(session=session, gait=gait, gait_name=gait_name, spec=spec,
                   make_controller=make_controller)


def _run_one(job: tuple[int, int, float]) -> tuple[dict[str, Any], pd.DataFrame]:
    """One pushed walk; (record, samples) for run id (force index, run index)."""
    from locoframe.experiments.walk import run_walk
    from locoframe.session import make_indicators

    k, r, force = job
    w = _WORKER
    spec, session = w["spec"], w["session"]
    ctrl = w["make_controller"](spec["controller"], session.robot, w["gait"],
                                spec["controller_params"])
    sampler = PoincareSampler(session.robot, session.backend,
                              make_indicators(spec["indicators"]), start_s=spec["start_s"],
                              max_cycles=spec["cycles"])
    push = RandomPush({"force_n": force, "start_s": spec["start_s"]})
    seed = spec["seed"] * 1_000_003 + k * 10_007 + r
    summary = run_walk(session.backend, session.robot, ctrl, gait=w["gait_name"],
                       duration_s=spec["duration_s"], seed=seed, perturbations=[push],
                       observers=[sampler])
    run_id = f"f{k:03d}-r{r:05d}"
    samples = sampler.table(run=k * 100_000 + r)
    samples.insert(1, "force_n", force)
    record = {"run_id": run_id, "force_index": k, "force_n": force, "run": r, "seed": seed,
              **{key: summary[key] for key in ("fell", "fall_time_s", "forward_m",
                                                "lateral_m", "sim_time_s")},
              "samples": len(samples)}
    if "error" in summary:
        record["error"] = summary["error"]
    return record, samples


def run_stability(out: Path, *, forces: list[float], runs: int, backend: str = "mujoco",
                  robot: str = "hoap2", controller: str = "sine", gait: str | None = None,
                  controller_params: dict[str, Any] | None = None,
                  settings: dict[str, Any] | None = None, indicators: list[str] | None = None,
                  start_s: float = 5.0, cycles: int = 10, frequency_hz: float | None = None,
                  seed: int = 0, workers: int = 1) -> dict[str, Any]:
    """Run (or resume) the sweep; returns the summary also written to ``summary.json``."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "runs").mkdir(exist_ok=True)
    spec = {"backend": backend, "robot": robot, "controller": controller, "gait": gait,
            "controller_params": controller_params or {}, "settings": settings or {},
            "indicators": indicators, "start_s": start_s, "cycles": cycles, "seed": seed,
            "forces": list(forces), "runs": runs}
    check_same_config(out / "config.json", spec, ignore=("runs",))  # more runs: fine
    (out / "config.json").write_text(json.dumps(spec, indent=2))
    spec["duration_s"] = start_s + cycles / (frequency_hz or _gait_frequency(spec)) + 0.5
    done = _finished(out)
    jobs = [(k, r, f) for k, f in enumerate(forces) for r in range(runs)
            if f"f{k:03d}-r{r:05d}" not in done]
    if jobs:
        with ProcessPoolExecutor(workers, initializer=_init, initargs=(spec,)) as pool, \
                (out / "runs.jsonl").open("a") as log:
            for record, samples in pool.map(_run_one, jobs):
                samples.to_parquet(out / "runs" / f"{record['run_id']}.parquet", index=False)
                log.write(json.dumps(json_safe(record)) + "\n")
                log.flush()
    return summarise(out)


def _gait_frequency(spec: dict[str, Any]) -> float:
    from locoframe.registry import get_registry
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robot = load_robot(get_registry().robot_path(spec["robot"]))
    return resolve_gait(robot, spec["gait"])[1].frequency_hz


def _finished(out: Path) -> set[str]:
    """Run ids whose record and samples are both on disk."""
    log = out / "runs.jsonl"
    if not log.exists():
        return set()
    ids = {json.loads(line)["run_id"] for line in log.read_text().splitlines() if line}
    return {i for i in ids if (out / "runs" / f"{i}.parquet").exists()}


def summarise(out: Path) -> dict[str, Any]:
    """Success level per force, spread per (force, indicator, component, section); on disk too."""
    records = pd.DataFrame([json.loads(line) for line in
                            (out / "runs.jsonl").read_text().splitlines() if line])
    records = records.drop_duplicates("run_id", keep="last")
    frames = [pd.read_parquet(p) for p in sorted((out / "runs").glob("*.parquet"))]
    samples = pd.concat([f for f in frames if len(f)], ignore_index=True) if frames else None
    success = (records.groupby("force_n")["fell"].agg(lambda s: 1.0 - s.mean())
               .rename("success").reset_index())
    success["runs"] = records.groupby("force_n").size().to_numpy()
    success.to_csv(out / "success.csv", index=False)
    if samples is not None and len(samples):
        samples.to_parquet(out / "samples.parquet", index=False)
        spread = pd.concat([section_spread(g).assign(force_n=f)
                            for f, g in samples.groupby("force_n")], ignore_index=True)
        spread.to_parquet(out / "spread.parquet", index=False)
    summary = {"out": str(out), "runs": len(records),
               "success": success.to_dict(orient="records")}
    (out / "summary.json").write_text(json.dumps(json_safe(summary), indent=2))
    return summary
