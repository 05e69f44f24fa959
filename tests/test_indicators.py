"""Indicators on every installed backend during a walk: CoP = ZMP, CoP inside the hull of the
raw contact points, contacts on the soles, sensor CoP inside the loaded sensors, samples at the
six sections, gait frame."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from locoframe.analysis.poincare import SECTIONS
from locoframe.analysis.sampler import PoincareSampler
from locoframe.experiments.walk import run_walk, walk
from locoframe.registry import get_registry
from locoframe.session import Session, make_controller, make_indicators, resolve_gait

from .conftest import installed_backends

#: docs/physics.md §2.2–2.3: CoP = ZMP per sample within 1 mm with consistent differencing;
#: excluded (the documented exclusions): samples with F_z < 0.2 M g and samples within ±5 ms
#: of a change in the set of feet in contact.
COP_ZMP_TOL_M = 1e-3


def inside_hull(p: np.ndarray, pts: np.ndarray, tol: float) -> bool:
    """Whether the point ``p`` (2,) lies within ``tol`` of the convex hull of ``pts`` (k, 2),
    written out independently of :mod:`locoframe.analysis.support_polygon`: a line through two
    of the points with every point on one side of it bounds the hull, and ``p`` may not be more
    than ``tol`` beyond any such line (near a vertex that admits points a little farther than
    ``tol`` from the hull; the tolerances here are µm or less); collinear points (a segment)
    and a single point are compared by distance."""
    p = np.asarray(p, float)
    pts = np.unique(np.asarray(pts, float), axis=0)
    d = pts[:, None, :] - pts[None, :, :]
    i, j = np.unravel_index(np.argmax((d**2).sum(-1)), d.shape[:2])
    a, e = pts[i], pts[j] - pts[i]
    if not e.any():  # one point
        return bool(np.linalg.norm(p - a) <= tol)
    if np.all(np.abs(_cross(e, pts - a)) <= 1e-12 * np.linalg.norm(e)):  # a segment a -> a + e
        t = np.clip((p - a) @ e / (e @ e), 0.0, 1.0)
        return bool(np.linalg.norm(p - (a + t * e)) <= tol)
    for k, a in enumerate(pts):
        for b in pts[k + 1:]:
            e = b - a
            length = np.linalg.norm(e)
            side = _cross(e, pts - a) / length
            for sign in (1.0, -1.0):
                bounding = np.all(sign * side >= -1e-12)  # every point on this side
                if bounding and sign * _cross(e, p - a) / length < -tol:
                    return False
    return True


def _cross(e: np.ndarray, v: np.ndarray) -> np.ndarray:
    """z of e × v for 2-vectors v (..., 2): positive when v is to the left of e."""
    return e[0] * v[..., 1] - e[1] * v[..., 0]


class RecordingSampler(PoincareSampler):
    """Also keeps, per sample time, the raw contacts of the snapshot and each foot's link frame
    as ``link_pose`` reports it: the references the indicator values are checked against."""

    raw: dict[float, tuple]

    def on_step(self, t, backend, controller) -> None:
        if self._pending:
            c = backend.snapshot().contacts
            feet = {side: backend.link_pose(body) for side, (body, _) in self._feet.items()}
            self.raw[t] = (c.position.copy(), c.force.copy(), c.body.copy(), feet)
        super().on_step(t, backend, controller)


@pytest.fixture(scope="module", params=installed_backends())
def walk_samples(request, hoap2) -> tuple[str, pd.DataFrame, PoincareSampler]:
    backend = get_registry().get("backends", request.param)()
    backend.load(hoap2)
    _, gait = resolve_gait(hoap2, "gentle")  # walks on every engine (the starter does not)
    sampler = RecordingSampler(hoap2, backend, make_indicators(None), start_s=2.0)
    sampler.raw = {}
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


def test_cop_lies_in_the_hull_of_the_raw_contact_points(walk_samples) -> None:
    """The ``cop`` indicator (contact-wrench CoP on z = 0) lies in the convex hull of the
    contact points the engine reported (I8), by a half-plane test of its own.

    Bound, derived: with normal loads f_zj >= 0 the load-weighted mean of the points is in
    their hull; the wrench CoP p = Σ f_zj q_j / F_z − Σ z_j f_xy,j / F_z differs from it by
    at most Σ |z_j| |f_xy,j| / F_z (contact points off z = 0 carrying friction)."""
    _, df, sampler = walk_samples
    cop = _wide(df, "cop")
    checked = 0
    for t, (pos, force, _, _) in sampler.raw.items():
        fz = force[:, 2]
        if fz.sum() <= 0:
            continue
        assert fz.min() >= -1e-9 * fz.sum(), f"t = {t}: a pulling contact, f_z = {fz.min():.3g}"
        tol = (np.abs(pos[:, 2]) * np.hypot(force[:, 0], force[:, 1])).sum() / fz.sum() + 1e-12
        p = cop.loc[t, ["x", "y"]].to_numpy(float)
        assert inside_hull(p, pos[:, :2], tol), f"t = {t}: CoP {p} outside the contact hull"
        checked += 1
    assert checked > 30


def test_contacts_lie_on_the_soles(walk_samples, hoap2) -> None:
    """Every contact point lies on its foot's sole rectangle (robot spec: centre and size; the
    foot frame from ``link_pose``), the sole being the only part of the robot that touches.

    In the sole frame a point is (x, y, h), h its offset normal to the sole. Engines put the
    point up to a penetration depth off the surfaces along the world normal, which the foot's
    tilt θ turns into at most |h| tan θ <= |h| in the sole's plane: |x| <= a + |h|,
    |y| <= b + |h| (+ rounding). And a loaded sole sinks less than 1 mm into the floor on every
    engine (a sanity bound on the contact models: MuJoCo's solimp width is 1 mm)."""
    sink_m = 1e-3
    _, _, sampler = walk_samples
    names = sampler._feet
    for t, (pos, _, body, feet) in sampler.raw.items():
        assert set(body.tolist()) <= {b for b, _ in names.values()}, (t, body)
        for side, (link_body, foot) in names.items():
            link_pos, link_rot = feet[side]
            center = link_pos + link_rot @ np.asarray(foot.sole_center)
            local = (pos[body == link_body] - center) @ link_rot
            h = np.abs(local[:, 2])
            half = np.asarray(foot.sole_size) / 2
            assert np.all(np.abs(local[:, :2]) <= half + h[:, None] + 1e-12), (t, side, local)
            assert np.all(h <= sink_m), (t, side, h.max())


def test_sensor_cop_inside_the_loaded_sensors(walk_samples, hoap2) -> None:
    """The ``cop_sensors`` indicator lies in the hull of the sensors that carry load (I6),
    the sensors placed here from the robot spec and the feet's ``link_pose``, and their loads
    taken from the ``foot_loads`` indicator; half-plane test of its own."""
    _, df, sampler = walk_samples
    scop, loads = _wide(df, "cop_sensors"), _wide(df, "foot_loads")
    checked = 0
    for t, (_, _, _, feet) in sampler.raw.items():
        points = []
        for side, prefix in (("left", "l"), ("right", "r")):
            _, foot = sampler._feet[side]
            link_pos, link_rot = feet[side]
            for name, (sx, sy) in zip(("fl", "fr", "bl", "br"), foot.sensors, strict=True):
                if loads.loc[t, f"{prefix}_{name}"] > 0:
                    local = np.asarray(foot.sole_center) + np.array([sx, sy, 0.0])
                    points.append((link_pos + link_rot @ local)[:2])
        if not points:
            continue
        p = scop.loc[t, ["x", "y"]].to_numpy(float)
        assert inside_hull(p, np.array(points), 1e-9), f"t = {t}: sensor CoP {p} outside"
        checked += 1
    assert checked > 30


def test_fri_only_in_single_support(walk_samples, hoap2) -> None:
    _, df, _ = walk_samples
    fri = _wide(df, "fri")
    loads = _wide(df, "foot_loads")
    f_min = 1e-3 * hoap2.mass * 9.81
    left = loads[[c for c in loads if c.startswith("l_")]].sum(axis=1) > f_min
    right = loads[[c for c in loads if c.startswith("r_")]].sum(axis=1) > f_min
    double = left & right
    assert fri["x"][double].isna().all()
    assert (left ^ right).any()
    # the same 1e-3 M g load rule as the FRI indicator's stance test: defined whenever one foot
    # alone is loaded (the sensors carry the contacts' normal load, I6)
    assert fri["x"][left ^ right].notna().all()


def test_gait_frame_positions(walk_samples, hoap2) -> None:
    """In the gait frame the CoM stays between the footprints the frame is built from. Across:
    within half the left-right distance, which is |y| of each mid-stance sole in the frame at
    its own time. Along: the stance foot stays put while the frame moves at the mean speed, by
    half a stride per step, so |x| stays within half a stride (same-foot footprints) plus half
    a sole; x does not grow with the distance walked (the frame follows)."""
    _, df, sampler = walk_samples
    frame = sampler.gait_frame()
    assert frame is not None
    com = df[(df["indicator"] == "com")].pivot_table(index="time", columns="component",
                                                     values="value").dropna()
    assert len(com) > 10
    records = sampler.midstance["left"] + sampler.midstance["right"]
    local = frame.transform([t for t, _ in records], np.array([p for _, p in records]))
    across = np.nanmin(np.abs(local[:, 1]))
    stride = max(np.linalg.norm(np.diff([p for _, p in sampler.midstance[side]], axis=0),
                                axis=1).max() for side in ("left", "right"))
    along = stride / 2 + hoap2.foot("left").sole_size[0] / 2
    assert com["y"].abs().max() < across, (com["y"].abs().max(), across)
    assert com["x"].abs().max() < along, (com["x"].abs().max(), along)


@pytest.mark.parametrize("backend", installed_backends())
def test_walk_out_writes_table_record_and_plots(tmp_path, backend) -> None:
    s = Session(backend, "hoap2")
    out = tmp_path / "run"
    summary = walk(s, controller="sine", gait=None, duration_s=7.0, seed=1, out=out,
                     indicators=["cop", "zmp", "foot_loads"], sample_after_s=2.0)
    df = pd.read_parquet(out / "samples.parquet")
    assert {"run", "time", "cycle", "section", "indicator", "component", "value"} <= set(df)
    assert set(df["indicator"]) == {"cop", "zmp", "foot_loads"}
    record = json.loads((out / "run.json").read_text())
    assert record["summary"]["forward_m"] == summary["forward_m"]
    assert record["config"]["seed"] == 1 and record["versions"]["engine"]
    assert {"std", "n"} <= set(record["spread"][0])
    assert (out / "plots" / "cop.png").is_file()


@pytest.mark.parametrize("backend_name", installed_backends())
def test_phase_from_foot_contacts_when_the_controller_has_none(hoap2, backend_name) -> None:
    """A controller without a gait phase: the sampler takes it from foot touch-downs, and the
    convention holds (the left foot carries most of the load at 0.25, the right at 0.75)."""
    from locoframe.controllers.sine import SineController

    class NoPhase(SineController):
        name = "no_phase"

        def phase(self) -> float:
            return float("nan")

    backend = get_registry().get("backends", backend_name)()
    backend.load(hoap2)
    _, gait = resolve_gait(hoap2, "gentle")  # walks on every engine (the starter does not)
    sampler = PoincareSampler(hoap2, backend, make_indicators(["foot_loads"]), start_s=3.0)
    run_walk(backend, hoap2, NoPhase({"gait": gait}), gait="gentle", duration_s=12.0, seed=0,
             observers=[sampler])
    df = sampler.table()
    assert set(df["section"]) == set(SECTIONS)
    loads = df.pivot_table(index=["time", "section"], columns="component", values="value")
    left = loads[[c for c in loads if c.startswith("l_")]].sum(axis=1)
    right = loads[[c for c in loads if c.startswith("r_")]].sum(axis=1)
    share = (left / (left + right)).groupby(level="section").mean()
    assert share[0.25] > 0.5 and share[0.75] < 0.5, share
