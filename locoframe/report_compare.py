"""Several stability sweeps side by side: ``locoframe report A B … --out C``.

Typically the same experiment on each engine, with each engine's own gait and with the shared
robust gait. From each folder's ``summary.json`` (written by ``locoframe stability``, also part
way through: rerun the command or ``locoframe report DIR`` to refresh it) the comparison puts
together:

* the sweeps' configurations, with a warning for every setting in which they differ besides the
  engine, gait and controller (a comparison across force grids, cycles or push directions is of
  different experiments);
* the success-level tables (Table 5.1) of both measures, one column per sweep;
* the success curves (steps walked, runs without a fall) against force, overlaid;
* the indicator rankings (§5.4.1), one column per sweep, and the components in every sweep's
  top ``TOP`` (those that reflect the loss of stability on every engine).

It writes ``comparison.html``, ``comparison.md`` (figures in ``comparison_files/``) and
``comparison.json``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from locoframe.errors import ConfigError
from locoframe.execution.files import StoreWriteError, refuse_links, write_atomic
from locoframe.experiments.records import SweepSummary
from locoframe.perturbation import level_label
from locoframe.report import _fmt, _html, _markdown, _read_json, _Section

TOP = 10
#: settings that must agree for the sweeps to be one experiment on several engines/gaits
SAME = ("robot", "forces", "runs_per_level", "cycles", "start_s", "push_direction", "seed",
        "perturbation", "fixed_perturbations")
#: what a summary without the key means (written before the key existed: a push sweep)
_ABSENT = {"perturbation": "push", "fixed_perturbations": {}}


def load_sweeps(dirs: list[Path]) -> list[dict[str, Any]]:
    """Each folder's summary.json, with a unique ``label`` (engine · gait · controller)."""
    if len(dirs) < 2:
        raise ConfigError(f"give two or more sweep folders to compare, got {len(dirs)}",
                          field="dir")
    sweeps = []
    for d in dirs:
        s = _read_json(d / "summary.json", SweepSummary)
        if s is None:
            raise ConfigError("no summary.json: not a folder written by 'locoframe stability "
                              "--out DIR' (or a gain grid's top folder)", file=str(d),
                              field="dir")
        sweeps.append(s)
    labels = [f"{s['backend']} · {s['gait']} · {s['controller']}" for s in sweeps]
    for i, (s, d) in enumerate(zip(sweeps, dirs, strict=True)):
        s["label"] = labels[i] if labels.count(labels[i]) == 1 else f"{labels[i]} ({d.name})"
    return sweeps


def compare(sweeps: list[dict[str, Any]], top: int = TOP) -> dict[str, Any]:
    """The side-by-side tables as data (``comparison.json``)."""
    differ = [k for k in SAME if len({json.dumps(s.get(k, _ABSENT.get(k))) for s in sweeps}) > 1]
    levels = list(sweeps[0].get("success_levels", {}))
    tables = {}
    for measure, key in (("steps", "success_levels_detail"),
                         ("no_fall", "success_levels_no_fall_detail")):
        tables[measure] = {level: {s["label"]: _level(s, key, level) for s in sweeps}
                           for level in levels}
    rankings = {s["label"]: [_component(r) for r in s.get("indicator_quality", [])[:top]]
                for s in sweeps}
    tops = [{(r["indicator"], r["component"], r["section"]) for r in s.get(
        "indicator_quality", [])[:top]} for s in sweeps]
    common = sorted(set.intersection(*tops)) if tops else []
    return {"sweeps": [_describe(s) for s in sweeps], "differ": differ,
            "success_levels": tables, "rankings": rankings, "top": top,
            "top_in_every_sweep": [{"indicator": i, "component": c, "section": sec}
                                   for i, c, sec in common]}


def write_comparison(dirs: list[Path | str], out: Path | str, top: int = TOP) -> dict[str, str]:
    """Write comparison.html, .md and .json for the sweep folders ``dirs`` into ``out``."""
    paths = [Path(d) for d in dirs]
    sweeps = load_sweeps(paths)
    data = compare(sweeps, top)
    out = Path(out)
    if out.is_dir():
        refuse_links(out, ("comparison_files",))
    sections = _sections(sweeps, data)
    files = out / "comparison_files"
    try:
        files.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StoreWriteError(files, exc) from None
    title = "locoframe stability comparison: " + ", ".join(p.name for p in paths)
    write_atomic(out / "comparison.html", _html(title, sections))
    write_atomic(out / "comparison.md", _markdown(title, sections, files))
    write_atomic(out / "comparison.json", json.dumps(data, indent=2))
    return {"html": str(out / "comparison.html"), "md": str(out / "comparison.md"),
            "json": str(out / "comparison.json")}


def _describe(s: dict[str, Any]) -> dict[str, Any]:
    keys = ("label", "out", "backend", "engine_version", "robot", "gait", "gait_frequency_hz",
            "controller", "controller_params", "runs", "failed", *SAME)
    return {k: s.get(k) for k in keys}


