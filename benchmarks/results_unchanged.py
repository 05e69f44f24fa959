"""Are the stored results of two locoframe checkouts equal? (docs/execution.md §6)

Runs one benchmark set of commands with each checkout — on every engine a sine walk, a pushed
walk, a CPG walk with load feedback and a small stability sweep of pushed sampled walks; on
MuJoCo also a tiny search and a small feedback sweep — each through
`python -m locoframe ... --json` in a subprocess that imports the checkout's `locoframe` package
and its plugins' packages (PYTHONPATH = the checkout and its plugins/*_backend folders, ahead of
the installed copies), each writing to its own folder. Then every stored record (.json,
.jsonl: JSON numbers) and table (.parquet, .csv, .npz) of the two folders is compared field by
field, column by column: numbers equal to `--tol` (1e-9) absolute or relative, other values
exactly, after replacing the folder and checkout paths by placeholders. Ignored: the keys of
`IGNORED` (wall times, rates, versions, provenance); keys present on one side only are listed.

    nice -n 10 .venv/bin/python benchmarks/results_unchanged.py \
        --before /tmp/before --after . --out /tmp/results_unchanged

Resumable: a command whose folder holds `done.json` is not run again (delete the folder to
rerun). The table is printed and written to <out>/table.json.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

ENGINES = ("mujoco", "pybullet", "dart")
SWEEP = ["--forces", "0,2,4", "--runs", "2", "--cycles", "3", "--executor", "serial"]
FEEDBACK = ["--controller", "cpg", "--feedback-gains", "0.01,0.01"]


def cases(engines: list[str]) -> list[tuple[str, str, list[str]]]:
    """(name, engine, locoframe arguments without --out) of the benchmark set."""
    out = []
    for e in engines:
        b = ["--backend", e]
        out += [
            ("walk", e, ["walk", *b, "--duration", "8"]),
            ("walk --push 3", e, ["walk", *b, "--duration", "8", "--push", "3", "--seed", "1"]),
            ("walk cpg feedback", e, ["walk", *b, *FEEDBACK, "--duration", "8"]),
            ("stability", e, ["stability", *b, *SWEEP]),
        ]
    if "mujoco" in engines:
        out += [
            ("search", "mujoco", ["search", "--backend", "mujoco", "--particles", "4",
                                  "--iterations", "2", "--duration", "3", "--executor", "serial"]),
            ("stability feedback-grid", "mujoco",
             ["stability", "--backend", "mujoco", "--controller", "cpg", "--feedback-grid",
              "0.01,0:0.02:0.02", "--forces", "0,3", "--runs", "2", "--cycles", "2",
              "--executor", "serial"]),
        ]
    return out


# Keys whose values may differ between two runs of the same arithmetic: times, rates,
# versions, the command line and provenance (which name paths and versions).
IGNORED = {
    "wall_time_s", "steps_per_second", "elapsed_s", "wall_s", "seconds", "locoframe_version",
    "engine_version", "engines", "commit", "git_commit", "command", "created",
    "started", "finished", "timestamp", "time_utc", "host", "hostname", "python", "pid",
}
TABLES = (".parquet", ".csv", ".npz")


def checkout_path(root: Path) -> str:
    """PYTHONPATH importing the checkout's core and plugin packages first."""
    plugins = sorted(str(p) for p in (root / "plugins").glob("*_backend"))
    return os.pathsep.join([str(root), *plugins])


def run_case(root: Path, args: list[str], folder: Path) -> dict:
    """Run one command with one checkout (skipped when its folder holds done.json)."""
    done = folder / "done.json"
    if done.exists():
        return json.loads(done.read_text())
    folder.parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=checkout_path(root))
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "locoframe", *args, "--out", str(folder / "out"),
                        "--json"], env=env, capture_output=True, text=True, cwd=folder.parent)
    info = {"rc": p.returncode, "wall_s": round(time.perf_counter() - t0, 1),
            "stderr": p.stderr[-2000:]}
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "stdout.json").write_text(p.stdout)
    if p.returncode == 0:
        done.write_text(json.dumps(info))
    return info


