"""Human-readable tables for the command line (rich)."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from locoframe.perturbation import level_label

console = Console(width=None if Console().is_terminal else 120)


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return escape("[" + ", ".join(_fmt(x) for x in v) + "]")
    if isinstance(v, dict):  # a backend's capabilities: the flags set, the lists
        return "; ".join(k if x is True else f"{k}: {_fmt(x)}" for k, x in v.items()
                         if x is not False and x != [])
    return escape(str(v))


def print_plugins(table: dict[str, list[dict[str, Any]]]) -> None:
    """One table per plugin kind."""
    for kind, rows in table.items():
        if not rows:
            continue
        t = Table(title=kind)
        for col in rows[0]:
            t.add_column(col, overflow="fold")  # paths and reasons whole, never cut
        for row in rows:
            t.add_row(*(_fmt(v) for v in row.values()))
        console.print(t)


def print_table(title: str, result: dict[str, Any]) -> None:
    """A key/value table of ``result`` (its ``engine``: backend and version)."""
    t = Table(title=title)
    t.add_column("key")
    t.add_column("value")
    for k, v in result.items():
        if k != "engine":
            t.add_row(k, _fmt(v))
    engine = result.get("engine")
    if engine:
        t.add_row("engine", f"{engine['backend']} {engine['engine_version']}")
    console.print(t)


def print_check(result: dict[str, Any]) -> None:
    """``check``: the scenarios (a fall with its time), one row per identity, the notes."""
    title = f"check: {result['backend']} / {result['robot']}"
    if result.get("failed"):
        console.print(f"{escape(title)}: FAILED: {escape(str(result.get('error')))}")
        return
    t = Table(title=title)
    for col in ("scenario", "duration s", "fell at s", "samples"):
        t.add_column(col)
    for name, sc in result["scenarios"].items():
        fell = f"{sc['fall_time_s']:.3f}" if sc["fell"] else "–"
        t.add_row(name, f"{sc['duration_s']:.3g}", fell, str(sc["samples"]))
    console.print(t)
    t = Table()
    for col in ("identity", "statistic", "value", "bound", "samples", "passed"):
        t.add_column(col)
    for name, c in result["checks"].items():
        bound = ("> " if c["must_exceed"] else "<= ") + f"{c['bound']:.3g}"
        t.add_row(name, f"{c['statistic']} {c['field']}", f"{c['value']:.3g}", bound,
                  str(c["samples"]), "yes" if c["passed"] else "NO")
    console.print(t)
    push = result["push"]
    console.print(f"push {push['force_n']:.4g} N ({push['fraction']:g} of the way to the "
                  f"support polygon's edge, {push['margin_m'] * 1000:.1f} mm away; torso COM "
                  f"{push['height_m']:.3f} m high)")
    for note in result.get("notes", []):
        console.print(f"note: {escape(note)}")
    console.print("passed" if result["passed"] else "FAILED")


def print_comparison(result: dict[str, Any]) -> None:
    """Backends as columns, measurements as rows."""
    from locoframe.experiments.compare import comparison_rows

    t = Table(title=f"compare: robot {result['robot']}, gait {result['gait']}, "
                    f"controller {result['controller']}, seed {result['seed']}")
    t.add_column("")
    for row in result["backends"]:
        t.add_column(row["backend"])
    for label, cells in comparison_rows(result):
        t.add_row(label, *cells)
    console.print(t)


def print_transfer(result: dict[str, Any]) -> None:
    """The gait x engine table: forward distance, speed, fall time."""
    t = Table(title=f"transfer: {result['duration_s']:g} s open loop, robot {result['robot']}")
    t.add_column("gait")
    for b in result["backends"]:
        t.add_column(b, justify="right")
    for gait in result["gaits"]:
        cells = []
        for b in result["backends"]:
            c = result["table"][gait][b]
            if c.get("failed"):
                cells.append(escape(f"failed: {c.get('error', '')}"[:40]))
                continue
            fall = "no fall" if c["fall_time_s"] is None else f"fell {c['fall_time_s']:.1f} s"
            cells.append(f"{c['forward_m']:.2f} m, {c['speed_m_s']:.3f} m/s, {fall}")
        t.add_row(gait, *cells)
    console.print(t)


def _num(v: Any, spec: str = ".2f") -> str:
    return "—" if v is None else format(v, spec)


def _interval(pair: Any) -> str:
    if not pair or pair[0] is None or pair[1] is None:
        return "—"
    return f"{pair[0]:.2f}–{pair[1]:.2f}"


#: Rows of the indicator ranking printed by ``stability`` (all of it is in summary.json).
RANKING_ROWS = 10


def print_stability(result: dict[str, Any]) -> None:
    """Success per force with intervals, the success-level table and the indicator ranking
    (a sweep that has nothing to rank: its warning first)."""
    if result.get("warning"):
        console.print(f"WARNING: {escape(result['warning'])}")
    weight = result.get("force_unit") == "weight"
    t = Table(title=f"stability: {result['runs']} runs in {escape(result['out'])}")
    label = level_label(result)
    for col in ("force (× M g)", label)[0 if weight else 1:]:
        t.add_column(col)
    for col in ("runs", "failed", "steps walked", "95 %", "no fall", "95 %"):
        t.add_column(col)
    for row in result["success"]:
        t.add_row(*([f"{row['force_fraction']:g}"] if weight else []),
                  f"{row['force_n']:g}", str(row["runs"]), str(row.get("failed", 0)),
                  _num(row.get("steps_fraction", row.get("success"))),
                  _interval(row.get("steps_fraction_ci")),
                  _num(row.get("no_fall", row.get("success"))), _interval(row.get("no_fall_ci")))
    console.print(t)
    detail = result.get("success_levels_detail")
    if detail and result.get("failed", 0) < result["runs"]:  # all failed: no levels (notes)
        below = f"<{min(result['forces']):g}"  # None: not reached even at the smallest force
        t = Table(title=f"success levels (steps walked; Table 5.1): largest {label}")
        t.add_column("level")
        for d in detail:
            t.add_column(f"{d['level']:g}")
        t.add_row(label.split(" (")[0], *[below if d["force_n"] is None else
                             ("≥" if d["censored"] else "") + f"{d['force_n']:g}"
                             for d in detail])
        t.add_row("95 %", *["–".join(below if v is None else f"{v:g}" for v in d["force_ci"])
                            for d in detail])
        console.print(t)
    ranking = result.get("indicator_quality") or []
    if ranking:
        t = Table(title="indicator ranking (AUC of per-run spread, runs that fall vs not, "
                        "same force, by its lower 95 % bound; Spearman ρ of spread with force)")
        for col in ("rank", "indicator", "component", "section", "AUC", "lower", "pairs", "ρ"):
            t.add_column(col)
        for r in ranking[:RANKING_ROWS]:
            t.add_row(str(r["rank"]), escape(r["indicator"]), escape(str(r["component"])),
                      f"{r['section']:g}", _num(r["auc_within_force"]),
                      _num(r.get("auc_lower")), str(r["pairs_within_force"]),
                      _num(r["spearman_rho"]))
        console.print(t)
    for note in result.get("notes", []):
        console.print(escape(note))


def print_grid(result: dict[str, Any]) -> None:
    """Per (γ_l, γ_f): the success-level forces and the paired tests against open loop."""
    levels = [f"{x:g}" for x in result["levels"]]
    base = ", ".join(_num(result["open_loop"]["success_levels"][k], "g") for k in levels)
    t = Table(title=f"feedback gain grid in {escape(result['out'])}: success-level force, N "
                    f"(open loop: {base})")
    for col in ("γ_l", "γ_f", *[f"F@{k}" for k in levels], "McNemar p", "Δ steps", "95 %"):
        t.add_column(col)
    for p in result["pairs"]:
        t.add_row(f"{p['gamma_l']:g}", f"{p['gamma_f']:g}",
                  *[_num(p["success_levels"][k], "g") for k in levels],
                  _num(p["mcnemar_p"], ".3g"),
                  _num(p["steps_diff"], "+.3f"), _interval(p["steps_diff_ci"]))
    console.print(t)
    if result.get("runs") and result["failed"] == result["runs"]:
        console.print(f"every run of every sweep failed ({result['failed']} of {result['runs']}"
                      "): no success level or test; see each sweep's summary.json")


def print_pick(result: dict) -> None:
    """``pick``: each re-checked candidate, and the one written."""
    t = Table(title=f"{result['search']}: {result['duration_s']:g} s on "
                    f"{', '.join(result['engines'])}")
    for col in ("iteration", "particle", "search fitness", *result["engines"], "walks"):
        t.add_column(col)
    for c in result["candidates"]:
        cells = []
        for e in result["engines"]:
            w = c["recheck"][e]
            cells.append("failed" if w.get("failed") else f"{w['forward_m']:.3f} m" + (
                f", fell {w['fall_time_s']:.1f} s" if w["fell"] else ""))
        t.add_row(str(c["iteration"]), str(c["particle"]), f"{c['fitness']:.4f}", *cells,
                  "yes" if c["walks"] else "no")
    console.print(t)
    picked = result["picked"]
    console.print(f"wrote {escape(picked['file'])}" if picked else result["note"])


def print_startup(result: dict) -> None:
    """``search --task startup``: the best, then every posture before and after."""
    console.print(f"{result['out']}: {result['iterations']} iterations, best fitness "
                  f"{result['best_fitness']:.4f} -> {escape(result['best'])}")
    rep = result["postures"]
    t = Table(title=f"start-up from each posture, {rep['horizon_s']:g} s on {rep['backend']} "
                    f"({rep['gait']})")
    for col in ("posture", "before: forward", "before: fell", "after: forward", "after: fell"):
        t.add_column(col)
    for b, a in zip(rep["before"]["postures"], rep["after"]["postures"], strict=True):
        t.add_row(b["posture"], _fmt(b["forward_m"]), _fmt(b["fall_time_s"]) if b["fell"]
                  else "no", _fmt(a["forward_m"]), _fmt(a["fall_time_s"]) if a["fell"] else "no")
    console.print(t)