def _level(s: dict[str, Any], key: str, level: str) -> dict[str, Any] | None:
    for d in s.get(key, []):
        if f"{d['level']:g}" == f"{float(level):g}":
            return {"force_n": d["force_n"], "force_ci": d["force_ci"],
                    "censored": d["censored"]}
    return None


def _component(r: dict[str, Any]) -> dict[str, Any]:
    return {"indicator": r["indicator"], "component": r["component"], "section": r["section"],
            "auc_within_force": r.get("auc_within_force"), "spearman_rho": r.get("spearman_rho")}


def _force(d: dict[str, Any] | None, smallest: float) -> str:
    if d is None:
        return "–"
    if d["force_n"] is None:
        return f"< {smallest:g}"
    lo, hi = (f"< {smallest:g}" if v is None else _fmt(v) for v in d["force_ci"])
    return ("≥ " if d["censored"] else "") + f"{_fmt(d['force_n'])} [{lo}, {hi}]"


def _sections(sweeps: list[dict[str, Any]], data: dict[str, Any]) -> list[_Section]:
    labels = [s["label"] for s in sweeps]
    level = level_label(sweeps[0])
    cfg = _Section("Sweeps")
    cfg.table(["sweep", "engine", "gait", "controller", "runs / failed", f"levels: {level}",
               "push", "folder"],
              [[s["label"], f"{s['backend']} {s.get('engine_version') or ''}",
                f"{s['gait']} ({_fmt(s.get('gait_frequency_hz'))} Hz)",
                f"{s['controller']} {json.dumps(s.get('controller_params') or {})}",
                f"{s.get('runs')} / {s.get('failed')}", _forces(s.get("forces", [])),
                s.get("push_direction"), s.get("out")] for s in sweeps])
    if data["differ"]:
        cfg.text("Warning: the sweeps differ in " + ", ".join(data["differ"]) + "; they are "
                 "not the same experiment, compare with care.")
    smallest = min(min(s.get("forces") or [0.0]) for s in sweeps)
    out = [cfg]
    for measure, title in (("steps", "mean fraction of the steps walked (the thesis' measure)"),
                           ("no_fall", "fraction of runs without a fall")):
        sec = _Section(f"Success levels, {title} (Table 5.1)")
        sec.text(f"{level[0].upper()}{level[1:]} up to which the measure stays at or above "
                 "the level, with the 95 % "
                 "interval from the same rule on the interval bounds; ≥: never below the level "
                 "on the grid (docs/stability.md §2).")
        sec.table(["level", *labels],
                  [[level, *(_force(row[lab], smallest) for lab in labels)]
                   for level, row in data["success_levels"][measure].items()])
        out.append(sec)
    curves = _Section("Success against force")
    curves.figure("success", _curves(sweeps), "both measures per sweep, 95 % intervals")
    out.append(curves)
    rank = _Section(f"Indicator rankings, top {data['top']} (§5.4.1)")
    rank.text("Each sweep's ranking (by the AUC separating runs that fall from runs that do not, "
              "at the same force; then ρ of the spread with force): indicator.component @ "
              "section (AUC).")
    rows = []
    for i in range(data["top"]):
        row = [i + 1]
        for lab in labels:
            r = data["rankings"][lab]
            row.append(f"{r[i]['indicator']}.{r[i]['component']} @ {_fmt(r[i]['section'])} "
                       f"({_fmt(r[i]['auc_within_force'])})" if i < len(r) else "–")
        rows.append(row)
    rank.table(["rank", *labels], rows)
    common = data["top_in_every_sweep"]
    rank.text("In every sweep's top: " + (", ".join(
        f"{c['indicator']}.{c['component']} @ {_fmt(c['section'])}" for c in common)
        if common else "none") + ".")
    out.append(rank)
    return out


def _forces(forces: list[float]) -> str:
    if len(forces) > 4:
        return f"{_fmt(forces[0])} … {_fmt(forces[-1])} ({len(forces)} levels)"
    return ", ".join(_fmt(f) for f in forces)


def _curves(sweeps: list[dict[str, Any]]) -> Any:
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), sharey=True)
    for ax, key, title in ((axes[0], "steps_fraction", "steps walked (mean fraction)"),
                           (axes[1], "no_fall", "runs without a fall")):
        for i, s in enumerate(sweeps):
            rows = s.get("success", [])
            f = np.array([r["force_n"] for r in rows], dtype=float)
            y, lo, hi = (np.array([np.nan if v is None else v for v in col], dtype=float)
                         for col in ([r[key] for r in rows], [r[f"{key}_ci"][0] for r in rows],
                                     [r[f"{key}_ci"][1] for r in rows]))
            ax.plot(f, y, "o-", ms=2.5, color=f"C{i}", label=s["label"])
            ax.fill_between(f, lo, hi, color=f"C{i}", alpha=0.15, lw=0)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(level_label(sweeps[0]))
        ax.set_ylim(-0.02, 1.05)
    axes[0].set_ylabel("success")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig

