"""Foot load-sensor model (corrected thesis eq. 5.6) and the load errors of eq. 5.8.

Units are SI (m, N), float64. Positions may be in a foot's sole frame or in the world frame, as
long as contacts and sensors use the same one.

Sensor order (docs/physics.md eq. 5.8): index 0 = front-left (s1), 1 = front-right (s2),
2 = back-left (s3), 3 = back-right (s4).

* :func:`sensor_loads`: inverse-distance split of contact normal forces onto the sensors, with the
  corrected normalisation w_ij = δ_ij⁻¹ / Σ_k δ_kj⁻¹, which conserves the total (identity I6).
* :func:`sensor_cop`: the load-weighted mean of the sensor positions. It lies inside the sensors'
  hull but is pulled towards their middle; it is not the true CoP (docs/physics.md eq. 5.6).
* :func:`load_errors`: the lateral and frontal errors ε_l, ε_f of eq. 5.8.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoframe.errors import ConfigError

FloatArray = NDArray[np.float64]

#: A contact closer than this to a sensor (m) counts as exactly at it and loads only that sensor.
AT_SENSOR_TOL_M = 1e-12

#: Index of each sensor in a (4,) load vector (docs/physics.md eq. 5.8).
FRONT_LEFT, FRONT_RIGHT, BACK_LEFT, BACK_RIGHT = 0, 1, 2, 3


def _xy(arr: ArrayLike, name: str) -> FloatArray:
    """Return ``arr`` as a float64 array of shape (k, 2), or raise :class:`ConfigError`."""
    out = np.asarray(arr, dtype=np.float64)
    if out.size == 0:
        return np.empty((0, 2))
    if out.ndim != 2 or out.shape[1] != 2:
        raise ConfigError(f"{name} must have shape (k, 2); got {out.shape}")
    return out


def sensor_weights(contact_xy: ArrayLike, sensor_xy: ArrayLike) -> FloatArray:
    """Weights w_ij of the corrected eq. 5.6: the share of contact j's force on sensor i.

    Args:
        contact_xy: (k, 2) contact positions, m.
        sensor_xy: (S, 2) sensor positions in the same frame, m (S = 4 for the thesis's foot).

    Returns:
        (S, k) weights, w_ij = (1/δ_ij) / Σ_s (1/δ_sj) with δ_ij = |sensor_i − contact_j|. Each
        column sums to 1. A contact within ``AT_SENSOR_TOL_M`` of one or more sensors is split
        equally among those sensors only.
    """
    contacts = _xy(contact_xy, "contact_xy")
    sensors = _xy(sensor_xy, "sensor_xy")
    if len(sensors) == 0:
        raise ConfigError("sensor_xy must hold at least one sensor; got none")
    diff = sensors[:, None, :] - contacts[None, :, :]  # (S, k, 2)
    delta = np.hypot(diff[..., 0], diff[..., 1])  # (S, k)
    at_sensor = delta <= AT_SENSOR_TOL_M
    inv = np.where(at_sensor, 0.0, 1.0 / np.where(at_sensor, 1.0, delta))
    hit = at_sensor.any(axis=0)  # (k,)
    inv = np.where(hit[None, :], at_sensor.astype(np.float64), inv)
    return inv / inv.sum(axis=0, keepdims=True)


def sensor_loads(
    contact_xy: ArrayLike, normal_forces: ArrayLike, sensor_xy: ArrayLike
) -> FloatArray:
    """Sensor loads F_si = Σ_j w_ij F_cj,n of the corrected eq. 5.6 (docs/physics.md eq. 5.6).

    Args:
        contact_xy: (k, 2) contact positions, in the foot's sole frame or the world frame, m.
        normal_forces: (k,) normal component of each contact force on the foot, N.
        sensor_xy: (S, 2) sensor positions in the same frame, m; S = 4 in the order
            front-left, front-right, back-left, back-right.

    Returns:
        (S,) sensor loads, N. Σ_i F_si = Σ_j F_cj,n exactly (up to rounding); zeros if k = 0.
    """
    forces = np.asarray(normal_forces, dtype=np.float64).reshape(-1)
    weights = sensor_weights(contact_xy, sensor_xy)
    if weights.shape[1] != len(forces):
        raise ConfigError(
            f"normal_forces has {len(forces)} entries but contact_xy has {weights.shape[1]} rows; "
            "give one normal force per contact"
        )
    return weights @ forces


def sensor_cop(sensor_xy: ArrayLike, loads: ArrayLike) -> FloatArray:
    """Sensor centre of pressure: the load-weighted mean of the sensor positions.

    Args:
        sensor_xy: (S, 2) sensor positions, m.
        loads: (S,) sensor loads, N.

    Returns:
        (2,) Σ_i F_si p_i / Σ_i F_si, in the frame of ``sensor_xy``; NaN if the total load is 0.
    """
    sensors = _xy(sensor_xy, "sensor_xy")
    f = np.asarray(loads, dtype=np.float64).reshape(-1)
    if len(f) != len(sensors):
        raise ConfigError(f"loads has {len(f)} entries but sensor_xy has {len(sensors)} rows")
    total = float(f.sum())
    if total == 0.0:
        return np.full(2, np.nan)
    return (f @ sensors) / total


def load_errors(
    loads_left: ArrayLike, loads_right: ArrayLike, weight_n: float
) -> tuple[float, float]:
    """Lateral and frontal load errors of thesis eq. 5.8.

    From the thesis (§5.5): ε_l = ((s1 + s3) − (s2 + s4))/W and ε_f = ((s1 + s2) − (s3 + s4))/W,
    with W the robot's weight in N; "more load on the left side of the foot" gives ε_l > 0, and
    likewise load at the front gives ε_f > 0. With the layout of docs/physics.md eq. 5.8 (s1
    front-left, s2 front-right, s3 back-left, s4 back-right) these are left-minus-right and
    front-minus-back.

    The thesis writes one set s1..s4 and does not say how two feet combine. Here s_i is the sum of
    sensor i of both feet, so W normalises the whole load (|ε| ≤ 1 for non-negative loads that
    carry the weight). For one foot only, pass zeros for the other.

    Args:
        loads_left: (4,) left-foot sensor loads, N, in the order FL, FR, BL, BR.
        loads_right: (4,) right-foot sensor loads, N, same order.
        weight_n: robot weight M·g, N; must be > 0.

    Returns:
        (eps_lateral, eps_frontal), dimensionless.
    """
    left = np.asarray(loads_left, dtype=np.float64).reshape(-1)
    right = np.asarray(loads_right, dtype=np.float64).reshape(-1)
    if left.shape != (4,) or right.shape != (4,):
        raise ConfigError(
            f"loads_left and loads_right must have shape (4,); got {left.shape}, {right.shape}"
        )
    if not weight_n > 0.0:
        raise ConfigError(f"weight_n must be the robot's weight in N, > 0; got {weight_n!r}")
    s = left + right
    eps_l = ((s[FRONT_LEFT] + s[BACK_LEFT]) - (s[FRONT_RIGHT] + s[BACK_RIGHT])) / weight_n
    eps_f = ((s[FRONT_LEFT] + s[FRONT_RIGHT]) - (s[BACK_LEFT] + s[BACK_RIGHT])) / weight_n
    return float(eps_l), float(eps_f)
