"""``locoframe stability``: pushed walks per force level; success levels and spread (thesis
§5.3); with ``--perturbation NAME --levels SPEC`` the same per level of any perturbation, others
held fixed with ``--set`` (docs/stability.md §5); with ``--feedback-grid`` one sweep per pair of
load-feedback gains (§5.5)."""

from __future__ import annotations

import argparse
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field

from locoframe.commands.base import Command, Invocation
from locoframe.commands.options import Cli, CommandConfig, ControlledOptions, ExecutorOptions
from locoframe.errors import ConfigError
from locoframe.preflight import MAX_CYCLES

#: Most levels one ``start:stop:step`` item may give (run ids number force levels below 1000).
MAX_FORCE_LEVELS = 1000


def parse_forces(text: str) -> list[float]:
    """``--forces``: comma-separated items, N (``"0,0.5,1"``, ``"0:5:0.1"``, ``"0:1:0.5,2"``);
    each item goes through :func:`_force_item`. Finite, >= 0 and distinct are the config
    model's checks (ranges check their own bounds)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("no force levels given; expected e.g. 0,0.5,1 or "
                                         "0:5:0.1 (N)")
    return [level for item in text.split(",") for level in _force_item(item.strip(), text)]


def _force_item(item: str, text: str) -> list[float]:
    """The levels of one item of ``--forces``: a number (one level) or ``start:stop:step``
    (:func:`_force_range`)."""
    if ":" in item:
        return _force_range(item, text)
    try:
        return [float(item)]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{item!r} in {text!r} is not a number; expected "
                                         "force levels in N, e.g. 0,0.5,1 or 0:5:0.1") from None


def _force_range(item: str, text: str) -> list[float]:
    """``start:stop:step``: start, start + step, ... while <= stop (>= stop for a negative
    step), stop included when the steps reach it. Decimal arithmetic, so 0:5:0.1 is the 51
    levels 0, 0.1, ..., 5 exactly as written (0.3, not 0.30000000000000004)."""
    def bad(why: str) -> argparse.ArgumentTypeError:
        return argparse.ArgumentTypeError(f"{item!r} in {text!r}: {why}; expected "
                                          "start:stop:step in N, e.g. 0:5:0.1")

    parts = item.split(":")
    if len(parts) != 3:
        raise bad("a range has three parts")
    try:
        start, stop, step = (Decimal(p.strip()) for p in parts)
    except InvalidOperation:
        raise bad("not numbers") from None
    if not all(x.is_finite() for x in (start, stop, step)):
        raise bad("start, stop and step must be finite")
    if start < 0 or stop < 0:
        raise bad("force levels must be >= 0 N")
    if step == 0:
        raise bad("the step must be > 0 (or < 0 to count down)")
    if step > 0 and stop < start:
        raise bad("stop is below start: no levels")
    if step < 0 and stop > start:
        raise bad("stop is above start with a negative step: no levels")
    count = int((stop - start) / step // 1) + 1
    if count > MAX_FORCE_LEVELS:
        raise bad(f"{count} levels; at most {MAX_FORCE_LEVELS}")
    return [float(start + i * step) for i in range(count)]


def _distinct(levels: list[float]) -> list[float]:
    repeated = sorted({f for f in levels if levels.count(f) > 1})
    if repeated:
        raise ValueError(f"force levels must be distinct; repeated: "
                         f"{', '.join(map(repr, repeated))}")
    return levels


def _gain_grid(text: str) -> tuple[list[float], list[float]]:
    from locoframe.experiments.gain_grid import parse_gain_grid

    return parse_gain_grid(text)


#: Push force levels, N: at least one, each finite and >= 0, no repeats.
ForceLevels = Annotated[list[Annotated[float, Field(ge=0)]], Field(min_length=1),
                        AfterValidator(_distinct), Cli(parse=parse_forces)]
Gains = list[Annotated[float, Field(ge=0)]]


class StabilityConfig(ExecutorOptions, ControlledOptions, CommandConfig):
    """``stability``."""

    out: str = Field(description="folder for runs, samples, spread, success")
    forces: Annotated[ForceLevels | None, Cli(parse=parse_forces)] = Field(
        None, description="force levels, N: a list 0,0.5,1 and/or start:stop:step ranges, "
        "stop included (0:5:0.1, the thesis' grid); the same as --perturbation push --levels")
    perturbation: str = Field(
        "push", description="the perturbation swept: push, slope, friction, terrain, "
        "sensor-noise, sensor-delay (locoframe plugins; docs/perturbations.md)")
    levels: Annotated[ForceLevels | None, Cli(parse=parse_forces)] = Field(
        None, description="its levels, in its unit: a list and/or start:stop:step ranges (a "
        "negative step counts down: 1.0:0.2:-0.2)")
    set: Annotated[list[str], Cli(repeat=True, metavar="NAME.FIELD=VALUE")] = Field(
        default_factory=list, description="NAME.level=X holds perturbation NAME at level X "
        "in every run (NAME.FIELD=X sets one of its fields); repeatable")
    force_unit: Literal["newton", "weight"] = Field(
        "newton", description="newton or weight: --forces as fractions of the robot's weight "
        "M g (0:0.1:0.02)")
    push_direction: Literal["horizontal", "perpendicular"] = Field(
        "horizontal", description="pushes in the ground plane, or perpendicular to the "
        "torso's up axis (the thesis' wording)")
    feedback_grid: Annotated[tuple[Gains, Gains] | None, Cli(parse=_gain_grid)] = Field(
        None, description="γl,γf axes, each a number or start:stop:step: one sweep per pair "
        "and open loop, same seeds (thesis §5.5; --controller cpg)")
    runs: int = Field(10, ge=1, le=100_000, description="runs per force level (run ids number "
                                                       "runs below 100 000)")
    record_poses: bool = Field(False, description="record every run's frames "
                                                  "(runs/<id>.poses.npz) for 'render'")
    cycles: int = Field(10, ge=1, le=MAX_CYCLES, description="gait cycles sampled per run")


class Stability(Command):
    """The sweep in ``--out`` (resumes), its success levels, spread and report."""

    name = "stability"
    help = "pushed walks per force level: success levels and spread"
    Config = StabilityConfig

    def check(self, cfg: Any) -> None:
        from locoframe.preflight import build_spec, check_controlled, check_options, check_sweep

        def checks(reg: Any, robot: Any, dt: float) -> None:
            cfg._spec = build_spec(cfg, robot)  # the sweep's spec, built once: here
            check_sweep(cfg, check_controlled(cfg, reg, robot, dt, gait=cfg._spec.gait))

        check_options(cfg, checks)

    def run(self, cfg: Any, how: Invocation) -> dict[str, Any]:
        common = dict(
            forces=cfg.forces if cfg.forces is not None else cfg.levels, runs=cfg.runs,
            backend=cfg.backend, robot=cfg.robot,
            controller=cfg.controller, gait=cfg.gait,
            controller_params=cfg.controller_parameters(), settings=cfg.backend_settings,
            indicators=cfg.indicators, start_s=cfg.sample_after, cycles=cfg.cycles,
            seed=cfg.seed, workers=cfg.workers, executor=cfg.executor, address=cfg.address,
            progress=not cfg.json_output, push_direction=cfg.push_direction,
            force_unit=cfg.force_unit, provenance=how.provenance())
        if cfg.feedback_grid is not None:
            from locoframe.experiments.gain_grid import run_gain_grid

            if cfg.forces is None:
                raise ConfigError("--feedback-grid sweeps push forces: give --forces",
                                  field="forces")
            if cfg.record_poses:
                raise ConfigError("--record-poses records the runs of one sweep, not of a "
                                  "--feedback-grid", field="record_poses")
            result = run_gain_grid(Path(cfg.out), gains_l=cfg.feedback_grid[0],
                                   gains_f=cfg.feedback_grid[1], **common)
        else:
            from locoframe.experiments.perturbation_sweep import parse_set
            from locoframe.experiments.stability import run_stability

            result = run_stability(Path(cfg.out), record_poses=cfg.record_poses,
                                   perturbation=cfg.perturbation,
                                   perturbation_params=parse_set(cfg.set), resolved=cfg._spec,
                                   **common)
        from locoframe.report import write_report

        write_report(Path(cfg.out))  # report.html and report.md (docs/stability.md)
        return result

    def show(self, cfg: Any, result: dict[str, Any]) -> None:
        from locoframe.output import print_grid, print_stability

        (print_grid if cfg.feedback_grid is not None else print_stability)(result)

    def exit_status(self, result: dict[str, Any]) -> int:
        # every run failed: the summary's first note says so (a grid's result has no "runs")
        return 1 if result.get("runs") and result["failed"] == result["runs"] else 0
