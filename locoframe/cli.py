"""The ``locoframe`` command line: plugins, stand, walk, check.

Every command takes ``--config FILE.toml`` (keys as the long option names, with ``-`` written
``_``, plus a ``[backend_settings]`` table for the engine); flags override the file. ``--json``
prints one JSON object on stdout and nothing else there. Bad input exits with status 2 and one
message naming the file, the field, the value and what was allowed.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

from pydantic import BaseModel, ConfigDict, Field

from locoframe.config import load_toml, validate
from locoframe.errors import ConfigError, LocoframeError
from locoframe.experiments.check import run_check
from locoframe.experiments.record import json_safe
from locoframe.experiments.stand import stand
from locoframe.experiments.walk import walk
from locoframe.output import print_comparison, print_plugins, print_summary
from locoframe.perturbations.push import RandomPush
from locoframe.quiet import flush_c_stdio
from locoframe.session import Session


class CommandConfig(BaseModel):
    """Options shared by every command; also the schema of ``--config`` files."""

    model_config = ConfigDict(extra="forbid")

    backend: str = "mujoco"
    robot: str = "hoap2"
    backend_settings: dict[str, Any] = Field(default_factory=dict)
    controller_params: dict[str, Any] = Field(default_factory=dict)
    json_output: bool = Field(False, alias="json")
    duration: float | None = Field(None, gt=0, le=3600)
    seed: int = Field(0, ge=0)
    controller: str = "sine"
    gait: str | None = None
    out: str | None = None
    indicators: list[str] | None = None
    sample_after: float = Field(5.0, ge=0)
    max_cycles: int | None = Field(None, gt=0)
    push: float = Field(0.0, ge=0, description="random torso pushes of this force, N")
    network: str | None = None
    feedback_gains: tuple[float, float] | None = None
    integrator: str | None = None
    form: str | None = None
    kick: tuple[str, float, float] | None = None
    backends: list[str] | None = None
    frequency: float = Field(1.0, gt=0, le=5)
    particles: int = Field(40, ge=2)
    iterations: int = Field(100, ge=1)
    workers: int | None = Field(None, ge=1)
    executor: str = Field("processes", description="serial, processes or ray")
    address: str | None = Field(None, description="Ray cluster address (ray executor)")
    forces: list[float] | None = None
    runs: int = Field(10, ge=1)
    cycles: int = Field(10, ge=1)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="locoframe", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--config", help="TOML file with the same keys as the options")
    common.add_argument("--json", action="store_const", const=True, default=None,
                        help="print one JSON object")
    sim = argparse.ArgumentParser(add_help=False, parents=[common])
    sim.add_argument("--backend", help="physics engine (default mujoco)")
    sim.add_argument("--robot", help="robot name or path to a robot.toml (default hoap2)")
    sub.add_parser("plugins", parents=[common], help="list registered plugins")
    stand = sub.add_parser("stand", parents=[sim], help="stand still; static balance")
    stand.add_argument("--duration", type=float, help="seconds (default 3)")
    walk = sub.add_parser("walk", parents=[sim], help="walk with a controller and a gait")
    walk.add_argument("--controller", help="controller name (default sine)")
    walk.add_argument("--gait", help="gait name or .toml path (default: the robot's)")
    walk.add_argument("--duration", type=float, help="seconds (default 20)")
    walk.add_argument("--seed", type=int, help="random seed (default 0)")
    walk.add_argument("--out", help="sample indicators; write samples.parquet, run.json, plots")
    walk.add_argument("--indicators", type=_names, help="comma-separated (default: all)")
    walk.add_argument("--sample-after", type=float, help="start sampling at (s, default 5)")
    walk.add_argument("--max-cycles", type=int, help="sample at most this many gait cycles")
    walk.add_argument("--push", type=float, help="random torso pushes of this force (N)")
    walk.add_argument("--network", help="CPG network file (cpg controller)")
    walk.add_argument("--feedback-gains", type=_pair, help="γl,γf (cpg controller)")
    walk.add_argument("--integrator", help="euler or rk4 (cpg controller)")
    walk.add_argument("--form", help="phase or cartesian (cpg controller)")
    plot = sub.add_parser("cpg-plot", parents=[common],
                          help="CPG outputs against the sine targets, and phase locking")
    plot.add_argument("--out", required=True, help="folder for the PNGs")
    plot.add_argument("--robot", help="robot name or path to a robot.toml (default hoap2)")
    plot.add_argument("--gait", help="gait name or .toml path (default: the robot's)")
    plot.add_argument("--duration", type=float, help="seconds (default 10)")
    plot.add_argument("--kick", type=_kick, help="role,time_s,dphi: a phase kick to show recovery")
    plot.add_argument("--form", help="phase or cartesian")
    plot.add_argument("--integrator", help="euler or rk4")
    sub.add_parser("check", parents=[sim], help="physics identities on scripted motions")
    search = sub.add_parser("search", parents=[sim],
                            help="evolve a sine gait with the thesis' PSO (resumes in --out)")
    search.add_argument("--out", required=True, help="folder for evaluations, state, best.toml")
    search.add_argument("--frequency", type=float, help="gait frequency, Hz (default 1.0)")
    search.add_argument("--particles", type=int, help="swarm size (default 40)")
    search.add_argument("--iterations", type=int, help="PSO iterations (default 100)")
    search.add_argument("--duration", type=float, help="evaluation horizon, s (default 10)")
    search.add_argument("--seed", type=int, help="random seed (default 0)")
    search.add_argument("--workers", type=int, help="processes (default: one per core)")
    _executor_options(search)
    stab = sub.add_parser("stability", parents=[sim],
                          help="pushed walks per force level: success levels and spread")
    stab.add_argument("--out", required=True, help="folder for runs, samples, spread, success")
    stab.add_argument("--forces", type=_floats, required=True, help="force levels, N: 0,0.5,1")
    stab.add_argument("--runs", type=int, help="runs per force level (default 10)")
    stab.add_argument("--controller", help="controller name (default sine)")
    stab.add_argument("--gait", help="gait name or .toml path (default: the robot's)")
    stab.add_argument("--cycles", type=int, help="gait cycles sampled per run (default 10)")
    stab.add_argument("--sample-after", type=float, help="start-up before pushes, s (default 5)")
    stab.add_argument("--indicators", type=_names, help="comma-separated (default: all)")
    stab.add_argument("--seed", type=int, help="random seed (default 0)")
    stab.add_argument("--workers", type=int, help="processes (default: one per core)")
    _executor_options(stab)
    cmp = sub.add_parser("compare", parents=[common],
                         help="stand, check and walk on several backends, side by side")
    cmp.add_argument("--backends", type=_names, help="comma-separated (default: all installed)")
    cmp.add_argument("--robot", help="robot name or path to a robot.toml (default hoap2)")
    cmp.add_argument("--gait", help="gait name or .toml path (default: the robot's)")
    cmp.add_argument("--controller", help="controller name (default sine)")
    cmp.add_argument("--duration", type=float, help="walk seconds (default 20)")
    cmp.add_argument("--seed", type=int, help="random seed (default 0)")
    return p


def _executor_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--executor", help="serial, processes (default) or ray")
    parser.add_argument("--address", help="Ray cluster address, e.g. auto (ray executor)")


def _names(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def _floats(text: str) -> list[float]:
    try:
        return [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers 'a,b,...', got {text!r}") from None


def _pair(text: str) -> tuple[float, float]:
    try:
        a, b = (float(t) for t in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers 'a,b', got {text!r}") from None
    return a, b


def _kick(text: str) -> tuple[str, float, float]:
    try:
        role, t, dphi = text.split(",")
        return role.strip(), float(t), float(dphi)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected 'role,time_s,dphi', got {text!r}") from None


def _controller_params(cfg: CommandConfig) -> dict[str, Any]:
    params: dict[str, Any] = dict(cfg.controller_params)
    if cfg.form is not None:
        params["form"] = cfg.form
    if cfg.network is not None:
        params["network"] = cfg.network
    if cfg.feedback_gains is not None:
        params["feedback_gains"] = cfg.feedback_gains
    if cfg.integrator is not None:
        params["integrator"] = cfg.integrator
    return params


def _config(args: argparse.Namespace) -> CommandConfig:
    data: dict[str, Any] = {}
    if args.config:
        data = load_toml(args.config)
    flags = {k: v for k, v in vars(args).items() if v is not None and k not in
             ("config", "command")}
    merged = {**data, **flags}
    return validate(CommandConfig, merged, file=args.config if set(data) else None)


@contextlib.contextmanager
def _stdout_reserved_for_json() -> Iterator[TextIO]:
    """Send everything else written to stdout (engines' C code included) to stderr; yield a
    stream on the real stdout for the one JSON object."""
    sys.stdout.flush()
    real = os.dup(1)
    os.dup2(2, 1)
    out = os.fdopen(real, "w")
    try:
        yield out
    finally:
        sys.stdout.flush()
        flush_c_stdio()  # engines' buffered C output goes to stderr too
        out.flush()
        os.dup2(real, 1)
        out.close()


def _cpg_plot(cfg: CommandConfig) -> dict[str, Any]:
    from locoframe.experiments.cpg_plots import plot_cpg
    from locoframe.registry import get_registry
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robot = load_robot(get_registry().robot_path(cfg.robot))
    name, gait = resolve_gait(robot, cfg.gait)
    params = {k: v for k, v in _controller_params(cfg).items() if k in ("form", "integrator")}
    paths = plot_cpg(Path(cfg.out), robot, gait, duration_s=cfg.duration or 10.0,
                     kick=cfg.kick, params=params)
    return {"robot": robot.name, "gait": name, "plots": [str(p) for p in paths]}


def run(argv: list[str] | None = None) -> int:
    """Parse ``argv``, run the command, print its result; returns the exit status."""
    args = _parser().parse_args(argv)
    cfg = _config(args)
    if not cfg.json_output:
        return _run(args, cfg, None)
    with _stdout_reserved_for_json() as out:
        return _run(args, cfg, out)


def _run(args: argparse.Namespace, cfg: CommandConfig, json_out: TextIO | None) -> int:
    if args.command == "plugins":
        from locoframe.session import plugin_table

        result = plugin_table()
        if not cfg.json_output:
            print_plugins(result)
    elif args.command == "cpg-plot":
        result = _cpg_plot(cfg)
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "search":
        from locoframe.experiments.gait_search import run_search

        pso = run_search(Path(cfg.out), backend=cfg.backend, robot=cfg.robot,
                         frequency=cfg.frequency, particles=cfg.particles,
                         iterations=cfg.iterations, horizon_s=cfg.duration or 10.0,
                         seed=cfg.seed, workers=cfg.workers, executor=cfg.executor,
                         address=cfg.address,
                         settings=cfg.backend_settings, quiet=cfg.json_output)
        result = {"out": cfg.out, "iterations": pso.iteration, "best_fitness": pso.g_fit,
                  "best_gait": str(Path(cfg.out) / "best.toml")}
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "stability":
        from locoframe.experiments.stability import run_stability

        if any(f < 0 for f in cfg.forces or []):
            raise ConfigError(f"force levels must be >= 0 N, got {cfg.forces}", field="forces")
        result = run_stability(
            Path(cfg.out), forces=cfg.forces or [], runs=cfg.runs, backend=cfg.backend,
            robot=cfg.robot, controller=cfg.controller, gait=cfg.gait,
            controller_params=_controller_params(cfg), settings=cfg.backend_settings,
            indicators=cfg.indicators, start_s=cfg.sample_after, cycles=cfg.cycles,
            seed=cfg.seed, workers=cfg.workers, executor=cfg.executor, address=cfg.address,
            progress=not cfg.json_output)
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "compare":
        from locoframe.experiments.compare import run_compare

        result = run_compare(cfg.backends, cfg.robot, gait=cfg.gait, controller=cfg.controller,
                             duration_s=cfg.duration or 20.0, seed=cfg.seed)
        if not cfg.json_output:
            print_comparison(result)
    else:
        session = Session(cfg.backend, cfg.robot, cfg.backend_settings)
        try:
            if args.command == "stand":
                result = stand(session, duration_s=cfg.duration or 3.0)
            elif args.command == "walk":
                pushes = [RandomPush({"force_n": cfg.push})] if cfg.push > 0 else []
                result = walk(
                    session, controller=cfg.controller, gait=cfg.gait,
                    duration_s=cfg.duration or 20.0, seed=cfg.seed,
                    controller_params=_controller_params(cfg),
                    out=Path(cfg.out) if cfg.out else None, indicators=cfg.indicators,
                    sample_after_s=cfg.sample_after, max_cycles=cfg.max_cycles,
                    perturbations=pushes)
            else:
                result = run_check(session.backend, session.robot)
        finally:
            session.close()
        if not cfg.json_output:
            print_summary(args.command, result)
    if json_out is not None:
        json_out.write(json.dumps(json_safe(result)) + "\n")
    if args.command == "check" and not result["passed"]:
        return 1
    if args.command in ("walk", "stand") and result.get("failed"):
        return 1
    return 0


def main(argv: list[str] | None = None) -> None:
    """Console entry point: errors the user can fix exit with status 2 and no traceback."""
    try:
        status = run(argv)
    except LocoframeError as exc:
        print(f"locoframe: error: {exc}", file=sys.stderr)
        status = 2
    sys.exit(status)
