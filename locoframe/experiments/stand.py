"""``stand``: hold the standing posture and report the static balance (JSON contract keys)."""

from __future__ import annotations

import numpy as np

from locoframe.backend import GRAVITY, Backend
from locoframe.experiments.episode import has_fallen, hold, place_standing
from locoframe.physics import com, cop, zmp
from locoframe.robot import Robot

AVERAGE_S = 0.5  # forces and points are averaged over the last half second


def run_stand(backend: Backend, robot: Robot, *, duration_s: float = 3.0) -> dict:
    """Stand for ``duration_s``; mass, weight, normal force, CoP, ground CoM, ZMP, height, fall."""
    place_standing(backend, robot)
    n_avg = max(1, round(min(AVERAGE_S, duration_s) / backend.dt))
    hold(backend, robot.standing_joints, duration_s - n_avg * backend.dt)
    normal, cops, gcoms, zmps, mass = [], [], [], [], 0.0
    for _ in range(n_avg):
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        mass = float(snap.bodies.mass.sum())
        normal.append(snap.contacts.force[:, 2].sum())
        cops.append(cop(snap))
        gcoms.append(com(snap)[:2])
        zmps.append(zmp(snap))
    pos, quat = backend.base_pose()
    return {
        "backend": backend.name, "robot": robot.name, "mass_kg": mass,
        "weight_n": mass * GRAVITY, "normal_force_n": float(np.mean(normal)),
        "cop_m": np.mean(cops, axis=0).tolist(), "gcom_m": np.mean(gcoms, axis=0).tolist(),
        "zmp_m": np.mean(zmps, axis=0).tolist(), "base_height_m": float(pos[2]),
        "fell": has_fallen(robot, pos, quat),
    }
