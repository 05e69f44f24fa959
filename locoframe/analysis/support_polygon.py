"""Support polygon and the signed-distance stability margin (docs/physics.md §3.1–3.2, I8).

Everything is in the world frame, SI units (m, N), z up, float64. The ground is the plane z = 0.

* :func:`convex_hull`: CCW convex hull of planar points (Andrew's monotone chain), with duplicate
  and collinear points dropped.
* :func:`support_polygon`: hull of the loaded contact points projected to z = 0.
* :func:`signed_distance` / :func:`signed_distances`: the margin of a point to such a hull,
  positive inside, minus the true Euclidean distance outside.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoframe.errors import ConfigError

FloatArray = NDArray[np.float64]

#: Points closer than this fraction of the point cloud's extent to a hull edge's line count as
#: collinear and are dropped.
COLLINEAR_RTOL = 1e-12


def _as_points(points: ArrayLike, name: str) -> FloatArray:
    """Return ``points`` as a float64 array of shape (k, 2), or raise :class:`ConfigError`."""
    arr = np.asarray(points, dtype=np.float64)
    if arr.size == 0:
        return np.empty((0, 2))
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ConfigError(f"{name} must have shape (k, 2); got {arr.shape}")
    return arr


def _half_hull(pts: FloatArray, tol: float) -> list[FloatArray]:
    """One monotone-chain pass over lexicographically sorted ``pts`` (k, 2): the lower hull."""
    chain: list[FloatArray] = []
    for p in pts:
        while len(chain) >= 2:
            a, b = chain[-2], chain[-1]
            cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
            if cross > tol:
                break
            chain.pop()
        chain.append(p)
    return chain


def convex_hull(points: ArrayLike) -> FloatArray:
    """Convex hull of planar points, counter-clockwise, by Andrew's monotone chain.

    Args:
        points: (k, 2) points; k may be 0.

    Returns:
        (h, 2) hull vertices in CCW order starting at the lexicographically smallest point, without
        repeating the first vertex. Duplicates and collinear points (on an edge, within
        ``COLLINEAR_RTOL`` of the extent) are dropped. Degenerate inputs give h = 0 (no points),
        h = 1 (all points equal) or h = 2 (all points on one line: its two end points).
    """
    pts = _as_points(points, "points")
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]  # sorted by x, then y
    if len(pts) > 1:  # duplicates dropped (np.unique(axis=0) does the same, slower)
        pts = pts[np.r_[True, (pts[1:] != pts[:-1]).any(axis=1)]]
    if len(pts) <= 2:
        return pts.copy()
    extent = float(np.max(pts.max(axis=0) - pts.min(axis=0)))
    tol = COLLINEAR_RTOL * extent * extent
    lower = _half_hull(pts, tol)
    upper = _half_hull(pts[::-1], tol)
    return np.array(lower[:-1] + upper[:-1])


def support_polygon(
    contact_positions: ArrayLike, normal_forces: ArrayLike, f_min: float
) -> FloatArray:
    """Support polygon S(t): ground hull of the loaded contacts (docs/physics.md §3.1).

    Args:
        contact_positions: (k, 3) contact points in the world frame, m.
        normal_forces: (k,) normal force of each contact on the robot, N.
        f_min: a contact counts when its normal force is strictly greater than this, N.

    Returns:
        (h, 2) CCW hull of the loaded contacts' (x, y), as :func:`convex_hull`; (0, 2) in flight.
    """
    pos = np.asarray(contact_positions, dtype=np.float64).reshape(-1, 3)
    fn = np.asarray(normal_forces, dtype=np.float64).reshape(-1)
    if len(fn) != len(pos):
        raise ConfigError(
            f"normal_forces has {len(fn)} entries but contact_positions has {len(pos)} rows; "
            "give one normal force per contact"
        )
    return convex_hull(pos[fn > f_min, :2])


def _segment_distances(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Euclidean distance of each point (n, 2) to each segment a_k→b_k (h, 2): shape (n, h)."""
    e = b - a  # (h, 2)
    d = points[:, None, :] - a[None, :, :]  # (n, h, 2)
    len2 = np.sum(e * e, axis=1)  # (h,)
    safe = np.where(len2 > 0.0, len2, 1.0)
    t = np.clip(np.sum(d * e[None], axis=2) / safe, 0.0, 1.0)  # (n, h)
    t = np.where(len2 > 0.0, t, 0.0)
    r = d - t[..., None] * e[None]
    return np.hypot(r[..., 0], r[..., 1])


def _edge_functions(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Edge functions h_k(p) = cross(b_k − a_k, p − a_k)/|b_k − a_k|: shape (n, h)."""
    e = b - a
    d = points[:, None, :] - a[None, :, :]
    cross = e[None, :, 0] * d[..., 1] - e[None, :, 1] * d[..., 0]
    return cross / np.hypot(e[:, 0], e[:, 1])[None, :]


def signed_distances(points: ArrayLike, hull: ArrayLike) -> FloatArray:
    """Signed distance of many points to a CCW convex hull, positive inside (docs/physics.md §3.2).

    Args:
        points: (n, 2) query points, m.
        hull: (h, 2) CCW convex polygon as returned by :func:`convex_hull`.

    Returns:
        (n,) margins: min over edges of the edge function where that is ≥ 0 (inside or on the
        boundary), otherwise minus the Euclidean distance to the nearest edge segment (exact near
        vertices). For a point or segment hull (h = 1, 2) it is −distance everywhere; for an empty
        hull (h = 0) it is NaN.
    """
    pts = _as_points(points, "points")
    poly = _as_points(hull, "hull")
    if len(poly) == 0:
        return np.full(len(pts), np.nan)
    a, b = poly, np.roll(poly, -1, axis=0)
    outside = -np.min(_segment_distances(pts, a, b), axis=1)
    if len(poly) < 3:
        return outside
    inside = np.min(_edge_functions(pts, a, b), axis=1)
    return np.where(inside >= 0.0, inside, outside)


def signed_distance(p: ArrayLike, hull: ArrayLike) -> float:
    """Signed distance of one point p (2,) to a CCW convex hull (h, 2), positive inside.

    See :func:`signed_distances`; returns NaN for an empty hull.
    """
    point = np.asarray(p, dtype=np.float64)
    if point.shape != (2,):
        raise ConfigError(f"p must have shape (2,); got {point.shape}")
    return float(signed_distances(point[None, :], hull)[0])
