"""The base of both Hopf network forms: state, integrators (Euler, RK4) and constructors.

See :mod:`locoframe.controllers.hopf` for the equations of the two forms.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoframe.controllers.hopf_params import (
    DEFAULT_GAMMA,
    FloatArray,
    HopfParams,
    _vector,
)
from locoframe.errors import ConfigError, UnknownNameError

if TYPE_CHECKING:
    from typing_extensions import Self

INTEGRATORS = ("euler", "rk4")
DEFAULT_COUPLING_EPS = 1e-12  # rad², docs/physics.md eq. 4.11 guard on r_i r_j


class HopfNetwork(ABC):
    """Common integrator, accessors and constructors of the two network forms.

    The public :attr:`state` is a (3, N) float64 array whose row 2 is the offset c in both forms;
    each form keeps its own internal layout for speed.
    """

    form: ClassVar[str]

    def __init__(
        self,
        params: HopfParams,
        phase: ArrayLike,
        *,
        r: ArrayLike | None = None,
        c: ArrayLike | None = None,
        integrator: str = "euler",
        coupling_eps: float = DEFAULT_COUPLING_EPS,
    ) -> None:
        """Start at amplitude ``r`` (default μ), sine phase ``phase`` and offset ``c`` (default C).

        ``phase``, ``r``, ``c``: scalar or (N,) in rad. ``integrator``: ``"euler"`` (fixed-step
        explicit Euler, the thesis' choice) or ``"rk4"``. ``coupling_eps``: the guard of
        docs/physics.md eq. 4.11 (rad²), used by the Cartesian form only.
        """
        if integrator not in INTEGRATORS:
            raise UnknownNameError("integrator", integrator, INTEGRATORS)
        if not coupling_eps > 0:
            raise ConfigError(f"must be > 0, got {coupling_eps!r}", field="coupling_eps")
        n = params.n
        self.params = params
        self._integrator = integrator
        self._step = self._euler if integrator == "euler" else self._rk4
        self.coupling_eps = float(coupling_eps)
        self.time = 0.0
        self._mu2 = params.mu**2
        self._C = params.C.copy()
        self._B = params.coupling_matrix()
        self._e = np.empty(n, dtype=np.complex128)  # unit phasors exp(iθ)
        self._ec = np.empty(n, dtype=np.complex128)  # their conjugates
        self._w = np.empty(n, dtype=np.complex128)  # B @ e
        self._a = np.empty(n)  # scratch
        self._b = np.empty(n)  # scratch
        r_arr = params.mu if r is None else _vector(r, n, "r")
        c_arr = params.C if c is None else _vector(c, n, "c")
        self._s = self._from_polar(r_arr, _vector(phase, n, "phase"), c_arr)
        self._k = np.empty((4, *self._s.shape), dtype=self._s.dtype)  # stage derivatives
        self._tmp = np.empty_like(self._s)  # stage state

    # --- form-specific -----------------------------------------------------------------------

    @abstractmethod
    def _from_polar(self, r: FloatArray, phase: FloatArray, c: FloatArray) -> NDArray[Any]:
        """The internal state for amplitudes r, sine phases φ and offsets c, each (N,)."""

    @abstractmethod
    def _derivative(self, s: NDArray[Any], out: NDArray[Any]) -> None:
        """Write the time derivative of the internal state ``s`` into ``out`` (same shape)."""

    @property
    @abstractmethod
    def state(self) -> FloatArray:
        """A copy of the (3, N) state."""

    @abstractmethod
    def set_state(self, state: ArrayLike) -> None:
        """Overwrite the (3, N) state (same layout as :attr:`state`)."""

    @abstractmethod
    def amplitudes(self) -> FloatArray:
        """(N,) amplitudes r in rad."""

    @abstractmethod
    def phases(self) -> FloatArray:
        """(N,) sine phases φ in [−π, π) with ``output = c + r sin φ``."""

    def amplitude_at(self, i: int) -> float:
        """Oscillator ``i``'s amplitude, ``amplitudes()[i]``."""
        return float(self.amplitudes()[i])

    def phase_at(self, i: int) -> float:
        """Oscillator ``i``'s sine phase, ``phases()[i]``."""
        return float(self.phases()[i])

    @abstractmethod
    def offsets(self) -> FloatArray:
        """(N,) current offsets c in rad."""

    @abstractmethod
    def outputs(self) -> FloatArray:
        """(N,) joint targets in rad."""

    # --- shared ------------------------------------------------------------------------------

    def _phase_rate(self, out: FloatArray) -> FloatArray:
        """Write φ̇ = ω + Σ_j β_ij sin(θ_j − θ_i − ψ_ij) (N,) into ``out``.

        Uses the unit phasors already in ``self._e``.
        """
        np.dot(self._B, self._e, out=self._w)
        np.conjugate(self._e, out=self._ec)
        np.multiply(self._ec, self._w, out=self._w)
        return np.add(self._w.imag, self.params.omega, out=out)

    def _check_public_state(self, state: ArrayLike) -> FloatArray:
        arr = np.asarray(state, dtype=np.float64)
        if arr.shape != (3, self.n):
            raise ConfigError(f"expected shape (3, {self.n}), got {arr.shape}", field="state")
        return arr

    @property
    def n(self) -> int:
        """Number of oscillators N."""
        return self.params.n

    @property
    def offset_target(self) -> FloatArray:
        """A copy of the (N,) offset targets C in rad."""
        return self._C.copy()

    def set_offset_target(self, C: ArrayLike) -> None:
        """Move the (N,) offset targets C (a scalar is broadcast); c follows at rate γ_c (4.4)."""
        self._C[...] = _vector(C, self.n, "C")

    def set_offset_target_at(self, node: int, value: float) -> None:
        """Move one oscillator's offset target C (rad); the per-step path of load feedback."""
        if not math.isfinite(value):
            raise ConfigError(f"must be finite, got {value!r}", field=f"C[{node}]")
        self._C[node] = value

    def shift_phase(self, delta: ArrayLike) -> None:
        """Advance each oscillator's phase by ``delta`` rad (scalar or (N,)); r and c are kept."""
        r, phase, c = self.amplitudes(), self.phases(), self.offsets()
        self._s[...] = self._from_polar(r, phase + _vector(delta, self.n, "delta"), c)

    @property
    def integrator(self) -> str:
        """The integrator's name, ``"euler"`` or ``"rk4"``."""
        return self._integrator

    def step(self, dt: float) -> None:
        """Advance the state by one fixed step ``dt`` (s) with the chosen integrator."""
        self._step(dt)
        self.time += dt

    def step_into(self, dt: float, q: FloatArray, idx: NDArray[np.intp]) -> None:
        """:meth:`step` by ``dt`` (s), then the outputs written into ``q[idx]`` (the CPG
        controller's per-step path; ``idx`` (N,) indexes ``q``)."""
        self.step(dt)
        q[idx] = self.outputs()

    def _euler(self, dt: float) -> None:
        k = self._k[0]
        self._derivative(self._s, k)
        k *= dt
        self._s += k

    def _rk4(self, dt: float) -> None:
        s, tmp, (k1, k2, k3, k4) = self._s, self._tmp, self._k
        self._derivative(s, k1)
        np.multiply(k1, 0.5 * dt, out=tmp)
        tmp += s
        self._derivative(tmp, k2)
        np.multiply(k2, 0.5 * dt, out=tmp)
        tmp += s
        self._derivative(tmp, k3)
        np.multiply(k3, dt, out=tmp)
        tmp += s
        self._derivative(tmp, k4)
        k2 += k3
        k2 *= 2.0
        k2 += k1
        k2 += k4
        k2 *= dt / 6.0
        s += k2

    def run(self, dt: float, n_steps: int) -> FloatArray:
        """Take ``n_steps`` steps of ``dt``; return the (n_steps, N) outputs after each step."""
        out = np.empty((n_steps, self.n))
        for i in range(n_steps):
            self.step(dt)
            out[i] = self.outputs()
        return out

    # --- constructors ------------------------------------------------------------------------

    @classmethod
    def from_sine(
        cls,
        amplitude: ArrayLike,
        phase: ArrayLike,
        offset: ArrayLike,
        frequency: float,
        *,
        src: ArrayLike = (),
        dst: ArrayLike = (),
        beta: ArrayLike = 1.0,
        psi: ArrayLike | None = None,
        gamma_r: ArrayLike = DEFAULT_GAMMA,
        gamma_c: ArrayLike = DEFAULT_GAMMA,
        integrator: str = "euler",
    ) -> Self:
        """A network on its limit cycle that reproduces ``A_i sin(2π f t + φ_i) + C_i`` from t = 0.

        Arguments as :meth:`HopfParams.from_sine`; ``psi`` defaults to ``phase[dst] − phase[src]``.
        """
        params = HopfParams.from_sine(
            amplitude, phase, offset, frequency, src=src, dst=dst, beta=beta, psi=psi,
            gamma_r=gamma_r, gamma_c=gamma_c,
        )
        return cls(params, phase, integrator=integrator)

    @classmethod
    def start_of_locomotion(
        cls,
        params: HopfParams,
        joint_angles: ArrayLike,
        phase: ArrayLike,
        *,
        r0: float = 0.0,
        integrator: str = "euler",
    ) -> Self:
        """Thesis §4.4.1: r = r0, c = the (N,) current joint angles, sine phases ``phase`` (N,).

        The output starts at the joint angles and c converges to C at rate γ_c. Note that r = 0 is
        an (unstable) equilibrium of 4.2: with ``r0 = 0`` exactly the amplitude stays 0, so pass a
        small ``r0 > 0`` to let r grow towards μ (initial rate γ_r μ²). In Cartesian form a zero
        amplitude also loses the phase, since the angle of (0, 0) is undefined.
        """
        return cls(params, phase, r=r0, c=joint_angles, integrator=integrator)

