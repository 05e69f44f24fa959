"""Networks of coupled Hopf oscillators (thesis ch. 4, with the corrections of ERRATA §1).

One oscillator per joint; every array is indexed by oscillator, shape ``(N,)``, float64, radians.
Two forms share one parameter set, :class:`HopfParams`:

- :class:`PhaseHopfNetwork`, phase space (4.2, 4.6, 4.7), state ``(r, φ, c)``::

      ṙ_i = γ_r,i (μ_i² − r_i²) r_i      φ̇_i = ω_i + Σ_j β_ij sin(φ_j − φ_i − ψ_ij)
      ċ_i = γ_c,i (C_i − c_i)             output_i = r_i sin φ_i + c_i

- :class:`CartesianHopfNetwork`, amplitude-preserving coupling (4.10, 4.11), state ``(x, y, c)``,
  ``x' = x − c``, ``r² = x'² + y²``::

      ẋ_i = γ_r,i (μ_i² − r_i²) x'_i − y_i φ̇_i + γ_c,i (C_i − c_i)
      ẏ_i = γ_r,i (μ_i² − r_i²) y_i + x'_i φ̇_i        output_i = x_i
      R_ij = [(y_j x'_i − x'_j y_i) cos ψ_ij − (x'_j x'_i + y_j y_i) sin ψ_ij] / (r_i r_j)

  with ``R_ij = 0`` when ``r_i r_j < eps`` (ERRATA 4.11). The oscillator angle is
  ``θ_i = atan2(y_i, x'_i) = φ_i − π/2`` (ERRATA 4.12), so that ``x = μ sin(ωt + φ) + C``.

**Coupling convention.** An edge ``(src, dst, psi, beta)`` acts on ``dst`` and pulls it to
``θ_dst − θ_src = psi``: it adds ``beta · sin(θ_src − θ_dst + psi)`` to ``φ̇_dst``. In the
thesis' notation (4.6) this is the term of oscillator ``i = dst`` with ``j = src`` and
``ψ_ij = −psi``. Symmetric coupling is two edges with opposite ``psi``.

:meth:`HopfNetwork.phases` returns the *sine* phase φ (``output = c + r sin φ``) in both forms,
so that the two forms can be compared directly; phase differences are the same for φ and θ.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoframe.errors import ConfigError, UnknownNameError

if TYPE_CHECKING:
    from typing_extensions import Self

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
IntArray = NDArray[np.intp]

INTEGRATORS = ("euler", "rk4")
DEFAULT_GAMMA = 15.0  # thesis §4.3, for Euler at 1 ms
DEFAULT_COUPLING_EPS = 1e-12  # rad², ERRATA 4.11 guard on r_i r_j


def _vector(value: ArrayLike, n: int, name: str) -> FloatArray:
    """A read-only float64 array of shape (n,) from a scalar or an (n,) array."""
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ConfigError(f"expected a scalar or shape ({n},), got shape {arr.shape}", field=name)
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"values must be finite, got {arr.tolist()}", field=name)
    arr = arr.copy()
    arr.flags.writeable = False
    return arr


def _indices(value: ArrayLike, n: int, name: str) -> IntArray:
    """A read-only index array with every entry in [0, n)."""
    arr = np.asarray(value, dtype=np.intp).reshape(-1).copy()
    if arr.size and (arr.min() < 0 or arr.max() >= n):
        raise ConfigError(f"indices must lie in [0, {n}), got {arr.tolist()}", field=name)
    arr.flags.writeable = False
    return arr


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Angles wrapped to [−π, π), same shape as ``angle``."""
    return (np.asarray(angle, dtype=np.float64) + np.pi) % (2.0 * np.pi) - np.pi


