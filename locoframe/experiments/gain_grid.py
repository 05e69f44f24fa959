"""The feedback gain grid (thesis §5.5, Figs. 5.10–5.12): one pushed-walk sweep per (γ_l, γ_f).

``locoframe stability --controller cpg --feedback-grid "0.001:0.01:0.0025,0.001:0.02:0.0025"``
runs the sweep of :mod:`locoframe.experiments.stability` with open loop (γ = (0, 0)) and with
every pair of the grid, each in its own folder under ``--out`` (``open_loop/``,
``gl<γ_l>_gf<γ_f>/``; each resumable as any sweep). Every sweep uses the same seed, so run (k,
r) has the same seed, hence the same push times and angles, in all of them: the runs are
paired. ``DIR/grid.json`` holds per pair the success-level forces (steps measure) at 0.99,
0.95 and 0.9 and two paired tests against open loop over all paired runs:

* McNemar's exact test on fall / no fall (a fall: fewer steps than the run's total), with
  ``only_open_loop_fell`` (b) and ``only_feedback_fell`` (c);
* a paired bootstrap of the mean difference of the steps fraction (feedback − open loop),
  resampling pairs within each force level.

p-values are per pair, not corrected for the number of pairs (32 on the thesis' grid: a
Bonferroni threshold is 0.05 / 32). ``DIR/report.html`` shows the heat maps.
"""

from __future__ import annotations

import argparse
import json
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Any

from locoframe.analysis.success import level_key, mcnemar_exact, paired_bootstrap_diff
from locoframe.errors import ConfigError
from locoframe.execution import Executor, RunStore, counted, make_executor
from locoframe.execution.files import read_json, refuse_links, write_atomic
from locoframe.execution.schemas import StoredConfig
from locoframe.experiments.records import StabilityRecord
from locoframe.experiments.stability import run_stability
from locoframe.json_safe import json_safe
from locoframe.registry import get_registry

#: The levels of Figs. 5.10–5.12.
GRID_LEVELS = (0.99, 0.95, 0.9)
#: Most values on one axis of the grid.
MAX_GAINS = 100


def parse_gain_grid(text: str) -> tuple[list[float], list[float]]:
    """``"GL,GF"``: the γ_l and γ_f axes, each a number or ``start:stop:step`` (stop included
    when the steps reach it; decimal arithmetic), values >= 0."""
    items = [t.strip() for t in text.split(",")]
    if len(items) != 2 or not all(items):
        raise argparse.ArgumentTypeError(
            f"expected two items 'γ_l,γ_f', each a number or start:stop:step, e.g. "
            f"0.001:0.01:0.0025,0.001:0.02:0.0025; got {text!r}")
    return _axis(items[0], text), _axis(items[1], text)


