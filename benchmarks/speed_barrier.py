"""What stops faster gaits: speed against falling over a search's walks, and how the fast ones
fall (docs/servo_and_gaits.md §16).

    python benchmarks/speed_barrier.py DIR [--rewalk K]
    python benchmarks/speed_barrier.py --gaits G[,G...] [--duration 20] [--hip-roll-deg 3,6]

Reads the search folder's ``runs/*.json``: the walks that lasted at least 5 s, binned by their
speed (forward distance / time walked), and the share of each bin that fell. With
``--rewalk K``, the K fastest walks that fell and the K fastest that did not are walked again
(the search's engine, frequency, horizon, seed and servo; the same walk, bit for bit, as the
search's) with an observer: the torso's roll and pitch when the walk ends (a fall: which way),
and per leg joint role the largest tracking error |q* - q| (deg) and the share of steps its
pd torque law reaches the torque limit; from 2 s on, the share of steps with both feet carrying
more than 5 % of the weight (double support) and how high each foot's link origin rose above
its standing height. ``--gaits`` walks gaits (optionally with their hip-roll amplitude
replaced) with the same observer. One JSON line per bin table and per walk.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from pathlib import Path

import numpy as np

from locoframe.backend import GRAVITY

BINS = (-1.0, 0.0, 0.02, 0.04, 0.05, 0.06, 0.07, 0.1, 0.15, 0.2, 1.0)
FROM_S = 2.0  # support and foot lift are measured from here on (the start-up is over)
ROLES = ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")


def walks(folder: Path) -> list[dict]:
    """The folder's evaluations (the result of each run file)."""
    out = []
    for p in sorted((folder / "runs").glob("*.json")):
        r = json.loads(p.read_text())
        out.append(r.get("result", r))
    return out


def speed_table(rows: list[dict], min_s: float = 5.0) -> list[dict]:
    """Walks of at least ``min_s`` by speed bin: how many, how many fell."""
    table = []
    for lo, hi in itertools.pairwise(BINS):
        sel = [r for r in rows if r["sim_time_s"] >= min_s
               and lo <= r["forward_m"] / r["sim_time_s"] < hi]
        if sel:
            table.append({"speed_m_s": [lo, hi], "walks": len(sel),
                          "fell": sum(bool(r["fell"]) for r in sel)})
    return table


class Recorder:
    """Observer: tracking errors and pd torque saturation at each step's start (the servo law
    of docs/servo_and_gaits.md §1), the last torso pose."""

    def __init__(self, robot) -> None:
        self.cols = {role: [robot.role_index[f"{s}_{role}"] for s in "lr"] for role in ROLES}
        joints = [robot.spec.joints[r] for r in robot.roles]
        self.kp = np.array([j.kp for j in joints])
        self.kd = np.array([j.kd for j in joints])
        self.limit = np.array([j.torque_limit for j in joints])
        self.err = {role: 0.0 for role in ROLES}
        self.sat = {role: 0 for role in ROLES}
        self.steps = 0
        self.target = np.zeros(len(joints))
        self.quat = np.array([1.0, 0.0, 0.0, 0.0])
        self.robot, self.weight = robot, robot.mass * GRAVITY
        self.feet: tuple[int, int] | None = None
        self.z0 = [0.0, 0.0]
        self.lift = [0.0, 0.0]
        self.walked = self.double = 0

    def on_targets(self, t, q_target) -> None:
        self.target = np.array(q_target)

    def before_step(self, t, backend, controller) -> None:
        q, qd = backend.joint_state()
        error = self.target - q
        saturated = np.abs(self.kp * error - self.kd * qd) >= self.limit
        self.steps += 1
        for role, cols in self.cols.items():
            self.err[role] = max(self.err[role], float(np.max(np.abs(error[cols]))))
            self.sat[role] += int(np.any(saturated[cols]))

    def on_step(self, t, backend, controller) -> None:
        self.quat = backend.base_pose()[1].copy()
        if self.feet is None:
            self.feet = tuple(backend.body_index(self.robot.foot(s).link)
                              for s in ("left", "right"))
            self.z0 = [backend.link_pose(f)[0][2] for f in self.feet]
        if t < FROM_S:
            return
        body, _, force = backend.foot_contacts(self.feet)
        loaded = [float(force[body == f].sum()) > 0.05 * self.weight for f in self.feet]
        self.walked += 1
        self.double += int(all(loaded))
        for i, f in enumerate(self.feet):
            lift = backend.link_pose(f)[0][2] - self.z0[i]
            self.lift[i] = max(self.lift[i], float(lift))


