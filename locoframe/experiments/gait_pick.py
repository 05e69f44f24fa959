"""``locoframe pick DIR``: the best gait of a finished search that also walks a longer horizon.

A search scores candidates over a short horizon (10–20 s); a gait that is to be shipped must walk
longer (60 s on its own engine without a fall). :func:`pick_gait` takes the search's
``top`` best distinct candidates (fitness over the search's horizon; with ``--backends``, the
minimum over its engines), walks each for ``duration_s`` on every engine of the search, and picks
the one that falls on none of them with the largest forward distance (the minimum over the
engines). The gait file it writes carries its provenance as comments: the search's configuration
and engine versions, the candidate's iteration, particle and fitness, the re-check and the
command. When no candidate walks the horizon, nothing is written and the result says so. An
existing gait file is never replaced unless ``force`` (checked before anything is walked).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from locoframe.controllers.sine import SineController, SineGait, robot_gait_defaults
from locoframe.errors import ConfigError
from locoframe.execution import JobError, RunStore, WorkerSpec, make_executor
from locoframe.execution.files import read_json, write_atomic
from locoframe.execution.schemas import Manifest
from locoframe.experiments.gait_search import gait_text
from locoframe.experiments.records import SearchConfigFile, SearchRecord
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import Session
from locoframe.toml_text import toml_comment


def walk_vector(session: Session, job: dict[str, Any]) -> dict[str, Any]:
    """Walk one search vector for the horizon (a job of the execution layer)."""
    robot, backend = session.robot, session.backend
    gait = SineGait.from_vector(job["x"], frequency_hz=job["frequency"],
                                **robot_gait_defaults(robot))
    ctrl = SineController({"gait": gait})
    res = run(backend, robot, ctrl, duration_s=job["duration_s"], seed=job["seed"])
    return {"forward_m": None if res.diverged else res.forward_m, "fell": res.fell,
            "fall_time_s": res.fall_time_s, "failed": res.diverged is not None}


def candidates(search: Path, top: int) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The search's configuration and its ``top`` best distinct candidates, best first:
    ``x``, ``fitness`` (minimum over the search's engines), ``iteration``, ``particle``."""
    if not (search / "config.json").is_file():
        raise ConfigError("no config.json: not a folder written by 'locoframe search --out'",
                          file=str(search), field="dir")
    _gait_search_config(search, read_json(search / "config.json"))
    config = read_json(search / "config.json", SearchConfigFile)
    engines = config.get("backends") or [config["backend"]]
    with RunStore(search, config, ignore=("iterations",), record=SearchRecord) as store:
        records = [r for r in store.records() if r.get("x") is not None]  # not failed jobs
    best: dict[tuple[float, ...], dict[str, Any]] = {}
    for r in records:
        key = tuple(r["x"])
        c = best.setdefault(key, {"x": list(key), "iteration": r["iteration"],
                                  "particle": r["particle"], "scores": {}})
        c["scores"][r.get("backend", engines[0])] = r["fitness"]
    full = [c for c in best.values() if set(c["scores"]) >= set(engines)]
    for c in full:
        c["fitness"] = min(c.pop("scores")[e] for e in engines)
    full.sort(key=lambda c: (-c["fitness"], c["iteration"], c["particle"]))
    return config, full[:top]


#: Keys of every search's config.json (gait_search.SearchRun) that pick reads.
SEARCH_KEYS = ("backend", "robot", "frequency_hz", "particles", "horizon_s")


def _gait_search_config(search: Path, config: Any) -> None:
    """``config`` is a gait search's (not a stability sweep's or a start-up search's)."""
    file = str(search / "config.json")
    if not isinstance(config, dict) or not all(k in config for k in SEARCH_KEYS):
        what = ("the folder of a stability sweep ('locoframe stability --out'), not of a search"
                if isinstance(config, dict) and "forces" in config
                else "not the folder of a search")
        raise ConfigError(f"{what}; pick reads the folder of 'locoframe search --out' (a "
                          f"config.json with {', '.join(SEARCH_KEYS)})", file=file, field="dir")
    if config.get("task", "gait") != "gait":
        raise ConfigError(f"a start-up search's (task {config['task']!r}): pick picks the "
                          "gait of a gait search (--task gait)", file=file, field="dir")


