"""Sensor model (corrected eq. 5.6, identity I6) and load errors (eq. 5.8) against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.analysis.load_sensors import load_errors, sensor_cop, sensor_loads
from locoframe.analysis.support_polygon import convex_hull, signed_distance
from locoframe.errors import ConfigError

A, B = 0.05, 0.03  # half length (x, forward) and half width (y, left) of the sensor rectangle, m
#: front-left, front-right, back-left, back-right
SENSORS = np.array([[A, B], [A, -B], [-A, B], [-A, -B]])


def test_total_conserved_on_random_inputs() -> None:
    rng = np.random.default_rng(10)
    for _ in range(50):
        k = int(rng.integers(1, 9))
        xy = rng.uniform(-0.08, 0.08, (k, 2))
        fn = rng.uniform(0.0, 40.0, k)
        loads = sensor_loads(xy, fn, SENSORS)
        assert loads.shape == (4,)
        assert loads.sum() == pytest.approx(fn.sum(), rel=1e-12)
        assert np.all(loads >= 0.0)


@pytest.mark.parametrize("i", range(4))
def test_contact_at_sensor_loads_only_that_sensor(i: int) -> None:
    xy = np.array([SENSORS[i], [0.01, -0.02]])
    loads = sensor_loads(xy, [7.0, 0.0], SENSORS)
    want = np.zeros(4)
    want[i] = 7.0
    np.testing.assert_array_equal(loads, want)


def test_centre_contact_splits_equally() -> None:
    np.testing.assert_allclose(sensor_loads([[0.0, 0.0]], [8.0], SENSORS), [2.0] * 4)


def test_front_edge_midpoint_closed_form() -> None:
    # δ = B to both front sensors, √(4A² + B²) to both back sensors.
    d_front, d_back = B, math.hypot(2 * A, B)
    w_front = (1 / d_front) / (2 / d_front + 2 / d_back)
    w_back = (1 / d_back) / (2 / d_front + 2 / d_back)
    loads = sensor_loads([[A, 0.0]], [10.0], SENSORS)
    np.testing.assert_allclose(loads, 10.0 * np.array([w_front, w_front, w_back, w_back]))


def test_sensor_cop_inside_sensor_rectangle() -> None:
    rng = np.random.default_rng(11)
    hull = convex_hull(SENSORS)
    for _ in range(50):
        k = int(rng.integers(1, 6))
        xy = rng.uniform(-0.1, 0.1, (k, 2))
        cop = sensor_cop(SENSORS, sensor_loads(xy, rng.uniform(0.1, 30.0, k), SENSORS))
        assert signed_distance(cop, hull) >= -1e-12


def test_sensor_cop_closed_form_and_zero_load() -> None:
    np.testing.assert_allclose(sensor_cop(SENSORS, [3.0, 1.0, 0.0, 0.0]), [A, B / 2])
    assert np.all(np.isnan(sensor_cop(SENSORS, np.zeros(4))))


def test_no_contacts_give_zero_loads() -> None:
    np.testing.assert_array_equal(sensor_loads(np.empty((0, 2)), [], SENSORS), np.zeros(4))


def test_load_errors_signs_and_scale() -> None:
    w = 40.0
    zero = np.zeros(4)
    assert load_errors([10.0, 0, 0, 0], zero, w) == pytest.approx((0.25, 0.25))  # front-left
    assert load_errors(zero, [0, 10.0, 0, 0], w) == pytest.approx((-0.25, 0.25))  # front-right
    assert load_errors([0, 0, 10.0, 0], zero, w) == pytest.approx((0.25, -0.25))  # back-left
    assert load_errors(zero, [0, 0, 0, 10.0], w) == pytest.approx((-0.25, -0.25))  # back-right
    assert load_errors([5.0] * 4, [5.0] * 4, w) == pytest.approx((0.0, 0.0))


def test_load_errors_sums_both_feet() -> None:
    left = np.array([4.0, 1.0, 2.0, 3.0])
    right = np.array([0.5, 2.5, 1.5, 0.0])
    s = left + right
    want = ((s[0] + s[2] - s[1] - s[3]) / 9.81, (s[0] + s[1] - s[2] - s[3]) / 9.81)
    assert load_errors(left, right, 9.81) == pytest.approx(want)


def test_load_errors_rejects_bad_weight() -> None:
    with pytest.raises(ConfigError, match="weight_n"):
        load_errors(np.ones(4), np.ones(4), 0.0)
