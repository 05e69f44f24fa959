"""Support polygon and signed distance against closed forms and brute-force references."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.analysis.support_polygon import (
    convex_hull,
    signed_distance,
    signed_distances,
    support_polygon,
)

UNIT_SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def _seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Reference point-to-segment distance, scalar code."""
    e = b - a
    L2 = float(e @ e)
    t = 0.0 if L2 == 0.0 else min(1.0, max(0.0, float((p - a) @ e) / L2))
    return float(np.linalg.norm(p - (a + t * e)))


def _inside(p: np.ndarray, poly: np.ndarray) -> bool:
    """Reference ray-casting point-in-polygon test (orientation-free)."""
    x, y = p
    inside = False
    for (x1, y1), (x2, y2) in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def _ref_signed(p: np.ndarray, poly: np.ndarray) -> float:
    """Brute-force signed distance: ± min distance to the boundary segments."""
    d = min(_seg_dist(p, a, b) for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True))
    return d if len(poly) >= 3 and _inside(p, poly) else -d


def _ref_hull_vertices(pts: np.ndarray) -> set[tuple[float, float]]:
    """O(n³) hull: (i, j) is a hull edge iff every other point is strictly to its left."""
    verts = set()
    for i, a in enumerate(pts):
        for j, b in enumerate(pts):
            if i == j:
                continue
            others = np.delete(pts, [i, j], axis=0)
            cross = (b[0] - a[0]) * (others[:, 1] - a[1]) - (b[1] - a[1]) * (others[:, 0] - a[0])
            if np.all(cross > 0):
                verts |= {tuple(a), tuple(b)}
    return verts


def _random_convex(rng: np.random.Generator) -> np.ndarray:
    """A random CCW convex polygon: points on a random ellipse at sorted random angles."""
    n = int(rng.integers(3, 12))
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    rx, ry = rng.uniform(0.05, 0.3, 2)
    c = rng.uniform(-1, 1, 2)
    return c + np.stack([rx * np.cos(ang), ry * np.sin(ang)], axis=1)


def test_unit_square_closed_forms() -> None:
    assert signed_distance([0.5, 0.5], UNIT_SQUARE) == pytest.approx(0.5)
    assert signed_distance([2.0, 2.0], UNIT_SQUARE) == pytest.approx(-math.sqrt(2.0))
    assert signed_distance([0.5, -0.25], UNIT_SQUARE) == pytest.approx(-0.25)
    assert signed_distance([0.9, 0.5], UNIT_SQUARE) == pytest.approx(0.1)
    assert signed_distance([1.0, 0.3], UNIT_SQUARE) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("corner", [(0, 0), (1, 0), (1, 1), (0, 1)])
def test_outside_near_corner_is_euclidean(corner: tuple[int, int]) -> None:
    rng = np.random.default_rng(1)
    c = np.array(corner, dtype=float)
    outward = np.where(c > 0.5, 1.0, -1.0)
    for _ in range(50):
        p = c + outward * rng.uniform(1e-4, 0.2, 2)  # in the corner's outer quadrant
        assert signed_distance(p, UNIT_SQUARE) == pytest.approx(-np.linalg.norm(p - c), rel=1e-12)


def test_random_convex_polygons_match_brute_force() -> None:
    rng = np.random.default_rng(2)
    for _ in range(30):
        poly = _random_convex(rng)
        hull = convex_hull(poly)
        assert len(hull) == len(poly)
        pts = poly.mean(axis=0) + rng.uniform(-0.5, 0.5, (40, 2))
        got = signed_distances(pts, hull)
        want = np.array([_ref_signed(p, poly) for p in pts])
        np.testing.assert_allclose(got, want, atol=1e-12)


def test_hull_of_random_points_matches_brute_force() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        pts = rng.normal(size=(int(rng.integers(3, 25)), 2))
        hull = convex_hull(pts)
        assert {tuple(v) for v in hull} == _ref_hull_vertices(pts)
        e = np.roll(hull, -1, axis=0) - hull
        turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
        assert np.all(turn > 0)  # strictly convex, counter-clockwise
        assert np.all(signed_distances(pts, hull) >= -1e-12)


def test_collinear_and_duplicate_points_dropped() -> None:
    pts = np.array(
        [[0, 0], [0.5, 0], [1, 0], [1, 0.5], [1, 1], [0, 1], [0, 1], [0.5, 0.5], [0, 0.25]],
        dtype=float,
    )
    np.testing.assert_array_equal(convex_hull(pts), UNIT_SQUARE)


def test_degenerate_hulls() -> None:
    assert convex_hull(np.empty((0, 2))).shape == (0, 2)
    np.testing.assert_array_equal(convex_hull([[1.0, 2.0], [1.0, 2.0]]), [[1.0, 2.0]])
    line = convex_hull([[2, 2], [0, 0], [1, 1], [0, 0], [3, 3]])
    np.testing.assert_array_equal(line, [[0, 0], [3, 3]])


def test_point_and_segment_hulls_give_minus_distance() -> None:
    assert signed_distance([3.0, 4.0], [[0.0, 0.0]]) == pytest.approx(-5.0)
    seg = np.array([[0.0, 0.0], [2.0, 0.0]])
    assert signed_distance([1.0, 0.5], seg) == pytest.approx(-0.5)
    assert signed_distance([3.0, 0.0], seg) == pytest.approx(-1.0)
    assert signed_distance([-3.0, -4.0], seg) == pytest.approx(-5.0)
    assert signed_distance([1.0, 0.0], seg) == pytest.approx(0.0, abs=1e-15)


def test_empty_hull_is_nan() -> None:
    assert math.isnan(signed_distance([0.0, 0.0], np.empty((0, 2))))
    assert np.all(np.isnan(signed_distances(np.zeros((3, 2)), np.empty((0, 2)))))


def test_vectorised_matches_scalar() -> None:
    pts = np.random.default_rng(4).uniform(-1, 2, (25, 2))
    want = [signed_distance(p, UNIT_SQUARE) for p in pts]
    np.testing.assert_array_equal(signed_distances(pts, UNIT_SQUARE), want)


def test_support_polygon_uses_loaded_contacts_projected() -> None:
    pos = np.array(
        [[0, 0, 0.01], [1, 0, -0.002], [1, 1, 0.0], [0, 1, 0.003], [5, 5, 0.0], [-3, 0, 0.0]]
    )
    forces = np.array([10.0, 2.0, 0.6, 3.0, 0.4, 0.5])  # last two at or below f_min
    np.testing.assert_array_equal(support_polygon(pos, forces, 0.5), UNIT_SQUARE)
    assert support_polygon(pos, np.zeros(6), 0.5).shape == (0, 2)
