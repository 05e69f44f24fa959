"""``locoframe robot gait NAME``: a default gait for any robot, in one command.

The rules are in docs/servo_and_gaits.md §10; in order:

1. checks, before anything is simulated: the robot has every role the sine gait drives
   (:data:`~locoframe.controllers.sine.REQUIRED_ROLES`), its gait bounds derive
   (:func:`~locoframe.controllers.gait_bounds.gait_bounds`), the gait file to write does not
   exist and the spec's ``default_gait`` is unset or already this gait (unless ``force``), and
   the spec can take ``default_gait`` line by line;
2. the frequency: the HOAP-2's default gait's (:data:`HOAP2_HZ`) at the robot's leg length, at
   equal Froude number, f = 0.75 Hz · sqrt(0.2405 m / l), rounded to 0.01 Hz;
3. the seeds: the bundled HOAP-2 gaits nearest that frequency (:func:`hoap2_seeds`), each
   made the robot's by :func:`scale_seed`;
4. the search: the thesis' PSO over the robot's derived bounds as they are (amplitude scale 1),
   :class:`Budget` (16 particles × 10 iterations at a 20 s horizon by default);
5. ``pick`` (:mod:`locoframe.experiments.gait_pick`) over the horizon: of the search's best
   candidates, the one that walks furthest without a fall;
6. the gait file into the robot's ``gaits/`` and ``default_gait`` into its ``robot.toml``
   (escaped by :mod:`locoframe.toml_text`). When no candidate walks, nothing is written.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from locoframe.config import tomllib
from locoframe.controllers.gait_bounds import (
    DRIVES,
    HOAP2_LEG_M,
    froude_frequency,
    gait_bounds,
    leg_geometry,
    sway_scale,
    torque_scale,
)
from locoframe.controllers.sine import REQUIRED_ROLES, robot_gait_defaults
from locoframe.controllers.sine_gait import BOUNDS, SEARCH_KEYS, load_gait
from locoframe.errors import ConfigError
from locoframe.execution.files import safe_file_name, write_atomic
from locoframe.experiments.gait_pick import pick_gait
from locoframe.experiments.gait_search import run_search
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.toml_text import toml_comment, with_top_level_pair

#: The frequency of the HOAP-2's default gait (``robust-0.75hz``), the Froude anchor, Hz.
HOAP2_HZ = 0.75


@dataclass(frozen=True)
class Budget:
    """What one ``robot gait`` evaluates: ``particles`` × ``iterations`` search walks of
    ``horizon_s``, then ``top`` re-walks of the same length (pick)."""

    particles: int = 16
    iterations: int = 10
    horizon_s: float = 20.0
    top: int = 10

    @property
    def evaluations(self) -> int:
        """Walks in all."""
        return self.particles * self.iterations + self.top

    @property
    def simulated_s(self) -> float:
        """Simulated time in all, s."""
        return self.evaluations * self.horizon_s


def default_frequency(robot: Robot) -> float:
    """The HOAP-2's 0.75 Hz at ``robot``'s leg length (equal Froude number), rounded to
    0.01 Hz."""
    return round(froude_frequency(robot, HOAP2_HZ), 2)


def scale_seed(x: Sequence[float], bounds: dict[str, tuple[float, float]]) -> list[float]:
    """A HOAP-2 search vector (order ``SEARCH_KEYS``, within Table 2.1) made a robot's: each
    amplitude times the robot's upper bound over Table 2.1's (the same sway, torque and range
    scales as its bounds), so it sits where it sat in Table 2.1; phases, offsets (the crouch
    is an angle, kept) and the start-up fraction as they are; all clipped to ``bounds``."""
    out = []
    for key, value in zip(SEARCH_KEYS, x, strict=True):
        if key in BOUNDS:
            lo, hi = bounds[key]
            if key.endswith("amplitude"):
                value = value * hi / BOUNDS[key][1]
            value = min(max(value, lo), hi)
        out.append(float(value))
    return out


def hoap2_seeds(bounds: dict[str, tuple[float, float]], count: int
                ) -> list[tuple[str, list[float]]]:
    """(name, vector) of up to ``count`` distinct bundled HOAP-2 gaits, nearest
    :data:`HOAP2_HZ` first (then by name), each through :func:`scale_seed`."""
    hoap2 = load_robot(get_registry().robot_path("hoap2"))
    gaits = [(name, load_gait(hoap2.gaits_dir / f"{name}.toml")) for name in hoap2.gait_names()]
    gaits.sort(key=lambda ng: (abs(ng[1].frequency_hz - HOAP2_HZ), ng[0]))
    out: list[tuple[str, list[float]]] = []
    seen: set[tuple[float, ...]] = set()
    for name, gait in gaits:
        x = tuple(gait.to_vector())
        if x not in seen and len(out) < count:
            seen.add(x)
            out.append((name, scale_seed(x, bounds)))
    return out


def check_roles(robot: Robot) -> None:
    """Every role the sine gait drives, or a :class:`ConfigError` naming the missing ones."""
    missing = [r for r in REQUIRED_ROLES if r not in robot.role_index]
    if missing:
        raise ConfigError(f"robot {robot.name!r} lacks roles the sine gait drives: "
                          f"{', '.join(missing)}; robot gait searches the sine gait, which "
                          "needs hip roll, hip pitch, knee and ankle pitch in each leg "
                          "(ankle roll when present; docs/servo_and_gaits.md §4)",
                          file=str(robot.spec_path), field="joints")


def spec_with_default_gait(spec: Path, name: str, force: bool) -> str:
    """``spec``'s text with ``default_gait = name``; an error if it sets another default gait
    (unless ``force``), is a symlink, or cannot take the line (the edit is checked by parsing:
    every other value stays as it was)."""
    if spec.is_symlink():
        raise ConfigError("is a symlink; robot gait edits only a robot.toml file itself",
                          file=str(spec), field="default_gait")
    text = spec.read_text()
    data = tomllib.loads(text)
    current = data.get("default_gait")
    if current not in (None, name) and not force:
        raise ConfigError(f"the robot's default_gait is {current!r}; robot gait replaces it "
                          "only with --force", file=str(spec), field="default_gait")
    new = with_top_level_pair(text, "default_gait", name)
    try:
        same = tomllib.loads(new) == {**data, "default_gait": name}
    except tomllib.TOMLDecodeError:
        same = False
    if not same:
        raise ConfigError(f"cannot add default_gait to this file line by line; add "
                          f"default_gait = {name!r} to its root table by hand",
                          file=str(spec), field="default_gait")
    return new


@dataclass(frozen=True)
class GaitPlan:
    """What ``robot gait`` will do, decided and checked before anything is simulated."""

    robot: Robot
    backend: str
    frequency_hz: float
    bounds: dict[str, tuple[float, float]]
    name: str
    path: Path

    def rules(self) -> dict[str, str]:
        """Where the frequency, the bounds and the hip-pitch offset come from, in words."""
        robot, spec = self.robot, self.robot.spec.gait
        leg = leg_geometry(robot)[1]
        froude = default_frequency(robot) == self.frequency_hz
        offset = robot_gait_defaults(robot)["hip_pitch_offset_rad"]
        return {
            "frequency": (f"{HOAP2_HZ} Hz * sqrt({HOAP2_LEG_M} m / {leg:.4f} m), equal Froude "
                          "number" if froude else "given"),
            "bounds": ("the spec's [gait] bounds_scale or bounds" if {"bounds", "bounds_scale"}
                       & set(spec) else f"derived (docs/servo_and_gaits.md §9): sway scale "
                       f"{sway_scale(robot):g}, torque scales " + ", ".join(
                           f"{j} {torque_scale(robot, j):g}" for j in DRIVES)),
            "hip_pitch_offset": (f"{offset:g} rad, " + ("the spec's" if "hip_pitch_offset_rad"
                                 in spec else "leaning as the HOAP-2 (§10)"))}

    def describe(self) -> dict[str, Any]:
        """The robot's figures, the rules and the files (JSON)."""
        half_width, leg = leg_geometry(self.robot)
        return {"robot": self.robot.name, "spec": str(self.robot.spec_path),
                "backend": self.backend, "mass_kg": self.robot.mass, "leg_m": leg,
                "half_width_m": half_width, "frequency_hz": self.frequency_hz,
                "rules": self.rules(), "bounds": {k: list(v) for k, v in self.bounds.items()},
                "gait": self.name, "gait_file": str(self.path)}


