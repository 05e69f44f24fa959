"""Cartesian Hopf network, amplitude-preserving coupling (4.10, 4.11; docs/physics.md §1.2)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from locoframe.controllers.hopf_network import HopfNetwork
from locoframe.controllers.hopf_params import ComplexArray, FloatArray, HopfParams, wrap_angle


class CartesianHopfNetwork(HopfNetwork):
    """Cartesian network with amplitude-preserving coupling (4.10, 4.11); output x.

    Public state rows (x, y, c) with ``x = c + r cos θ``, ``y = r sin θ``, ``θ = φ − π/2``
    (docs/physics.md eq. 4.12). Internally it integrates ``z = (x − c) + i y`` and c as a
    complex (2, N) array: ``ż = (γ_r (μ² − r²) + i φ̇) z`` is 4.10 minus ċ, and since Euler and
    RK4 are linear in the derivative this is the same discrete map as integrating x itself (up
    to rounding).
    """

    form = "cartesian"

    def __init__(self, params: HopfParams, phase: ArrayLike, **kwargs: Any) -> None:
        """As :class:`HopfNetwork`."""
        super().__init__(params, phase, **kwargs)
        n = params.n
        self._rate = np.empty(n, dtype=np.complex128)  # γ_r (μ² − r²) + i φ̇
        self._rate_re = self._rate.real
        self._rate_im = self._rate.imag
        self._Cz = self._C.astype(np.complex128)  # complex copies: mixed-type ufuncs are slower
        self._gamma_cz = params.gamma_c.astype(np.complex128)

    def set_offset_target(self, C: ArrayLike) -> None:
        """As :meth:`HopfNetwork.set_offset_target`."""
        super().set_offset_target(C)
        self._Cz[...] = self._C

    def _from_polar(self, r: FloatArray, phase: FloatArray, c: FloatArray) -> ComplexArray:
        # θ = φ − π/2: x − c = r cos θ = r sin φ, y = r sin θ = −r cos φ
        return np.stack([r * np.sin(phase) - 1j * r * np.cos(phase), c + 0j])

    def _guarded_matrix(self, z: ComplexArray, r: FloatArray) -> ComplexArray:
        """Unit phasors into ``self._e`` (0 where r = 0); B with pairs r_i r_j < eps zeroed."""
        self._e[:] = 0.0
        np.divide(z, r, out=self._e, where=r > 0)
        return self._B * (np.outer(r, r) >= self.coupling_eps)

    def _derivative(self, s: ComplexArray, out: ComplexArray) -> None:
        r, r2, e, w = self._a, self._b, self._e, self._w
        z = s[0]
        np.abs(z, out=r)
        np.multiply(r, r, out=r2)
        # φ̇ = ω + Im(conj(e) B e), guarded as in docs/physics.md eq. 4.11
        if np.minimum.reduce(r2) >= self.coupling_eps:  # then every r_i r_j ≥ eps
            np.divide(z, r, out=e)
            np.dot(self._B, e, out=w)
        else:
            np.dot(self._guarded_matrix(z, r), e, out=w)
        np.conjugate(e, out=self._ec)
        np.multiply(self._ec, w, out=w)
        np.add(w.imag, self.params.omega, out=self._rate_im)
        # ż = (γ_r (μ² − r²) + i φ̇) z,  ċ = γ_c (C − c)
        np.subtract(self._mu2, r2, out=self._rate_re)
        np.multiply(self._rate_re, self.params.gamma_r, out=self._rate_re)
        np.multiply(self._rate, z, out=out[0])
        c_dot = out[1]
        np.subtract(self._Cz, s[1], out=c_dot)
        np.multiply(c_dot, self._gamma_cz, out=c_dot)

    @property
    def state(self) -> FloatArray:
        """A copy of the (3, N) state (x, y, c)."""
        z, c = self._s
        return np.stack([z.real + c.real, z.imag, c.real])

    def set_state(self, state: ArrayLike) -> None:
        """Overwrite the (3, N) state (x, y, c)."""
        x, y, c = self._check_public_state(state)
        self._s[0] = (x - c) + 1j * y
        self._s[1] = c

    def amplitudes(self) -> FloatArray:
        return np.abs(self._s[0])

    def phases(self) -> FloatArray:
        return wrap_angle(np.angle(self._s[0]) + 0.5 * np.pi)

    def offsets(self) -> FloatArray:
        return self._s[1].real.copy()

    def outputs(self) -> FloatArray:
        z, c = self._s
        return z.real + c.real
