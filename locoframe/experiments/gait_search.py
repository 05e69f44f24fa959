"""Gait search (thesis §2.3): PSO over the sine gait's parameters at a fixed frequency.

Fitness: forward distance (m, ≥ 0) × the fraction of the horizon survived, the weighting that
made the search find walkers on this model (docs/servo_and_gaits.md §5); the thesis' plain
distance-until-fall rewards lunges. Part of the swarm is seeded with small amplitudes and the
amplitude bounds can be scaled down (``amplitude_scale``).

Evaluations run through :mod:`locoframe.execution`: each is a run of the search's run store
(``runs/i<iteration>-p<particle>.json``, listed in ``index.jsonl``), written the moment it
arrives; the swarm state goes to ``state.json`` after each iteration and the best gait to
``best.toml``, so an interrupted search resumes where it stopped (docs/execution.md).
Several searches can share one executor (:func:`run_searches`).

    locoframe search --out results/search-1hz --frequency 1.0

``--protocol thesis`` (:data:`THESIS_PROTOCOL`) is the thesis' protocol as written (§2.3): Table
2.1's bounds, 100 particles × 400 iterations, a 60 s horizon, fitness the Euclidean distance
from the start at the end or at the fall, the PSO of eq. 2.1 without velocity clamp or seeding
(docs/servo_and_gaits.md §12).
"""

from __future__ import annotations

import json
import os
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from locoframe.analysis.search_plots import plot_convergence
from locoframe.controllers.gait_bounds import froude_frequency, narrowed_bounds
from locoframe.controllers.sine import SineController, require_sine_roles, robot_gait_defaults
from locoframe.controllers.sine_gait import BOUNDS, SEARCH_KEYS, SineGait
from locoframe.errors import ConfigError, LocoframeWarning
from locoframe.execution import (
    Executor,
    JobError,
    RunStore,
    WorkerSpec,
    counted,
    make_executor,
)
from locoframe.execution.files import read_json, write_atomic
from locoframe.execution.interrupt import shielded
from locoframe.execution.schemas import SearchState
from locoframe.experiments.records import SearchRecord
from locoframe.experiments.resume import robot_inputs, versions
from locoframe.registry import get_registry
from locoframe.robot import Robot
from locoframe.run import run
from locoframe.session import Session
from locoframe.spec import engines_record
from locoframe.toml_text import toml_pair

#: The thesis' protocol (§2.3), each entry written to the search's config.json.
THESIS_PROTOCOL: dict[str, Any] = {
    "amplitude_scale": 1.0, "particles": 100, "iterations": 400, "horizon_s": 60.0,
    "fitness": "distance", "seeded_fraction": 0.0,
    "pso": {"inertia0": 1.2, "inertia_decay": 0.998, "c1": 2.0, "c2": 2.0,
            "wall_damping": 0.6, "v_max_fraction": None}}
#: Continuation (docs/servo_and_gaits.md §16): CMA-ES started at a known gait
#: (``--initial-gaits``), small steps, restarts from the best so far when a strategy stalls,
#: Table 2.1's full amplitude bounds, a 20 s horizon (re-check over 60 s with ``pick``).
CONTINUATION_PROTOCOL: dict[str, Any] = {
    "amplitude_scale": 1.0, "particles": 12, "iterations": 300, "horizon_s": 20.0,
    "optimizer": "cma", "cma": {"sigma0": 0.05, "restarts": 100, "stall": 8}}
#: The presets of ``--protocol``.
PROTOCOLS = {"thesis": THESIS_PROTOCOL, "continuation": CONTINUATION_PROTOCOL}
#: Fitness names: ``weighted`` = max(forward, 0) × fraction survived (the default);
#: ``distance`` = the Euclidean distance from the start at the end or at the fall (thesis).
FITNESSES = ("weighted", "distance")


