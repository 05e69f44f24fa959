"""``locoframe robot check R``: stand and the physics check on every installed engine.

For each backend: ``stand`` (3 s; it must not fall, and the normal force must carry the weight
within 1 %) and ``check`` (every identity of docs/physics.md §2, scaled to the robot: every
scenario's values, a fall with its time, and what the robot's roles left out as notes); then the
engines' stands must agree on the torso's height and the normal force
(:func:`standing_disagreements`). A backend that cannot load the robot (e.g. an MJCF model on a
third-party engine without an MJCF reader) is reported with the reason.
"""

from __future__ import annotations

from typing import Any

from locoframe.errors import LocoframeError
from locoframe.experiments.check import run_check
from locoframe.experiments.stand import run_stand
from locoframe.registry import get_registry
from locoframe.session import Session

STAND_S = 3.0
WEIGHT_RTOL = 0.01
#: Engines that stand the same robot must agree on the torso's height to this much, m, and on
#: the normal force to WEIGHT_RTOL of the weight (docs/engines.md §6, where they come from).
HEIGHT_ATOL_M = 2e-3


def check_robot(robot: str, backends: list[str] | None = None) -> dict[str, Any]:
    """``{"robot", "engines": {backend: {"stand", "check", "passed", "failures"}},
    "disagreements", "passed"}``; the engines' stands must agree
    (:func:`standing_disagreements`)."""
    names = backends or sorted(get_registry().classes("backends"))
    out: dict[str, Any] = {"robot": robot, "engines": {}}
    for name in names:
        row: dict[str, Any] = {"failures": []}
        try:
            with Session(name, robot) as s:
                stand = run_stand(s.backend, s.robot, duration_s=STAND_S)
                check = run_check(s.backend, s.robot)
                row["engine"] = s.backend.describe()
        except LocoframeError as exc:
            row.update(passed=False, error=str(exc), failures=[f"load: {exc}"])
            out["engines"][name] = row
            continue
        row["stand"] = {k: stand.get(k) for k in ("fell", "base_height_m", "normal_force_n",
                                                  "weight_n", "cop_m", "gcom_m", "failed",
                                                  "error") if k in stand}
        if stand.get("failed") or stand.get("fell"):
            row["failures"].append("stand: fell" if not stand.get("failed")
                                   else f"stand: {stand.get('error')}")
        elif abs(stand["normal_force_n"] - stand["weight_n"]) > WEIGHT_RTOL * stand["weight_n"]:
            row["failures"].append(f"stand: normal force {stand['normal_force_n']:.3f} N vs "
                                   f"weight {stand['weight_n']:.3f} N")
        row["check"], failures = _check_part(check)
        row["failures"] += failures
        row["notes"] = check.get("notes", [])
        row["passed"] = not row["failures"]
        out["engines"][name] = row
    out["disagreements"] = standing_disagreements(
        {name: row["stand"] for name, row in out["engines"].items() if "stand" in row})
    out["passed"] = all(r["passed"] for r in out["engines"].values()) and not out[
        "disagreements"]
    return out


def standing_disagreements(stands: dict[str, dict[str, Any]]) -> list[str]:
    """What the engines that stood the robot (backend -> ``stand`` result; a fall or a failure
    is left out) disagree on: the torso's height by more than :data:`HEIGHT_ATOL_M`, the
    normal force by more than :data:`WEIGHT_RTOL` of the weight."""
    stood = {b: s for b, s in sorted(stands.items())
             if not (s.get("fell") or s.get("failed")) and s.get("normal_force_n") is not None}
    if len(stood) < 2:
        return []
    out = []
    for key, what, unit, tol in (
            ("base_height_m", "the torso stands at", "m", HEIGHT_ATOL_M),
            ("normal_force_n", "the normal force is", "N",
             WEIGHT_RTOL * max(s["weight_n"] for s in stood.values()))):
        values = {b: float(s[key]) for b, s in stood.items()}
        if max(values.values()) - min(values.values()) > tol:
            listed = ", ".join(f"{v:.4f} {unit} on {b}" for b, v in values.items())
            out.append(f"engines disagree: {what} {listed} (more than {tol:.3g} {unit} apart)")
    return out


def _check_part(check: dict[str, Any]) -> tuple[dict[str, Any], list[str]]:
    """The check's measured values (``passed``, every identity's value, the push in N) and its
    failures: a diverged engine, each scenario the robot fell in, each check that failed."""
    values: dict[str, Any] = {"passed": check["passed"]}
    failures = [f"check: {check.get('error')}"] if check.get("failed") else []
    for name, sc in check.get("scenarios", {}).items():
        if sc["fell"]:
            failures.append(f"check {name}: the robot fell at t = {sc['fall_time_s']:.3f} s "
                            f"({sc['samples']} samples before the fall)")
    for name, c in check.get("checks", {}).items():
        values[name] = c["value"]
        if not c["passed"]:
            sense = ">" if c["must_exceed"] else "<="
            failures.append(f"check {name}: {c['statistic']} {c['value']:.3g} "
                            f"(needs {sense} {c['bound']:g}, {c['samples']} samples)")
    if "push" in check:
        values["push_force_n"] = check["push"]["force_n"]
    return values, failures


def report_lines(result: dict[str, Any]) -> list[str]:
    """The text report of :func:`check_robot`: per engine the verdict, each failure, the
    check's measured values and its notes."""
    lines = []
    for name, row in result["engines"].items():
        lines.append(f"{name}: {'passed' if row['passed'] else 'FAILED'}")
        lines += [f"  {f}" for f in row["failures"]]
        values = {k: v for k, v in row.get("check", {}).items() if k != "passed"}
        if values:
            lines.append("  check: " + ", ".join(f"{k} {v:.3g}" for k, v in values.items()))
        lines += [f"  note: {n}" for n in row.get("notes", [])]
    return lines + result.get("disagreements", [])