def _axis(item: str, text: str) -> list[float]:
    def bad(why: str) -> argparse.ArgumentTypeError:
        return argparse.ArgumentTypeError(f"{item!r} in {text!r}: {why}")

    parts = item.split(":")
    if len(parts) not in (1, 3):
        raise bad("expected a number or start:stop:step")
    try:
        nums = [Decimal(p.strip()) for p in parts]
    except InvalidOperation:
        raise bad("not numbers") from None
    if not all(x.is_finite() for x in nums):
        raise bad("gains must be finite")
    if nums[0] < 0:
        raise bad("gains must be >= 0")
    if len(nums) == 1:
        return [float(nums[0])]
    start, stop, step = nums
    if step <= 0:
        raise bad("the step must be > 0")
    if stop < start:
        raise bad("stop is below start: no values")
    count = int((stop - start) // step) + 1
    if count > MAX_GAINS:
        raise bad(f"{count} values; at most {MAX_GAINS}")
    return [float(start + i * step) for i in range(count)]


def pair_dir(gamma_l: float, gamma_f: float) -> str:
    """The sub-folder of one pair."""
    return f"gl{gamma_l:g}_gf{gamma_f:g}"


def run_gain_grid(out: Path, *, gains_l: list[float], gains_f: list[float],
                  controller: str = "cpg", controller_params: dict[str, Any] | None = None,
                  executor: str | Executor = "processes", workers: int | None = None,
                  address: str | None = None, **sweep: Any
                  ) -> dict[str, Any]:
    """Open loop and every (γ_l, γ_f) pair on the same seeds; writes and returns ``grid.json``.
    ``sweep``: the other arguments of :func:`run_stability` (forces, runs, seed, ...)."""
    cls = get_registry().get("controllers", controller)
    if "feedback_gains" not in cls.Params.model_fields:
        raise ConfigError(f"controller {controller!r} has no feedback_gains; the gain grid "
                          "needs one that has (cpg)", field="controller")
    out = Path(out)
    if out.is_dir():
        refuse_links(out)  # the pairs' folders too: each is a sweep of its own
    out.mkdir(parents=True, exist_ok=True)
    params = dict(controller_params or {})
    own = not isinstance(executor, Executor)
    ex = make_executor(executor, workers, address) if own else executor
    folders = ["open_loop", *(pair_dir(gl, gf) for gl in gains_l for gf in gains_f
                              if gl != 0 or gf != 0)]
    per_sweep = len(sweep.get("forces") or []) * int(sweep.get("runs", 0))

    def stored() -> int:  # the runs in every sweep's store (each at most one sweep's runs)
        return sum(min(per_sweep, len(list((out / f / "runs").glob("*.json"))))
                   for f in folders)

    try:
        def one(folder: str, gains: tuple[float, float]) -> dict[str, Any]:
            return run_stability(out / folder, controller=controller, executor=ex,
                                 controller_params={**params, "feedback_gains": gains},
                                 **sweep)

        with counted(stored, per_sweep * len(folders)):  # one count for the whole grid
            base = one("open_loop", (0.0, 0.0))
            runs, failed = base["runs"], base["failed"]
            pairs = []
            for gl in gains_l:
                for gf in gains_f:
                    if gl == 0 and gf == 0:
                        continue  # open loop
                    s = one(pair_dir(gl, gf), (gl, gf))
                    runs, failed = runs + s["runs"], failed + s["failed"]
                    pairs.append({"gamma_l": gl, "gamma_f": gf, "dir": pair_dir(gl, gf),
                                  "success_levels": {level_key(x): s["success_levels"][
                                      level_key(x)] for x in GRID_LEVELS},
                                  **_paired(out / "open_loop", out / pair_dir(gl, gf),
                                            base["steps_per_run"], seed=base["seed"])})
    finally:
        if own:
            ex.close()
    grid = {"controller": controller, "controller_params": params, "gains_l": gains_l,
            "gains_f": gains_f, "levels": list(GRID_LEVELS), "forces": base["forces"],
            "runs_per_level": base["runs_per_level"], "backend": base["backend"],
            "gait": base["gait"],
            "open_loop": {"dir": "open_loop", "success_levels": {
                level_key(x): base["success_levels"][level_key(x)] for x in GRID_LEVELS}},
            "pairs": pairs}
    grid = json_safe(grid)
    write_atomic(out / "grid.json", json.dumps(grid, indent=2))
    return {"out": str(out), **grid, "runs": runs, "failed": failed}  # runs of every sweep


def _records(folder: Path) -> dict[str, dict[str, Any]]:
    """The finished, not failed runs of a sweep folder (just written by its sweep)."""
    config = read_json(folder / "config.json", StoredConfig)
    with RunStore(folder, config, record=StabilityRecord) as store:
        recs = store.records()
    return {r["run_id"]: r for r in recs if not r.get("failed")
            and r.get("steps_walked") is not None}


def _paired(open_dir: Path, fb_dir: Path, steps_per_run: int, *, seed: int) -> dict[str, Any]:
    """McNemar and the paired bootstrap over the runs finished (not failed) in both."""
    a, b = _records(open_dir), _records(fb_dir)
    ids = sorted(set(a) & set(b))
    fell_a = [a[i]["steps_walked"] < steps_per_run for i in ids]
    fell_b = [b[i]["steps_walked"] < steps_per_run for i in ids]
    only_open = sum(x and not y for x, y in zip(fell_a, fell_b, strict=True))
    only_fb = sum(y and not x for x, y in zip(fell_a, fell_b, strict=True))
    diff, ci = paired_bootstrap_diff([a[i]["steps_walked"] / steps_per_run for i in ids],
                                     [b[i]["steps_walked"] / steps_per_run for i in ids],
                                     [a[i]["force_n"] for i in ids], rng=seed)
    return {"paired_runs": len(ids), "only_open_loop_fell": only_open,
            "only_feedback_fell": only_fb, "mcnemar_p": mcnemar_exact(only_open, only_fb),
            "steps_diff": diff, "steps_diff_ci": list(ci)}
