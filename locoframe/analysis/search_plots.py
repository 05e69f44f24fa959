"""Plots people look at after a search or a walk: the convergence of a search (thesis Fig. 2.3)
and joint trajectories, commanded against measured servo angle (Figs. 2.4–2.7)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.execution.files import write_figure
from locoframe.observer import Needs, Observer
from locoframe.robot import Robot


def _pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend, imported when a plot is drawn (a walk that
    plots nothing starts without it; docs/timing.md §6)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_convergence(iterations: list[int], best: list[float], mean: list[float],
                     path: Path, *, title: str = "search") -> Path:
    """Best-so-far and mean fitness per iteration (one point each)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 3.4))
    ax.plot(iterations, best, "-", color="C3", label="best so far")
    ax.plot(iterations, mean, ".-", color="0.5", ms=3, label="iteration mean")
    ax.set_xlabel("iteration")
    ax.set_ylabel("fitness")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return write_figure(path, fig, dpi=110)


class TrajectoryRecorder(Observer):
    """Observer: servo targets sent (after the target filter) and angles measured after the
    step, of chosen roles, every ``every`` steps; role convention, for :meth:`plot`."""

    needs = Needs(targets=True)

    def __init__(self, robot: Robot, roles: list[str], every: int = 5):
        self.idx = [robot.role_index[r] for r in roles]
        self.roles, self.every, self._sign = roles, every, robot.sign
        self.t: list[float] = []
        self.commanded: list[np.ndarray] = []
        self.measured: list[np.ndarray] = []
        self._k = 0

    def on_targets(self, t: float, q_target: np.ndarray) -> None:
        """Keep the targets of the steps recorded."""
        if self._k % self.every == 0:
            self.t.append(t)
            self.commanded.append((self._sign * q_target)[self.idx])

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Nothing before the step."""

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """The angles reached at the end of a recorded step."""
        if self._k % self.every == 0:
            self.measured.append((self._sign * backend.joint_state()[0])[self.idx])
        self._k += 1

    def plot(self, path: Path, *, title: str = "joint trajectories") -> Path:
        """One panel per role: commanded (dashed) and measured (solid), degrees."""
        t = np.array(self.t)
        cmd, meas = np.degrees(np.array(self.commanded)), np.degrees(np.array(self.measured))
        n = len(self.roles)
        plt = _pyplot()
        fig, axes = plt.subplots(n, 1, figsize=(6.5, 1.6 * n), sharex=True, squeeze=False)
        for i, (ax, role) in enumerate(zip(axes[:, 0], self.roles, strict=True)):
            ax.plot(t, cmd[:, i], "--", color="C0", lw=1, label="commanded")
            ax.plot(t, meas[:, i], "-", color="C3", lw=1, label="measured")
            ax.set_ylabel(f"{role}\n(deg)", fontsize=7)
            ax.tick_params(labelsize=7)
        axes[0, 0].legend(fontsize=7, loc="upper right")
        axes[0, 0].set_title(title, fontsize=9)
        axes[-1, 0].set_xlabel("time (s)")
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return path
