"""The CPG controller's per-step path in one compiled call (docs/timing.md §3).

After the start-up ramp, a step of :class:`~locoframe.controllers.cpg.CpgController` with the
phase form and Euler is: the roles outside the network (their sine), the load feedback law
(eq. 5.8 and corrected 5.9), one Euler step of the network and its outputs. The Python path
(``CpgController._step_python`` and ``_feedback``: the reference, and the path of the other
forms) spends a dozen numpy calls and a scalar law of 1–5 µs each on it; here it is one call,
with the same operations in the same order, so the same bits
(tests/controllers/test_cpg_kernel.py).

The constants travel packed, so that the call has few array arguments (numba's dispatch costs
about 0.1 µs an array): :class:`CpgKernelArgs` builds them and names their layout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from locoframe.controllers.hopf_phase import _phase_euler
from locoframe.servo import _filter

#: The feedback state vector ``fb``: gains, T_d, the ε filter's time constant and the weight
#: (constants), then the learned offsets, ε, the previous ε, whether there is one, and the
#: value of a non-finite offset target (set only when the kernel reports one).
FB_GAIN_L, FB_GAIN_F, FB_TD, FB_TAU, FB_WEIGHT = 0, 1, 2, 3, 4
FB_LEARNED, FB_EPS, FB_PREV, FB_HAS_PREV, FB_BAD = 5, 7, 9, 11, 12
FB_SIZE = 13


@dataclass(frozen=True)
class CpgKernelArgs:
    """The packed arrays of :func:`cpg_step`.

    ``kf`` (float64): the hold posture (n,), the sine roles' amplitudes (m,) and phases (m,),
    the base offset target C0 of each fed-back oscillator (k,). ``ix`` (int64): the role of
    each oscillator (N,), the sine roles (m,), the fed-back oscillators (k,) and the axis each
    follows (k,: 0 = C_l, 1 = C_f). ``fb``: the feedback state (``FB_*`` indices). ``s``, ``B``,
    ``par``, ``C``: the network's state (3, N), coupling matrix (N, N), rows ω, μ², γ_r, γ_c
    (4, N) and offset targets (N,) (the network's own arrays, updated in place).
    """

    m: int
    k: int
    kf: np.ndarray
    ix: np.ndarray
    fb: np.ndarray
    s: np.ndarray
    B: np.ndarray
    par: np.ndarray
    C: np.ndarray

    @classmethod
    def build(cls, hold: np.ndarray, sine_idx: np.ndarray, sine_amp: np.ndarray,
              sine_phase: np.ndarray, idx: np.ndarray, fb_targets: list[list[tuple[int, float]]],
              fb: np.ndarray, s: np.ndarray, B: np.ndarray, par: np.ndarray, C: np.ndarray
              ) -> CpgKernelArgs:
        """Pack the controller's arrays; ``fb_targets``: per axis, (oscillator, C0) pairs."""
        pairs = [(node, axis, c0) for axis, rows in enumerate(fb_targets) for node, c0 in rows]
        kf = np.concatenate([hold, sine_amp, sine_phase, [c0 for _, _, c0 in pairs]])
        ix = np.concatenate([idx, sine_idx, [n for n, _, _ in pairs], [a for _, a, _ in pairs]])
        return cls(len(sine_idx), len(pairs), np.ascontiguousarray(kf, dtype=np.float64),
                   np.ascontiguousarray(ix, dtype=np.int64), fb, s, B, par, C)

    def arrays(self) -> tuple:
        """``(m, k, kf, ix, fb, s, B, par, C)``: the tail of :func:`cpg_step`'s arguments."""
        return (self.m, self.k, self.kf, self.ix, self.fb, self.s, self.B, self.par, self.C)


def new_feedback_state(gains: np.ndarray, td: float, tau: float, weight: float) -> np.ndarray:
    """The ``fb`` vector at the start of a run: constants set, learned offsets and ε zero."""
    fb = np.zeros(FB_SIZE)
    fb[FB_GAIN_L], fb[FB_GAIN_F], fb[FB_TD], fb[FB_TAU], fb[FB_WEIGHT] = (
        gains[0], gains[1], td, tau, weight)
    return fb


@numba.njit(cache=True, nogil=True)
def cpg_step(w: float, h: float, feedback: bool, q: np.ndarray, loads: np.ndarray, m: int,
             k: int, kf: np.ndarray, ix: np.ndarray, fb: np.ndarray, s: np.ndarray,
             B: np.ndarray, par: np.ndarray, C: np.ndarray) -> int:  # pragma: no cover
    """One step into the role targets ``q`` (n,): the hold posture, the sine roles at
    ``w = ω (t − startup_s)``, with ``feedback`` the law on ``loads`` (2, 4) N, then one Euler
    step of ``h`` s and the outputs. Returns -1, or the oscillator whose offset target came out
    non-finite (its value in ``fb[FB_BAD]``; the step stops there, as the Python path raises)."""
    n, nn = q.shape[0], s.shape[1]
    for j in range(n):
        q[j] = kf[j]
    for j in range(m):  # q[sine_idx] += a sin(w + φ)
        r = ix[nn + j]
        q[r] = q[r] + kf[n + j] * math.sin(w + kf[n + m + j])
    if feedback:
        bad = _feedback(h, loads, k, kf[n + 2 * m:], ix[nn + m:], fb, C)
        if bad >= 0:
            return bad
    _phase_euler(s, h, B, par[0], par[1], par[2], par[3], C)
    for i in range(nn):
        q[ix[i]] = s[0, i] * math.sin(s[1, i]) + s[2, i]
    return -1


@numba.njit(cache=True, nogil=True)
def _feedback(h: float, loads: np.ndarray, k: int, c0: np.ndarray, nodes: np.ndarray,
              fb: np.ndarray, C: np.ndarray) -> int:  # pragma: no cover - compiled
    """``CpgController._feedback`` on the packed state (the same operations in order)."""
    s1 = loads[0, 0] + loads[1, 0]  # per foot: FL, FR, BL, BR; both feet
    s2 = loads[0, 1] + loads[1, 1]
    s3 = loads[0, 2] + loads[1, 2]
    s4 = loads[0, 3] + loads[1, 3]
    wt = fb[FB_WEIGHT]
    e0, e1 = (s1 + s3 - s2 - s4) / wt, (s1 + s2 - s3 - s4) / wt  # eq. 5.8: (ε_l, ε_f)
    has_prev = fb[FB_HAS_PREV] != 0.0
    p0, p1 = (fb[FB_PREV], fb[FB_PREV + 1]) if has_prev else (e0, e1)
    tau, td = fb[FB_TAU], fb[FB_TD]
    if tau > 0.0 and has_prev:  # backward-Euler low-pass
        a = h / (tau + h)
        e0, e1 = p0 + a * (e0 - p0), p1 + a * (e1 - p1)
    for axis in range(2):
        e, p = (e0, p0) if axis == 0 else (e1, p1)
        fb[FB_LEARNED + axis] += fb[FB_GAIN_L + axis] * (h * e + td * (e - p))
        for j in range(k):
            if nodes[k + j] == axis:
                value = c0[j] + fb[FB_LEARNED + axis]
                if not math.isfinite(value):
                    fb[FB_BAD] = value
                    return nodes[j]
                C[nodes[j]] = value
    fb[FB_EPS], fb[FB_EPS + 1] = e0, e1
    fb[FB_PREV], fb[FB_PREV + 1] = e0, e1
    fb[FB_HAS_PREV] = 1.0
    return -1


@numba.njit(cache=True, nogil=True)
def cpg_step_filtered(w: float, h: float, feedback: bool, q: np.ndarray, loads: np.ndarray,
                      m: int, k: int, kf: np.ndarray, ix: np.ndarray, fb: np.ndarray,
                      s: np.ndarray, B: np.ndarray, par: np.ndarray, C: np.ndarray,
                      limits: np.ndarray, qj: np.ndarray) -> int:  # pragma: no cover
    """:func:`cpg_step` into the role targets ``q``, then the target filter
    (:class:`locoframe.servo.TargetFilter`: ``limits`` its rows sign, lo, hi, step; ``qj`` its
    joint targets, updated) in the same call; the same return (the filter is not run when
    an offset target came out non-finite)."""
    bad = cpg_step(w, h, feedback, q, loads, m, k, kf, ix, fb, s, B, par, C)
    if bad < 0:
        _filter(limits[0], q, limits[1], limits[2], limits[3], qj)
    return bad
