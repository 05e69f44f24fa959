"""Post-hoc gait-phase reference frame (thesis Fig. 5.3, docs/physics.md §3.4).

At each mid-stance (phase s = 0.25 for the left foot, 0.75 for the right) the stance foot's sole
centre, projected to z = 0, is recorded: L_n at t^L_n and R_n at t^R_n. For a sample time t, L_t
and R_t interpolate those records linearly in time, and

* origin Ref_t = (L_t + R_t)/2;
* ŷ = unit horizontal vector of L_t − R_t (to the left), x̂ = ŷ × ẑ (forward), ẑ up;
* an indicator m maps to m_x = (m − Ref_t)·x̂, m_y = (m − Ref_t)·ŷ, m_z = m_z.

Samples outside the recorded span of either foot are NaN (no extrapolation). World frame, m, s,
float64 throughout.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoframe.analysis.poincare import section_crossings
from locoframe.errors import ConfigError

FloatArray = NDArray[np.float64]

#: Gait phase of left and right mid-stance (docs/physics.md §3.3: [0, 0.5) is the left step).
LEFT_MIDSTANCE = 0.25
RIGHT_MIDSTANCE = 0.75


class MidstanceRecords(NamedTuple):
    """Mid-stance foot records; unpack into :meth:`GaitFrame.from_midstance`."""

    times_left: FloatArray  #: (nL,) s
    left_xy: FloatArray  #: (nL, 2) m
    times_right: FloatArray  #: (nR,) s
    right_xy: FloatArray  #: (nR, 2) m


def _records(
    times: FloatArray, phase: FloatArray, foot_xy: FloatArray, section: float
) -> tuple[FloatArray, FloatArray]:
    """Time (m,) and foot position (m, 2) at each crossing of ``section``, linearly interpolated."""
    k, _, lam = section_crossings(phase, section)
    t = times[k - 1] + lam * (times[k] - times[k - 1])
    xy = foot_xy[k - 1] + lam[:, None] * (foot_xy[k] - foot_xy[k - 1])
    return t, xy


def midstance_records(
    times: ArrayLike, phase: ArrayLike, foot_xy_left: ArrayLike, foot_xy_right: ArrayLike
) -> MidstanceRecords:
    """Extract the mid-stance records from per-step (or per-sample) arrays.

    Args:
        times: (n,) sample times, s, increasing.
        phase: (n,) gait phase s ∈ [0, 1) at each sample.
        foot_xy_left: (n, 2) left sole centre projected to the ground, m (extra columns such as
            z are ignored).
        foot_xy_right: (n, 2) right sole centre, m.

    Returns:
        Left records at the crossings of s = 0.25 and right records at s = 0.75, each
        interpolated between the two samples around the crossing (see
        :func:`locoframe.analysis.poincare.section_crossings`).
    """
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    s = np.asarray(phase, dtype=np.float64).reshape(-1)
    left = np.asarray(foot_xy_left, dtype=np.float64)
    right = np.asarray(foot_xy_right, dtype=np.float64)
    n = len(t)
    if (
        len(s) != n
        or left.shape[:1] != (n,)
        or right.shape[:1] != (n,)
        or min(left.ndim, right.ndim) != 2
    ):
        raise ConfigError(
            f"times and phase must be (n,) and the foot positions (n, 2) with the same n; got "
            f"{t.shape}, {s.shape}, {left.shape}, {right.shape}"
        )
    t_l, xy_l = _records(t, s, left[:, :2], LEFT_MIDSTANCE)
    t_r, xy_r = _records(t, s, right[:, :2], RIGHT_MIDSTANCE)
    return MidstanceRecords(t_l, xy_l, t_r, xy_r)


def _check_track(times: ArrayLike, xy: ArrayLike, side: str) -> tuple[FloatArray, FloatArray]:
    """Validate one foot's records: (m,) strictly increasing times and (m, 2) positions."""
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    p = np.asarray(xy, dtype=np.float64)
    if p.size == 0:
        p = np.empty((0, 2))
    if p.shape != (len(t), 2):
        raise ConfigError(f"{side}_xy must have shape ({len(t)}, 2); got {np.shape(xy)}")
    if np.any(np.diff(t) <= 0.0) or not np.all(np.isfinite(t)):
        raise ConfigError(f"times_{side} must be finite and strictly increasing; got {t}")
    return t, p


def _interp(t: FloatArray, times: FloatArray, xy: FloatArray) -> FloatArray:
    """Linear interpolation of records (m,), (m, 2) at times t (n,): (n, 2), NaN outside."""
    if len(times) == 0:
        return np.full((len(t), 2), np.nan)
    return np.stack(
        [np.interp(t, times, xy[:, i], left=np.nan, right=np.nan) for i in range(2)], axis=1
    )


@dataclass(frozen=True, eq=False)
class GaitFrame:
    """The gait reference frame, built from left and right mid-stance foot records.

    Use :meth:`from_midstance` to build one; arrays are read-only copies.
    """

    times_left: FloatArray  #: (nL,) s
    left_xy: FloatArray  #: (nL, 2) m
    times_right: FloatArray  #: (nR,) s
    right_xy: FloatArray  #: (nR, 2) m

    @classmethod
    def from_midstance(
        cls,
        times_left: ArrayLike,
        left_xy: ArrayLike,
        times_right: ArrayLike,
        right_xy: ArrayLike,
    ) -> GaitFrame:
        """Build the frame from (nL,), (nL, 2) left and (nR,), (nR, 2) right mid-stance records."""
        left = _check_track(times_left, left_xy, "left")
        right = _check_track(times_right, right_xy, "right")
        arrays = (*left, *right)
        for a in arrays:
            a.setflags(write=False)
        return cls(*arrays)

    def origin_and_axes(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Origin Ref_t (n, 2), forward axis x̂ (n, 2) and left axis ŷ (n, 2) at times t (n,).

        Rows are NaN outside either foot's recorded span, or where L_t = R_t.
        """
        times = np.asarray(t, dtype=np.float64).reshape(-1)
        lt = _interp(times, self.times_left, self.left_xy)
        rt = _interp(times, self.times_right, self.right_xy)
        across = lt - rt
        norm = np.hypot(across[:, 0], across[:, 1])[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            y_hat = np.where(norm > 0.0, across / norm, np.nan)
        x_hat = np.stack([y_hat[:, 1], -y_hat[:, 0]], axis=1)  # ŷ × ẑ
        return 0.5 * (lt + rt), x_hat, y_hat

    def transform(self, t: ArrayLike, points: ArrayLike) -> FloatArray:
        """Express world points in the gait frame.

        Args:
            t: (n,) sample times, s.
            points: (n, 2) or (n, 3) world positions, m.

        Returns:
            Same shape: (m_x forward, m_y left[, m_z unchanged]); NaN rows outside the span.
        """
        times = np.asarray(t, dtype=np.float64).reshape(-1)
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[0] != len(times) or pts.shape[1] not in (2, 3):
            raise ConfigError(
                f"points must have shape ({len(times)}, 2) or ({len(times)}, 3); got {pts.shape}"
            )
        ref, x_hat, y_hat = self.origin_and_axes(times)
        rel = pts[:, :2] - ref
        out = pts.copy()
        out[:, 0] = np.sum(rel * x_hat, axis=1)
        out[:, 1] = np.sum(rel * y_hat, axis=1)
        if pts.shape[1] == 3:
            out[:, 2] = np.where(np.isnan(out[:, 0]), np.nan, pts[:, 2])
        return out
