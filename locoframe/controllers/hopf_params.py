"""Parameters of a Hopf oscillator network and the array checks they share.

:class:`HopfParams` holds the (N,) oscillator and (E,) edge arrays of both network forms of
:mod:`locoframe.controllers.hopf` (see there for the equations and the coupling convention).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoframe.errors import ConfigError

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
IntArray = NDArray[np.intp]

DEFAULT_GAMMA = 15.0  # thesis §4.3, for Euler at 1 ms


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
        mu: (N,) amplitudes μ in rad, ≥ 0 (radians, not degrees: docs/physics.md eq. 4.2).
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

