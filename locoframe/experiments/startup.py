"""Start of locomotion (thesis §4.4.1–4.4.2, Tables 4.1 and 4.2): the CPG's start-up parameters.

The CPG encodes a gait and starts from a posture (``start = "posture"``: r = r0, c = the joint
angles; §4.4.1). Ten parameters decide how it gets from there to the gait (Table 4.1,
:data:`STARTUP_KEYS`): the inter-leg phase ψ_lr ∈ [0, π] and coupling β_lr ∈ [0, 50], and γ_r,
γ_c ∈ [0, 50] of each joint group (lateral hip and ankle, frontal hip, knee, frontal ankle); the
couplings within a leg are β_inter = 50. A candidate is scored on each of the robot's start-up
postures (``[startup_postures]`` in its spec, the upright one among them): the robot stands,
is brought to the posture in :data:`RAMP_S` = 2 s (a linear ramp of the targets), then the CPG
runs from it for ``horizon`` (thesis: 30 s). Fitness: the mean over the postures of the
forward distance × the fraction of the run survived (the gait search's weighting,
docs/servo_and_gaits.md §5; the thesis uses the plain mean distance).

``locoframe search --task startup --gait G …`` runs the thesis' PSO over these parameters
(:class:`~locoframe.experiments.gait_search.SearchRun`); its best goes to ``best_startup.toml``.
:func:`startup_report` walks every posture with given parameters (e.g. before and after the
search: the network's defaults against the best).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from locoframe.controller import Controller, Observation
from locoframe.controllers.cpg import CpgController
from locoframe.controllers.sine_gait import SineGait
from locoframe.errors import ConfigError
from locoframe.robot import Robot
from locoframe.run import run
from locoframe.session import Session, resolve_gait

GROUPS = ("lateral", "hip_pitch", "knee", "ankle_pitch")  # Table 4.2's column order
STARTUP_KEYS = ("psi_lr", "beta_lr",
                *(f"{g}.{k}" for g in GROUPS for k in ("gamma_r", "gamma_c")))
LOWER = np.zeros(len(STARTUP_KEYS))
UPPER = np.array([math.pi, 50.0] + [50.0] * 2 * len(GROUPS))
BETA_INTER = 50.0  # thesis §4.4.1
RAMP_S = 2.0  # to the posture, before the CPG starts
#: The network's own start-up (ψ_lr = π, β = 1, γ = 15; §4.3): the "before" of Table 4.2.
DEFAULT = np.array([math.pi, 1.0] + [15.0] * 2 * len(GROUPS))


def cpg_params(x: Any, *, beta_inter: float = BETA_INTER) -> dict[str, Any]:
    """The CPG controller's parameters (beyond the gait) for a start-up vector ``x`` (10,)."""
    v = [float(a) for a in x]
    if len(v) != len(STARTUP_KEYS):
        raise ConfigError(f"expected {len(STARTUP_KEYS)} values ({', '.join(STARTUP_KEYS)}), "
                          f"got {len(v)}", field="startup")
    named = dict(zip(STARTUP_KEYS, v, strict=True))
    return {"start": "posture", "leg_phase": named["psi_lr"], "leg_coupling": named["beta_lr"],
            "leg_internal_coupling": beta_inter,
            "gamma_r": {g: named[f"{g}.gamma_r"] for g in GROUPS},
            "gamma_c": {g: named[f"{g}.gamma_c"] for g in GROUPS}}


def postures(robot: Robot) -> list[tuple[str, np.ndarray]]:
    """(name, role angles (n,)) of the robot's start-up postures: standing plus the offsets of
    ``[startup_postures.<name>]`` (role -> rad)."""
    table = robot.spec.startup_postures
    if not table:
        raise ConfigError(f"robot {robot.name!r} has no [startup_postures]: the start-up "
                          "search needs postures to start from", file=str(robot.spec_path),
                          field="startup_postures")
    out = []
    for name, offsets in table.items():
        q = robot.standing_roles.copy()
        for role, delta in offsets.items():
            if role not in robot.role_index:
                raise ConfigError(f"{role!r} is not a joint role of {robot.name!r}",
                                  file=str(robot.spec_path),
                                  field=f"startup_postures.{name}.{role}")
            q[robot.role_index[role]] += delta
        out.append((name, q))
    return out


