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
import warnings
from collections.abc import Iterator
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Annotated, Any, Literal, NoReturn, TextIO

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, PrivateAttr

from locoframe.config import load_toml, validate
from locoframe.errors import ConfigError, LocoframeError, LocoframeWarning
from locoframe.experiments.check import run_check
from locoframe.experiments.record import json_safe
from locoframe.experiments.stand import stand
from locoframe.experiments.walk import walk
from locoframe.output import print_comparison, print_plugins, print_summary
from locoframe.perturbations.push import RandomPush
from locoframe.preflight import MAX_CYCLES, MAX_RUN_S, check_command
from locoframe.quiet import flush_c_stdio
from locoframe.render.config import VideoFile, VideoSize, render_options
from locoframe.session import Session


def _distinct(levels: list[float]) -> list[float]:
    repeated = sorted({f for f in levels if levels.count(f) > 1})
    if repeated:
        raise ValueError(f"force levels must be distinct; repeated: "
                         f"{', '.join(map(repr, repeated))}")
    return levels


#: Push force levels, N: at least one, each finite and >= 0, no repeats.
ForceLevels = Annotated[list[Annotated[float, Field(ge=0)]], Field(min_length=1),
                        AfterValidator(_distinct)]


class CommandConfig(BaseModel):
    """What every command takes; each command has its own model below, adding its keys (the
    schema of its ``--config`` files: a key the command does not use is an error listing the
    ones it does). Every number must be finite."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    json_output: bool = Field(False, alias="json")
    _file: str | None = PrivateAttr(None)
    _file_keys: frozenset[str] = PrivateAttr(frozenset())

    def file_of(self, key: str) -> str | None:
        """The ``--config`` file if the top-level ``key`` was read from it (not a flag)."""
        return self._file if key in self._file_keys else None


class PluginsConfig(CommandConfig):
    """``plugins``."""


class _EngineConfig(CommandConfig):
    backend: str = "mujoco"
    robot: str = "hoap2"
    backend_settings: dict[str, Any] = Field(default_factory=dict)


class StandConfig(_EngineConfig):
    """``stand``."""

    duration: float = Field(3.0, gt=0, le=MAX_RUN_S, description="s")


class CheckConfig(_EngineConfig):
    """``check``."""


class _ControlledConfig(_EngineConfig):
    controller: str = "sine"
    gait: str | None = None
    controller_params: dict[str, Any] = Field(default_factory=dict)
    seed: int = Field(0, ge=0)
    indicators: list[str] | None = None
    sample_after: float = Field(5.0, ge=0, le=MAX_RUN_S, description="s")


class WalkConfig(_ControlledConfig):
    """``walk``."""

    duration: float = Field(20.0, gt=0, le=MAX_RUN_S, description="s")
    out: str | None = None
    max_cycles: int | None = Field(None, gt=0, le=MAX_CYCLES)
    push: float = Field(0.0, ge=0, description="random torso pushes of this force, N")
    network: str | None = None
    feedback_gains: tuple[float, float] | None = None
    integrator: str | None = None
    form: str | None = None
    video: VideoFile | None = Field(None, description="render the run to this .mp4 or .gif")
    side_by_side: list[str] | None = Field(None, min_length=2, description="walk on each of "
                                           "these engines; one pane each in --video")
    video_size: VideoSize = Field((320, 240), description="pane size, pixels")
    renderer: Literal["tiny", "mujoco"] = Field("tiny", description="video renderer")
    fps: float = Field(30.0, gt=0, le=1000, description="video frames per simulated second")


class RenderConfig(CommandConfig):
    """``render``."""

    runs: list[str] = Field(min_length=1, description="run folders of walk --out")
    video: VideoFile
    video_size: VideoSize = Field((320, 240), description="pane size, pixels")
    renderer: Literal["tiny", "mujoco"] = Field("tiny", description="video renderer")


class StabilityConfig(_ControlledConfig):
    """``stability``."""

    out: str
    forces: ForceLevels
    force_unit: Literal["newton", "weight"] = Field(
        "newton", description="forces in newtons, or as fractions of the robot's weight M g")
    runs: int = Field(10, ge=1, le=100_000, description="run ids number runs below 100 000")
    cycles: int = Field(10, ge=1, le=MAX_CYCLES)
    workers: int | None = Field(None, ge=1)
    executor: str = Field("processes", description="serial, processes or ray")
    address: str | None = Field(None, description="Ray cluster address (ray executor)")
    push_direction: Literal["horizontal", "perpendicular"] = Field(
        "horizontal", description="pushes in the ground plane, or perpendicular to the torso's "
        "up axis (the thesis' wording)")
    record_poses: bool = Field(False, description="record every run's frames for render")
    feedback_grid: tuple[list[Annotated[float, Field(ge=0)]],
                         list[Annotated[float, Field(ge=0)]]] | None = Field(
        None, description="(γ_l values, γ_f values): one sweep per pair plus open loop")


class ReportConfig(CommandConfig):
    """``report``: one sweep folder, or several side by side into ``out``."""

    dir: list[str]
    out: str | None = None


class SearchConfig(_EngineConfig):
    """``search``."""

    out: str
    backends: list[str] | None = Field(None, description="score on several engines (minimum)")
    initial_gaits: list[str] | None = Field(None, description="gaits that seed the swarm")
    optimizer: str = Field("pso", description="a registered optimiser: pso or cma")
    task: Literal["gait", "startup"] = Field(
        "gait", description="the sine gait, or the CPG start-up for --gait (thesis §4.4.2)")
    gait: str | None = Field(None, description="--task startup: the gait the CPG encodes")
    frequency: float = Field(1.0, gt=0, le=5, description="Hz")
    protocol: Literal["thesis"] | None = Field(
        None, description="a preset: thesis = §2.3 as written (gait_search.THESIS_PROTOCOL); "
        "--particles, --iterations, --duration given as well replace its values")
    servo: Literal["pd", "velocity-limited"] | None = Field(
        None, description="servo model of the evaluations (default: the robot's)")
    particles: int | None = Field(None, ge=2, description="default 40 (thesis preset 100)")
    iterations: int | None = Field(None, ge=1, description="default 100 (thesis preset 400)")
    duration: float | None = Field(None, gt=0, le=MAX_RUN_S,
                                   description="evaluation horizon, s (default 10, thesis 60)")
    seed: int = Field(0, ge=0)
    workers: int | None = Field(None, ge=1)
    executor: str = Field("processes", description="serial, processes or ray")
    address: str | None = Field(None, description="Ray cluster address (ray executor)")


class PickConfig(CommandConfig):
    """``pick``."""

    dir: str
    duration: float = Field(60.0, gt=0, le=MAX_RUN_S, description="re-check horizon, s")
    top: int = Field(10, ge=1, description="best distinct candidates re-checked")
    seed: int = Field(0, ge=0)
    out: str | None = Field(None, description="gait file (default DIR/picked-<duration>s.toml)")
    name: str | None = Field(None, description="the gait's name (default: the file's stem)")
    workers: int | None = Field(None, ge=1)
    force: bool = Field(False, description="replace an existing gait file")


class CpgPlotConfig(CommandConfig):
    """``cpg-plot``."""

    out: str
    robot: str = "hoap2"
    gait: str | None = None
    duration: float = Field(10.0, gt=0, le=MAX_RUN_S, description="s")
    kick: tuple[str, Annotated[float, Field(ge=0)], float] | None = None
    form: str | None = None
    integrator: str | None = None


class CompareConfig(CommandConfig):
    """``compare``."""

    backends: list[str] | None = Field(None, min_length=1)
    robot: str = "hoap2"
    gait: str | None = None
    controller: str = "sine"
    duration: float = Field(20.0, gt=0, le=MAX_RUN_S, description="walk, s")
    seed: int = Field(0, ge=0)


class TransferConfig(CommandConfig):
    """``transfer``."""

    gaits: list[str] = Field(min_length=1)
    backends: list[str] | None = Field(None, min_length=1)
    robot: str = "hoap2"
    duration: float = Field(60.0, gt=0, le=MAX_RUN_S, description="walk, s")
    seed: int = Field(0, ge=0)
    out: str | None = None
    workers: int | None = Field(None, ge=1)
    executor: str = Field("processes", description="serial, processes or ray")
    address: str | None = Field(None, description="Ray cluster address (ray executor)")


#: Command -> the model of its options and ``--config`` keys.
COMMAND_CONFIGS: dict[str, type[CommandConfig]] = {
    "plugins": PluginsConfig, "stand": StandConfig, "walk": WalkConfig, "check": CheckConfig,
    "cpg-plot": CpgPlotConfig, "search": SearchConfig, "stability": StabilityConfig,
    "compare": CompareConfig, "transfer": TransferConfig}


class RobotCommandConfig(CommandConfig):
    """``robot init``, ``robot check`` and ``robot gait`` (:mod:`locoframe.robot_init`,
    :mod:`locoframe.experiments.robot_check`, :mod:`locoframe.experiments.robot_gait`)."""

    robot_command: str
    model: str | None = None
    out: str | None = None
    name: str | None = None
    visual_meshes: bool = True
    verify: bool = True
    force: bool = False
    asset_root: list[str] = Field(default_factory=list)
    srdf: str | None = None
    repair_inertia: bool = False
    target: str | None = None
    backends: list[str] | None = Field(None, min_length=1)
    gait: bool = Field(False, description="robot init: then robot gait on the new spec")
    backend: str = "mujoco"
    frequency: float | None = Field(None, gt=0, le=5, description="Hz (default: Froude)")
    particles: int | None = Field(None, ge=2)
    iterations: int | None = Field(None, ge=1)
    duration: float | None = Field(None, gt=0, le=MAX_RUN_S, description="search and pick, s")
    top: int | None = Field(None, ge=1, description="best distinct candidates picked from")
    seed: int = Field(0, ge=0)
    workers: int | None = Field(None, ge=1)


COMMAND_CONFIGS["robot"] = RobotCommandConfig
COMMAND_CONFIGS["report"] = ReportConfig
COMMAND_CONFIGS["pick"] = PickConfig
COMMAND_CONFIGS["render"] = RenderConfig


RENDERER_HELP = ("tiny (default: PyBullet's TinyRenderer, no GPU) or mujoco (MuJoCo's own "
                 "renderer, needs EGL)")


class _Parser(argparse.ArgumentParser):
    """Bad arguments are one line (a :class:`ConfigError`: exit status 2), not a usage dump."""

    def error(self, message: str) -> NoReturn:
        raise ConfigError(f"{message} (see '{self.prog} --help')")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="locoframe", usage="locoframe [-h] COMMAND ...",
                description="Biped locomotion experiments (the thesis' sine and CPG gaits, "
                "stability under pushes) on MuJoCo, PyBullet and DART.",
                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", prog="locoframe",
                           help=argparse.SUPPRESS)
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
    walk.add_argument("--video", help="render the run to this .mp4 or .gif, after the run")
    walk.add_argument("--side-by-side", type=_names,
                      help="walk on each of these engines (comma-separated) and show them "
                           "side by side in --video")
    walk.add_argument("--video-size", help="video pane size WxH, pixels (default 320x240)")
    walk.add_argument("--renderer", help=RENDERER_HELP)
    walk.add_argument("--fps", type=float, help="video frames per simulated second (default 30)")
    ren = sub.add_parser("render", parents=[common],
                         help="video of runs recorded with walk --out; several side by side")
    ren.add_argument("runs", nargs="+", help="run folders (walk --out) or their poses.npz")
    ren.add_argument("--video", required=True, help="the .mp4 or .gif to write")
    ren.add_argument("--video-size", help="pane size WxH, pixels (default 320x240)")
    ren.add_argument("--renderer", help=RENDERER_HELP)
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
    search.add_argument("--task", help="gait (default: the sine gait) or startup (the CPG's "
                                       "start from six postures for --gait, thesis §4.4.2)")
    search.add_argument("--gait", help="--task startup: gait name or .toml path (default: the "
                                       "robot's)")
    search.add_argument("--particles", type=int, help="swarm size (default 40)")
    search.add_argument("--iterations", type=int, help="PSO iterations (default 100)")
    search.add_argument("--duration", type=float, help="evaluation horizon, s (default 10)")
    search.add_argument("--seed", type=int, help="random seed (default 0)")
    search.add_argument("--workers", type=int, help="processes (default: one per core)")
    search.add_argument("--backends", type=_names,
                        help="score every candidate on these engines; fitness = the minimum")
    search.add_argument("--optimizer", help="pso (the thesis', default) or cma (CMA-ES)")
    search.add_argument("--initial-gaits", type=_names,
                        help="gait names or .toml paths that seed the first particles")
    search.add_argument("--protocol", help="thesis: §2.3 as written (Table 2.1 bounds, 100 "
                        "particles x 400 iterations, 60 s, distance fitness, literal PSO)")
    search.add_argument("--servo", help="pd or velocity-limited (default: the robot's)")
    _executor_options(search)
    stab = sub.add_parser("stability", parents=[sim],
                          help="pushed walks per force level: success levels and spread")
    stab.add_argument("--out", required=True, help="folder for runs, samples, spread, success")
    stab.add_argument("--forces", type=parse_forces, required=True,
                      help="force levels, N: a list 0,0.5,1 and/or start:stop:step ranges, "
                           "stop included (0:5:0.1, the thesis' grid)")
    stab.add_argument("--force-unit", choices=("newton", "weight"),
                      help="newton (default) or weight: --forces as fractions of the robot's "
                           "weight M g (0:0.1:0.02)")
    stab.add_argument("--push-direction", choices=("horizontal", "perpendicular"),
                      help="horizontal (default) or perpendicular to the torso's up axis")
    stab.add_argument("--feedback-grid", type=_gain_grid,
                      help="γl,γf axes, each a number or start:stop:step: one sweep per pair "
                           "and open loop, same seeds (thesis §5.5; --controller cpg)")
    stab.add_argument("--runs", type=int, help="runs per force level (default 10)")
    stab.add_argument("--record-poses", action="store_true", default=None,
                      help="record every run's frames (runs/<id>.poses.npz) for 'render'")
    stab.add_argument("--controller", help="controller name (default sine)")
    stab.add_argument("--gait", help="gait name or .toml path (default: the robot's)")
    stab.add_argument("--cycles", type=int, help="gait cycles sampled per run (default 10)")
    stab.add_argument("--sample-after", type=float, help="start-up before pushes, s (default 5)")
    stab.add_argument("--indicators", type=_names, help="comma-separated (default: all)")
    stab.add_argument("--seed", type=int, help="random seed (default 0)")
    stab.add_argument("--workers", type=int, help="processes (default: one per core)")
    _executor_options(stab)
    pick = sub.add_parser("pick", parents=[common],
                          help="the best gait of a search that walks a longer horizon")
    pick.add_argument("dir", help="the search's --out folder")
    pick.add_argument("--duration", type=float, help="re-check horizon, s (default 60)")
    pick.add_argument("--top", type=int, help="best distinct candidates re-checked (default 10)")
    pick.add_argument("--seed", type=int, help="random seed of the re-check walks (default 0)")
    pick.add_argument("--out", help="gait file to write (default DIR/picked-<duration>s.toml)")
    pick.add_argument("--name", help="the gait's name (default: the file's stem)")
    pick.add_argument("--workers", type=int, help="processes (default: one per core)")
    pick.add_argument("--force", action="store_const", const=True,
                      help="replace the gait file if it exists")
    rep = sub.add_parser("report", parents=[common],
                         help="report.html and report.md of a stability sweep folder, or "
                              "several sweeps side by side (--out)")
    rep.add_argument("dir", nargs="+", help="the sweep's --out folder (several: compared)")
    rep.add_argument("--out", help="folder for comparison.html/.md/.json (several folders)")
    cmp = sub.add_parser("compare", parents=[common],
                         help="stand, check and walk on several backends, side by side")
    cmp.add_argument("--backends", type=_names, help="comma-separated (default: all installed)")
    cmp.add_argument("--robot", help="robot name or path to a robot.toml (default hoap2)")
    cmp.add_argument("--gait", help="gait name or .toml path (default: the robot's)")
    cmp.add_argument("--controller", help="controller name (default sine)")
    cmp.add_argument("--duration", type=float, help="walk seconds (default 20)")
    cmp.add_argument("--seed", type=int, help="random seed (default 0)")
    _robot_commands(sub, common)
    tr = sub.add_parser("transfer", parents=[common],
                        help="every gait open loop on every engine: distance, speed, fall time")
    tr.add_argument("--gaits", type=_names, required=True, help="gait names or .toml paths")
    tr.add_argument("--backends", type=_names, help="comma-separated (default: all installed)")
    tr.add_argument("--robot", help="robot name or path to a robot.toml (default hoap2)")
    tr.add_argument("--duration", type=float, help="walk seconds (default 60)")
    tr.add_argument("--seed", type=int, help="random seed (default 0)")
    tr.add_argument("--out", help="folder for the table's run store (resumes)")
    tr.add_argument("--workers", type=int, help="processes (default: one per core)")
    _executor_options(tr)
    p.epilog = _command_groups(sub)
    return p


#: The commands of ``locoframe --help``, grouped.
COMMAND_GROUPS = {
    "run": ("stand", "walk", "check", "compare", "search", "stability", "transfer"),
    "analyse": ("report", "pick", "render", "cpg-plot"),
    "robots": ("robot",),
    "plugins": ("plugins",),
}


def _command_groups(sub: argparse._SubParsersAction) -> str:
    """The grouped command list, one line each (``locoframe COMMAND --help`` for its options)."""
    helps = {a.dest: a.help for a in sub._choices_actions}
    lines = ["commands (locoframe COMMAND --help for its options):"]
    for group, names in COMMAND_GROUPS.items():
        lines.append(f"  {group}:")
        lines += [f"    {n:<11} {' '.join(str(helps[n]).split())}" for n in names]
    return "\n".join(lines)


def _initial_vectors(cfg: SearchConfig) -> list[list[float]] | None:
    """Search vectors of the ``--initial-gaits`` (the robot's gait names or .toml paths)."""
    if not cfg.initial_gaits:
        return None
    from locoframe.registry import get_registry
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robot = load_robot(get_registry().robot_path(cfg.robot))
    return [resolve_gait(robot, g)[1].to_vector() for g in cfg.initial_gaits]


def _robot_commands(sub: Any, common: argparse.ArgumentParser) -> None:
    """``robot init MODEL --out DIR``, ``robot check R`` and ``robot gait R``."""
    rob = sub.add_parser("robot", help="bring in a robot: init (draft a package), check, gait")
    rsub = rob.add_subparsers(dest="robot_command", required=True)
    init = rsub.add_parser("init", parents=[common],
                           help="draft an installable robot package from a URDF or MJCF")
    init.add_argument("model", help="the robot's URDF or MJCF file")
    init.add_argument("--out", required=True, help="folder for the package (pip install DIR)")
    init.add_argument("--name", help="robot name (default: the model's)")
    init.add_argument("--no-visual-meshes", dest="visual_meshes", action="store_const",
                      const=False, default=None, help="leave visual meshes out of the copy")
    init.add_argument("--no-verify", dest="verify", action="store_const", const=False,
                      default=None, help="do not stand the draft on MuJoCo")
    init.add_argument("--force", action="store_const", const=True,
                      help="write into a non-empty --out, replacing files of the same names")
    init.add_argument("--asset-root", action="append", metavar="DIR",
                      help="a folder the model's meshes, textures and includes may also come "
                           "from (default: only the model's folder; repeatable)")
    init.add_argument("--srdf", help="the SRDF whose half_sitting or standing group state is "
                                     "the standing posture (default: one beside the URDF)")
    init.add_argument("--repair-inertia", action="store_const", const=True,
                      help="raise each invalid inertia's smallest principal moment so that "
                           "A + B >= C, and say what changed (default: refuse the model)")
    chk = rsub.add_parser("check", parents=[common],
                          help="stand and check on every installed engine")
    chk.add_argument("target", help="robot name or path to a robot.toml")
    chk.add_argument("--backends", type=_names, help="comma-separated (default: all installed)")
    init.add_argument("--gait", action="store_const", const=True,
                      help="then find a default gait (robot gait, its default budget)")
    gait = rsub.add_parser("gait", parents=[common],
                           help="find a default gait that walks (docs/servo_and_gaits.md §10)")
    gait.add_argument("target", help="robot name or path to a robot.toml")
    gait.add_argument("--backend", help="physics engine (default mujoco)")
    gait.add_argument("--frequency", type=float, help="Hz (default: the HOAP-2's 0.75 Hz at "
                                                      "equal Froude number)")
    for opt, text in (("--particles", "swarm size (default 16)"),
                      ("--iterations", "PSO iterations (default 10)"),
                      ("--top", "best candidates pick re-walks (default 10)"),
                      ("--seed", "random seed (default 0)"),
                      ("--workers", "processes (default: one per core)")):
        gait.add_argument(opt, type=int, help=text)
    gait.add_argument("--duration", type=float, help="search and pick horizon, s (default 20)")
    gait.add_argument("--out", help="keep the search in this folder (resumes; default: a "
                                    "temporary one)")
    gait.add_argument("--name", help="the gait's name (default <backend>-<frequency>hz)")
    gait.add_argument("--force", action="store_const", const=True,
                      help="replace the gait file and the robot's default_gait")


def _robot_command(cfg: RobotCommandConfig, argv: list[str]) -> tuple[dict[str, Any], int]:
    from locoframe.output import print_summary

    if cfg.robot_command == "gait":
        from locoframe.experiments.robot_gait import gait_command

        return gait_command(cfg, cfg.target, "locoframe " + " ".join(argv))
    if cfg.robot_command == "init":
        from locoframe.robot_init import robot_init

        result = robot_init(cfg.model, cfg.out, name=cfg.name,
                            visual_meshes=cfg.visual_meshes, verify=cfg.verify,
                            force=cfg.force, asset_roots=cfg.asset_root, srdf=cfg.srdf,
                            repair_inertia=cfg.repair_inertia)
        if not cfg.json_output:
            print(f"robot {result['robot']!r}: package in {result['package']}, spec "
                  f"{result['spec']}")
            for key in ("notes", "undecided"):
                for line in result[key]:
                    print(f"{'NOT DECIDED' if key == 'undecided' else 'note'}: {line}")
            for backend, res in result["stand"].items():
                print(f"stand on {backend} ({result['standing_source']}): "
                      f"{'FELL' if res.get('fell') else 'stood'} {res}")
            print(f"next: pip install {result['package']} && locoframe robot check "
                  f"{result['robot']}")
        if cfg.gait:  # robot gait on the new spec, its default budget
            from locoframe.experiments.robot_gait import gait_command

            found, status = gait_command(cfg, result["spec"], "locoframe " + " ".join(argv))
            return result | {"gait": found}, status
        return result, 0
    from locoframe.experiments.robot_check import check_robot, report_lines

    result = check_robot(cfg.target, cfg.backends)
    if not cfg.json_output:
        print("\n".join(report_lines(result)))
        print_summary("robot check", {"robot": result["robot"], "passed": result["passed"]})
    return result, 0 if result["passed"] else 1


def _executor_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--executor", help="serial, processes (default) or ray")
    parser.add_argument("--address", help="Ray cluster address, e.g. auto (ray executor)")


def _names(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def parse_forces(text: str) -> list[float]:
    """``--forces``: comma-separated items, N (``"0,0.5,1"``, ``"0:5:0.1"``, ``"0:1:0.5,2"``);
    each item goes through :func:`_force_item`. Finite, >= 0 and distinct are the config
    model's checks (ranges check their own bounds)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("no force levels given; expected e.g. 0,0.5,1 or "
                                         "0:5:0.1 (N)")
    return [level for item in text.split(",") for level in _force_item(item.strip(), text)]


#: Most levels one ``start:stop:step`` item may give (run ids number force levels below 1000).
MAX_FORCE_LEVELS = 1000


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
    """``start:stop:step``: start, start + step, ... while <= stop, stop included when the
    steps reach it. Decimal arithmetic, so 0:5:0.1 is the 51 levels 0, 0.1, ..., 5 exactly as
    written (0.3, not 0.30000000000000004)."""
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
    if start < 0:
        raise bad("force levels must be >= 0 N")
    if step <= 0:
        raise bad("the step must be > 0")
    if stop < start:
        raise bad("stop is below start: no levels")
    count = int((stop - start) // step) + 1
    if count > MAX_FORCE_LEVELS:
        raise bad(f"{count} levels; at most {MAX_FORCE_LEVELS}")
    return [float(start + i * step) for i in range(count)]


def _gain_grid(text: str) -> tuple[list[float], list[float]]:
    from locoframe.experiments.gain_grid import parse_gain_grid

    return parse_gain_grid(text)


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
    params: dict[str, Any] = dict(getattr(cfg, "controller_params", {}))
    for key in ("form", "network", "feedback_gains", "integrator"):
        if getattr(cfg, key, None) is not None:
            params[key] = getattr(cfg, key)
    return params


def _config(args: argparse.Namespace) -> CommandConfig:
    """The command's options: the ``--config`` file, flags over it, validated by the
    command's model; an error names the file only for a key read from it."""
    data: dict[str, Any] = {}
    if args.config:
        data = load_toml(args.config)
    flags = {k: v for k, v in vars(args).items() if v is not None and k not in
             ("config", "command")}
    try:
        cfg = validate(COMMAND_CONFIGS[args.command], {**data, **flags}, file=args.config)
    except ConfigError as exc:
        if (exc.field or "").split(".")[0] in flags or not data:
            raise ConfigError(exc.reason, field=exc.field) from None
        raise
    cfg._file, cfg._file_keys = args.config, frozenset(set(data) - set(flags))
    return cfg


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
    args.argv = list(sys.argv[1:] if argv is None else argv)  # for provenance records
    if getattr(cfg, "renderer", None) == "mujoco":  # before mujoco is imported (docs/engines.md)
        os.environ.setdefault("MUJOCO_GL", "egl")
    if args.command != "pick":  # pick and report read a folder and say what is missing
        # (report: its --out is checked); robot init reads and checks its model itself
        check_command(args.command, cfg)  # before anything is simulated
    if not cfg.json_output:
        return _run(args, cfg, None)
    with _stdout_reserved_for_json() as out:
        return _run(args, cfg, out)


def _report(cfg: Any) -> dict[str, str]:
    """``report``: one folder's report, or the comparison of several into ``--out``."""
    if len(cfg.dir) == 1:
        if cfg.out is not None:
            raise ConfigError("--out is for comparing several sweep folders; one folder's "
                              "report is written into it", field="out")
        from locoframe.report import write_report

        return write_report(Path(cfg.dir[0]))
    if cfg.out is None:
        raise ConfigError(f"comparing {len(cfg.dir)} sweep folders needs --out FOLDER",
                          field="out")
    from locoframe.report_compare import write_comparison

    return write_comparison([Path(d) for d in cfg.dir], Path(cfg.out))


def _run(args: argparse.Namespace, cfg: CommandConfig, json_out: TextIO | None) -> int:
    if args.command == "robot":
        result, status = _robot_command(cfg, args.argv)
        if json_out is not None:
            json_out.write(json.dumps(json_safe(result)) + "\n")
        return status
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
        from locoframe.experiments.gait_search import run_search, search_preset

        pso = run_search(Path(cfg.out), backend=cfg.backend, robot=cfg.robot,
                         frequency=cfg.frequency, seed=cfg.seed, workers=cfg.workers,
                         executor=cfg.executor, address=cfg.address, backends=cfg.backends,
                         initial=_initial_vectors(cfg), optimizer=cfg.optimizer,
                         settings=cfg.backend_settings, quiet=cfg.json_output,
                         task=cfg.task, gait=cfg.gait, provenance=_invocation(args, cfg),
                         servo=cfg.servo,
                         **search_preset(cfg.protocol, particles=cfg.particles,
                                         iterations=cfg.iterations, horizon_s=cfg.duration))
        best = "best_startup.toml" if cfg.task == "startup" else "best.toml"
        result = {"out": cfg.out, "iterations": pso.iteration, "best_fitness": pso.g_fit,
                  "best_gait" if cfg.task == "gait" else "best": str(Path(cfg.out) / best)}
        if cfg.task == "startup":  # each posture before (the network's own) and after
            from locoframe.experiments.startup import write_startup_report

            result["postures"] = write_startup_report(Path(cfg.out), pso.g_best.tolist())
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "stability" and cfg.feedback_grid is not None:
        from locoframe.experiments.gain_grid import run_gain_grid

        if cfg.record_poses:
            raise ConfigError("--record-poses records the runs of one sweep, not of a "
                              "--feedback-grid", field="record_poses")

        result = run_gain_grid(
            Path(cfg.out), gains_l=cfg.feedback_grid[0], gains_f=cfg.feedback_grid[1],
            forces=cfg.forces, runs=cfg.runs, backend=cfg.backend, robot=cfg.robot,
            controller=cfg.controller, gait=cfg.gait,
            controller_params=_controller_params(cfg), settings=cfg.backend_settings,
            indicators=cfg.indicators, start_s=cfg.sample_after, cycles=cfg.cycles,
            seed=cfg.seed, workers=cfg.workers, executor=cfg.executor, address=cfg.address,
            progress=not cfg.json_output, push_direction=cfg.push_direction,
            force_unit=cfg.force_unit,
            provenance=_invocation(args, cfg))
        if not cfg.json_output:
            print_summary("stability-grid", result)
    elif args.command == "stability":
        from locoframe.experiments.stability import run_stability

        result = run_stability(
            Path(cfg.out), forces=cfg.forces or [], runs=cfg.runs, backend=cfg.backend,
            robot=cfg.robot, controller=cfg.controller, gait=cfg.gait,
            controller_params=_controller_params(cfg), settings=cfg.backend_settings,
            indicators=cfg.indicators, start_s=cfg.sample_after, cycles=cfg.cycles,
            seed=cfg.seed, workers=cfg.workers, executor=cfg.executor, address=cfg.address,
            progress=not cfg.json_output, push_direction=cfg.push_direction, report=True,
            record_poses=cfg.record_poses, force_unit=cfg.force_unit,
            provenance=_invocation(args, cfg))
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "pick":
        from locoframe.experiments.gait_pick import pick_gait

        result = pick_gait(Path(cfg.dir), duration_s=cfg.duration, top=cfg.top, seed=cfg.seed,
                           out=Path(cfg.out) if cfg.out else None, name=cfg.name,
                           workers=cfg.workers, command="locoframe " + " ".join(args.argv),
                           force=cfg.force)
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "report":
        result = _report(cfg)
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "transfer":
        from locoframe.experiments.transfer import run_transfer

        result = run_transfer(cfg.gaits, backends=cfg.backends, robot=cfg.robot,
                              duration_s=cfg.duration, seed=cfg.seed,
                              out=Path(cfg.out) if cfg.out else None, executor=cfg.executor,
                              workers=cfg.workers, address=cfg.address,
                              provenance=_invocation(args, cfg))
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "render":
        from locoframe.render.runs import render_runs

        result = render_runs(cfg.runs, Path(cfg.video), options=render_options(cfg))
        if not cfg.json_output:
            print_summary(args.command, result)
    elif args.command == "walk" and cfg.side_by_side:
        from locoframe.render.runs import walk_side_by_side

        result = walk_side_by_side(
            cfg.side_by_side, robot=cfg.robot, controller=cfg.controller, gait=cfg.gait,
            duration_s=cfg.duration, seed=cfg.seed, video=cfg.video, out=cfg.out,
            controller_params=_controller_params(cfg), settings={cfg.backend: cfg.backend_settings},
            perturbations=[RandomPush({"force_n": cfg.push})] if cfg.push > 0 else [],
            fps=cfg.fps, options=render_options(cfg))
        if not cfg.json_output:
            print_summary(args.command, {k: v for k, v in result.items() if k != "runs"})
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
                    perturbations=pushes, video=Path(cfg.video) if cfg.video else None,
                    fps=cfg.fps, video_options=render_options(cfg))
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
    if args.command == "stability" and result.get("runs") and result["failed"] == result["runs"]:
        return 1  # every run failed: the summary's first note says so
    return 0


def _invocation(args: argparse.Namespace, cfg: CommandConfig) -> dict[str, Any]:
    """The command line and ``--config`` file, for a results folder's manifest."""
    from locoframe.experiments.resume import invocation

    return invocation(args.argv, cfg._file)


def _show_warning(message: Warning | str, category: type[Warning], *args: Any,
                  **kwargs: Any) -> None:
    """A :class:`LocoframeWarning` as one ``locoframe: warning:`` line; others as Python
    shows them."""
    if issubclass(category, LocoframeWarning):
        print(f"locoframe: warning: {' '.join(str(message).splitlines())}", file=sys.stderr)
    else:
        _python_showwarning(message, category, *args, **kwargs)


_python_showwarning = warnings.showwarning


def main(argv: list[str] | None = None) -> None:
    """Console entry point: errors the user can fix exit with status 2 and no traceback;
    SIGINT and SIGTERM stop the command with one line and 130 or 143 (docs/execution.md §5)."""
    from locoframe.execution.interrupt import Interrupted, handling_signals

    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        try:
            with handling_signals():
                status = run(argv)
        except Interrupted as exc:
            print(f"locoframe: {exc.message()}", file=sys.stderr)
            status = exc.exit_status
        except LocoframeError as exc:
            print(f"locoframe: error: {' '.join(str(exc).splitlines())}", file=sys.stderr)
            status = 2
    sys.exit(status)