def search_preset(protocol: str | None, **given: Any) -> dict[str, Any]:
    """:class:`SearchRun` keywords of a preset (None: the defaults), with the ``given``
    (particles, iterations, horizon_s, amplitude_scale, optimizer, cma) that are not None over
    it; a given ``cma`` is merged key by key into the preset's."""
    if protocol is None:
        base: dict[str, Any] = {"particles": 40, "iterations": 100, "horizon_s": 10.0}
    elif protocol in PROTOCOLS:
        base = {**PROTOCOLS[protocol], "protocol": protocol}
    else:
        raise ConfigError(f"search protocol {protocol!r}; allowed: {', '.join(PROTOCOLS)}",
                          field="protocol")
    out = {**base, **{k: v for k, v in given.items() if v is not None}}
    if given.get("cma") is not None and "cma" in base:
        out["cma"] = {**base["cma"], **given["cma"]}
    return out


def search_bounds(amplitude_scale: float, bounds: dict[str, tuple[float, float]] | None = None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower, upper (d,) and periodic flags (d,) of the search vector (``SEARCH_KEYS``):
    ``bounds`` (a robot's, :func:`~locoframe.controllers.gait_bounds.gait_bounds`; default
    Table 2.1) with the amplitudes' upper bounds times ``amplitude_scale``."""
    bounds = bounds or BOUNDS
    lo = np.array([bounds[k][0] for k in BOUNDS] + [0.0])
    hi = np.array([bounds[k][1] for k in BOUNDS] + [1.0])
    amp = np.array([k.endswith("amplitude") for k in SEARCH_KEYS])
    hi = np.where(amp, hi * amplitude_scale, hi)
    periodic = np.array([k in ("knee.phase", "ankle_pitch.phase") for k in SEARCH_KEYS])
    return lo, hi, periodic


#: The search's default frequency on the HOAP-2 (the thesis' searches at 1.0 Hz), Hz.
SEARCH_HZ = 1.0


def search_frequency(robot: Robot) -> float:
    """The default search frequency: :data:`SEARCH_HZ` at ``robot``'s leg length, at equal
    Froude number, f = 1.0 Hz · sqrt(0.2405 m / l), rounded to 0.01 Hz (the HOAP-2: 1.0 Hz;
    docs/servo_and_gaits.md §5)."""
    return round(froude_frequency(robot, SEARCH_HZ), 2)


#: What each fitness scores, as written to a search's config.json.
FITNESS_RULES = {
    "weighted": "max(forward, 0) x fraction of the horizon survived; a fall is credited its "
                "forward distance less the torso's standing height",
    "distance": "euclidean distance from the start at the end or at the fall",
}


def walk_fitness(forward_m: float, fell: bool, survived: float, lunge_m: float) -> float:
    """max(forward, 0) x the fraction of the horizon survived (docs/servo_and_gaits.md §5); a
    walk that fell is credited its forward distance less ``lunge_m``, the torso origin's
    standing height: the furthest forward a fall pivoting about the feet carries it, so a
    candidate that lunges forward and falls scores only what it walked before the fall."""
    credited = forward_m - lunge_m if fell else forward_m
    return max(credited, 0.0) * survived


def evaluate(session: Session, job: Any) -> dict[str, Any]:
    """Walk one candidate for the horizon (a job of the execution layer): fitness and figures.

    ``job``: (x, frequency, horizon, seed) of a sine gait, or a start-up search's dict
    (:func:`locoframe.experiments.startup.evaluate_startup`)."""
    if isinstance(job, dict):
        from locoframe.experiments.startup import evaluate_startup

        return evaluate_startup(session, job)
    x, frequency, horizon, seed, *rest = job
    fitness_name = rest[0] if rest else "weighted"
    backend, robot = session.backend, session.robot
    gait = SineGait.from_vector(x, frequency_hz=frequency, **robot_gait_defaults(robot))
    controller = SineController({"gait": gait})
    # open loop: MuJoCo's rollout where the engine has one (bit-identical, tested), else the loop
    res = run(backend, robot, controller, duration_s=horizon, seed=seed,
              chunk_s=0.5)
    failed = res.diverged is not None
    if fitness_name == "distance":  # thesis §2.3: distance from the start, end or fall
        fitness = 0.0 if failed else float(np.hypot(res.forward_m, res.lateral_m))
    else:
        fitness = 0.0 if failed else walk_fitness(res.forward_m, res.fell,
                                                  res.sim_time_s / horizon,
                                                  robot.standing_base_height())
    return {"x": list(x), "fitness": fitness, "forward_m": res.forward_m,
            "lateral_m": res.lateral_m, "fell": res.fell, "sim_time_s": res.sim_time_s,
            "failed": failed, **({"error": res.diverged} if failed else {})}


def seeded_particles(rng: np.random.Generator, k: int, lo: np.ndarray,
                     hi: np.ndarray) -> np.ndarray:
    """k start positions (k, d) with amplitudes in the lowest fifth of their range."""
    x = lo + rng.random((k, lo.size)) * (hi - lo)
    amp = np.array([key.endswith("amplitude") for key in SEARCH_KEYS])
    x[:, amp] = lo[amp] + rng.random((k, amp.sum())) * (hi[amp] - lo[amp]) * 0.2
    return x


class SearchRun:
    """One PSO search over a run store: each evaluation a run, the swarm state per iteration.

    Resume: the swarm continues from ``state.json`` (saved after every iteration); evaluations of
    the interrupted iteration that finished are read back from the store, not redone, since the
    swarm proposes the same candidates from the same state.
    """

    def __init__(self, out: Path, *, backend: str = "mujoco", robot: str = "hoap2",
                 frequency: float | None = None, particles: int = 40, iterations: int = 100,
                 horizon_s: float = 10.0, seed: int = 0, amplitude_scale: float = 0.5,
                 settings: dict[str, Any] | None = None, backends: list[str] | None = None,
                 initial: list[list[float]] | None = None, optimizer: str = "pso",
                 task: str = "gait", gait: str | None = None, servo: str | None = None,
                 fitness: str = "weighted", seeded_fraction: float = 1 / 3,
                 pso: dict[str, Any] | None = None, protocol: str | None = None,
                 cma: dict[str, Any] | None = None,
                 bounds: dict[str, Any] | None = None):
        """``backends``: score each candidate on several engines, fitness = the minimum over
        them (a gait that walks everywhere); ``settings`` then maps engine -> its settings.
        ``initial``: start vectors for the first particles (e.g. known gaits).
        ``optimizer``: a registered optimiser (``pso``, the thesis', or ``cma``).
        ``frequency``: Hz; by default :func:`search_frequency` (1.0 Hz on the HOAP-2).
        ``task``: ``gait`` (the sine gait at ``frequency``) or ``startup`` (the CPG start-up
        parameters for ``gait``, :mod:`locoframe.experiments.startup`; the frequency is the
        gait's; the network's own start-up is the first particle).
        ``servo``: the servo model of every evaluation (the backend setting ``servo``; default
        the robot's). ``fitness``: one of :data:`FITNESSES`. ``seeded_fraction``: the share of
        the swarm started with small amplitudes. ``pso``: :class:`PSOSettings` fields for the
        ``pso`` optimiser. ``bounds``: ranges narrowed within the robot's
        (:func:`~locoframe.controllers.gait_bounds.narrowed_bounds`; recorded as the search's
        ``bounds``). ``cma``: :class:`~locoframe.optimize.cmaes.CMASettings` fields for the
        ``cma`` optimiser (step size, restarts). ``protocol``: the preset's name, recorded
        (``thesis``, ``continuation``)."""
        if fitness not in FITNESSES:
            raise ConfigError(f"fitness {fitness!r}; allowed: {', '.join(FITNESSES)}",
                              field="fitness")
        self.fitness = fitness
        self.out, self.iterations = Path(out), iterations
        self.frequency, self.horizon_s, self.seed = frequency, horizon_s, seed
        self.task, self.gait = task, gait
        from locoframe.robot import load_robot

        model = load_robot(get_registry().robot_path(robot))
        inputs = robot_inputs(robot, gaits=[gait] if task == "startup" else [],
                              controller="cpg" if task == "startup" else None)
        self._gait_defaults = robot_gait_defaults(model)
        if bounds:
            self._gait_defaults["bounds"] = narrowed_bounds(self._gait_defaults["bounds"],
                                                            bounds)
        rng = np.random.default_rng(seed)
        if task == "startup":
            from locoframe.experiments import startup
            from locoframe.session import resolve_gait

            gait, sine = resolve_gait(model, gait)
            self.gait = gait
            self.frequency = frequency = sine.frequency_hz  # the encoded gait's

            lo, hi = startup.LOWER, startup.UPPER
            periodic = np.zeros(len(lo), bool)
            start = np.vstack([startup.DEFAULT, lo + rng.random((particles // 3, len(lo)))
                               * (hi - lo)])
            keys: tuple[str, ...] = startup.STARTUP_KEYS
        elif task == "gait":
            require_sine_roles(model)  # before anything runs: a clear error, not fitness 0
            if frequency is None:
                self.frequency = frequency = search_frequency(model)
            lo, hi, periodic = search_bounds(amplitude_scale, self._gait_defaults["bounds"])
            seeded = particles // 3 if seeded_fraction == 1 / 3 else round(
                particles * seeded_fraction)
            start = seeded_particles(rng, seeded, lo, hi)
            keys = SEARCH_KEYS
        else:
            raise ConfigError(f"search task {task!r}; allowed: gait, startup", field="task")
        if initial:
            start = np.vstack([np.clip(np.array(initial, float), lo, hi), start])[:particles]
        if cma is not None:
            if optimizer != "cma":
                raise ConfigError(f"CMA-ES settings ({', '.join(cma)}) given to the "
                                  f"{optimizer!r} optimiser; they need --optimizer cma",
                                  field="optimizer")
            from locoframe.config import validate
            from locoframe.optimize.cmaes import CMASettings

            cma = validate(CMASettings, cma).model_dump()  # every field recorded
        if pso is not None and optimizer == "pso":
            from locoframe.optimize.pso import PSO, PSOSettings

            self.pso = PSO(lo, hi, rng, settings=PSOSettings(particles=particles, **pso),
                           periodic=periodic, initial=start if len(start) else None)
        else:
            self.pso = get_registry().get("optimizers", optimizer).create(
                lo, hi, rng, population=particles, periodic=periodic, initial=start,
                **(cma or {}))
        self.backends = list(backends) if backends else [backend]
        multi = backends is not None
        servo_setting = {"servo": servo} if servo else {}
        self.workers = {b: WorkerSpec(b, robot, {**((settings or {}).get(b, {}) if multi
                                                    else settings or {}), **servo_setting})
                        for b in self.backends}
        config = {"backend": backend, "robot": robot, "frequency_hz": frequency,
                  "particles": particles, "horizon_s": horizon_s, "seed": seed,
                  "amplitude_scale": amplitude_scale, "settings": settings or {},
                  "keys": list(keys), "iterations": iterations,
                  **({"task": task, "gait": gait} if task != "gait" else {}),
                  # a robot's own gait bounds (Table 2.1's are not written: a folder resumes)
                  **({"bounds": {k: list(v) for k, v in self._gait_defaults["bounds"].items()}}
                     if task == "gait" and self._gait_defaults["bounds"] != BOUNDS else {}),
                  **({"optimizer": optimizer} if optimizer != "pso" else {}),
                  **({"protocol": protocol} if protocol else {}),
                  **({"servo": servo} if servo else {}),
                  # the rule is part of the folder: a folder scored by another rule is refused
                  **({"fitness_rule": FITNESS_RULES[fitness]} if task == "gait" else {}),
                  **({"seeded_fraction": seeded_fraction} if seeded_fraction != 1 / 3
                     else {}),
                  **({"pso": pso} if pso is not None else {}),
                  **({"cma": cma} if cma is not None else {}),
                  **({"backends": self.backends, "fitness": "min over engines"} if multi
                     else {}), **({"initial": initial} if initial else {})}
        self._suffix = multi
        self.store = RunStore(self.out, config, ignore=("iterations",),  # more: fine
                              inputs=inputs, record=SearchRecord)

    def __enter__(self) -> SearchRun:
        self.store.__enter__()
        try:
            self._restore()
        except BaseException:
            self.store.__exit__()
            raise
        return self

    def _restore(self) -> None:
        """Continue the optimiser from ``state.json``, if there is one: its outer shape is
        checked (:class:`SearchState`), and anything the optimiser cannot take from it (its
        own fields, its candidates' shape) is one error naming the file."""
        state = self.out / "state.json"
        if not os.path.lexists(state):
            return
        data = read_json(state, SearchState)
        try:
            self.pso.restore(data)
            shape = np.shape(self.pso.ask())
        except ConfigError as exc:  # the optimiser's own check of its fields
            raise ConfigError(exc.reason, file=str(state), field=exc.field) from None
        except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
            raise ConfigError(f"not a state of this search's {self.pso.name} optimiser "
                              f"({type(exc).__name__}: {exc}); repair or delete it, or use "
                              "another --out", file=str(state)) from None
        if shape != (self.pso.population, len(self.store.config["keys"])):
            raise ConfigError(f"its candidates have the shape {shape}, not (particles, "
                              f"parameters) = ({self.pso.population}, "
                              f"{len(self.store.config['keys'])})", file=str(state))
        if self.pso.iteration > self.iterations:
            warnings.warn(f"{self.out}: --iterations {self.iterations} asked, but "
                          f"{self.pso.iteration} are stored there: they are kept, and the "
                          "search ends there", LocoframeWarning, stacklevel=3)
            self.iterations = self.pso.iteration
            self.store.set_config("iterations", self.iterations)

    def __exit__(self, *exc: object) -> None:
        self.store.__exit__(*exc)

    @property
    def done(self) -> bool:
        """All iterations told."""
        return self.pso.iteration >= self.iterations

    def _rid(self, it: int, particle: int, backend: str) -> str:
        return f"i{it:05d}-p{particle:03d}" + (f"-{backend}" if self._suffix else "")

    def jobs(self) -> list[tuple[str, tuple[WorkerSpec, Any]]]:
        """(run id, job) for the current iteration's evaluations not yet in the store."""
        it, finished = self.pso.iteration, self.store.finished()
        return [(self._rid(it, i, b), (self.workers[b], self._payload(x.tolist())))
                for i, x in enumerate(self.pso.ask()) for b in self.backends
                if self._rid(it, i, b) not in finished]

    def _payload(self, x: list[float]) -> Any:
        if self.task == "startup":
            return {"task": "startup", "x": x, "gait": self.gait, "horizon_s": self.horizon_s,
                    "seed": self.seed}
        if self.fitness != "weighted":
            return (x, self.frequency, self.horizon_s, self.seed, self.fitness)
        return (x, self.frequency, self.horizon_s, self.seed)

    def accept(self, rid: str, result: Any) -> None:
        """Store one evaluation (a failed job scores 0 and is recorded as failed)."""
        it, particle = (int(part[1:]) for part in rid.split("-")[:2])
        if isinstance(result, JobError):
            result = {"fitness": 0.0, "failed": True, "error": result.error}
        backend = rid.split("-")[2] if self._suffix else self.backends[0]
        self.store.add(rid, {"iteration": it, "particle": particle, "backend": backend,
                             **result})

    def tell(self) -> None:
        """All of this iteration's evaluations are in: move the swarm, save state and best."""
        it = self.pso.iteration
        fit = [min(self.store.record(self._rid(it, i, b))["fitness"] for b in self.backends)
               for i in range(self.pso.population)]
        self.pso.tell(np.array(fit, dtype=float))
        write_atomic(self.out / "state.json", json.dumps(self.pso.state()))
        self._log_convergence(it, float(np.max(fit)), float(np.mean(fit)))
        if self.task == "startup":
            from locoframe.experiments.startup import write_startup

            write_startup(self.out / "best_startup.toml", self.pso.g_best.tolist(),
                          gait=self.gait, fitness=float(self.pso.g_fit),
                          iteration=self.pso.iteration)
            return
        best = SineGait.from_vector(self.pso.g_best.tolist(), frequency_hz=self.frequency,
                                    name=f"search-{self.frequency:g}hz", **self._gait_defaults)
        write_gait(self.out / "best.toml", best,
                   f"{self.pso.name} best, fitness {self.pso.g_fit:.4f}")


    def _log_convergence(self, iteration: int, best: float, mean: float) -> None:
        """One row of ``convergence.csv`` (best so far, best and mean of the iteration) and
        ``convergence.png`` (thesis Fig. 2.3) redrawn from it."""
        path = self.out / "convergence.csv"
        rows = path.read_text().splitlines()[1:] if path.exists() else []
        rows = [r for r in rows if int(r.split(",")[0]) < iteration]  # a redone iteration
        rows.append(f"{iteration},{self.pso.g_fit!r},{best!r},{mean!r}")
        write_atomic(path, "iteration,best_so_far,iteration_best,iteration_mean\n"
                     + "".join(f"{r}\n" for r in rows))
        cols = list(zip(*(r.split(",") for r in rows), strict=True))
        plot_convergence([int(v) for v in cols[0]], [float(v) for v in cols[1]],
                         [float(v) for v in cols[3]], self.out / "convergence.png",
                         title=f"{self.pso.name}, {'+'.join(self.backends)}, "
                               f"{self.frequency:g} Hz")


def run_searches(searches: list[SearchRun], executor: Executor, *, quiet: bool = False
                 ) -> None:
    """Run several searches side by side on one executor: each round submits the current
    iteration of every unfinished search as one batch (one swarm cannot fill a cluster)."""
    while True:
        active = [s for s in searches if not s.done]
        if not active:
            return
        tagged = [(s, rid, job) for s in active for rid, job in s.jobs()]
        for i, result in executor.run_batch(evaluate, [job for _, _, job in tagged]):
            search, rid, _ = tagged[i]
            search.accept(rid, result)
        for s in active:
            with shielded():  # state, convergence and best gait of one iteration together
                s.tell()
            if not quiet:
                print(f"{s.out}: iteration {s.pso.iteration}, best {s.pso.g_fit:.3f}",
                      file=sys.stderr, flush=True)


def run_search(out: Path, *, workers: int | None = None, executor: str | Executor = "processes",
               address: str | None = None, quiet: bool = False,
               provenance: dict[str, Any] | None = None, **config: Any) -> Any:
    """Run (or resume) one search, writing results under ``out`` as it goes; returns the
    optimiser (``g_best``, ``g_fit``, ``iteration``).

    ``config``: the :class:`SearchRun` keywords. Resuming needs the same configuration
    (``iterations`` may grow). ``provenance``: more of this command for ``manifest.json``.
    """
    own = not isinstance(executor, Executor)
    ex = make_executor(executor, workers, address) if own else executor
    try:
        with SearchRun(out, **config) as search, counted(
                lambda: len(search.store.finished()),
                search.iterations * search.pso.population * len(search.backends)):
            robot = next(iter(search.workers.values())).robot
            search.store.write_manifest({**versions(search.backends), **engines_record(
                robot, {b: w.settings for b, w in search.workers.items()}), **ex.describe(),
                **(provenance or {})})
            run_searches([search], ex, quiet=quiet)
            return search.pso
    finally:
        if own:
            ex.close()


def write_gait(path: Path, gait: SineGait, description: str, header: str = "") -> None:
    """Write a gait file, parameters at full precision (repr of the floats), atomically;
    ``header``: comment lines before it."""
    write_atomic(path, header + gait_text(gait, description))


def gait_text(gait: SineGait, description: str) -> str:
    """The gait file's text (names and description escaped: :mod:`locoframe.toml_text`)."""
    lines = [toml_pair("name", gait.name), toml_pair("description", description),
             f"frequency_hz = {gait.frequency_hz!r}", f"startup_s = {gait.startup_s!r}",
             f"torso_pitch_rad = {gait.torso_pitch_rad!r}", ""]
    for joint in ("hip_roll", "hip_pitch", "knee", "ankle_pitch"):
        s = getattr(gait, joint)
        lines += [f"[{joint}]", f"amplitude = {s.amplitude!r}", f"phase = {s.phase!r}",
                  f"offset = {s.offset!r}", ""]
    return "\n".join(lines)
