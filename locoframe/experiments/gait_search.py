"""Gait search (thesis §2.3): PSO over the sine gait's parameters at a fixed frequency.

Fitness: forward distance (m, ≥ 0) × the fraction of the horizon survived, the weighting that
made the search find walkers on this model (docs/servo_and_gaits.md §5); the thesis' plain
distance-until-fall rewards lunges. Part of the swarm is seeded with small amplitudes and the
amplitude bounds can be scaled down (``amplitude_scale``).

Every evaluation is appended to ``evaluations.jsonl`` and the swarm state written to
``state.json`` after each iteration, so an interrupted search resumes where it stopped.

    python -m locoframe.experiments.gait_search --out results/search-1hz --frequency 1.0
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import BOUNDS, SEARCH_KEYS, SineGait
from locoframe.experiments.episode import run_episode
from locoframe.experiments.open_loop import run_open_loop
from locoframe.experiments.resume import check_same_config
from locoframe.optimize.pso import PSO, PSOSettings
from locoframe.registry import get_registry
from locoframe.robot import load_robot

_WORKER: dict[str, Any] = {}


def search_bounds(amplitude_scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower, upper (d,) and periodic flags (d,) of the search vector (``SEARCH_KEYS``)."""
    lo = np.array([BOUNDS[k][0] for k in BOUNDS] + [0.0])
    hi = np.array([BOUNDS[k][1] for k in BOUNDS] + [1.0])
    amp = np.array([k.endswith("amplitude") for k in SEARCH_KEYS])
    hi = np.where(amp, hi * amplitude_scale, hi)
    periodic = np.array([k in ("knee.phase", "ankle_pitch.phase") for k in SEARCH_KEYS])
    return lo, hi, periodic


def _init_worker(backend: str, robot: str, settings: dict[str, Any]) -> None:
    reg = get_registry()
    rob = load_robot(reg.robot_path(robot))
    be = reg.get("backends", backend)(settings)
    be.load(rob)
    _WORKER.update(backend=be, robot=rob)


def evaluate(args: tuple[list[float], float, float, int]) -> dict[str, Any]:
    """Walk one candidate for the horizon; fitness and the walk's figures."""
    x, frequency, horizon, seed = args
    gait = SineGait.from_vector(x, frequency_hz=frequency)
    backend, robot = _WORKER["backend"], _WORKER["robot"]
    controller = SineController({"gait": gait})
    # open loop: MuJoCo's rollout where the engine has one (bit-identical, tested), else the loop
    res = run_open_loop(backend, robot, controller, duration_s=horizon, seed=seed,
                        chunk_s=0.5)
    if res is None:
        res = run_episode(backend, robot, controller, duration_s=horizon, seed=seed)
    survived = res.sim_time_s / horizon
    fitness = max(res.forward_m, 0.0) * survived
    return {"x": list(x), "fitness": fitness, "forward_m": res.forward_m,
            "lateral_m": res.lateral_m, "fell": res.fell, "sim_time_s": res.sim_time_s}


def seeded_particles(rng: np.random.Generator, k: int, lo: np.ndarray,
                     hi: np.ndarray) -> np.ndarray:
    """k start positions (k, d) with amplitudes in the lowest fifth of their range."""
    x = lo + rng.random((k, lo.size)) * (hi - lo)
    amp = np.array([key.endswith("amplitude") for key in SEARCH_KEYS])
    x[:, amp] = lo[amp] + rng.random((k, amp.sum())) * (hi[amp] - lo[amp]) * 0.2
    return x


def run_search(out: Path, *, backend: str = "mujoco", robot: str = "hoap2",
               frequency: float = 1.0, particles: int = 40, iterations: int = 100,
               horizon_s: float = 10.0, seed: int = 0, workers: int = 2,
               amplitude_scale: float = 0.5, settings: dict[str, Any] | None = None,
               quiet: bool = False) -> PSO:
    """Run (or resume) a search, writing results under ``out`` as it goes; returns the swarm.

    Resuming needs the same configuration (``iterations`` may grow); evaluations of an
    iteration that was interrupted before its state was saved are dropped and redone.
    """
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    lo, hi, periodic = search_bounds(amplitude_scale)
    pso = PSO(lo, hi, rng, settings=PSOSettings(particles=particles), periodic=periodic,
              initial=seeded_particles(rng, particles // 3, lo, hi))
    config = {"backend": backend, "robot": robot, "frequency_hz": frequency,
              "particles": particles, "horizon_s": horizon_s, "seed": seed,
              "amplitude_scale": amplitude_scale, "settings": settings or {},
              "keys": list(SEARCH_KEYS)}
    state_file, config_file = out / "state.json", out / "config.json"
    if state_file.exists():
        check_same_config(config_file, config)
        pso.restore(json.loads(state_file.read_text()))
        _drop_unsaved(out / "evaluations.jsonl", pso.iteration)
    config_file.write_text(json.dumps({**config, "iterations": iterations}, indent=2))
    with ProcessPoolExecutor(workers, initializer=_init_worker,
                             initargs=(backend, robot, settings or {})) as pool, \
            (out / "evaluations.jsonl").open("a") as log:
        while pso.iteration < iterations:
            xs = pso.ask()
            jobs = [(x.tolist(), frequency, horizon_s, seed) for x in xs]
            results = list(pool.map(evaluate, jobs))
            for i, r in enumerate(results):
                log.write(json.dumps({"iteration": pso.iteration, "particle": i, **r}) + "\n")
            log.flush()
            pso.tell(np.array([r["fitness"] for r in results]))
            state_file.write_text(json.dumps(pso.state()))
            best = SineGait.from_vector(pso.g_best.tolist(), frequency_hz=frequency,
                                        name=f"search-{frequency:g}hz")
            write_gait(out / "best.toml", best, f"PSO best, fitness {pso.g_fit:.4f}")
            if not quiet:
                print(f"iter {pso.iteration}: best {pso.g_fit:.3f}", flush=True)
    return pso


def _drop_unsaved(log: Path, iteration: int) -> None:
    """Keep only evaluations of iterations whose swarm state was saved."""
    if not log.exists():
        return
    rows = [line for line in log.read_text().splitlines()
            if line and json.loads(line)["iteration"] < iteration]
    log.write_text("".join(f"{r}\n" for r in rows))


def write_gait(path: Path, gait: SineGait, description: str) -> None:
    """Write a gait file, parameters at full precision (repr of the floats)."""
    lines = [f'name = "{gait.name}"', f'description = "{description}"',
             f"frequency_hz = {gait.frequency_hz!r}", f"startup_s = {gait.startup_s!r}",
             f"torso_pitch_rad = {gait.torso_pitch_rad!r}", ""]
    for joint in ("hip_roll", "hip_pitch", "knee", "ankle_pitch"):
        s = getattr(gait, joint)
        lines += [f"[{joint}]", f"amplitude = {s.amplitude!r}", f"phase = {s.phase!r}",
                  f"offset = {s.offset!r}", ""]
    path.write_text("\n".join(lines))


def main() -> None:
    """Command-line entry (see the module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--backend", default="mujoco")
    ap.add_argument("--robot", default="hoap2")
    ap.add_argument("--frequency", type=float, default=1.0)
    ap.add_argument("--particles", type=int, default=40)
    ap.add_argument("--iterations", type=int, default=100)
    ap.add_argument("--horizon", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--amplitude-scale", type=float, default=0.5)
    a = ap.parse_args()
    run_search(a.out, backend=a.backend, robot=a.robot, frequency=a.frequency,
               particles=a.particles, iterations=a.iterations, horizon_s=a.horizon,
               seed=a.seed, workers=a.workers, amplitude_scale=a.amplitude_scale)


if __name__ == "__main__":
    main()