class Diff:
    """The running result of comparing two folders."""

    def __init__(self, tol: float, subs: list[tuple[str, str]]):
        self.tol, self.subs = tol, subs
        self.max_abs = 0.0
        self.bad: list[str] = []
        self.one_side: set[str] = set()
        self.ignored: set[str] = set()  # the IGNORED keys met
        self.files = 0

    def text(self, s: str) -> str:
        for old, new in self.subs:
            s = s.replace(old, new)
        return s

    def number(self, a: float, b: float, where: str) -> None:
        if (math.isnan(a) and math.isnan(b)) or a == b:
            return
        d = abs(a - b)
        self.max_abs = max(self.max_abs, d if math.isfinite(d) else math.inf)
        if not d <= self.tol * max(1.0, abs(a), abs(b)):
            self.bad.append(f"{where}: {a!r} != {b!r}")

    def value(self, a, b, where: str) -> None:
        if isinstance(a, dict) and isinstance(b, dict):
            for k in a.keys() - b.keys():
                self.one_side.add(f"-{where.split(':')[0]}:{k}")
            for k in b.keys() - a.keys():
                self.one_side.add(f"+{where.split(':')[0]}:{k}")
            for k in a.keys() & b.keys():
                if k in IGNORED:
                    self.ignored.add(k)
                else:
                    self.value(a[k], b[k], f"{where}.{k}")
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                self.bad.append(f"{where}: length {len(a)} != {len(b)}")
            for i, (x, y) in enumerate(zip(a, b, strict=False)):
                self.value(x, y, f"{where}[{i}]")
        elif _num(a) and _num(b):
            self.number(float(a), float(b), where)
        elif isinstance(a, str) and isinstance(b, str):
            if self.text(a) != self.text(b):
                self.bad.append(f"{where}: {a!r} != {b!r}")
        elif a != b:
            self.bad.append(f"{where}: {a!r} != {b!r}")

    def table(self, a: dict[str, np.ndarray], b: dict[str, np.ndarray], where: str) -> None:
        for k in a.keys() - b.keys():
            self.one_side.add(f"-{where}:{k}")
        for k in b.keys() - a.keys():
            self.one_side.add(f"+{where}:{k}")
        for k in sorted(a.keys() & b.keys()):
            x, y = np.asarray(a[k]), np.asarray(b[k])
            if x.shape != y.shape:
                self.bad.append(f"{where}:{k}: shape {x.shape} != {y.shape}")
            elif x.dtype.kind in "fiub" and y.dtype.kind in "fiub":
                x, y = x.astype(float), y.astype(float)
                same = (x == y) | (np.isnan(x) & np.isnan(y))
                d = np.where(same, 0.0, np.abs(x - y))
                if d.size:
                    self.max_abs = max(self.max_abs, float(np.nan_to_num(d, nan=np.inf).max()))
                lim = self.tol * np.maximum(1.0, np.maximum(np.abs(x), np.abs(y)))
                n = int(np.sum(~same & ~(d <= lim)))
                if n:
                    i = int(np.argmax(np.nan_to_num(d, nan=np.inf)))
                    self.bad.append(f"{where}:{k}: {n} values differ, max {d.flat[i]:.3g}")
            elif x.shape == () and _json(x) is not None and _json(y) is not None:
                self.value(_json(x), _json(y), f"{where}:{k}")  # a JSON record in a table
            else:
                xs = [self.text(str(v)) for v in x.ravel()]
                ys = [self.text(str(v)) for v in y.ravel()]
                if xs != ys:
                    self.bad.append(f"{where}:{k}: values differ")


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _json(a: np.ndarray):
    """The JSON object held by a 0-d string array, or None."""
    try:
        v = json.loads(str(a))
    except ValueError:
        return None
    return v if isinstance(v, dict) else None


def _records(path: Path) -> list:
    if path.suffix == ".json":
        return [json.loads(path.read_text())]
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    return sorted(rows, key=lambda r: json.dumps(r.get("run_id", r.get("id", "")))
                  if isinstance(r, dict) else "")


def _columns(path: Path) -> dict[str, np.ndarray]:
    if path.suffix == ".npz":
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    df = pd.read_parquet(path) if path.suffix == ".parquet" else pd.read_csv(path)
    return {str(c): df[c].to_numpy() for c in df.columns}


