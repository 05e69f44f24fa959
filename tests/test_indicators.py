"""Indicators on every installed backend during a walk: CoP = ZMP, CoP inside the support
polygon, sensor CoP inside the sensor rectangle, samples at the six sections, gait frame."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from locoframe.analysis.poincare import SECTIONS
from locoframe.analysis.sampler import PoincareSampler
from locoframe.analysis.support_polygon import convex_hull, signed_distance
from locoframe.experiments.walk import run_walk
from locoframe.indicators.points import foot_sensor_loads, sensor_world
from locoframe.registry import get_registry
from locoframe.session import Session, make_controller, make_indicators, resolve_gait

from .conftest import installed_backends

#: ERRATA §2: CoP = ZMP per sample within 1 mm with consistent differencing; excluded (the
#: documented exclusions): samples with F_z < 0.2 M g and samples within ±5 ms of a change in
#: the set of feet in contact.
COP_ZMP_TOL_M = 1e-3


class CheckingSampler(PoincareSampler):
    """Also records, per sample, the signed distance of the sensor CoP to the hull of the
    sensors that carry load (positive inside)."""

    sensor_checks: list[float]

    def on_step(self, t, backend, controller) -> None:
        if self._pending:
            snap = backend.snapshot()
            points, loads = [], []
            for side in ("left", "right"):
                body, foot = self._feet[side]
                w = foot_sensor_loads(snap, body, foot)
                p = sensor_world(snap, body, foot)[2][:, :2]
                points.append(p[w > 0])
                loads.append(w[w > 0])
            pts, w = np.concatenate(points), np.concatenate(loads)
            if w.sum() > 0:
                hull = convex_hull(pts)
                p = (pts * w[:, None]).sum(0) / w.sum()
                self.sensor_checks.append(signed_distance(p, hull) if len(hull) > 2 else 0.0)
        super().on_step(t, backend, controller)


@pytest.fixture(scope="module", params=installed_backends())
def walk_samples(request, hoap2) -> tuple[str, pd.DataFrame, PoincareSampler]:
    backend = get_registry().get("backends", request.param)()
    backend.load(hoap2)
    _, gait = resolve_gait(hoap2, "gentle")  # walks on every engine (the starter does not)
    sampler = CheckingSampler(hoap2, backend, make_indicators(None), start_s=2.0)
    sampler.sensor_checks = []
    run_walk(backend, hoap2, make_controller("sine", hoap2, gait), gait="gentle",
             duration_s=8.0, seed=0, observers=[sampler])
    return request.param, sampler.table(), sampler


def _wide(df: pd.DataFrame, name: str) -> pd.DataFrame:
    d = df[df["indicator"] == name]
    return d.pivot_table(index="time", columns="component", values="world_value")


def test_samples_fall_at_the_six_sections(walk_samples) -> None:
    _, df, _ = walk_samples
    assert set(df["section"].unique()) == set(SECTIONS)
    per_cycle = df[df["indicator"] == "com"].groupby("cycle")["section"].nunique()
    assert (per_cycle.iloc[1:-1] == 6).all()  # whole cycles carry all six
    assert df["time"].min() >= 2.0


def test_cop_equals_zmp_during_walk(walk_samples, hoap2) -> None:
    _, df, _ = walk_samples
    cop, zmp = _wide(df, "cop"), _wide(df, "zmp")
    loads = _wide(df, "foot_loads").sum(axis=1)
    changed = df.groupby("time")["contact_change"].any()
    keep = (loads >= 0.2 * hoap2.mass * 9.81) & ~changed
    err = np.hypot(cop["x"] - zmp["x"], cop["y"] - zmp["y"])[keep]
    assert keep.sum() >= 10, f"only {keep.sum()} of {len(keep)} samples left after exclusions"
    assert err.max() <= COP_ZMP_TOL_M, f"max |CoP − ZMP| = {err.max():.3g} m"


def test_cop_never_leaves_the_support_polygon(walk_samples) -> None:
    _, df, _ = walk_samples
    margin = _wide(df, "support_margin")["cop"].dropna()
    assert len(margin) > 30 and margin.min() >= -1e-9


def test_sensor_cop_inside_the_sensor_rectangles(walk_samples) -> None:
    """The sensor CoP is a convex combination of the loaded sensors: inside their hull."""
    _, _, sampler = walk_samples
    assert len(sampler.sensor_checks) > 30
    assert min(sampler.sensor_checks) >= -1e-9


def test_fri_only_in_single_support(walk_samples, hoap2) -> None:
    _, df, _ = walk_samples
    fri = _wide(df, "fri")
    loads = _wide(df, "foot_loads")
    f_min = 1e-3 * hoap2.mass * 9.81
    left = loads[[c for c in loads if c.startswith("l_")]].sum(axis=1) > f_min
    right = loads[[c for c in loads if c.startswith("r_")]].sum(axis=1) > f_min
    double = left & right
    assert fri["x"][double].isna().all()
    assert fri["x"][left ^ right].notna().mean() > 0.8


def test_gait_frame_positions(walk_samples) -> None:
    """In the gait frame the CoM sways about y = 0 and stays near x = 0 (the frame follows)."""
    _, df, sampler = walk_samples
    assert sampler.gait_frame() is not None
    com = df[(df["indicator"] == "com")].pivot_table(index="time", columns="component",
                                                     values="value").dropna()
    assert len(com) > 10
    assert abs(com["y"].mean()) < 0.02 and com["x"].abs().max() < 0.1


def test_walk_out_writes_table_record_and_plots(tmp_path) -> None:
    s = Session("mujoco", "hoap2")
    out = tmp_path / "run"
    summary = s.walk(controller="sine", gait=None, duration_s=7.0, seed=1, out=out,
                     indicators=["cop", "zmp", "foot_loads"], sample_after_s=2.0)
    df = pd.read_parquet(out / "samples.parquet")
    assert {"run", "time", "cycle", "section", "indicator", "component", "value"} <= set(df)
    assert set(df["indicator"]) == {"cop", "zmp", "foot_loads"}
    record = json.loads((out / "run.json").read_text())
    assert record["summary"]["forward_m"] == summary["forward_m"]
    assert record["config"]["seed"] == 1 and record["versions"]["engine"]
    assert {"std", "n"} <= set(record["spread"][0])
    assert (out / "plots" / "cop.png").is_file()


def test_phase_from_foot_contacts_when_the_controller_has_none(hoap2) -> None:
    """A controller without a gait phase: the sampler takes it from foot touch-downs, and the
    convention holds (the left foot carries the load at 0.25, the right at 0.75)."""
    from locoframe.controllers.sine import SineController

    class NoPhase(SineController):
        name = "no_phase"

        def phase(self) -> float:
            return float("nan")

    backend = get_registry().get("backends", "mujoco")()
    backend.load(hoap2)
    _, gait = resolve_gait(hoap2, None)
    sampler = PoincareSampler(hoap2, backend, make_indicators(["foot_loads"]), start_s=3.0)
    run_walk(backend, hoap2, NoPhase({"gait": gait}), gait="starter", duration_s=12.0, seed=0,
             observers=[sampler])
    df = sampler.table()
    assert set(df["section"]) == set(SECTIONS)
    loads = df.pivot_table(index=["time", "section"], columns="component", values="value")
    left = loads[[c for c in loads if c.startswith("l_")]].sum(axis=1)
    right = loads[[c for c in loads if c.startswith("r_")]].sum(axis=1)
    share = (left / (left + right)).groupby(level="section").mean()
    assert share[0.25] > 0.6 and share[0.75] < 0.4, share
