"""Phase-space Hopf network (thesis 4.2, 4.6, 4.7), state ``(r, φ, c)``."""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import ArrayLike

from locoframe.controllers.hopf_network import HopfNetwork
from locoframe.controllers.hopf_params import FloatArray, wrap_angle


class PhaseHopfNetwork(HopfNetwork):
    """Phase-space network (4.2, 4.6, 4.7): state rows (r, φ, c), output r sin φ + c."""

    form = "phase"

    def _from_polar(self, r: FloatArray, phase: FloatArray, c: FloatArray) -> FloatArray:
        return np.stack([r, phase, c]).astype(np.float64)

    def _derivative(self, s: FloatArray, out: FloatArray) -> None:
        p, g = self.params, self._a
        np.multiply(s[1], 1j, out=self._e)
        np.exp(self._e, out=self._e)
        self._phase_rate(out[1])
        np.multiply(s[0], s[0], out=g)
        np.subtract(self._mu2, g, out=g)
        g *= p.gamma_r
        np.multiply(g, s[0], out=out[0])
        np.subtract(self._C, s[2], out=out[2])
        out[2] *= p.gamma_c

    def _euler(self, dt: float) -> None:
        """The Euler step compiled (it runs every physics step; docs/timing.md §3); the same
        arithmetic as ``_derivative`` in numpy, which it is tested against (tests/controllers/
        test_hopf.py)."""
        p = self.params
        _phase_euler(self._s, dt, self._B, p.omega, self._mu2, p.gamma_r, p.gamma_c, self._C)

    def step_into(self, dt: float, q: FloatArray, idx: np.ndarray) -> None:
        """The Euler step and the outputs ``r sin φ + c`` into ``q[idx]`` in one compiled call
        (the same operations as ``step`` then ``outputs``, so the same bits; tests/controllers/
        test_hopf.py); RK4 through the base class."""
        if self._integrator != "euler":
            super().step_into(dt, q, idx)
            return
        p = self.params
        _phase_euler_into(self._s, dt, self._B, p.omega, self._mu2, p.gamma_r, p.gamma_c,
                          self._C, q, idx)
        self.time += dt

    def kernel_arrays(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """The arrays a compiled caller of the Euler step needs: the state (3, N) and the
        offset targets C (N,) (the network's own, updated in place), the coupling matrix
        (N, N) and the rows ω, μ², γ_r, γ_c (4, N) (copies: the parameters are fixed)."""
        p = self.params
        par = np.ascontiguousarray(np.stack([p.omega, self._mu2, p.gamma_r, p.gamma_c]),
                                   dtype=np.float64)
        return self._s, self._B, par, self._C

    @property
    def state(self) -> FloatArray:
        """A copy of the (3, N) state (r, φ, c); φ is not wrapped."""
        return self._s.copy()

    def set_state(self, state: ArrayLike) -> None:
        """Overwrite the (3, N) state (r, φ, c)."""
        self._s[...] = self._check_public_state(state)

    def amplitudes(self) -> FloatArray:
        return self._s[0].copy()

    def phases(self) -> FloatArray:
        return wrap_angle(self._s[1])

    def amplitude_at(self, i: int) -> float:
        """Oscillator ``i``'s amplitude r (no array made)."""
        return float(self._s[0, i])

    def phase_at(self, i: int) -> float:
        """Oscillator ``i``'s phase wrapped as :func:`wrap_angle` does (the same operations
        on a Python float: ``%`` is numpy's floored remainder, so the same bits)."""
        return (float(self._s[1, i]) + math.pi) % (2.0 * math.pi) - math.pi

    def offsets(self) -> FloatArray:
        return self._s[2].copy()

    def outputs(self) -> FloatArray:
        r, phi, c = self._s
        return r * np.sin(phi) + c



@numba.njit(cache=True, nogil=True)
def _phase_euler(s: FloatArray, dt: float, B: np.ndarray, omega: FloatArray, mu2: FloatArray,
                 gamma_r: FloatArray, gamma_c: FloatArray, C: FloatArray
                 ) -> None:  # pragma: no cover - compiled
    """One Euler step of 4.2/4.6/4.7 in place on the (3, N) state (r, φ, c)."""
    n = s.shape[1]
    e = np.empty(n, np.complex128)
    for j in range(n):
        e[j] = complex(math.cos(s[1, j]), math.sin(s[1, j]))
    for i in range(n):
        w = 0j
        for j in range(n):
            w += B[i, j] * e[j]
        dphi = (e[i].conjugate() * w).imag + omega[i]
        r = s[0, i]
        dr = (mu2[i] - r * r) * gamma_r[i] * r
        dc = (C[i] - s[2, i]) * gamma_c[i]
        s[0, i] = r + dr * dt
        s[1, i] += dphi * dt
        s[2, i] += dc * dt


@numba.njit(cache=True, nogil=True)
def _phase_euler_into(s: FloatArray, dt: float, B: np.ndarray, omega: FloatArray,
                      mu2: FloatArray, gamma_r: FloatArray, gamma_c: FloatArray, C: FloatArray,
                      q: FloatArray, idx: np.ndarray) -> None:  # pragma: no cover - compiled
    """:func:`_phase_euler`, then q[idx[i]] = r_i sin φ_i + c_i for the new state."""
    _phase_euler(s, dt, B, omega, mu2, gamma_r, gamma_c, C)
    for i in range(s.shape[1]):
        q[idx[i]] = s[0, i] * math.sin(s[1, i]) + s[2, i]
