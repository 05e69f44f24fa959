"""From a model file to a walking, checked robot: the robot-independence table (docs/robots.md §6).

    python benchmarks/robot_table.py --models DIR --out table.jsonl [--work DIR]
        [--robots toddlerbot,booster_t1] [--budget small|default] [--backends mujoco,pybullet,dart]
        [--workers 1]

For each robot of ``ROBOTS`` whose model file is present (the upstream trees fetched into
``--models``: ToddlerBot from github.com/hshi74/toddlerbot, TALOS and Romeo from
example-robot-data), through the ``locoframe`` CLI with ``--json``, each command timed:

1. ``robot init MODEL --out WORK/<robot>`` with the options the model needs;
2. ``robot gait SPEC`` at ``--budget`` (``default``: robot gait's own; ``small``: 8 x 5 + 5);
3. ``walk --robot SPEC --duration 20`` on MuJoCo with the default gait just written;
4. ``robot check SPEC --backends B`` for each engine of ``--backends``;
5. a reduced sweep ``stability --force-unit weight`` (``SWEEP``) on MuJoCo.

One JSON line per robot is appended to ``--out`` when its row is done; a rerun skips the robots
already in it. A markdown table of every row in ``--out`` is printed at the end. Models stay out
of the repository; absent ones are skipped with a line saying so.
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
LOCOFRAME = [sys.executable, "-m", "locoframe"]
WALK_S = 20.0

# name: (model file, options; "{models}" / "{repo}" are the two roots)
ROBOTS: dict[str, tuple[str, list[str]]] = {
    "toddlerbot": ("{models}/toddlerbot/toddlerbot/descriptions/toddlerbot_active/"
                   "toddlerbot_active.urdf", ["--no-visual-meshes"]),
    "talos": ("{models}/example-robot-data/robots/talos_data/robots/talos_reduced_box.urdf",
              ["--no-visual-meshes"]),
    "booster_t1": ("{models}/booster/resources/T1/T1_locomotion.xml",
                   ["--asset-root", "{models}/booster"]),
    "booster_t1_urdf": ("{models}/booster/resources/T1/T1_locomotion.urdf",
                        ["--no-visual-meshes"]),
    "bhl": ("{models}/bhl/data/mjcf/berkeley_humanoid_lite.xml",
            ["--asset-root", "{models}/bhl"]),
    "h1": ("{models}/unitree/robots/h1_description/urdf/h1.urdf",
           ["--no-visual-meshes", "--name", "h1"]),
    "h1_2": ("{models}/unitree/robots/h1_2_description/h1_2.urdf", ["--no-visual-meshes"]),
    "romeo": ("{models}/example-robot-data/robots/romeo_description/urdf/romeo.urdf",
              ["--no-visual-meshes", "--repair-inertia"]),
}
BUDGETS = {"default": [], "small": ["--particles", "8", "--iterations", "5", "--top", "5"]}
SWEEP = ["--forces", "0,0.03,0.06,0.1", "--force-unit", "weight", "--runs", "3",
         "--cycles", "4"]


def run(args: list[str]) -> dict[str, Any]:
    """One ``locoframe ... --json`` command: its JSON (or None), exit status, wall time and,
    on failure, the last line of its stderr."""
    start = time.perf_counter()
    proc = subprocess.run([*LOCOFRAME, *args, "--json"], capture_output=True, text=True)
    out: dict[str, Any] = {"rc": proc.returncode, "wall_s": round(time.perf_counter() - start, 1)}
    try:
        out["json"] = json.loads(proc.stdout)
    except json.JSONDecodeError:
        out["json"] = None
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines()
        out["error"] = lines[-1] if lines else f"exit {proc.returncode}"
    return out


def robot_row(name: str, model: Path, options: list[str], work: Path,
              cfg: argparse.Namespace) -> dict[str, Any]:
    """Every step of the module doc for one robot; a step that fails ends the row there."""
    row: dict[str, Any] = {"robot": name, "model": str(model), "budget": cfg.budget}
    init = run(["robot", "init", str(model), "--out", str(work / name), "--force", *options])
    row["init_s"] = init["wall_s"]
    if init["rc"] != 0 or not init["json"]:
        return row | {"error": f"robot init: {init.get('error')}"}
    res = init["json"]
    spec = res["spec"]
    row |= {"spec": spec, "mass_kg": res["mass_kg"], "undecided": res["undecided"],
            "standing_height_m": {b: s.get("base_height_m") for b, s in res["stand"].items()}}
    gait = run(["robot", "gait", spec, "--force", "--workers", str(cfg.workers),
                *BUDGETS[cfg.budget]])
    g = gait["json"] or {}
    row |= {"gait_s": gait["wall_s"], "gait": g.get("default_gait"),
            "gait_hz": g.get("frequency_hz"), "picked": g.get("picked")}
    if gait["rc"] == 0:
        walk = run(["walk", "--robot", spec, "--duration", str(WALK_S)])
        w = walk["json"] or {}
        row["walk"] = {k: w.get(k) for k in ("forward_m", "distance_m", "fell", "fall_time_s")}
        row["walk"]["error"] = walk.get("error")
        row["walk"]["wall_s"] = walk["wall_s"]
    else:
        row["gait_error"] = gait.get("error") or g.get("note")
    row["check"] = {b: check_row(spec, b) for b in cfg.backends.split(",")}
    if row.get("gait"):
        row["sweep"] = sweep_row(spec, work / name / "sweep", cfg.workers)
    return row


def check_row(spec: str, backend: str) -> dict[str, Any]:
    """``robot check`` on one engine: passed, time, the failures and the measured values."""
    r = run(["robot", "check", spec, "--backends", backend])
    engine = ((r["json"] or {}).get("engines") or {}).get(backend)
    if engine is None:
        return {"passed": False, "wall_s": r["wall_s"], "failures": [r.get("error")]}
    return {"passed": engine["passed"], "wall_s": r["wall_s"], "failures": engine["failures"],
            "values": {k: v for k, v in engine.get("check", {}).items() if k != "passed"},
            "stand_height_m": (engine.get("stand") or {}).get("base_height_m")}


def sweep_row(spec: str, out: Path, workers: int) -> dict[str, Any]:
    """The reduced sweep: success (no fall) per force fraction, and whether it falls."""
    r = run(["stability", "--robot", spec, "--out", str(out), "--workers", str(workers),
             *SWEEP])
    s = r["json"] or {}
    success = [(x.get("force_fraction"), x["success"]) for x in s.get("success", [])]
    rates = [v for _, v in success if v is not None]
    return {"wall_s": r["wall_s"], "error": r.get("error"), "warning": s.get("warning"),
            "success": success,
            "falls_with_force": bool(rates) and rates[-1] < rates[0]
            and all(b <= a for a, b in itertools.pairwise(rates))}


def fmt(x: Any, spec: str = ".3g") -> str:
    """A number in ``spec``, or a dash for a missing value."""
    return "–" if x is None else format(x, spec)


def markdown(rows: list[dict[str, Any]], backends: list[str]) -> str:
    """The summary table, then the check values per robot and engine."""
    head = ["robot", "mass kg", "stand height m (" + " / ".join(backends) + ")", "gait",
            "20 s walk", "speed cm/s", "check (" + " / ".join(backends) + ")",
            "sweep success per M g fraction", "times s: init, gait, check, sweep"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    checks = ["| robot | engine | check | failures | values |", "|---|---|---|---|---|"]
    for row in rows:
        heights = row.get("standing_height_m", {})
        walk = row.get("walk") or {}
        fell = walk.get("fell")
        walked = ("–" if not walk else f"{fmt(walk.get('forward_m'))} m, "
                  + (f"fell at {fmt(walk.get('fall_time_s'))} s" if fell else "no fall"))
        speed = None if walk.get("forward_m") is None else 100 * walk["forward_m"] / WALK_S
        chk = row.get("check", {})
        sweep = row.get("sweep") or {}
        curve = ", ".join(f"{fmt(f, 'g')}: {fmt(v, '.2f')}" for f, v in sweep.get("success", []))
        if curve:
            curve += "; falls with force" if sweep["falls_with_force"] else "; NOT falling"
        times = [row.get("init_s"), row.get("gait_s"),
                 sum(c["wall_s"] for c in chk.values()) if chk else None, sweep.get("wall_s")]
        cells = [row["robot"], fmt(row.get("mass_kg"), ".2f"),
                 " / ".join(fmt(heights.get(b), ".3f") for b in backends),
                 row.get("gait") or row.get("gait_error") or row.get("error", "–"), walked,
                 fmt(speed, ".2f"),
                 " / ".join("–" if b not in chk else "pass" if chk[b]["passed"] else "FAIL"
                            for b in backends),
                 curve or "–", ", ".join(fmt(t, ".0f") for t in times)]
        lines.append("| " + " | ".join(str(c).replace("|", "/") for c in cells) + " |")
        for b, c in chk.items():
            values = ", ".join(f"{k} {fmt(v)}" for k, v in (c.get("values") or {}).items())
            checks.append(f"| {row['robot']} | {b} | {'pass' if c['passed'] else 'FAIL'} | "
                          f"{'; '.join(map(str, c['failures'])) or '–'} | {values or '–'} |")
    return "\n".join(lines) + "\n\n" + "\n".join(checks)


def main() -> None:
    """Run the rows not yet in ``--out`` and print the table of all of them."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", type=Path, required=True, help="folder of the upstream trees")
    ap.add_argument("--out", type=Path, required=True, help="JSON lines, one per robot")
    ap.add_argument("--work", type=Path, help="robot packages and sweeps (default OUT.work)")
    ap.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated subset")
    ap.add_argument("--budget", choices=sorted(BUDGETS), default="default")
    ap.add_argument("--backends", default="mujoco,pybullet,dart")
    ap.add_argument("--workers", type=int, default=1)
    cfg = ap.parse_args()
    work = cfg.work or cfg.out.with_suffix(".work")
    done = {}
    if cfg.out.exists():
        done = {r["robot"]: r for r in map(json.loads, cfg.out.read_text().splitlines()) if r}
    for name in cfg.robots.split(","):
        if name not in ROBOTS:
            sys.exit(f"robot_table: error: --robots: unknown {name!r}; known: {', '.join(ROBOTS)}")
        if name in done:
            print(f"{name}: in {cfg.out}, skipped", flush=True)
            continue
        path, options = ROBOTS[name]
        roots = {"models": str(cfg.models.resolve()), "repo": str(REPO)}
        model = Path(path.format(**roots))
        if not model.is_file():
            print(f"{name}: {model} absent, skipped", flush=True)
            continue
        print(f"{name}: {model}", flush=True)
        row = robot_row(name, model, [o.format(**roots) for o in options], work, cfg)
        with cfg.out.open("a") as f:
            f.write(json.dumps(row) + "\n")
        done[name] = row
    print(markdown([done[n] for n in ROBOTS if n in done], cfg.backends.split(",")))


if __name__ == "__main__":
    main()
