"""Human-readable tables for the command line (rich)."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

console = Console(width=None if Console().is_terminal else 120)


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return escape("[" + ", ".join(_fmt(x) for x in v) + "]")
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


def print_summary(command: str, result: dict[str, Any]) -> None:
    """A key/value table; ``check`` gets one row per identity."""
    if command == "check":
        t = Table(title=f"check: {result['backend']} / {result['robot']}")
        for col in ("identity", "statistic", "value", "bound", "samples", "passed"):
            t.add_column(col)
        for name, c in result["checks"].items():
            bound = ("> " if c["must_exceed"] else "<= ") + f"{c['bound']:.3g}"
            t.add_row(name, f"{c['statistic']} {c['field']}", f"{c['value']:.3g}", bound,
                      str(c["samples"]), "yes" if c["passed"] else "NO")
        console.print(t)
        console.print("passed" if result["passed"] else "FAILED")
        return
    if command == "stability":
        t = Table(title=f"stability: {result['runs']} runs in {escape(result['out'])}")
        for col in ("force (N)", "runs", "failed", "success (no fall)"):
            t.add_column(col)
        for row in result["success"]:
            ok = row.get("success")
            t.add_row(f"{row['force_n']:g}", str(row["runs"]), str(row.get("failed", 0)),
                      "—" if ok is None else f"{ok:.2f}")
        console.print(t)
        for note in result.get("notes", []):
            console.print(escape(note))
        return
    if command == "transfer":
        print_transfer(result)
        return
    t = Table(title=command)
    t.add_column("key")
    t.add_column("value")
    for k, v in result.items():
        if k != "engine":
            t.add_row(k, _fmt(v))
    engine = result.get("engine")
    if engine:
        t.add_row("engine", f"{engine['backend']} {engine['engine_version']}")
    console.print(t)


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
