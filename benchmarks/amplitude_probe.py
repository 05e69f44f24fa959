"""Speed against amplitude: the shipped gaits with their sagittal amplitudes scaled
(docs/servo_and_gaits.md §15).

    python benchmarks/amplitude_probe.py [--gaits mujoco-1.0hz] [--scales 1,1.5,2,3]
        [--duration 20] [--backend mujoco] [--torso-deg 20] [--servos pd,velocity-limited]

Each gait's hip-pitch, knee and ankle-pitch amplitudes times each scale (clipped to Table 2.1),
walked for ``--duration`` s with each servo model, at each fixed torso pitch of ``--torso-deg``
(the thesis' 20 degrees by default): forward distance, speed and fall time. One JSON line per
walk.
"""

from __future__ import annotations

import argparse
import json
import math

from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import BOUNDS
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import load_backend, resolve_gait

JOINTS = ("hip_pitch", "knee", "ankle_pitch")


def scaled(gait, scale: float):
    """The gait with its sagittal amplitudes times ``scale``, within Table 2.1."""
    update = {}
    for j in JOINTS:
        s = getattr(gait, j)
        top = BOUNDS[f"{j}.amplitude"][1]
        update[j] = s.model_copy(update={"amplitude": min(s.amplitude * scale, top)})
    return gait.model_copy(update=update)


def main() -> None:
    """One line per gait × scale × servo."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gaits", default="mujoco-1.0hz")
    ap.add_argument("--scales", default="1,1.5,2,3")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--backend", default="mujoco")
    ap.add_argument("--torso-deg", default="20", help="torso pitches, degrees (comma list)")
    ap.add_argument("--servos", default="pd,velocity-limited")
    a = ap.parse_args()
    robot = load_robot(get_registry().robot_path("hoap2"))
    for servo in a.servos.split(","):
        b = load_backend(a.backend, robot, {"servo": servo})
        for name in a.gaits.split(","):
            base = resolve_gait(robot, name)[1]
            for scale, torso in ((float(s), float(t)) for s in a.scales.split(",")
                                 for t in a.torso_deg.split(",")):
                gait = scaled(base, scale).model_copy(
                    update={"torso_pitch_rad": math.radians(torso)})
                res = run(b, robot, SineController({"gait": gait}),
                          duration_s=a.duration, seed=0)
                print(json.dumps({
                    "gait": name, "scale": scale, "torso_deg": torso, "servo": servo,
                    "backend": a.backend,
                    "forward_m": round(res.forward_m, 3), "fell": res.fell,
                    "time_s": round(res.sim_time_s, 3),
                    "speed_m_s": round(res.forward_m / res.sim_time_s, 4)}), flush=True)
        b.close()


if __name__ == "__main__":
    main()
