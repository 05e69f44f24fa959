"""How a gait search's budget was spent: evaluations, simulated seconds, share falling early.

    python benchmarks/search_budget.py DIR [DIR ...] [--cpu-s S]

Reads each search folder's ``runs/*.json`` (docs/servo_and_gaits.md §12); with ``--cpu-s``
(the search's CPU time, e.g. from ``/usr/bin/time``) also evaluations and simulated steps per
CPU second. Prints one JSON line per folder.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def budget(folder: Path, dt: float = 0.001) -> dict:
    """Evaluations, simulated seconds and steps of the walks (each walk's 0.5 s settle before
    it not counted), falls before 2 s, best fitness."""
    runs = [json.loads(p.read_text()) for p in sorted((folder / "runs").glob("*.json"))]
    res = [r.get("result", r) for r in runs]
    sim = [r.get("sim_time_s") or 0.0 for r in res]
    early = [r for r, s in zip(res, sim, strict=True) if r.get("fell") and s < 2.0]
    full = [r for r in res if not r.get("fell")]
    return {"dir": str(folder), "evaluations": len(res), "sim_s": round(sum(sim), 3),
            "steps": round(sum(sim) / dt), "fell_within_2s": len(early),
            "walked_horizon": len(full), "failed": sum(bool(r.get("failed")) for r in res),
            "best_fitness": max((r.get("fitness") or 0.0 for r in res), default=0.0)}


def main() -> None:
    """Print the budget of each folder."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--cpu-s", type=float, nargs="*", help="CPU seconds of each search")
    a = ap.parse_args()
    for i, d in enumerate(a.dirs):
        b = budget(Path(d))
        if a.cpu_s:
            cpu = a.cpu_s[i]
            b.update(cpu_s=cpu, evaluations_per_cpu_s=round(b["evaluations"] / cpu, 2),
                     steps_per_cpu_s=round(b["steps"] / cpu))
        print(json.dumps(b))


if __name__ == "__main__":
    main()