def plan_gait(target: str, *, backend: str = "mujoco", frequency: float | None = None,
              name: str | None = None, force: bool = False) -> GaitPlan:
    """Step 1 of the module doc: every check, nothing written or simulated."""
    robot = load_robot(get_registry().robot_path(target))
    check_roles(robot)
    get_registry().get("backends", backend)
    bounds = gait_bounds(robot)
    freq = default_frequency(robot) if frequency is None else frequency
    name = name or f"{backend}-{freq:g}hz"
    if safe_file_name(name) != name or name.endswith(".toml"):
        raise ConfigError(f"gait name {name!r}: expected letters, digits, '.', '_' and '-', "
                          "no .toml", field="name")
    path = robot.gaits_dir / f"{name}.toml"
    if os.path.lexists(robot.gaits_dir) and not robot.gaits_dir.is_dir():
        raise ConfigError(f"{robot.gaits_dir} is not a folder", field="name")
    if os.path.lexists(path) and (path.is_dir() or not force):
        raise ConfigError(f"{path} exists; robot gait does not overwrite a gait file "
                          "(--force replaces it)", field="name")
    spec_with_default_gait(robot.spec_path, name, force)
    return GaitPlan(robot, backend, freq, bounds, name, path)


def robot_gait(target: str, *, backend: str = "mujoco", budget: Budget | None = None,
               frequency: float | None = None, seed: int = 0, workers: int | None = None,
               out: str | Path | None = None, name: str | None = None, force: bool = False,
               command: str | None = None, quiet: bool = False) -> dict[str, Any]:
    """Find and write a default gait for the robot ``target`` (a name or a robot.toml path):
    the module doc's steps. ``out``: the search's folder (kept, and resumed when run again);
    by default a temporary one. The result's ``picked`` is None when no candidate walks."""
    start = time.perf_counter()
    budget = budget or Budget()
    plan = plan_gait(target, backend=backend, frequency=frequency, name=name, force=force)
    seeds = hoap2_seeds(plan.bounds, budget.particles - budget.particles // 3)
    result = plan.describe() | {"budget": {**asdict(budget), "evaluations": budget.evaluations,
                                           "simulated_s": budget.simulated_s},
                                "seeds": [n for n, _ in seeds], "search": None}
    with contextlib.ExitStack() as stack:
        folder = Path(out) if out else Path(stack.enter_context(
            tempfile.TemporaryDirectory(prefix="locoframe-gait-")))
        pso = run_search(folder, backend=backend, robot=str(plan.robot.spec_path),
                         frequency=plan.frequency_hz, particles=budget.particles,
                         iterations=budget.iterations, horizon_s=budget.horizon_s, seed=seed,
                         amplitude_scale=1.0, initial=[x for _, x in seeds], workers=workers,
                         quiet=quiet)
        picked = pick_gait(folder, duration_s=budget.horizon_s, top=budget.top,
                           out=folder / "picked.toml", name=plan.name, workers=workers,
                           command=command, force=True)
        text = (folder / "picked.toml").read_text() if picked["picked"] else ""
        result |= {"search": str(folder) if out else None, "best_fitness": pso.g_fit}
    result["picked"] = None
    if picked["picked"]:
        win = picked["picked"]
        _write(plan, _header(plan, budget, result["seeds"]) + text, force)
        result["picked"] = {"forward_m": win["recheck_forward_m"], "fell": False,
                            "iteration": win["iteration"], "particle": win["particle"],
                            "fitness": win["fitness"]}
        result["default_gait"] = plan.name
    else:
        result["note"] = (f"{picked['note']}: nothing written; a larger budget "
                          "(--iterations, --particles) may find one")
    result["wall_time_s"] = time.perf_counter() - start
    return result


def _header(plan: GaitPlan, budget: Budget, seeds: list[str]) -> str:
    """The gait file's own provenance lines (pick's follow)."""
    rules = plan.rules()
    lines = [f"robot gait: frequency {plan.frequency_hz:g} Hz ({rules['frequency']}); bounds "
             f"{rules['bounds']}; hip pitch offset {rules['hip_pitch_offset']}",
             f"seeds: the HOAP-2 gaits {', '.join(seeds)}, amplitudes scaled as the bounds",
             f"budget: {budget.particles} particles x {budget.iterations} iterations at "
             f"{budget.horizon_s:g} s, then pick over the {budget.top} best "
             f"({budget.evaluations} walks)"]
    return "".join(toml_comment(line) + "\n" for line in lines)


def _write(plan: GaitPlan, text: str, force: bool) -> None:
    """The gait file, then ``default_gait`` in the spec (both checked again: the search took
    minutes)."""
    spec_text = spec_with_default_gait(plan.robot.spec_path, plan.name, force)
    if os.path.lexists(plan.path) and not force:
        raise ConfigError(f"{plan.path} appeared during the search; robot gait does not "
                          "overwrite a gait file (--force replaces it)", field="name")
    plan.path.parent.mkdir(exist_ok=True)
    write_atomic(plan.path, text)
    write_atomic(plan.robot.spec_path, spec_text)


def print_gait(result: dict[str, Any]) -> None:
    """The text form of ``robot gait``'s result."""
    deg = {k: [round(math.degrees(v), 2) if "phase" not in k else round(v, 3) for v in pair]
           for k, pair in result["bounds"].items()}
    b = result["budget"]
    print(f"robot {result['robot']!r}: {result['mass_kg']:.3f} kg, leg {result['leg_m']:.4f} m")
    rules = result["rules"]
    print(f"frequency {result['frequency_hz']:g} Hz ({rules['frequency']}); hip pitch offset "
          f"{rules['hip_pitch_offset']}")
    print(f"bounds {rules['bounds']} (deg; phases rad): "
          + ", ".join(f"{k} {v}" for k, v in deg.items()))
    print(f"budget: {b['particles']} x {b['iterations']} at {b['horizon_s']:g} s + pick of "
          f"{b['top']} = {b['evaluations']} walks; seeds {', '.join(result['seeds'])}")
    if result["picked"]:
        print(f"gait {result['gait']!r}: {result['picked']['forward_m']:.3f} m in "
              f"{b['horizon_s']:g} s without a fall; written to {result['gait_file']}, "
              f"default_gait set in {result['spec']}")
    else:
        print(f"no gait: {result['note']}")
    print(f"{result['wall_time_s']:.0f} s")


def gait_command(cfg: Any, target: str, command: str, *, own: bool = True
                 ) -> tuple[dict[str, Any], int]:
    """``robot gait`` (or ``robot init --gait``, ``own=False``: its ``--out`` and ``--name``
    are the package's) from the command's options: the result and the exit status (1 when no
    candidate walks)."""
    given = {"particles": cfg.particles, "iterations": cfg.iterations,
             "horizon_s": cfg.duration, "top": cfg.top}
    budget = Budget(**{k: v for k, v in given.items() if v is not None})
    result = robot_gait(target, backend=cfg.backend, budget=budget, frequency=cfg.frequency,
                        seed=cfg.seed, workers=cfg.workers, out=cfg.out if own else None,
                        name=cfg.name if own else None, force=cfg.force, command=command,
                        quiet=cfg.json_output)
    if not cfg.json_output:
        print_gait(result)
    return result, 0 if result["picked"] else 1
