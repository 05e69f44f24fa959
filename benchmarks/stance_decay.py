"""How fast a standing robot's rocking on its ankles dies out (docs/robots.md §6).

    python benchmarks/stance_decay.py SPEC [--backend mujoco] [--duration 30]

Holds the standing posture (``HoldPosture``, no settle) for ``--duration`` s on the robot's
physics step, samples the left ankle pitch every 10 ms from 2 s on, and prints the period
and the damping ratio of its oscillation (log decrement over the positive peaks), next to the
closed form of the body as a point mass at the COM height above the ankle axes on both ankle servos:
ω² = (2 kp − M g h) / (M h²), ζ = 2 kd / (2 √((2 kp − M g h) M h²)).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.controllers.scripted import HoldPosture
from locoframe.run import run
from locoframe.session import Session


class AnkleLog:
    """Observer: the joint angles every ``every`` steps."""

    def __init__(self, every: int) -> None:
        self.q: list[np.ndarray] = []
        self.k = 0
        self.every = every

    def before_step(self, t: float, backend, controller) -> None:
        """Nothing to prepare."""

    def on_step(self, t: float, backend, controller) -> None:
        """Keep every ``every``-th step's joint angles."""
        if self.k % self.every == 0:
            self.q.append(backend.joint_state()[0].copy())
        self.k += 1


def main() -> None:
    """Measure and print (module doc)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("spec")
    ap.add_argument("--backend", default="mujoco")
    ap.add_argument("--duration", type=float, default=30.0)
    cfg = ap.parse_args()
    with Session(cfg.backend, cfg.spec) as s:
        robot, log = s.robot, AnkleLog(max(1, round(0.01 / s.backend.dt)))
        res = run(s.backend, robot, HoldPosture(), duration_s=cfg.duration, seed=0,
                  settle_s=0.0, observers=[log])
        if res.fell:
            raise SystemExit(f"stance_decay: the robot fell at {res.fall_time_s} s")
        ankle = robot.spec.joints["l_ankle_pitch"].joint
        q = np.array(log.q)[200:, robot.joint_names.index(ankle)]
        q = q - q.mean()
        peaks = [i for i in range(1, q.size - 1) if q[i - 1] < q[i] >= q[i + 1] and q[i] > 0]
        period = float(np.mean(np.diff(peaks))) * 0.01
        delta = math.log(q[peaks[0]] / q[peaks[-1]]) / (len(peaks) - 1)
        zeta = delta / math.sqrt(4 * math.pi**2 + delta**2)
        i = robot.role_index["l_ankle_pitch"]
        kp, kd = 2 * robot.kp[i], 2 * robot.kd[i]
        qs = dict(zip(robot.joint_names, robot.standing_joints, strict=True))
        com = robot.urdf.com(qs)
        axis = robot.urdf.link_poses(qs)[robot.urdf.joint(ankle).child][0]
        h, m = float(com[2] - axis[2]), robot.mass
        k_net, inertia = kp - m * GRAVITY * h, m * h * h
        print(f"{cfg.backend}: {len(peaks)} peaks, {q[peaks[0]]:.2e} -> {q[peaks[-1]]:.2e} rad;"
              f" dt {s.backend.dt * 1e3:g} ms, period {period:.3f} s, damping ratio {zeta:.4f}"
              f" ({zeta * 2 * math.pi / period:.3f}/s); closed form (M {m:.2f} kg, h {h:.3f} m,"
              f" 2 kp {kp:.0f}, 2 kd {kd:.3f}): "
              f"period {2 * math.pi / math.sqrt(k_net / inertia):.3f} s, damping ratio "
              f"{kd / (2 * math.sqrt(k_net * inertia)):.4f}")


if __name__ == "__main__":
    main()
