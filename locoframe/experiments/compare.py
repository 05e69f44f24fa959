"""``compare``: stand, check and walk on several backends, side by side.

The same robot, gait, controller and seed on every engine; what differs is the engine. A
backend that cannot load the robot, or diverges, is reported with its error instead of numbers.
"""

from __future__ import annotations

from typing import Any

from locoframe.errors import LocoframeError
from locoframe.experiments.check import run_check
from locoframe.experiments.stand import stand
from locoframe.experiments.walk import walk
from locoframe.registry import get_registry
from locoframe.session import Session, resolve_gait


def run_compare(backends: list[str] | None, robot: str, *, gait: str | None,
                controller: str = "sine", duration_s: float = 20.0, seed: int = 0,
                stand_s: float = 3.0) -> dict[str, Any]:
    """``{"robot", "gait", "backends": [{"backend", "stand", "check", "walk"}]}``."""
    names = backends or sorted(get_registry().classes("backends"))
    rows = []
    gait_name = gait
    for name in names:
        row: dict[str, Any] = {"backend": name}
        try:
            session = Session(name, robot)
        except LocoframeError as exc:
            rows.append({**row, "error": str(exc)})
            continue
        try:
            gait_name = resolve_gait(session.robot, gait)[0]
            for key, job in (("stand", lambda s=session: stand(s, duration_s=stand_s)),
                             ("check", lambda s=session: run_check(s.backend, s.robot)),
                             ("walk", lambda s=session: walk(
                                 s, controller=controller, gait=gait, duration_s=duration_s,
                                 seed=seed))):
                try:
                    row[key] = job()
                except LocoframeError as exc:
                    row[key] = {"error": str(exc)}
            row["engine"] = session.backend.describe()
        finally:
            session.close()
        rows.append(row)
    return {"robot": robot, "gait": gait_name, "controller": controller, "seed": seed,
            "backends": rows}


def comparison_rows(result: dict[str, Any]) -> list[tuple[str, list[str]]]:
    """(label, one cell per backend) for the side-by-side table."""

    def get(row: dict, *path: str) -> Any:
        for p in path:
            if not isinstance(row, dict) or p not in row:
                return None
            row = row[p]
        return row

    def fmt(v: Any, spec: str = ".4g") -> str:
        if v is None:
            return "—"
        if isinstance(v, bool):
            return "yes" if v else "no"
        return format(v, spec) if isinstance(v, int | float) else str(v)

    def check(row: dict, name: str) -> str:
        c = get(row, "check", "checks", name)
        return "—" if c is None else f"{c['value']:.2g} {'ok' if c['passed'] else 'FAIL'}"

    def cop_gcom(row: dict) -> Any:
        cop, g = get(row, "stand", "cop_m"), get(row, "stand", "gcom_m")
        if cop is None or g is None:
            return None
        return 1000 * ((cop[0] - g[0]) ** 2 + (cop[1] - g[1]) ** 2) ** 0.5

    def load(row: dict) -> Any:
        f, w = get(row, "stand", "normal_force_n"), get(row, "stand", "weight_n")
        return None if f is None or w is None else f / w

    rows = result["backends"]
    table = [
        ("engine version", [fmt(get(r, "engine", "engine_version")) for r in rows]),
        ("mass (kg)", [fmt(get(r, "stand", "mass_kg"), ".5f") for r in rows]),
        ("normal force / weight", [fmt(load(r), ".5f") for r in rows]),
        ("|CoP − ground CoM| standing (mm)", [fmt(cop_gcom(r), ".3f") for r in rows]),
        ("I1 force balance, sway (max, M g)", [check(r, "I1_sway") for r in rows]),
        ("I2 CoP = ZMP, sway (max, m)", [check(r, "I2_sway") for r in rows]),
        ("I2 CoP = ZMP, push (max, m)", [check(r, "I2_push") for r in rows]),
        ("I4 static CoP − GCoM (max, m)", [check(r, "I4_static_cop_gcom") for r in rows]),
        ("check passed", [fmt(get(r, "check", "passed")) for r in rows]),
        ("walk: forward (m)", [fmt(get(r, "walk", "forward_m"), ".3f") for r in rows]),
        ("walk: lateral (m)", [fmt(get(r, "walk", "lateral_m"), ".3f") for r in rows]),
        ("walk: fell at (s)", [fmt(get(r, "walk", "fall_time_s"), ".2f")
                               if get(r, "walk", "fell") else "no fall" for r in rows]),
        ("walk: steps per second", [fmt(get(r, "walk", "steps_per_second"), ".0f")
                                    for r in rows]),
        ("contact settings", [contact_settings(get(r, "engine", "settings") or {})
                              for r in rows]),
    ]
    errors = [r.get("error") or get(r, "walk", "error") for r in rows]
    if any(errors):
        table.append(("error", [e or "" for e in errors]))
    return table


CONTACT_KEYS = ("friction", "solref_timeconst", "solref_dampratio", "cone", "contact_stiffness",
                "contact_cfm",
                "contact_damping", "contact_erp", "solver_iterations", "iterations",
                "collision_detector", "lcp_solver", "restitution")


def contact_settings(settings: dict[str, Any]) -> str:
    """The settings that shape contact, as ``key=value`` pairs."""
    return ", ".join(f"{k}={settings[k]}" for k in CONTACT_KEYS if k in settings)