class StartupController(Controller):
    """Ramp the targets to ``posture`` in ``ramp_s``, then the CPG from it (open loop)."""

    name = "startup"
    open_loop = True

    def __init__(self, gait: SineGait, posture: np.ndarray, params: dict[str, Any],
                 ramp_s: float = RAMP_S):
        super().__init__({})
        self._posture, self._ramp = np.asarray(posture, float), ramp_s
        self._t = 0.0
        self.cpg = CpgController({"gait": gait, **params})

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Start the ramp at ``q0``; the CPG starts from the posture (its targets)."""
        self._q0 = np.array(q0, float)
        self._t = 0.0
        self.cpg.reset(robot, rng, dt=dt, q0=self._posture)

    def step(self, t: float, obs: Observation | None) -> np.ndarray:
        """Targets (n,) at time t."""
        self._t = t
        if t < self._ramp:
            return self._q0 + (t / self._ramp) * (self._posture - self._q0)
        return self.cpg.step(t - self._ramp, None)

    def phase(self) -> float:
        """The CPG's gait phase once it runs (NaN during the ramp)."""
        return self.cpg.phase() if self._t >= self._ramp else math.nan


def evaluate_startup(session: Session, job: dict[str, Any]) -> dict[str, Any]:
    """One candidate on every posture (a job of the execution layer): fitness and figures."""
    robot, backend = session.robot, session.backend
    _, gait = resolve_gait(robot, job["gait"])
    params = cpg_params(job["x"])
    horizon = RAMP_S + job["horizon_s"]
    runs, scores = [], []
    for name, posture in postures(robot):
        ctrl = StartupController(gait, posture, params)
        res = run(backend, robot, ctrl, duration_s=horizon, seed=job["seed"])
        failed = res.diverged is not None
        scores.append(0.0 if failed else max(res.forward_m, 0.0) * res.sim_time_s / horizon)
        runs.append({"posture": name, "forward_m": None if failed else res.forward_m,
                     "fell": res.fell, "fall_time_s": res.fall_time_s, "failed": failed})
    return {"x": list(job["x"]), "fitness": float(np.mean(scores)), "postures": runs,
            "failed": any(r["failed"] for r in runs)}


def startup_report(session: Session, gait: str | None, vectors: dict[str, Any], *,
                   horizon_s: float = 30.0, seed: int = 0) -> dict[str, Any]:
    """Each labelled vector (e.g. ``{"before": DEFAULT, "after": best}``) on every posture."""
    return {label: evaluate_startup(session, {"x": list(x), "gait": gait,
                                              "horizon_s": horizon_s, "seed": seed})
            for label, x in vectors.items()}


def write_startup_report(out: Any, best: list[float]) -> dict[str, Any]:
    """A finished start-up search's postures before (:data:`DEFAULT`) and after (``best``),
    on its engine and horizon, into ``out/startup_report.json``."""
    from pathlib import Path

    from locoframe.execution.files import read_json, write_atomic
    from locoframe.experiments.records import SearchConfigFile
    from locoframe.json_safe import json_safe

    config = read_json(Path(out) / "config.json", SearchConfigFile)
    with Session(config["backend"], config["robot"], config.get("settings") or None) as s:
        report = startup_report(s, config["gait"], {"before": DEFAULT, "after": best},
                                horizon_s=config["horizon_s"], seed=config["seed"])
    report = json_safe({"gait": config["gait"], "backend": config["backend"],
                        "horizon_s": config["horizon_s"], **report})
    write_atomic(Path(out) / "startup_report.json", json.dumps(report, indent=2))
    return report


def write_startup(path: Any, x: list[float], *, gait: str | None, fitness: float,
                  iteration: int) -> None:
    """The start-up parameters ``x`` (order :data:`STARTUP_KEYS`) as a TOML file, with the
    CPG controller's parameters they stand for (``--params`` of ``walk --controller cpg``)."""
    from locoframe.execution.files import write_atomic

    lines = [f"# start-up search best after {iteration} iterations: fitness {fitness:.4f}",
             f'gait = "{gait or ""}"', f"fitness = {fitness!r}", "", "[startup]"]
    lines += [f'"{k}" = {v!r}' for k, v in zip(STARTUP_KEYS, x, strict=True)]
    params = cpg_params(x)
    lines += ["", "[cpg]", f'start = "{params["start"]}"', f"leg_phase = {params['leg_phase']!r}",
              f"leg_coupling = {params['leg_coupling']!r}",
              f"leg_internal_coupling = {params['leg_internal_coupling']!r}"]
    for key in ("gamma_r", "gamma_c"):
        lines += ["", f"[cpg.{key}]"] + [f"{g} = {v!r}" for g, v in params[key].items()]
    write_atomic(path, "\n".join(lines) + "\n")