def compare(a: Path, b: Path, diff: Diff) -> None:
    """Compare every record and table of folder a with folder b."""
    kinds = (".json", ".jsonl", *TABLES)
    fa = {p.relative_to(a) for p in a.rglob("*") if p.suffix in kinds}
    fb = {p.relative_to(b) for p in b.rglob("*") if p.suffix in kinds}
    for r in sorted(fa ^ fb):
        diff.one_side.add(("-" if r in fa else "+") + f"file:{r}")
    for r in sorted(fa & fb):
        diff.files += 1
        if r.suffix in TABLES:
            diff.table(_columns(a / r), _columns(b / r), str(r))
        else:
            diff.value(_records(a / r), _records(b / r), f"{r}:")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, help="checkout A (its root folder)")
    ap.add_argument("--after", type=Path, help="checkout B (its root folder)")
    ap.add_argument("--out", type=Path, help="folder for both sides' runs")
    ap.add_argument("--engines", default=",".join(ENGINES))
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--compare", nargs=2, type=Path, metavar=("A", "B"),
                    help="only compare two result folders (e.g. a resumed one and a whole run)")
    o = ap.parse_args()
    if o.compare:
        a, b = (p.resolve() for p in o.compare)
        d = Diff(o.tol, [(str(a), "<out>"), (str(b), "<out>")])
        compare(a, b, d)
        print(HEADER)
        print(_line({"command": "compare", "engine": "-", "files": d.files, "max_abs": d.max_abs,
                     "equal": not d.bad, "one_side": sorted(d.one_side)}))
        print("\n".join(d.bad[:20]))
        return 0 if not d.bad else 1
    if not (o.before and o.after and o.out):
        ap.error("--before, --after and --out are required (or --compare A B)")
    rows = []
    print(HEADER, flush=True)
    for name, engine, args in cases(o.engines.split(",")):
        slug = f"{engine}-{name.replace(' ', '_').replace('-', '')}"
        side = {}
        for label, root in (("before", o.before), ("after", o.after)):
            side[label] = run_case(root.resolve(), args, o.out / label / slug)
        row = {"command": name, "engine": engine}
        if any(s["rc"] for s in side.values()):
            row.update(error={k: s["stderr"][-400:] for k, s in side.items() if s["rc"]})
        else:
            a, b = o.out / "before" / slug / "out", o.out / "after" / slug / "out"
            subs = [(str(a), "<out>"), (str(b), "<out>"), (str(o.before.resolve()), "<root>"),
                    (str(o.after.resolve()), "<root>")]
            d = Diff(o.tol, subs)
            compare(a, b, d)
            row.update(files=d.files, max_abs=d.max_abs, equal=not d.bad,
                       differences=d.bad[:20], n_differences=len(d.bad),
                       one_side=sorted(d.one_side), ignored=sorted(d.ignored),
                       wall_s={k: s["wall_s"] for k, s in side.items()})
        rows.append(row)
        (o.out / "table.json").write_text(json.dumps(rows, indent=1))
        print(_line(row), flush=True)
    return 0 if all(r.get("equal") for r in rows) else 1


def _keys(one_side: list[str]) -> str:
    """Keys on one side only, a run's id and a sub-sweep's folder as ``*``
    (``+runs/*.json:plan``, ``+*/index.jsonl:plan``)."""
    keys = {re.sub(r"^([+-])[^/:]+/(?=index\.jsonl|runs/)", r"\1*/",
                   re.sub(r"runs/[^/:]+\.", "runs/*.", k)) for k in one_side}
    return " ".join(sorted(keys)) or "-"


HEADER = ("| command | engine | files | max abs diff | equal to tol | keys on one side "
          "(+ B only, - A only) |\n|---|---|---|---|---|---|")


def _line(r: dict) -> str:
    """One row of the table (markdown)."""
    if "error" in r:
        return f"| {r['command']} | {r['engine']} | FAILED: {r['error']} | | | |"
    return (f"| {r['command']} | {r['engine']} | {r['files']} | {r['max_abs']:.3g} | "
            f"{'yes' if r['equal'] else 'NO'} | {_keys(r['one_side'])} |")


if __name__ == "__main__":
    sys.exit(main())
