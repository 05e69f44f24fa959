"""Stability under perturbation (thesis §5.3–5.4): many pushed walks per force level.

Each run walks with random torso pushes of one force level (``RandomPush``: U(0.25,
0.75) s pushes, U(0, 2) s pauses, random direction, from ``start_s``), samples the indicators at
the Poincaré sections after the start-up, for up to ``cycles`` gait cycles (thesis: 20 steps =
10 cycles), and stops at a fall. Instability is the spread of each indicator component across all
runs of a force level at a section (std with ddof = 1, and n). Success per force is measured
both ways, with intervals: the thesis' mean fraction of the steps walked (a step is half a gait
cycle after the start-up; Table 5.1) and the fraction of runs without a fall
(:mod:`locoframe.analysis.success`); indicator quality is in
:mod:`locoframe.analysis.indicator_quality`. ``summary.json`` is documented in
docs/stability.md §1; ``locoframe stability`` ends by writing ``report.html``
(:mod:`locoframe.report`).

Pushes are horizontal by default (``push_direction="horizontal"``); ``"perpendicular"`` is the
thesis' wording, perpendicular to the torso's up axis (:mod:`locoframe.perturbations.push`).
The default stays horizontal so that existing sweep folders resume as the same experiment and
the README's figures keep their meaning. The two differ: the starter gait walks with the torso
pitched forward by 0.24 rad (14°, measured), so a perpendicular push along the torso's forward
axis is tilted 14° out of the ground plane (docs/stability.md §4).

Runs are identified by (force index, run index) and seeded by ``SeedSequence([seed, k, r])``,
so results do not depend on the executor, the number of workers or the order in which runs
finish. Runs go through :mod:`locoframe.execution`: every finished run is in the run store the
moment it arrives, and rerunning the same command resumes (docs/execution.md). A run that went
wrong (the engine diverged, or the job raised) is recorded as failed with its reason and counted
apart: it is neither a fall nor a success.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Any

import pandas as pd

from locoframe.analysis.indicator_quality import indicator_quality, spread_table
from locoframe.analysis.sampler import PoincareSampler
from locoframe.analysis.success import level_key, steps_walked, success_table
from locoframe.backend import GRAVITY
from locoframe.errors import ConfigError, LocoframeWarning
from locoframe.execution import (
    BatchProgress,
    Executor,
    JobError,
    RunStore,
    WorkerSpec,
    counted,
    make_executor,
    run_seed,
)
from locoframe.execution.files import write_atomic, write_table
from locoframe.experiments.perturbation_sweep import (
    harsher,
    level_unit,
    run_perturbations,
    success_levels_along,
    sweep_spec,
)
from locoframe.experiments.records import StabilityRecord
from locoframe.experiments.resume import robot_inputs, versions
from locoframe.experiments.walk import walk_summary
from locoframe.json_safe import json_safe
from locoframe.registry import get_registry
from locoframe.render.recording import PoseRecorder
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import Session, make_controller, make_indicators, resolve_gait
from locoframe.spec import RunSpec, run_spec


def pushed_walk(session: Session, job: dict[str, Any]) -> tuple[dict[str, Any], pd.DataFrame]:
    """One pushed walk (a job of the execution layer): (record, samples).

    ``job``: ``spec`` (the sweep's), ``run`` (its :class:`~locoframe.spec.RunSpec`; built
    from ``spec`` if absent), ``k``, ``r``, ``force``; ``stepping`` insists on a plan
    (``"step"``: the benchmark's reference; every plan gives the same results)."""
    spec, k, r, force = job["spec"], job["k"], job["r"], job["force"]
    robot, backend = session.robot, session.backend
    run_: RunSpec = job.get("run") or run_spec(  # a sweep's jobs carry the one it resolved
        backend=backend.name, robot=robot.name, gait=spec["gait"], model=robot,
        controller=spec["controller"], controller_params=spec.get("controller_params"),
        settings=spec.get("settings"))
    gait_name, gait = run_.gait_name, run_.gait
    ctrl = make_controller(run_.controller, robot, gait, run_.controller_params)
    seed = run_seed(spec["seed"], k, r)
    sampler = PoincareSampler(robot, backend, make_indicators(spec["indicators"]),
                              start_s=spec["start_s"], max_cycles=spec["cycles"])
    extra = [PoseRecorder(robot, backend)] if spec.get("record_poses") else []
    perts = run_perturbations(spec, force)
    # planned once from what the parts declare (docs/architecture.md §4): on MuJoCo an open-loop
    # gait runs through the engine's rollout between the samples
    res = run(backend, robot, ctrl, duration_s=spec["duration_s"], seed=seed,
              perturbations=perts, observers=[sampler, *extra], stepping=job.get("stepping"))
    if extra and job.get("poses_to"):  # beside the run's record (docs/stability.md §1)
        extra[0].recording(fall_time_s=res.fall_time_s if res.fell else None,
                           meta={"gait": gait_name, "force_n": force, "seed": seed}
                           ).save(job["poses_to"])
    summary = walk_summary(res, backend, robot, ctrl, gait=gait_name)
    samples = sampler.table(run=k * 100_000 + r)
    samples.insert(1, "force_n", force)
    failed = bool(summary.get("failed", False))
    end = summary["sim_time_s"]
    pushes = [e for p in perts for e in p.log() if e["t_s"] < end]
    record = {"force_index": k, "force_n": force, "run": r, "seed": seed,
              **{key: summary[key] for key in ("fell", "fall_time_s", "forward_m",
                                                "lateral_m", "sim_time_s")},
              "failed": failed, "samples": len(samples),
              # steps (half cycles) walked after the start-up, from the fall time and the
              # gait's frequency (analysis.success.steps_walked; docs/stability.md §2)
              "steps_walked": steps_walked(
                  fell=None if failed else summary["fell"], fall_time_s=summary["fall_time_s"],
                  start_s=spec["start_s"], frequency_hz=gait.frequency_hz,
                  cycles=spec["cycles"]),
              "gait_frequency_hz": gait.frequency_hz, "plan": summary["plan"],
              "pushes": len(pushes),
              "push_s": sum(min(e["duration_s"], end - e["t_s"]) for e in pushes)}
    if "error" in summary:
        record["error"] = summary["error"]
    return record, samples


#: ``--force-unit``: the force levels in newtons, or as fractions of the robot's weight M g.
FORCE_UNITS = ("newton", "weight")
#: Largest force level as a fraction of the weight: a push of the whole weight is a typo.
MAX_WEIGHT_FRACTION = 1.0


def sweep_forces(forces: list[float], unit: str, robot: str) -> dict[str, Any]:
    """The sweep's force levels in newtons, ``{"forces": [...]}``, and for ``unit`` ``weight``
    (``forces`` fractions of M g) also ``force_unit``, ``force_fractions`` and ``weight_n``,
    the keys the sweep's configuration records (absent for newtons, so folders written
    without them resume)."""
    if unit not in FORCE_UNITS:
        raise ConfigError(f"force unit {unit!r}; allowed: {', '.join(FORCE_UNITS)}",
                          field="force_unit")
    if unit == "newton":
        return {"forces": list(forces)}
    too_big = [f for f in forces if f > MAX_WEIGHT_FRACTION]
    if too_big:
        raise ConfigError(f"force levels {too_big} are fractions of the robot's weight "
                          f"(--force-unit weight); allowed: 0 to {MAX_WEIGHT_FRACTION:g}",
                          field="forces")
    weight = load_robot(get_registry().robot_path(robot)).mass * GRAVITY
    return {"forces": [f * weight for f in forces], "force_unit": "weight",
            "force_fractions": list(forces), "weight_n": weight}


def run_id(k: int, r: int) -> str:
    """The store id of run r at force index k."""
    return f"f{k:03d}-r{r:05d}"


def run_stability(out: Path, *, forces: list[float], runs: int, backend: str = "mujoco",
                  robot: str = "hoap2", controller: str = "sine", gait: str | None = None,
                  controller_params: dict[str, Any] | None = None,
                  settings: dict[str, Any] | None = None, indicators: list[str] | None = None,
                  start_s: float = 5.0, cycles: int = 10, frequency_hz: float | None = None,
                  seed: int = 0, workers: int | None = None, executor: str | Executor =
                  "processes", address: str | None = None, progress: bool = False,
                  push_direction: str = "horizontal",
                  record_poses: bool = False, force_unit: str = "newton",
                  perturbation: str = "push",
                  perturbation_params: dict[str, dict[str, Any]] | None = None,
                  provenance: dict[str, Any] | None = None, resolved: RunSpec | None = None
                  ) -> dict[str, Any]:
    """Run (or resume) the sweep; returns the summary also written to ``summary.json``.

    ``perturbation``: the registered perturbation swept, ``forces`` its levels (in its unit;
    push: N); ``perturbation_params``: name -> fields, the swept one's other fields and the
    perturbations held fixed at a level (``--set``;
    :mod:`locoframe.experiments.perturbation_sweep`).

    ``force_unit``: ``"newton"`` (default) or ``"weight"``: ``forces`` are fractions of the
    robot's weight M g, pushed as that many newtons (:func:`sweep_forces`).
    ``push_direction``: ``"horizontal"`` (default) or ``"perpendicular"`` (to the torso's up
    axis; module docstring). ``locoframe stability`` then writes ``report.html`` and
    ``report.md`` (:mod:`locoframe.report`).
    ``record_poses``: also record every run's frames (30 fps, with the CoP/ZMP/CMP overlays)
    as ``runs/<id>.poses.npz``, for ``locoframe render`` afterwards (never in the workers).
    ``resolved``: the sweep's :class:`~locoframe.spec.RunSpec` if the command's check built it
    (from these same arguments); else it is built here, once.
    ``provenance``: more of this command for its entry in ``manifest.json`` (the command line,
    the ``--config`` file's hash: :func:`locoframe.execution.resume.invocation`).
    """
    if not forces or len(set(forces)) != len(forces):
        raise ConfigError(f"forces must be a non-empty list without repeats, got {forces}",
                          field="forces")
    spec = {"backend": backend, "robot": robot, "controller": controller, "gait": gait,
            "controller_params": controller_params or {}, "settings": settings or {},
            "indicators": indicators, "start_s": start_s, "cycles": cycles, "seed": seed,
            **sweep_forces(forces, force_unit, robot), "runs": runs,
            **sweep_spec(perturbation, forces, perturbation_params or {})}
    if "perturbation" in spec and force_unit != "newton":
        raise ConfigError(f"--force-unit {force_unit} is for push sweeps; the levels of "
                          f"{perturbation!r} are in its own unit", field="force_unit")
    if push_direction not in ("horizontal", "perpendicular"):
        raise ConfigError(f"push direction {push_direction!r}; allowed: horizontal, "
                          "perpendicular", field="push_direction")
    if push_direction != "horizontal":  # absent means horizontal: folders without the key resume
        spec["push_direction"] = push_direction
    if record_poses:  # absent means not recorded: likewise
        spec["record_poses"] = True
    resolved = resolved or run_spec(backend=backend, robot=robot, gait=gait,
                                    controller=controller, settings=settings,
                                    controller_params=spec["controller_params"])
    duration = start_s + cycles / (frequency_hz or resolved.gait.frequency_hz) + 0.5
    inputs = robot_inputs(robot, gaits=[gait], controller=controller,
                          controller_params=spec["controller_params"])
    own = not isinstance(executor, Executor)
    ex = make_executor(executor, workers, address) if own else executor
    try:
        with RunStore(out, spec, ignore=("runs",), inputs=inputs,  # more runs: fine
                      record=StabilityRecord) as store:
            asked, runs = runs, _runs_per_level(store, runs)
            wanted = {run_id(k, r) for r in range(runs) for k in range(len(forces))}
            with counted(lambda: len(store.finished() & wanted), len(wanted)):
                # run-major order: a sweep stopped part-way has every force level, with fewer runs
                done = store.finished()
                jobs = [{"spec": {**spec, "duration_s": duration}, "run": resolved,
                         "k": k, "r": r, "force": f,
                         "poses_to": str(out / "runs" / f"{run_id(k, r)}.poses.npz")}
                        for r in range(runs) for k, f in enumerate(spec["forces"])
                        if run_id(k, r) not in done]
                store.write_manifest({**_manifest(resolved, ex), **(provenance or {})})
                _run_jobs(store, ex, WorkerSpec(backend, robot, resolved.engine.settings), jobs,
                          total=len(forces) * runs, progress=progress)
                store.write_manifest({**_manifest(resolved, ex), **(provenance or {})})
                summary = summarise(store, asked=asked,
                                    gait=(resolved.gait_name, resolved.gait.frequency_hz))
    finally:
        if own:
            ex.close()
    return summary


def _runs_per_level(store: RunStore, runs: int) -> int:
    """The runs per force level of this sweep: ``runs``, or more if the folder already holds
    more (they are kept, counted and labelled so; a warning and a note in the summary say
    so)."""
    stored = max((store.record(k)["run"] + 1 for k in store.finished()), default=0)
    if stored > runs:
        warnings.warn(f"{store.out}: --runs {runs} asked, but {stored} runs per force level are "
                      f"stored there: they are kept, and the summary covers all {stored}",
                      LocoframeWarning, stacklevel=3)
        runs = stored
    if store.config["runs"] != runs:
        store.set_config("runs", runs)
    return runs


def _run_jobs(store: RunStore, ex: Executor, worker: WorkerSpec, jobs: list[dict[str, Any]],
              *, total: int, progress: bool) -> None:
    """Run ``jobs``, writing each result to the store as it arrives."""
    with BatchProgress(total, total - len(jobs), enabled=progress, label="pushed walks") as bar:
        for i, result in ex.run_batch(pushed_walk, [(worker, j) for j in jobs]):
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


def _manifest(run: RunSpec, ex: Executor) -> dict[str, Any]:
    """Versions, the engine settings the runs use and the executor for ``manifest.json``."""
    return {**versions([run.engine.backend]), "engine": run.engine.describe(), **ex.describe()}


def _gait(spec: dict[str, Any]) -> tuple[str, float]:
    """The gait's name and frequency, Hz."""
    robot = load_robot(get_registry().robot_path(spec["robot"]))
    name, gait = resolve_gait(robot, spec["gait"])
    return name, gait.frequency_hz


def summarise(store: RunStore, *, confidence: float = 0.95, asked: int | None = None,
              gait: tuple[str, float] | None = None) -> dict[str, Any]:
    """Success measures, success levels, spread and indicator quality; on disk too.

    Writes ``success.csv`` (one row per force: both measures with intervals), ``samples.parquet``,
    ``spread.parquet`` (std with its bootstrap interval per force, indicator, component,
    section), ``indicator_quality.csv`` (the ranking) and ``summary.json`` (docs/stability.md
    §1). Failed runs (diverged or raised) are counted per force and left out of both measures.
    A sweep whose runs produced no samples still writes its tables, and says why. ``asked``:
    the runs per level the command asked for (fewer than the folder holds: a note says so).
    """
    out, spec = store.out, store.config
    forces = list(spec["forces"])
    gait_name, frequency = gait or _gait(spec)
    cycles = int(spec["cycles"])
    records = [_with_steps(r, spec, frequency) for r in store.records()]
    notes: list[str] = []
    if asked is not None and asked < spec["runs"]:
        notes.append(f"--runs {asked} asked, but {spec['runs']} runs per force level were "
                     f"stored: all {spec['runs']} are kept and summarised")
    success = success_table(records, forces, steps_per_run=2 * cycles, confidence=confidence,
                            seed=spec["seed"])
    success["success"] = success["no_fall"]  # a second name, for that column's readers
    write_table(out / "success.csv", success)
    sign = harsher(spec)
    levels = success_levels_along(forces, sign, success["steps_fraction"],
                                  success["steps_fraction_lo"], success["steps_fraction_hi"])
    levels_no_fall = success_levels_along(forces, sign, success["no_fall"],
                                          success["no_fall_lo"], success["no_fall_hi"])
    frames = [store.samples(r["run_id"]) for r in records if r.get("has_samples")]
    frames = [f for f in frames if f is not None and len(f)]
    quality = pd.DataFrame()
    if frames:
        samples = pd.concat(frames, ignore_index=True)
        write_table(out / "samples.parquet", samples)
        spread = spread_table(samples, confidence=confidence, seed=spec["seed"])
        write_table(out / "spread.parquet", spread)
        quality = indicator_quality(samples, records, spread, frequency_hz=frequency,
                                    steps_per_run=2 * cycles)
        write_table(out / "indicator_quality.csv", quality)
        if not quality["auc_within_force"].notna().any():
            notes.append("no force level has both runs that fell and runs that did not (with "
                         "samples): no fall-separation AUC; the ranking is by rank correlation")
    else:
        notes.append("no run produced samples (every run fell or failed before sampling "
                     "began, or none ran): no spread table")
    ranked = quality[quality["rank"].notna()] if len(quality) else quality
    warning = _sampling_warning(records, spec, frames_exist=bool(frames))
    failed_total = int(success["failed"].sum())
    if records and failed_total == len(records):
        notes.insert(0, f"every run failed ({failed_total} of {len(records)}: the engine "
                        "diverged or the job raised): no success measure, level or ranking; "
                        "the runs' records in runs/ give the reasons")
    elif failed_total:
        notes.append(f"{failed_total} run(s) failed (engine diverged or the job raised); see "
                     "their records in runs/ and the 'failed' column of success.csv")
    harsh_order = sorted(range(len(forces)), key=lambda k: sign * forces[k])
    if _rises(success["steps_fraction"].to_numpy(dtype=float)[harsh_order]):
        notes.append("the steps measure rises with force somewhere on the grid (not monotone); "
                     "success_levels use the first dip below each level (docs/stability.md §2)")
    manifest = store.manifest()
    unit = _force_unit(spec)
    swept, level_of = level_unit(spec)
    rows = [{"force_n": r["force_n"], **_fraction(unit, k), "runs": r["runs"],
             "failed": r["failed"],
             "falls": r["falls"], "late_falls": r["late_falls"],
             "steps_fraction": r["steps_fraction"],
             "steps_fraction_ci": [r["steps_fraction_lo"], r["steps_fraction_hi"]],
             "no_fall": r["no_fall"], "no_fall_ci": [r["no_fall_lo"], r["no_fall_hi"]],
             "success": r["no_fall"], "forward_m_mean": _mean_forward(records, r["force_n"])}
            for k, r in enumerate(success.to_dict(orient="records"))]
    summary = {
        "out": str(out), "backend": spec["backend"],
        "engine_version": (manifest.get("engine") or {}).get("engine_version"),
        "locoframe_version": manifest.get("locoframe_version"),
        "robot": spec["robot"], "gait": gait_name, "gait_frequency_hz": frequency,
        "controller": spec["controller"], "controller_params": spec["controller_params"],
        "push_direction": spec.get("push_direction", "horizontal"),
        # the swept perturbation and its level's unit; "forces" and the "force_n" columns
        # hold its levels (docs/stability.md §5)
        "perturbation": swept, "level_unit": level_of,
        "levels": forces, "perturbation_params": spec.get("perturbation_params", {}),
        "fixed_perturbations": spec.get("fixed", {}),
        "runs_per_level": spec["runs"], "cycles": cycles, "steps_per_run": 2 * cycles,
        "start_s": spec["start_s"], "seed": spec["seed"], "confidence": confidence,
        "forces": forces, **{k: v for k, v in unit.items() if k != "fractions"},
        **({"force_fractions": unit["fractions"]} if "fractions" in unit else {}),
        "runs": len(records), "failed": failed_total, "warning": warning,
        "success": rows,
        "success_levels": {level_key(x["level"]): x["force_n"] for x in levels},
        "success_levels_detail": levels,
        "success_levels_no_fall": {level_key(x["level"]): x["force_n"] for x in levels_no_fall},
        "success_levels_no_fall_detail": levels_no_fall,
        "indicator_quality": ranked.to_dict(orient="records"),
        "indicators_unranked": len(quality) - len(ranked),
        "pushes": _push_summary(records, forces),
        "notes": notes}
    summary = json_safe(summary)
    write_atomic(out / "summary.json", json.dumps(summary, indent=2))
    return summary


def _mean_forward(records: list[dict[str, Any]], level: float) -> float | None:
    """Mean forward distance (m) of the valid runs at ``level`` (to a fall or the end)."""
    d = [r["forward_m"] for r in records if r["force_n"] == level and not r.get("failed")
         and r.get("forward_m") is not None]
    return sum(d) / len(d) if d else None


def _force_unit(spec: dict[str, Any]) -> dict[str, Any]:
    """``force_unit`` and ``weight_n`` of the sweep, with ``fractions`` for ``weight``."""
    if spec.get("force_unit", "newton") == "weight":
        return {"force_unit": "weight", "weight_n": spec["weight_n"],
                "fractions": list(spec["force_fractions"])}
    robot = load_robot(get_registry().robot_path(spec["robot"]))
    return {"force_unit": "newton", "weight_n": robot.mass * GRAVITY}


def _fraction(unit: dict[str, Any], k: int) -> dict[str, Any]:
    """The ``force_fraction`` of force level k, for a sweep in fractions of the weight."""
    return {"force_fraction": unit["fractions"][k]} if "fractions" in unit else {}


def _sampling_warning(records: list[dict[str, Any]], spec: dict[str, Any], *,
                      frames_exist: bool) -> str | None:
    """The warning at the top of the report when the gait falls before it is sampled: no run
    gave a Poincaré sample, or every run fell before its first step after the start-up (its
    samples give no spread); None otherwise."""
    ran = [r for r in records if not r.get("failed")]
    if frames_exist and (not ran or any(not r.get("fell") or r.get("steps_walked", 0) > 0
                                        for r in ran)):
        return None
    falls = [r["fall_time_s"] for r in ran if r.get("fell") and r.get("fall_time_s") is not None]
    when = f"; the runs fell at {min(falls):.3g}–{max(falls):.3g} s" if falls else ""
    start = f"sampling begins at {spec['start_s']:g} s, --sample-after{when}"
    if not frames_exist:
        return (f"no Poincaré samples: every run fell or failed before sampling began "
                f"({start}); no indicator is ranked")
    return (f"every run fell before its first step after the start-up ({start}): the "
            "samples give no spread; no indicator is ranked")


def _with_steps(record: dict[str, Any], spec: dict[str, Any], frequency: float
                ) -> dict[str, Any]:
    """The record with ``steps_walked`` (computed for records written before it existed)."""
    if "steps_walked" in record:
        return record
    failed = bool(record.get("failed")) or record.get("fell") is None
    return {**record, "steps_walked": steps_walked(
        fell=None if failed else record["fell"], fall_time_s=record.get("fall_time_s"),
        start_s=spec["start_s"], frequency_hz=frequency, cycles=spec["cycles"])}


def _rises(curve: Any) -> bool:
    """Does the curve (NaN points skipped) go up anywhere?"""
    finite = curve[pd.notna(curve)]
    return bool(len(finite) > 1 and (finite[1:] > finite[:-1] + 1e-12).any())


def _push_summary(records: list[dict[str, Any]], forces: list[float]) -> list[dict[str, Any]]:
    """Per force: the runs with a push log, mean pushes per run and mean pushed time per run
    (s, up to the run's end)."""
    out = []
    for f in forces:
        at = [r for r in records if r["force_n"] == f and "pushes" in r]
        out.append({"force_n": f, "runs": len(at),
                    "pushes_per_run": (sum(r["pushes"] for r in at) / len(at)) if at else None,
                    "push_s_per_run": (sum(r["push_s"] for r in at) / len(at)) if at else None})
    return out



