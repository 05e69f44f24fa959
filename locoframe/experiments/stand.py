"""``stand``: hold the standing posture and report the static balance (JSON contract keys).

One :func:`~locoframe.run.run` with the :class:`HoldPosture` controller;
an observer averages forces and points over the last half second.
"""

from __future__ import annotations

import numpy as np

from locoframe.backend import GRAVITY, Backend
from locoframe.controller import Controller
from locoframe.controllers.scripted import HoldPosture
from locoframe.physics import com, cop, zmp
from locoframe.robot import Robot
from locoframe.run import has_fallen, run
from locoframe.session import Session

AVERAGE_S = 0.5  # forces and points are averaged over the last half second


class StandAverages:
    """Observer: normal force, CoP, ground CoM and ZMP at every step from ``from_s`` on."""

    def __init__(self, from_s: float):
        self.from_s = from_s
        self.mass = 0.0
        self.normal: list[float] = []
        self.points: dict[str, list[np.ndarray]] = {"cop": [], "gcom": [], "zmp": []}

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Ask for the snapshot of the first step (the mass: a robot may fall before the
        averaged steps) and of the steps averaged."""
        if t >= self.from_s or self.mass == 0.0:
            backend.prepare_snapshot()

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Accumulate one step."""
        if t < self.from_s and self.mass != 0.0:
            return
        snap = backend.snapshot()
        self.mass = float(snap.bodies.mass.sum())
        if t < self.from_s:
            return
        self.normal.append(float(snap.contacts.force[:, 2].sum()))
        self.points["cop"].append(cop(snap))
        self.points["gcom"].append(com(snap)[:2])
        self.points["zmp"].append(zmp(snap))

    def mean(self, key: str) -> list[float]:
        """Mean (2,) of one point over the averaged steps."""
        return np.mean(self.points[key], axis=0).tolist()


def run_stand(backend: Backend, robot: Robot, *, duration_s: float = 3.0) -> dict:
    """Stand for ``duration_s``; mass, weight, normal force, CoP, ground CoM, ZMP, height, fall.

    A diverged engine gives ``"failed": true`` and the reason, never averages.
    """
    n_avg = max(1, round(min(AVERAGE_S, duration_s) / backend.dt))
    avg = StandAverages(from_s=(round(duration_s / backend.dt) - n_avg) * backend.dt
                        - backend.dt / 2)
    res = run(backend, robot, HoldPosture(), duration_s=duration_s, seed=0,
              settle_s=0.0, observers=[avg])
    out = {"backend": backend.name, "robot": robot.name}
    if res.diverged:
        return out | {"failed": True, "error": res.diverged, "fell": True}
    pos, quat = backend.base_pose()
    return out | {
        "mass_kg": avg.mass, "weight_n": avg.mass * GRAVITY,
        "normal_force_n": float(np.mean(avg.normal)) if avg.normal else None,
        "cop_m": avg.mean("cop") if avg.normal else None,
        "gcom_m": avg.mean("gcom") if avg.normal else None,
        "zmp_m": avg.mean("zmp") if avg.normal else None, "base_height_m": float(pos[2]),
        "fell": res.fell or has_fallen(robot, pos, quat),
    }


def stand(session: Session, *, duration_s: float = 3.0) -> dict:
    """The ``stand`` summary on a session, with the engine's description."""
    return run_stand(session.backend, session.robot, duration_s=duration_s) | {
        "engine": session.backend.describe()}
