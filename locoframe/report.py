"""``locoframe report DIR``: a self-contained report of a stability sweep folder.

Reads what a sweep wrote (``summary.json``, ``manifest.json``, ``spread.parquet``; a gain grid's
``grid.json`` where there is one) and writes

* ``DIR/report.html``: one file, no server and no network: the plots are PNGs embedded as
  base64 ``data:`` URIs, the style is inline;
* ``DIR/report.md``: the same text and tables, with the plots as ``DIR/report_files/*.png``.

Contents: the configuration and versions; the success curve (both measures, 95 % intervals);
the success-level table (Table 5.1); the spread of every indicator component against force at
each Poincaré section, with intervals (Figs. 5.4–5.7); the indicator ranking; the gain heat maps
(Figs. 5.10–5.12) and paired tests of a gain grid; the push log summary; the summary's notes.
``locoframe stability`` writes it at the end of every sweep.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
import os
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from pydantic import BaseModel

from locoframe.errors import ConfigError
from locoframe.execution.files import (
    StoreWriteError,
    read_json,
    read_table,
    refuse_links,
    remove_own,
    write_atomic,
)
from locoframe.execution.schemas import Manifest
from locoframe.experiments.records import GainGrid, SweepSummary
from locoframe.perturbation import level_label

#: Rows of the indicator ranking shown (all are in summary.json and indicator_quality.csv).
RANKING_ROWS = 25
#: The figures the report writes into report_files/ (the only files it deletes there).
FIGURES = r"(success|spread_.+|grid_.+)\.png"
#: Columns of spread.parquet the report plots.
SPREAD_COLUMNS = ("indicator", "component", "section", "force_n", "std", "std_lo", "std_hi")


def write_report(out: Path | str) -> dict[str, str]:
    """Write ``report.html`` and ``report.md`` for the sweep (or gain grid) folder ``out``."""
    out = Path(out)
    if out.is_dir():
        refuse_links(out, ("report_files",))
    grid = _read_json(out / "grid.json", GainGrid)
    summary = _read_json(out / "summary.json", SweepSummary)
    if summary is None and grid is None:
        raise ConfigError(f"{str(out)!r} has no summary.json (nor grid.json): not a folder "
                          "written by 'locoframe stability --out DIR'", field="dir")
    for folder in (out, out / "report_files"):
        if folder.is_dir() and not os.access(folder, os.W_OK | os.X_OK):
            raise ConfigError(f"cannot write the report into {str(folder)!r}: not writable "
                              "(a read-only folder?); report a writable copy of the folder",
                              field="dir")
    manifest = _read_json(out / "manifest.json", Manifest) or {}
    sections: list[_Section] = []
    if grid is not None:
        sections += _grid_sections(out, grid)
    if summary is not None:
        spread = (read_table(out / "spread.parquet", SPREAD_COLUMNS)
                  if os.path.lexists(out / "spread.parquet") else None)
        sections += _sweep_sections(summary, manifest, spread)
    title = f"locoframe stability report: {out.name}"
    files = out / "report_files"
    try:
        files.mkdir(exist_ok=True)
    except OSError as exc:
        raise StoreWriteError(files, exc) from None
    remove_own(files, FIGURES)
    html_doc = _html(title, sections)
    md_doc = _markdown(title, sections, files)
    write_atomic(out / "report.html", html_doc)
    write_atomic(out / "report.md", md_doc)
    return {"html": str(out / "report.html"), "md": str(out / "report.md")}


# -- content ---------------------------------------------------------------------------------
class _Section:
    """A heading, paragraphs, tables (header, rows) and figures (name, PNG bytes, caption)."""

    def __init__(self, title: str):
        self.title = title
        self.parts: list[tuple[str, Any]] = []

    def text(self, text: str) -> _Section:
        self.parts.append(("text", text))
        return self

    def table(self, header: list[str], rows: list[list[Any]]) -> _Section:
        self.parts.append(("table", (header, rows)))
        return self

    def figure(self, name: str, fig: Any, caption: str) -> _Section:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=90)
        plt.close(fig)
        self.parts.append(("figure", (name, buf.getvalue(), caption)))
        return self


def _fmt(v: Any, digits: int = 3) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def _ci(pair: Any, digits: int = 3) -> str:
    if not pair or all(x is None for x in pair):
        return "–"
    return f"[{_fmt(pair[0], digits)}, {_fmt(pair[1], digits)}]"


def _sweep_sections(summary: dict[str, Any], manifest: dict[str, Any],
                    spread: pd.DataFrame | None) -> list[_Section]:
    cfg = _Section("Configuration and versions")
    engine = manifest.get("engine") or {}
    rows = [["backend", f"{summary.get('backend')} {engine.get('engine_version') or ''}"],
            ["robot", summary.get("robot")],
            ["gait", f"{summary.get('gait')} ({_fmt(summary.get('gait_frequency_hz'))} Hz)"],
            ["controller", f"{summary.get('controller')} "
                           f"{json.dumps(summary.get('controller_params') or {})}"],
            ["push direction", summary.get("push_direction")],
            *_force_rows(summary),
            ["runs per level", summary.get("runs_per_level")],
            ["steps per run (half cycles)", summary.get("steps_per_run")],
            ["start-up, s", summary.get("start_s")], ["seed", summary.get("seed")],
            ["runs finished / failed", f"{summary.get('runs')} / {summary.get('failed')}"],
            ["locoframe", manifest.get("locoframe_version") or summary.get("locoframe_version")],
            ["engine settings", json.dumps(engine.get("settings", {}))],
            ["executor", f"{manifest.get('executor', '')} workers={manifest.get('workers', '')}"]]
    cfg.table(["", ""], [[k, _fmt(v)] for k, v in rows])

    succ = _Section("Success per force")
    succ.text("steps: mean fraction of the steps walked (a step is half a gait cycle after the "
              "start-up; the thesis' measure), 95 % bootstrap interval over runs. no fall: "
              "fraction of runs without a fall, 95 % Wilson interval. Failed runs (engine "
              "diverged) are counted apart.")
    weight = summary.get("force_unit") == "weight"
    label = level_label(summary)
    succ.table([*(["force (× M g)"] if weight else []), label, "runs", "failed", "falls",
                "steps", "steps 95 %", "no fall", "no fall 95 %"],
               [[*([_fmt(r["force_fraction"])] if weight else []), _fmt(r["force_n"]),
                 r["runs"], r["failed"], r.get("falls"), _fmt(r["steps_fraction"]),
                 _ci(r["steps_fraction_ci"]), _fmt(r["no_fall"]), _ci(r["no_fall_ci"])]
                for r in summary.get("success", [])])
    if summary.get("success"):
        succ.figure("success", _success_plot(summary), "success against force, 95 % intervals")

    lev = _Section("Success levels (Table 5.1)")
    lev.text("For each level: the largest force up to which the measure stays at or above it "
             "(the last force before its first dip below the level, in increasing force); the "
             "interval is the same rule on the interval bounds. ≥: the measure never fell below "
             "the level on the grid. 'anywhere': the largest force at which it is at or above "
             "the level at all (differs where the curve is not monotone).")
    both = zip(summary.get("success_levels_detail", []),
               summary.get("success_levels_no_fall_detail", []), strict=False)
    below = f"< {min(summary.get('forces') or [0]):g}"  # not reached at the smallest force

    def force(d: dict[str, Any]) -> str:
        if d["force_n"] is None:
            return below
        return ("≥ " if d["censored"] else "") + _fmt(d["force_n"])

    def interval(d: dict[str, Any]) -> str:
        return "[" + ", ".join(below if v is None else _fmt(v) for v in d["force_ci"]) + "]"

    lev.table(["level", f"steps: {label}", "95 %", "anywhere", f"no fall: {label}", "95 %"],
              [[_fmt(a["level"]), force(a), interval(a), _fmt(a["last_at_or_above"]),
                force(b), interval(b)] for a, b in both])

    ranking = _Section("Indicator ranking (§5.4.1)")
    ranking.text("Per indicator component and section: Spearman's ρ of the spread (std) with "
                 "force; AUC of the per-run spread separating runs that fall from runs that do "
                 "not, over pairs at the same force (0.5 = chance; the last step before a fall "
                 "left out); spread ratio = std at the largest force / at the smallest. Ranked "
                 "by the AUC's lower 95 % bound (which shrinks an AUC resting on few runs; "
                 "docs/stability.md §3), then the AUC, its number of pairs, ρ.")
    q = summary.get("indicator_quality", [])
    if not q:
        ranking.text("No indicator is ranked: no component has a fall-separation AUC or a "
                     "rank correlation with force" + (" (see the warning at the top)."
                                                      if summary.get("warning") else "."))
    else:
        ranking.table(["rank", "indicator", "component", "section", "AUC (within force)",
                       "lower bound", "pairs", "AUC (pooled)", "ρ", "levels", "spread ratio"],
                      [[r["rank"], r["indicator"], r["component"], _fmt(r["section"]),
                        _fmt(r["auc_within_force"]), _fmt(r.get("auc_lower")),
                        r["pairs_within_force"], _fmt(r["auc_pooled"]), _fmt(r["spearman_rho"]),
                        r["levels"], _fmt(r["spread_ratio"])] for r in q[:RANKING_ROWS]])
    if len(q) > RANKING_ROWS:
        ranking.text(f"{len(q) - RANKING_ROWS} more rows in indicator_quality.csv.")

    spreads = _Section("Spread against force (Figs. 5.4–5.7)")
    if spread is None or spread.empty:
        spreads.text("No spread table (no run produced samples).")
    else:
        spreads.text("std (ddof = 1) of each component over all runs of a force level at each "
                     "Poincaré section; bars: 95 % bootstrap interval over runs.")
        for name, df in spread.groupby("indicator", sort=True):
            spreads.figure(f"spread_{name}", _spread_plot(str(name), df), f"{name}")

    push = _Section("Pushes")
    push.text(f"Direction: {summary.get('push_direction')}. Per run: the number of pushes "
              "started and the time being pushed, until the run's end (a fall or the last "
              "cycle); at 0 N the same schedule runs with zero force.")
    push.table(["force (N)", "runs", "pushes per run", "pushed s per run"],
               [[_fmt(p["force_n"]), p["runs"], _fmt(p["pushes_per_run"]),
                 _fmt(p["push_s_per_run"])] for p in summary.get("pushes", [])])
    out = [cfg, succ, lev, ranking, spreads, push]
    if summary.get("warning"):
        out.insert(0, _Section("Warning").text(summary["warning"]))
    if summary.get("notes"):
        notes = _Section("Notes")
        for n in summary["notes"]:
            notes.text(n)
        out.append(notes)
    return out


def _force_rows(summary: dict[str, Any]) -> list[list[Any]]:
    """The configuration's force rows: newtons, and for a sweep in fractions of the weight
    the fractions and M g."""
    newtons = ", ".join(_fmt(f) for f in summary.get("forces", []))
    if summary.get("force_unit") != "weight":
        return [["forces, N", newtons]]
    return [["forces, × M g", ", ".join(_fmt(f) for f in summary["force_fractions"])],
            ["forces, N", newtons], ["weight M g, N", _fmt(summary.get("weight_n"), 4)]]


def _grid_sections(out: Path, grid: dict[str, Any]) -> list[_Section]:
    sec = _Section("Feedback gain grid (§5.5, Figs. 5.10–5.12)")
    sec.text("Success-level force (steps measure) per (γ_l, γ_f) pair, every pair on the same "
             "seeds and pushes as open loop. McNemar: exact two-sided test on the runs that "
             "fell in one and not the other; paired bootstrap: interval of the mean difference "
             "of the steps fraction, feedback − open loop, over the paired runs.")
    pairs = grid.get("pairs", [])
    gl = sorted({p["gamma_l"] for p in pairs})
    gf = sorted({p["gamma_f"] for p in pairs})
    for level in grid.get("levels", []):
        key = f"{level:g}"
        z = np.full((len(gl), len(gf)), np.nan)
        for p in pairs:
            v = p["success_levels"].get(key)
            z[gl.index(p["gamma_l"]), gf.index(p["gamma_f"])] = np.nan if v is None else v
        fig, ax = plt.subplots(figsize=(5, 3.6))
        im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(gf)), [f"{v:g}" for v in gf], fontsize=7, rotation=45)
        ax.set_yticks(range(len(gl)), [f"{v:g}" for v in gl], fontsize=7)
        ax.set_xlabel("γ_f")
        ax.set_ylabel("γ_l")
        open_loop = grid.get("open_loop", {}).get("success_levels", {}).get(key)
        ax.set_title(f"force at the {key} level (open loop: {_fmt(open_loop)} N)", fontsize=9)
        for i in range(len(gl)):
            for j in range(len(gf)):
                ax.text(j, i, _fmt(z[i, j], 2), ha="center", va="center", fontsize=6,
                        color="w")
        fig.colorbar(im, ax=ax, label="N")
        fig.tight_layout()
        sec.figure(f"grid_{key}", fig, f"maximum force for the {key} success level")
    sec.table(["γ_l", "γ_f", *[f"F@{lv:g}" for lv in grid.get("levels", [])], "McNemar p",
               "b (only open loop fell)", "c (only feedback fell)", "Δ steps", "Δ 95 %"],
              [[_fmt(p["gamma_l"]), _fmt(p["gamma_f"]),
                *[_fmt(p["success_levels"].get(f"{lv:g}")) for lv in grid.get("levels", [])],
                _fmt(p["mcnemar_p"]), p["only_open_loop_fell"], p["only_feedback_fell"],
                _fmt(p["steps_diff"]), _ci(p["steps_diff_ci"])] for p in pairs])
    return [sec]


# -- plots -----------------------------------------------------------------------------------
def _success_plot(summary: dict[str, Any]) -> Any:
    rows = summary["success"]
    f = np.array([r["force_n"] for r in rows], dtype=float)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for key, label, color in (("steps_fraction", "steps walked (mean fraction)", "C0"),
                              ("no_fall", "runs without a fall", "C1")):
        y = np.array([np.nan if r[key] is None else r[key] for r in rows], dtype=float)
        lo = np.array([np.nan if r[f"{key}_ci"][0] is None else r[f"{key}_ci"][0]
                       for r in rows], dtype=float)
        hi = np.array([np.nan if r[f"{key}_ci"][1] is None else r[f"{key}_ci"][1]
                       for r in rows], dtype=float)
        ax.plot(f, y, "o-", color=color, ms=3, label=label)
        ax.fill_between(f, lo, hi, color=color, alpha=0.2, lw=0)
    for level in (0.99, 0.95, 0.9, 0.8, 0.5, 0.25):
        ax.axhline(level, color="0.8", lw=0.6, zorder=0)
    ax.set_xlabel(level_label(summary))
    ax.set_ylabel("success")
    ax.set_ylim(-0.02, 1.05)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    return fig


def _spread_plot(name: str, df: pd.DataFrame) -> Any:
    comps = list(dict.fromkeys(df["component"]))
    ncol = min(4, len(comps))
    nrow = -(-len(comps) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.3 * ncol, 2.6 * nrow), squeeze=False)
    for ax in axes.flat[len(comps):]:
        ax.set_visible(False)
    for ax, comp in zip(axes.flat, comps, strict=False):
        d = df[df["component"] == comp]
        span = float(np.ptp(d["force_n"])) or 1.0
        for i, (section, g) in enumerate(d.groupby("section", sort=True)):
            g = g.sort_values("force_n")
            x = g["force_n"].to_numpy(dtype=float) + 0.006 * span * (i - 2.5)
            (line,) = ax.plot(x, g["std"].to_numpy(dtype=float), ".-", ms=4, lw=0.8,
                              label=f"{section:g}")
            ax.vlines(x, g["std_lo"].to_numpy(dtype=float), g["std_hi"].to_numpy(dtype=float),
                      color=line.get_color(), lw=0.6, alpha=0.7)
        if not np.isfinite(d["std"].to_numpy(dtype=float)).any():
            ax.text(0.5, 0.5, "no std (fewer than 2 finite samples;\ngait-frame x, y need "
                    "mid-stance records around them)", ha="center", va="center", fontsize=7,
                    transform=ax.transAxes)
        ax.set_title(f"{name}.{comp}", fontsize=9)
        ax.set_xlabel("force (N)", fontsize=8)
        ax.set_ylabel("std", fontsize=8)
        ax.tick_params(labelsize=7)
    axes.flat[0].legend(title="section", fontsize=6, title_fontsize=6)
    # tight_layout would draw the figure once more: about half the report's time
    fig.subplots_adjust(left=0.08 if ncol > 1 else 0.2, right=0.98, bottom=0.5 / (2.6 * nrow),
                        top=1 - 0.3 / (2.6 * nrow), wspace=0.35, hspace=0.55)
    return fig


# -- writers ---------------------------------------------------------------------------------
_STYLE = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;
color:#222}table{border-collapse:collapse;margin:0.6em 0;font-size:0.9em}td,th{border:1px solid
#ccc;padding:2px 8px;text-align:right}th{background:#f3f3f3}td:first-child{text-align:left}
figure{margin:1em 0}figcaption{font-size:0.85em;color:#555}img{max-width:100%}"""