def pick_gait(search: Path, *, duration_s: float = 60.0, top: int = 10, seed: int = 0,
              out: Path | None = None, name: str | None = None, executor: str = "processes",
              workers: int | None = None, command: str | None = None,
              force: bool = False) -> dict[str, Any]:
    """Re-check the best candidates over ``duration_s`` and write the winner (module doc)."""
    config, cands = candidates(search, top)
    manifest = (read_json(search / "manifest.json", Manifest)
                if os.path.lexists(search / "manifest.json") else {})
    if not cands:
        raise ConfigError("the search has no finished evaluation yet", file=str(search),
                          field="dir")
    path = out or search / f"picked-{duration_s:g}s.toml"
    check_new_file(path, force)
    engines = config.get("backends") or [config["backend"]]
    settings = config.get("settings") or {}
    multi = "backends" in config
    servo = {"servo": config["servo"]} if config.get("servo") else {}  # the search's model
    jobs = [(WorkerSpec(e, config["robot"], {**(settings.get(e, {}) if multi else settings),
                                             **servo}),
             {"x": c["x"], "frequency": config["frequency_hz"], "duration_s": duration_s,
              "seed": seed}) for c in cands for e in engines]
    ex = make_executor(executor, workers, None)
    try:
        results = dict(ex.run_batch(walk_vector, jobs))
    finally:
        ex.close()
    for i, c in enumerate(cands):
        walks = [results[i * len(engines) + j] for j in range(len(engines))]
        c["recheck"] = {e: ({"failed": True, "error": w.error} if isinstance(w, JobError)
                            else w) for e, w in zip(engines, walks, strict=True)}
        ok = all(not w.get("failed") and not w["fell"] for w in c["recheck"].values())
        c["walks"] = ok
        c["recheck_forward_m"] = (min(w["forward_m"] for w in c["recheck"].values())
                                  if ok else None)
    good = [c for c in cands if c["walks"]]
    result: dict[str, Any] = {"search": str(search), "engines": engines,
                              "duration_s": duration_s, "candidates": cands, "picked": None}
    if not good:
        result["note"] = (f"none of the {len(cands)} best candidates walks {duration_s:g} s "
                          f"on {', '.join(engines)} without a fall")
        return result
    win = max(good, key=lambda c: c["recheck_forward_m"])
    gait_name = name or path.stem
    robot = load_robot(get_registry().robot_path(config["robot"]))
    gait = SineGait.from_vector(win["x"], frequency_hz=config["frequency_hz"], name=gait_name,
                                **robot_gait_defaults(robot))
    text = gait_text(gait, f"{'+'.join(engines)} {config['frequency_hz']:g} Hz: search "
                     f"fitness {win['fitness']:.4f}, walks {duration_s:g} s")
    command = command or f"pick_gait({str(search)!r}, duration_s={duration_s!r}, top={top})"
    check_new_file(path, force)
    if path.is_symlink():  # only with --force: the link itself is replaced, not its target
        path.unlink()
    write_atomic(path, _provenance(search, config, manifest, win, engines, duration_s, seed,
                                   command) + text)
    result["picked"] = {**win, "file": str(path)}
    return result


def _provenance(search: Path, config: dict[str, Any], manifest: dict[str, Any],
                win: dict[str, Any], engines: list[str], duration_s: float, seed: int,
                command: str) -> str:
    reg = get_registry()
    versions = ", ".join(f"{e} {reg.get('backends', e).engine_version()}" for e in engines)
    walks = ", ".join(f"{e} {w['forward_m']:.3f} m" for e, w in win["recheck"].items())
    lines = [
        f"search: {search.name}, {config.get('optimizer', 'pso')}, "
        f"{config['particles']} particles, {config['iterations']} iterations, "
        f"{config['horizon_s']:g} s horizon, seed {config['seed']}, amplitude scale "
        f"{config['amplitude_scale']:g}"
        + "".join(f"; {k} {v}" for k, v in (config.get("cma") or {}).items()),
        *([f"search command: {' '.join(manifest['command'])}"]
          if isinstance(manifest.get("command"), list) else []),
        f"engines: {versions}; settings {config.get('settings') or 'default'}; servo "
        f"{config.get('servo', 'the robot spec')}; protocol {config.get('protocol', 'default')}",
        f"locoframe {manifest.get('locoframe_version', '?')}",
        f"candidate: iteration {win['iteration']}, particle {win['particle']}, fitness "
        f"{win['fitness']:.4f} ("
        f"{config.get('fitness_rule', 'forward distance x fraction of the horizon survived')})",
        f"re-checked: {duration_s:g} s, seed {seed}, no fall: {walks} forward",
        f"command: {command}",
    ]
    return "".join(toml_comment(line) + "\n" for line in lines)


def check_new_file(path: Path, force: bool) -> None:
    """Refuse to write ``path`` if it exists (a symlink too) unless ``force``, or if it is a
    folder or its folder does not exist."""
    if path.is_dir():
        raise ConfigError(f"{path} is a folder; expected the gait file to write", field="out")
    if os.path.lexists(path) and not force:
        raise ConfigError(f"{path} exists; pick does not overwrite a file (--force replaces "
                          "it)", field="out")
    if not path.parent.is_dir():
        raise ConfigError(f"{path.parent} is not a folder; the gait file goes into an "
                          "existing one", field="out")