@dataclass(frozen=True, eq=False)
class HopfParams:
    """Parameters of an N-oscillator network with E directed coupling edges.

    Attributes:
        mu: (N,) amplitudes μ in rad (must be ≥ 0; radians, not degrees, see ERRATA 4.2).
        omega: (N,) angular frequencies ω in rad/s; a scalar is broadcast.
        C: (N,) target offsets in rad (the initial target; a network may move it at run time).
        gamma_r: (N,) amplitude convergence gains γ_r (rate 2 γ_r μ² near the cycle).
        gamma_c: (N,) offset convergence gains γ_c in 1/s.
        src: (E,) index of the oscillator that pulls.
        dst: (E,) index of the oscillator that is pulled.
        psi: (E,) desired phase difference θ_dst − θ_src in rad.
        beta: (E,) coupling weights β ≥ 0 in rad/s.
    """

    mu: FloatArray
    omega: FloatArray
    C: FloatArray
    gamma_r: FloatArray
    gamma_c: FloatArray
    src: IntArray
    dst: IntArray
    psi: FloatArray
    beta: FloatArray

    def __post_init__(self) -> None:
        n = np.asarray(self.mu).reshape(-1).size
        put = object.__setattr__
        for name in ("mu", "omega", "C", "gamma_r", "gamma_c"):
            put(self, name, _vector(getattr(self, name), n, name))
        for name in ("src", "dst"):
            put(self, name, _indices(getattr(self, name), n, name))
        e = self.src.size
        if self.dst.size != e:
            raise ConfigError(f"src has {e} entries but dst has {self.dst.size}", field="dst")
        for name in ("psi", "beta"):
            put(self, name, _vector(getattr(self, name), e, name))
        for name in ("mu", "gamma_r", "gamma_c", "beta"):
            if np.any(getattr(self, name) < 0):
                raise ConfigError(f"must be ≥ 0, got {getattr(self, name).tolist()}", field=name)

    @property
    def n(self) -> int:
        """Number of oscillators N."""
        return self.mu.size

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
    ) -> HopfParams:
        """Encode the sine gait ``α_i(t) = A_i sin(2π f t + φ_i) + C_i`` (thesis §4.3).

        ``amplitude``, ``phase``, ``offset``: (N,) in rad; ``frequency`` f in Hz. ``psi``
        defaults to the encoded phase differences ``phase[dst] − phase[src]``.
        """
        phase = np.asarray(phase, dtype=np.float64)
        src_i = np.asarray(src, dtype=np.intp).reshape(-1)
        dst_i = np.asarray(dst, dtype=np.intp).reshape(-1)
        if psi is None:
            n = phase.size
            psi = phase[_indices(dst_i, n, "dst")] - phase[_indices(src_i, n, "src")]
        return cls(
            mu=amplitude, omega=2.0 * np.pi * frequency, C=offset, gamma_r=gamma_r,
            gamma_c=gamma_c, src=src_i, dst=dst_i, psi=psi, beta=beta,
        )

    def coupling_matrix(self) -> ComplexArray:
        """The (N, N) complex coupling matrix ``B[i, j] = Σ β exp(i psi)`` over edges j → i.

        With unit phasors ``e = exp(iθ)`` (N,), the coupling sum of oscillator i is
        ``Σ_j β_ij sin(θ_j − θ_i − ψ_ij) = Im(conj(e_i) (B e)_i)`` (thesis ``ψ_ij = −psi``).
        """
        b = np.zeros((self.n, self.n), dtype=np.complex128)
        np.add.at(b, (self.dst, self.src), self.beta * np.exp(1j * self.psi))
        return b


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
        explicit Euler, the thesis' choice) or ``"rk4"``. ``coupling_eps``: the ERRATA 4.11 guard
        (rad²), used by the Cartesian form only.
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

    def offsets(self) -> FloatArray:
        return self._s[2].copy()

    def outputs(self) -> FloatArray:
        r, phi, c = self._s
        return r * np.sin(phi) + c


class CartesianHopfNetwork(HopfNetwork):
    """Cartesian network with amplitude-preserving coupling (4.10, 4.11); output x.

    Public state rows (x, y, c) with ``x = c + r cos θ``, ``y = r sin θ``, ``θ = φ − π/2``
    (ERRATA 4.12). Internally it integrates ``z = (x − c) + i y`` and c as a complex (2, N) array:
    ``ż = (γ_r (μ² − r²) + i φ̇) z`` is 4.10 minus ċ, and since Euler and RK4 are linear in the
    derivative this is the same discrete map as integrating x itself (up to rounding).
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
        # φ̇ = ω + Im(conj(e) B e), guarded as in ERRATA 4.11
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
