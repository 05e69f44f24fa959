"""PSO (the thesis') against CMA-ES on the same budget and seeds: best fitness per evaluation.

    python benchmarks/optimizer_comparison.py --out DIR [--frequency 1.0] [--seeds 0,1,2]
        [--particles 16] [--iterations 15] [--duration 10] [--backend mujoco]

Runs one ``locoframe search`` per optimiser and seed into ``DIR/<optimizer>-s<seed>`` (resumable:
rerun the same command), neither seeded with known gaits, then prints the best fitness after
each quarter of the budget (median and range over the seeds) and writes
``DIR/optimizers.png`` (best so far against evaluations) and ``DIR/optimizers.csv``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from locoframe.experiments.gait_search import run_search

OPTIMIZERS = ("pso", "cma")


def main() -> None:
    """Run the searches, then tabulate and plot them."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--backend", default="mujoco")
    ap.add_argument("--frequency", type=float, default=1.0)
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("--particles", type=int, default=16)
    ap.add_argument("--iterations", type=int, default=15)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--workers", type=int, default=None)
    a = ap.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    rows = []
    for opt in OPTIMIZERS:
        for seed in seeds:
            out = a.out / f"{opt}-s{seed}"
            run_search(out, backend=a.backend, frequency=a.frequency, particles=a.particles,
                       iterations=a.iterations, horizon_s=a.duration, seed=seed,
                       optimizer=opt, workers=a.workers, quiet=True)
            conv = pd.read_csv(out / "convergence.csv")
            for it, best in zip(conv["iteration"], conv["best_so_far"], strict=True):
                rows.append({"optimizer": opt, "seed": seed, "iteration": int(it),
                             "evaluations": (int(it) + 1) * a.particles, "best": float(best)})
    df = pd.DataFrame(rows)
    df.to_csv(a.out / "optimizers.csv", index=False)
    budget = a.iterations * a.particles
    marks = [budget // 4, budget // 2, 3 * budget // 4, budget]
    print(f"{a.backend}, {a.frequency:g} Hz, {a.particles} particles x {a.iterations} "
          f"iterations, {a.duration:g} s horizon, seeds {seeds}: best fitness (median [min, max])")
    print(f"{'evaluations':>12} " + " ".join(f"{o:>24}" for o in OPTIMIZERS))
    for n in marks:
        cells = []
        for opt in OPTIMIZERS:
            v = df[(df.optimizer == opt) & (df.evaluations <= n)].groupby("seed")["best"].max()
            cells.append(f"{v.median():.3f} [{v.min():.3f}, {v.max():.3f}]")
        print(f"{n:12d} " + " ".join(f"{c:>24}" for c in cells))
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for i, opt in enumerate(OPTIMIZERS):
        wide = df[df.optimizer == opt].pivot(index="evaluations", columns="seed", values="best")
        x = wide.index.to_numpy()
        ax.plot(x, np.median(wide.to_numpy(), axis=1), color=f"C{i}", label=f"{opt} (median)")
        ax.fill_between(x, wide.min(axis=1), wide.max(axis=1), color=f"C{i}", alpha=0.2, lw=0)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best fitness so far (m)")
    ax.set_title(f"{a.backend}, {a.frequency:g} Hz, seeds {a.seeds} (band: min to max)",
                 fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out / "optimizers.png", dpi=90)


if __name__ == "__main__":
    main()
