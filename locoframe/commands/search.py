"""``locoframe search``: evolve a sine gait (or the CPG's start-up) with an optimiser."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import CommandConfig, EngineOptions, ExecutorOptions, SeedOption
from locoframe.preflight import MAX_RUN_S


class SearchConfig(ExecutorOptions, SeedOption, EngineOptions, CommandConfig):
    """``search``."""

    out: str = Field(description="folder for evaluations, state, best.toml")
    frequency: float | None = Field(
        None, gt=0, le=5, description="gait frequency, Hz (default: the HOAP-2's 1.0 Hz at the "
        "robot's leg length l, equal Froude number: 1.0 Hz * sqrt(0.2405 m / l), rounded to "
        "0.01 Hz; HOAP-2 1.0 Hz)")
    task: Literal["gait", "startup"] = Field(
        "gait", description="gait (the sine gait) or startup (the CPG's start from six "
        "postures for --gait, thesis §4.4.2)")
    gait: str | None = Field(None, description="--task startup: gait name or .toml path "
                                               "(default: the robot's)")
    particles: int = Field(40, ge=2, description="swarm size")
    iterations: int = Field(100, ge=1, description="PSO iterations")
    duration: float = Field(10.0, gt=0, le=MAX_RUN_S, description="evaluation horizon, s")
    backends: list[str] | None = Field(
        None, description="score every candidate on these engines; fitness = the minimum")
    optimizer: str = Field("pso", description="pso (the thesis') or cma (CMA-ES)")
    initial_gaits: list[str] | None = Field(
        None, description="gait names or .toml paths that seed the first particles")
    protocol: Literal["thesis", "continuation"] | None = Field(
        None, description="a preset: thesis = §2.3 as written (Table 2.1 bounds, 100 particles "
        "x 400 iterations, 60 s, distance fitness, the PSO of eq. 2.1 without velocity clamp "
        "or seeding); continuation = CMA-ES from --initial-gaits with small steps and restarts "
        "from the best so far, Table 2.1 bounds, 12 x 300, 20 s; options given with it "
        "replace its values")
    amplitude_scale: float | None = Field(
        None, gt=0, le=1, description="the amplitudes' upper bounds times this (default 0.5; "
        "1 = Table 2.1)")
    bound: list[str] | None = Field(
        None, description="narrow a gait bound: KEY=LOW:HIGH in rad, e.g. "
        "hip_roll.amplitude=0.12:0.35 (a floor under the sway); within the robot's bounds")
    sigma0: float | None = Field(None, gt=0, le=1, description="--optimizer cma: initial step "
                                 "size, a fraction of every range (default 0.25)")
    restarts: int | None = Field(None, ge=0, description="--optimizer cma: restarts from the "
                                 "best so far, at most (default 0)")
    stall: int | None = Field(None, ge=1, description="--optimizer cma: restart after this "
                              "many iterations without a better strategy best (default: "
                              "only when cma stops)")
    servo: Literal["pd", "velocity-limited"] | None = Field(
        None, description="servo model of every evaluation (default: the robot's)")


def _budget(cfg: SearchConfig) -> dict[str, Any]:
    """The search's size and protocol: the options, or ``--protocol``'s preset with the
    options given on the command line (or in ``--config``) over it."""
    from locoframe.experiments.gait_search import search_preset

    given = cfg.model_fields_set
    cma = {k: getattr(cfg, k) for k in ("sigma0", "restarts", "stall")
           if getattr(cfg, k) is not None}
    if cfg.protocol is None:
        return {"particles": cfg.particles, "iterations": cfg.iterations,
                "horizon_s": cfg.duration,
                **({"amplitude_scale": cfg.amplitude_scale}
                   if cfg.amplitude_scale is not None else {}),
                **({"cma": cma} if cma else {})}
    return search_preset(cfg.protocol, amplitude_scale=cfg.amplitude_scale,
                         cma=cma or None, **{
        key: getattr(cfg, opt) for opt, key in (("particles", "particles"),
                                                ("iterations", "iterations"),
                                                ("duration", "horizon_s"),
                                                ("optimizer", "optimizer")) if opt in given})


def _bounds(cfg: SearchConfig) -> dict[str, list[float]] | None:
    """``--bound KEY=LOW:HIGH`` options as key -> [low, high] (rad)."""
    if not cfg.bound:
        return None
    from locoframe.errors import ConfigError

    out: dict[str, list[float]] = {}
    for item in cfg.bound:
        key, _, rng = item.partition("=")
        lo, _, hi = rng.partition(":")
        try:
            out[key.strip()] = [float(lo), float(hi)]
        except ValueError:
            raise ConfigError(f"--bound {item!r}: expected KEY=LOW:HIGH (rad), e.g. "
                              "hip_roll.amplitude=0.12:0.35", file=cfg.file_of("bound"),
                              field="bound") from None
    return out


def _initial_vectors(cfg: SearchConfig) -> list[list[float]] | None:
    """Search vectors of the ``--initial-gaits`` (the robot's gait names or .toml paths)."""
    if not cfg.initial_gaits:
        return None
    from locoframe.registry import get_registry
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robot = load_robot(get_registry().robot_path(cfg.robot))
    return [resolve_gait(robot, g)[1].to_vector() for g in cfg.initial_gaits]


def _check_search_options(cfg: SearchConfig) -> None:
    """What the options ask must fit together: continuation has gaits to start from, a
    ``--bound`` narrows the robot's bounds, CMA-ES settings go to CMA-ES."""
    from locoframe.errors import ConfigError

    if cfg.protocol == "continuation" and not cfg.initial_gaits:
        raise ConfigError("--protocol continuation continues from known gaits: give "
                          "--initial-gaits (e.g. mujoco-0.75hz)", field="initial_gaits")
    bounds = _bounds(cfg)
    if bounds:
        from locoframe.controllers.gait_bounds import narrowed_bounds
        from locoframe.controllers.sine import robot_gait_defaults
        from locoframe.registry import get_registry
        from locoframe.robot import load_robot

        robot = load_robot(get_registry().robot_path(cfg.robot))
        narrowed_bounds(robot_gait_defaults(robot)["bounds"], bounds)
    budget = _budget(cfg)
    if budget.get("cma") and budget.get("optimizer", cfg.optimizer) != "cma":
        raise ConfigError(f"--sigma0, --restarts and --stall set the CMA-ES optimiser, "
                          f"not {budget.get('optimizer', cfg.optimizer)!r} (give "
                          "--optimizer cma)",
                          file=cfg.file_of("optimizer"), field="optimizer")


class Search(Command):
    """The search in ``--out`` (resumes); the best fitness and gait."""

    name = "search"
    help = "evolve a sine gait with the thesis' PSO (resumes in --out)"
    Config = SearchConfig

    def check(self, cfg: Any) -> None:
        from locoframe.preflight import check_options, check_search_task

        check_options(cfg, lambda reg, robot, dt: check_search_task(cfg, robot))
        _check_search_options(cfg)

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        from locoframe.experiments.gait_search import run_search

        pso = run_search(Path(cfg.out), backend=cfg.backend, robot=cfg.robot,
                         frequency=cfg.frequency, seed=cfg.seed, workers=cfg.workers,
                         executor=cfg.executor, address=cfg.address, backends=cfg.backends,
                         initial=_initial_vectors(cfg), bounds=_bounds(cfg),
                         settings=cfg.backend_settings, quiet=cfg.json_output,
                         task=cfg.task, gait=cfg.gait, provenance=how.provenance(),
                         servo=cfg.servo, **{"optimizer": cfg.optimizer, **_budget(cfg)})
        best = "best_startup.toml" if cfg.task == "startup" else "best.toml"
        result = {"out": cfg.out, "iterations": pso.iteration, "best_fitness": pso.g_fit,
                  "best_gait" if cfg.task == "gait" else "best": str(Path(cfg.out) / best)}
        if cfg.task == "startup":  # each posture before (the network's own) and after
            from locoframe.experiments.startup import write_startup_report

            result["postures"] = write_startup_report(Path(cfg.out), pso.g_best.tolist())
        return result

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_startup, print_table

        if "postures" in result:
            print_startup(result)
        else:
            print_table(self.name, result)
