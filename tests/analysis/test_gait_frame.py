"""Gait reference frame (docs/physics.md §3.4) on synthetic walks with closed-form footprints."""

from __future__ import annotations

import numpy as np
import pytest

from locoframe.analysis.gait_frame import GaitFrame, midstance_records
from locoframe.errors import ConfigError

PERIOD = 1.0  # s
STEP = 0.1  # step length s, m; stride 2s
HALF_WIDTH = 0.05  # m
DT = 1e-3


def _foot_x(phase_total: np.ndarray, offset: float) -> np.ndarray:
    """Foot x for a foot planted during [offset, offset + 0.5) of each cycle, swinging otherwise.

    ``phase_total`` is t/T. The foot planted in cycle n sits at 2s(n + offset); during the swing it
    moves linearly to its next footprint.
    """
    u = phase_total - offset  # stance for frac(u) < 0.5
    n, frac = np.floor(u), u - np.floor(u)
    swing = np.clip((frac - 0.5) / 0.5, 0.0, 1.0)
    return 2 * STEP * (n + offset + swing)


def _straight_walk() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Times (n,), phase (n,), left and right sole centres (n, 2) of a symmetric straight walk."""
    t = np.arange(round(6.0 / DT) + 1) * DT
    tau = t / PERIOD
    left = np.stack([_foot_x(tau, 0.0), np.full_like(t, HALF_WIDTH)], axis=1)
    right = np.stack([_foot_x(tau, 0.5), np.full_like(t, -HALF_WIDTH)], axis=1)
    return t, np.mod(tau, 1.0), left, right


def _rotate(xy: np.ndarray, deg: float, shift: np.ndarray) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return xy[..., :2] @ np.array([[c, s], [-s, c]]) + shift


def test_midstance_records_closed_form() -> None:
    rec = midstance_records(*_straight_walk())
    np.testing.assert_allclose(rec.times_left, (np.arange(6) + 0.25) * PERIOD, atol=1e-9)
    np.testing.assert_allclose(rec.times_right, (np.arange(6) + 0.75) * PERIOD, atol=1e-9)
    np.testing.assert_allclose(rec.left_xy[:, 0], 2 * STEP * np.arange(6), atol=1e-12)
    np.testing.assert_allclose(rec.right_xy[:, 0], 2 * STEP * (np.arange(6) + 0.5), atol=1e-12)
    np.testing.assert_allclose(rec.left_xy[:, 1], HALF_WIDTH)
    np.testing.assert_allclose(rec.right_xy[:, 1], -HALF_WIDTH)


def test_straight_walk_origin_moves_at_constant_speed() -> None:
    frame = GaitFrame.from_midstance(*midstance_records(*_straight_walk()))
    t = np.linspace(0.8, 5.2, 301)
    ref, x_hat, y_hat = frame.origin_and_axes(t)
    np.testing.assert_allclose(ref[:, 0], 2 * STEP * (t / PERIOD - 0.25), atol=1e-9)
    np.testing.assert_allclose(ref[:, 1], 0.0, atol=1e-12)
    np.testing.assert_allclose(x_hat, np.tile([1.0, 0.0], (len(t), 1)), atol=1e-12)
    np.testing.assert_allclose(y_hat, np.tile([0.0, 1.0], (len(t), 1)), atol=1e-12)


def test_straight_walk_transform_removes_travel() -> None:
    frame = GaitFrame.from_midstance(*midstance_records(*_straight_walk()))
    t = np.linspace(1.0, 5.0, 101)
    body = np.stack([0.01 + 0 * t, 0.02 * np.sin(2 * np.pi * t), 0.3 + 0 * t], axis=1)
    world = body + np.stack([2 * STEP * (t / PERIOD - 0.25), 0 * t, 0 * t], axis=1)
    np.testing.assert_allclose(frame.transform(t, world), body, atol=1e-9)
    np.testing.assert_allclose(frame.transform(t, world[:, :2]), body[:, :2], atol=1e-9)


def test_rotated_walk_gives_same_body_coordinates() -> None:
    t, phase, left, right = _straight_walk()
    shift = np.array([1.5, -2.0])
    frame = GaitFrame.from_midstance(*midstance_records(t, phase, left, right))
    rotated = GaitFrame.from_midstance(
        *midstance_records(t, phase, _rotate(left, 30.0, shift), _rotate(right, 30.0, shift))
    )
    rng = np.random.default_rng(30)
    ts = rng.uniform(0.0, 6.0, 200)
    pts = np.column_stack([rng.uniform(-1.0, 1.5, (200, 2)), rng.uniform(0.0, 0.5, 200)])
    pts_rot = np.column_stack([_rotate(pts, 30.0, shift), pts[:, 2]])
    want = frame.transform(ts, pts)
    got = rotated.transform(ts, pts_rot)
    assert np.any(np.isfinite(want[:, 0])) and np.any(np.isnan(want[:, 0]))
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    np.testing.assert_allclose(got, want, atol=1e-9)
    _, x_hat, _ = rotated.origin_and_axes(np.array([3.0]))
    np.testing.assert_allclose(x_hat[0], [np.cos(np.radians(30)), np.sin(np.radians(30))])


def test_outside_recorded_span_is_nan() -> None:
    frame = GaitFrame.from_midstance(*midstance_records(*_straight_walk()))
    out = frame.transform([0.74, 0.76, 5.24, 5.26], np.zeros((4, 3)))
    assert np.all(np.isnan(out[[0, 3]]))
    assert np.all(np.isfinite(out[[1, 2]]))


def test_rejects_unsorted_records() -> None:
    with pytest.raises(ConfigError, match="increasing"):
        GaitFrame.from_midstance([1.0, 0.0], np.zeros((2, 2)), [0.0], np.zeros((1, 2)))
