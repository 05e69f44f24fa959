"""The thesis' PSO (eq. 2.1): update rule, walls, wrapping, convergence, resume."""

from __future__ import annotations

import json

import numpy as np
import pytest

from locoframe.optimize.pso import PSO, PSOSettings


def sphere(x: np.ndarray) -> np.ndarray:
    return -((x - 0.3) ** 2).sum(axis=1)


def test_converges_on_a_sphere() -> None:
    pso = PSO(-np.ones(4), np.ones(4), np.random.default_rng(1),
              settings=PSOSettings(particles=30))
    for _ in range(400):  # the thesis' iteration count; w > 1 for the first 91
        pso.tell(sphere(pso.ask()))
    np.testing.assert_allclose(pso.g_best, 0.3, atol=1e-3)


def test_inertia_schedule() -> None:
    pso = PSO(np.zeros(1), np.ones(1), np.random.default_rng(0))
    pso.iteration = 91
    assert pso.inertia() == pytest.approx(1.2 * 0.998**91)
    assert pso.inertia() > 1.0  # ln 1.2 / -ln 0.998 = 91.07
    pso.iteration = 92
    assert pso.inertia() < 1.0


def test_update_rule_matches_eq_2_1() -> None:
    rng = np.random.default_rng(5)
    pso = PSO(-10 * np.ones(3), 10 * np.ones(3), rng,
              settings=PSOSettings(particles=4, v_max_fraction=None))
    pso.x[:] = rng.uniform(-1, 1, (4, 3))
    pso.v[:] = rng.uniform(-1, 1, (4, 3))
    x0, v0 = pso.x.copy(), pso.v.copy()
    fit = np.array([1.0, 3.0, 2.0, 0.0])
    state = rng.bit_generator.state
    pso.tell(fit)
    rng2 = np.random.default_rng()
    rng2.bit_generator.state = state
    r1, r2 = rng2.random((4, 3)), rng2.random((4, 3))
    v = 1.2 * v0 + 2 * r1 * (x0 - x0) + 2 * r2 * (x0[1] - x0)
    np.testing.assert_allclose(pso.v, v)
    np.testing.assert_allclose(pso.x, x0 + v)


def test_wall_clamps_and_reflects() -> None:
    pso = PSO(np.zeros(1), np.ones(1), np.random.default_rng(0),
              settings=PSOSettings(particles=1, v_max_fraction=None))
    pso.x[:] = 0.9
    pso.v[:] = 1.0
    pso.p_fit[:] = 0.0
    pso.g_fit = 0.0
    pso.p_best[:] = 0.9
    pso.g_best[:] = 0.9
    pso._move()
    assert pso.x[0, 0] == 1.0
    assert pso.v[0, 0] == pytest.approx(-0.6 * 1.2)


def test_periodic_dimension_wraps() -> None:
    pso = PSO(np.array([-np.pi]), np.array([np.pi]), np.random.default_rng(0),
              settings=PSOSettings(particles=1, v_max_fraction=None),
              periodic=np.array([True]))
    pso.x[:] = 3.0
    pso.v[:] = 0.5
    pso.p_best[:] = 3.0
    pso.g_best[:] = 3.0
    pso._move()
    assert pso.x[0, 0] == pytest.approx(3.0 + 0.6 - 2 * np.pi)
    assert pso.v[0, 0] == pytest.approx(0.6)


def test_resume_gives_identical_search() -> None:
    def run(split: bool) -> np.ndarray:
        pso = PSO(-np.ones(3), np.ones(3), np.random.default_rng(3),
                  settings=PSOSettings(particles=8))
        for i in range(20):
            if split and i == 10:
                state = json.loads(json.dumps(pso.state()))
                pso = PSO(-np.ones(3), np.ones(3), np.random.default_rng(99),
                          settings=PSOSettings(particles=8))
                pso.restore(state)
            pso.tell(sphere(pso.ask()))
        return pso.g_best

    np.testing.assert_array_equal(run(False), run(True))
