"""Networks of coupled Hopf oscillators (thesis ch. 4, corrected as in docs/physics.md §1.2).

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

  with ``R_ij = 0`` when ``r_i r_j < eps`` (docs/physics.md eq. 4.11). The oscillator angle is
  ``θ_i = atan2(y_i, x'_i) = φ_i − π/2`` (docs/physics.md eq. 4.12), so that
  ``x = μ sin(ωt + φ) + C``.

**Coupling convention.** An edge ``(src, dst, psi, beta)`` acts on ``dst`` and pulls it to
``θ_dst − θ_src = psi``: it adds ``beta · sin(θ_src − θ_dst + psi)`` to ``φ̇_dst``. In the
thesis' notation (4.6) this is the term of oscillator ``i = dst`` with ``j = src`` and
``ψ_ij = −psi``. Symmetric coupling is two edges with opposite ``psi``.

:meth:`HopfNetwork.phases` returns the *sine* phase φ (``output = c + r sin φ``) in both forms,
so that the two forms can be compared directly; phase differences are the same for φ and θ.

The code is split by what it holds: :mod:`~locoframe.controllers.hopf_params` (parameters and
array checks), :mod:`~locoframe.controllers.hopf_network` (the shared base and integrators),
:mod:`~locoframe.controllers.hopf_phase` and :mod:`~locoframe.controllers.hopf_cartesian` (the
two forms). Import from here.
"""

from locoframe.controllers.hopf_cartesian import CartesianHopfNetwork
from locoframe.controllers.hopf_network import DEFAULT_COUPLING_EPS, INTEGRATORS, HopfNetwork
from locoframe.controllers.hopf_params import (
    DEFAULT_GAMMA,
    ComplexArray,
    FloatArray,
    HopfParams,
    IntArray,
    wrap_angle,
)
from locoframe.controllers.hopf_phase import PhaseHopfNetwork

__all__ = [
    "DEFAULT_COUPLING_EPS",
    "DEFAULT_GAMMA",
    "INTEGRATORS",
    "CartesianHopfNetwork",
    "ComplexArray",
    "FloatArray",
    "HopfNetwork",
    "HopfParams",
    "IntArray",
    "PhaseHopfNetwork",
    "wrap_angle",
]
