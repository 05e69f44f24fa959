"""CPG wave patterns in the style of thesis Figs. 4.3–4.6, and phase locking after a kick.

The oscillator network is integrated alone (no physics engine): :class:`CpgController` is stepped
without observations, so load feedback is off. ``plot_cpg`` writes one PNG per joint pair (lateral
hip, frontal hip, knee, frontal ankle: the oscillator outputs of both legs against the encoded
sine) and one PNG of the phase-lock errors ``wrap(φ_dst − φ_src − ψ)`` of the network's edges.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from locoframe.controllers.cpg import CpgController
from locoframe.controllers.hopf import wrap_angle
from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import SineGait
from locoframe.execution.files import write_figure
from locoframe.robot import Robot

#: (file stem, title, joint) of thesis Figs. 4.3–4.6.
FIGURES = (("cpg_lateral_hip", "Lateral hip", "hip_roll"),
           ("cpg_frontal_hip", "Frontal hip", "hip_pitch"),
           ("cpg_knee", "Knee", "knee"),
           ("cpg_frontal_ankle", "Frontal ankle", "ankle_pitch"))


@dataclass
class CpgTrace:
    """A run of the network alone.

    Attributes:
        t: (T,) controller time, s.
        nodes: the N oscillator roles.
        output: (T, N) oscillator outputs (joint targets), rad.
        sine: (T, N) the encoded sine at the same times (the sine controller's targets in
            ``limit_cycle`` mode; ``A sin(ω t + φ) + C`` from t = 0 in ``posture`` mode), rad.
        lock_error: (T, E) ``wrap(φ_dst − φ_src − ψ)`` per undirected edge, rad.
        edges: the E edges as (src, dst) role names.
        kick_time: time of the phase kick, s, or None.
    """

    t: np.ndarray
    nodes: tuple[str, ...]
    output: np.ndarray
    sine: np.ndarray
    lock_error: np.ndarray
    edges: list[tuple[str, str]]
    kick_time: float | None = None

    def recovery_time(self, tol: float = 0.01) -> float:
        """Seconds after the kick until every |lock error| stays below ``tol`` rad (NaN: never)."""
        if self.kick_time is None:
            return float("nan")
        worst = np.abs(self.lock_error).max(axis=1)
        after = self.t >= self.kick_time
        bad = np.flatnonzero(after & (worst >= tol))
        if bad.size == 0:
            return 0.0
        if bad[-1] == len(self.t) - 1:
            return float("nan")
        return float(self.t[bad[-1] + 1] - self.kick_time)


def simulate_cpg(robot: Robot, gait: SineGait, *, duration_s: float = 10.0, dt: float = 0.001,
                 kick: tuple[str, float, float] | None = None,
                 params: Mapping[str, Any] | None = None) -> CpgTrace:
    """Step the CPG controller alone from the standing posture.

    ``kick``: (role, time s, Δφ rad), a phase shift of one oscillator. ``params``: further
    :class:`CpgController` parameters (form, integrator, start, gains, ...).
    """
    q0 = robot.standing_roles
    ctrl = CpgController({**(params or {}), "gait": gait})
    ctrl.reset(robot, np.random.default_rng(0), dt=dt, q0=q0)
    sine = SineController({"gait": gait})
    sine.reset(robot, np.random.default_rng(0), dt=dt, q0=q0)
    shift = gait.startup_s - ctrl.start_time  # posture mode: the encoded sine runs from t = 0
    hp = ctrl.network.params
    pairs = sorted({(min(s, d), max(s, d)) for s, d in zip(hp.src, hp.dst, strict=True)})
    psi = {(int(s), int(d)): float(p) for s, d, p in zip(hp.src, hp.dst, hp.psi, strict=True)}
    idx = [robot.role_index[r] for r in ctrl.nodes]
    n = round(duration_s / dt)
    t = dt * np.arange(n)
    out, ref = np.empty((n, len(idx))), np.empty((n, len(idx)))
    lock = np.empty((n, len(pairs)))
    k_kick = None if kick is None else round(kick[1] / dt)
    for k in range(n):
        if k == k_kick:
            delta = np.zeros(len(idx))
            delta[ctrl.nodes.index(kick[0])] = kick[2]
            ctrl.network.shift_phase(delta)
        out[k] = ctrl.step(t[k], None)[idx]
        ref[k] = sine.targets(t[k] + shift)[idx]
        phi = ctrl.network.phases()
        lock[k] = [phi[d] - phi[s] - psi[s, d] for s, d in pairs]
    return CpgTrace(t=t, nodes=ctrl.nodes, output=out, sine=ref, lock_error=wrap_angle(lock),
                    edges=[(ctrl.nodes[s], ctrl.nodes[d]) for s, d in pairs],
                    kick_time=None if kick is None else kick[1])


def plot_cpg(out_dir: Path, robot: Robot, gait: SineGait, *, duration_s: float = 10.0,
             dt: float = 0.001, kick: tuple[str, float, float] | None = None,
             params: Mapping[str, Any] | None = None) -> list[Path]:
    """Write the wave-pattern PNGs (Figs. 4.3–4.6 style) and ``cpg_phase_lock.png``.

    Arguments as :func:`simulate_cpg`; returns the paths written under ``out_dir``.
    """
    trace = simulate_cpg(robot, gait, duration_s=duration_s, dt=dt, kick=kick, params=params)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for stem, title, joint in FIGURES:
        roles = [f"{s}_{joint}" for s in "lr" if f"{s}_{joint}" in trace.nodes]
        if not roles:
            continue
        fig, axes = plt.subplots(len(roles), 1, figsize=(7, 2.2 * len(roles)), sharex=True,
                                 squeeze=False)
        for ax, role in zip(axes[:, 0], roles, strict=True):
            k = trace.nodes.index(role)
            ax.plot(trace.t, trace.sine[:, k], "--", color="0.5", lw=1, label="sine")
            ax.plot(trace.t, trace.output[:, k], color="C0", lw=1.2, label="CPG")
            _mark_kick(ax, trace)
            ax.set_ylabel(f"{role} (rad)", fontsize=8)
            ax.legend(fontsize=7, loc="upper right")
        axes[0, 0].set_title(title)
        axes[-1, 0].set_xlabel("time (s)")
        paths.append(_save(fig, out_dir / f"{stem}.png"))
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for e, (src, dst) in enumerate(trace.edges):
        ax1.plot(trace.t, trace.lock_error[:, e], lw=1, label=f"{dst} − {src}")
    ax1.set_ylabel("φ_dst − φ_src − ψ (rad)", fontsize=8)
    ax1.legend(fontsize=6, ncol=2, loc="upper right")
    ax2.semilogy(trace.t, np.maximum(np.abs(trace.lock_error).max(axis=1), 1e-12), color="C3")
    ax2.set_ylabel("max |lock error| (rad)", fontsize=8)
    ax2.set_xlabel("time (s)")
    for ax in (ax1, ax2):
        _mark_kick(ax, trace)
    rec = trace.recovery_time()
    ax1.set_title("Phase differences" + ("" if np.isnan(rec) else
                                         f" (recovered to 0.01 rad in {rec:.2f} s)"))
    paths.append(_save(fig, out_dir / "cpg_phase_lock.png"))
    return paths


def _mark_kick(ax: Any, trace: CpgTrace) -> None:
    if trace.kick_time is not None:
        ax.axvline(trace.kick_time, color="C3", lw=0.8, ls=":")


def _save(fig: Any, path: Path) -> Path:
    fig.tight_layout()
    return write_figure(path, fig, dpi=90)
