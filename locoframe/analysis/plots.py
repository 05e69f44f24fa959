"""Plots of sampled indicators: one figure per indicator, one panel per component, values by
Poincaré section (each sample a dot, mean ± standard deviation as a bar)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from locoframe.execution.files import write_figure


def plot_sections(samples: pd.DataFrame, out_dir: Path) -> list[Path]:
    """Write ``<indicator>.png`` per indicator under ``out_dir``; returns the paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, df in samples.groupby("indicator", sort=True):
        comps = list(dict.fromkeys(df["component"]))
        ncol = min(4, len(comps))
        nrow = -(-len(comps) // ncol)
        fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.8 * nrow), squeeze=False)
        for ax in axes.flat[len(comps):]:
            ax.set_visible(False)
        for ax, comp in zip(axes.flat, comps, strict=False):
            d = df[df["component"] == comp]
            for section, g in d.groupby("section"):
                v = g["value"].dropna().to_numpy()
                jitter = np.linspace(-0.01, 0.01, len(v)) if len(v) > 1 else np.zeros(len(v))
                ax.plot(section + jitter, v, ".", ms=3, color="0.4")
                if len(v) > 1:
                    ax.errorbar(section + 0.02, v.mean(), yerr=v.std(ddof=1), fmt="o",
                                color="C3", ms=4, capsize=3)
            ax.set_title(f"{name}.{comp}", fontsize=9)
            ax.set_xlabel("gait section")
            ax.set_xticks(sorted(d["section"].unique()))
            ax.tick_params(labelsize=7)
        fig.tight_layout()
        paths.append(write_figure(out_dir / f"{name}.png", fig, dpi=90))
    return paths
