"""How a gait search's budget was spent: evaluations, simulated seconds, share falling early.

    python benchmarks/search_budget.py DIR [DIR ...] [--cpu-s S]
    python benchmarks/search_budget.py DIR --rewalk [--servos pd,velocity-limited]

Reads each search folder's ``runs/*.json`` (docs/servo_and_gaits.md §12); with ``--cpu-s``
(the search's CPU time, e.g. from ``/usr/bin/time``) also evaluations and simulated steps per
CPU second. ``--rewalk`` walks the folder's candidates again in this process with each servo
model (its frequency, horizon and fitness; MuJoCo) and times them in CPU seconds, each walk's
0.5 s settle counted as simulated. Prints one JSON line per folder or servo model.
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


def rewalk(folder: Path, servo: str) -> dict:
    """The folder's candidates walked again with ``servo``: evaluations and steps per CPU s."""
    import time

    from locoframe.experiments.gait_search import evaluate
    from locoframe.session import Session

    cfg = json.loads((folder / "config.json").read_text())
    xs = [json.loads(p.read_text())["x"] for p in sorted((folder / "runs").glob("*.json"))]
    fitness = "distance" if cfg.get("fitness_rule") else "weighted"
    session = Session(cfg["backend"], cfg["robot"], {"servo": servo})
    job = (cfg["frequency_hz"], cfg["horizon_s"], cfg["seed"], fitness)
    evaluate(session, (xs[0], *job))  # compiled code and caches warm
    cpu, sim = time.process_time(), 0.0
    for x in xs:
        sim += evaluate(session, (x, *job))["sim_time_s"] + 0.5
    cpu = time.process_time() - cpu
    return {"dir": str(folder), "servo": servo, "evaluations": len(xs), "cpu_s": round(cpu, 2),
            "evaluations_per_cpu_s": round(len(xs) / cpu, 2),
            "steps_per_cpu_s": round(sim / session.backend.dt / cpu)}


def main() -> None:
    """Print the budget of each folder."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--cpu-s", type=float, nargs="*", help="CPU seconds of each search")
    ap.add_argument("--rewalk", action="store_true")
    ap.add_argument("--servos", default="pd,velocity-limited")
    a = ap.parse_args()
    if a.rewalk:
        for d in a.dirs:
            for servo in a.servos.split(","):
                print(json.dumps(rewalk(Path(d), servo)), flush=True)
        return
    for i, d in enumerate(a.dirs):
        b = budget(Path(d))
        if a.cpu_s:
            cpu = a.cpu_s[i]
            b.update(cpu_s=cpu, evaluations_per_cpu_s=round(b["evaluations"] / cpu, 2),
                     steps_per_cpu_s=round(b["steps"] / cpu))
        print(json.dumps(b))


if __name__ == "__main__":
    main()
