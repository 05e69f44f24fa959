"""CoP (contacts) versus ZMP (dynamics) at the Poincaré samples of a walk, per engine.

    python benchmarks/walk_identities.py [--gait gentle] [--duration 14]

Samples after 5 s; exclusions as docs/physics.md §2.2: F_z < 0.2 M g, and samples within ±5 ms
of a change in the set of feet touching the ground. Prints median and max |CoP − ZMP| with and
without the contact-change exclusion.
"""

from __future__ import annotations

import argparse

import numpy as np

from locoframe.analysis.sampler import PoincareSampler
from locoframe.experiments.walk import run_walk
from locoframe.registry import get_registry
from locoframe.session import Session, make_controller, make_indicators, resolve_gait


def main() -> None:
    """One walk per installed backend."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gait", default="gentle")
    ap.add_argument("--duration", type=float, default=14.0)
    a = ap.parse_args()
    for name in sorted(get_registry().classes("backends")):
        s = Session(name, "hoap2")
        _, gait = resolve_gait(s.robot, a.gait)
        sampler = PoincareSampler(s.robot, s.backend, make_indicators(["cop", "zmp", "foot_loads"]),
                                  start_s=5.0)
        walk = run_walk(s.backend, s.robot, make_controller("sine", s.robot, gait), gait=a.gait,
                        duration_s=a.duration, seed=0, observers=[sampler])
        df = sampler.table()
        if df.empty:
            print(f"{name:9s} fell at {walk['fall_time_s']} s: no samples")
            s.close()
            continue

        def wide(ind: str, df=df):
            return df[df.indicator == ind].pivot_table(index="time", columns="component",
                                                       values="world_value")

        cop, zmp = wide("cop"), wide("zmp")
        loaded = wide("foot_loads").sum(axis=1) >= 0.2 * s.robot.mass * 9.81
        changed = df.groupby("time")["contact_change"].any()
        err = np.hypot(cop.x - zmp.x, cop.y - zmp.y) * 1e3
        kept = loaded & ~changed
        print(f"{name:9s} fell={walk['fell']!s:5s} samples={len(err):3d} kept={kept.sum():3d}  "
              f"kept: median {err[kept].median():.4f} max {err[kept].max():.4f} mm  "
              f"(F_z rule only: median {err[loaded].median():.4f} max {err[loaded].max():.4f} mm)")
        s.close()


if __name__ == "__main__":
    main()