def _html(title: str, sections: list[_Section]) -> str:
    e = html.escape
    body = [f"<h1>{e(title)}</h1>"]
    for sec in sections:
        body.append(f"<h2>{e(sec.title)}</h2>")
        for kind, part in sec.parts:
            if kind == "text":
                body.append(f"<p>{e(part)}</p>")
            elif kind == "table":
                header, rows = part
                head = "".join(f"<th>{e(str(h))}</th>" for h in header)
                cells = "".join("<tr>" + "".join(f"<td>{e(str(c))}</td>" for c in row)
                                + "</tr>" for row in rows)
                body.append(f"<table><tr>{head}</tr>{cells}</table>")
            else:
                name, png, caption = part
                data = base64.b64encode(png).decode()
                body.append(f'<figure><img alt="{e(name)}" src="data:image/png;base64,{data}">'
                            f"<figcaption>{e(caption)}</figcaption></figure>")
    return (f'<!DOCTYPE html><html><head><meta charset="utf-8"><title>{e(title)}</title>'
            f"<style>{_STYLE}</style></head><body>{''.join(body)}</body></html>\n")


def _markdown(title: str, sections: list[_Section], files: Path) -> str:
    lines = [f"# {title}", ""]
    for sec in sections:
        lines += [f"## {sec.title}", ""]
        for kind, part in sec.parts:
            if kind == "text":
                lines += [part, ""]
            elif kind == "table":
                header, rows = part
                cell = lambda c: str(c).replace("|", "\\|")  # noqa: E731
                lines.append("| " + " | ".join(cell(h) for h in header) + " |")
                lines.append("|" + "---|" * len(header))
                lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
                lines.append("")
            else:
                name, png, caption = part
                write_atomic(files / f"{name}.png", png)
                lines += [f"![{caption}]({files.name}/{name}.png)", ""]
    return "\n".join(lines)


def _read_json(path: Path, model: type[BaseModel]) -> Any:
    """``path``'s JSON, validated as ``model``; None if there is no such file."""
    return read_json(path, model) if os.path.lexists(path) else None