def rewalk(folder: Path, run: dict) -> dict:
    """One walk of the folder again, observed."""
    from locoframe.controllers.sine import robot_gait_defaults
    from locoframe.controllers.sine_gait import SineGait
    from locoframe.session import Session

    cfg = json.loads((folder / "config.json").read_text())
    settings = {**cfg.get("settings", {}), **({"servo": cfg["servo"]} if "servo" in cfg
                                               else {})}
    session = Session(cfg["backend"], cfg["robot"], settings)
    gait = SineGait.from_vector(run["x"], frequency_hz=cfg["frequency_hz"],
                                **robot_gait_defaults(session.robot))
    out = observed(session, gait, cfg["horizon_s"], cfg["seed"])
    session.close()
    return {"iteration": run["iteration"], "particle": run["particle"],
            "same_as_search": out.pop("forward_m") == run["forward_m"], **out}


def observed(session, gait, duration_s: float, seed: int) -> dict:
    """One walk of ``gait`` with the :class:`Recorder`: its figures."""
    from locoframe.controllers.sine import SineController
    from locoframe.rotations import roll_pitch
    from locoframe.run import run as run_episode

    robot, backend = session.robot, session.backend
    rec = Recorder(robot)
    res = run_episode(backend, robot, SineController({"gait": gait}),
                      duration_s=duration_s, seed=seed, observers=[rec])
    roll, pitch = roll_pitch(rec.quat)
    return {"forward_m": res.forward_m,
            "speed_m_s": round(res.forward_m / res.sim_time_s, 4), "fell": res.fell,
            "time_s": round(res.sim_time_s, 3), "end_roll_deg": round(math.degrees(roll), 1),
            "end_pitch_deg": round(math.degrees(pitch), 1),
            "max_error_deg": {k: round(math.degrees(v), 2) for k, v in rec.err.items()},
            "torque_saturated_share": {k: round(v / max(rec.steps, 1), 4)
                                       for k, v in rec.sat.items()},
            "double_support_share": round(rec.double / max(rec.walked, 1), 3),
            "max_foot_lift_mm": [round(1e3 * v, 1) for v in rec.lift]}


def main() -> None:
    """The table, then the re-walks."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path, nargs="?")
    ap.add_argument("--rewalk", type=int, default=0)
    ap.add_argument("--gaits", help="instead of a folder: these gaits (names or .toml), "
                    "MuJoCo, pd, seed 0")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--hip-roll-deg", help="--gaits: each with these hip-roll amplitudes")
    a = ap.parse_args()
    if a.gaits:
        from locoframe.session import Session, resolve_gait

        session = Session("mujoco", "hoap2")
        for name in a.gaits.split(","):
            gait = resolve_gait(session.robot, name)[1]
            rolls = ([math.radians(float(v)) for v in a.hip_roll_deg.split(",")]
                     if a.hip_roll_deg else [gait.hip_roll.amplitude])
            for roll in rolls:
                g = gait.model_copy(update={"hip_roll": gait.hip_roll.model_copy(
                    update={"amplitude": roll})})
                out = observed(session, g, a.duration, 0)
                print(json.dumps({"gait": name, "hip_roll_deg": round(math.degrees(roll), 2),
                                  **out}), flush=True)
        return
    rows = walks(a.dir)
    print(json.dumps({"dir": str(a.dir), "evaluations": len(rows),
                      "by_speed": speed_table(rows)}), flush=True)
    if not a.rewalk:
        return
    long = [r for r in rows if r["sim_time_s"] >= 5.0]
    for fell in (True, False):
        sel = sorted((r for r in long if bool(r["fell"]) == fell),
                     key=lambda r: -r["forward_m"] / r["sim_time_s"])[:a.rewalk]
        for r in sel:
            print(json.dumps(rewalk(a.dir, r)), flush=True)


if __name__ == "__main__":
    main()
