"""Plots of a run: one panel per recorded variable against time, one curve per member."""

from __future__ import annotations

import os
import textwrap

from .results import Results

MAX_CURVES = 200  # a Monte-Carlo study beyond this is drawn as a band


def plot(results: Results, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    names = list(results.series)
    times, series = results.with_event_rows()
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 2.4 * len(names) + 0.6),
                             squeeze=False)
    labels = results.members.labels
    for ax, name in zip(axes[:, 0], names):
        values = series[name]
        if results.members.monte_carlo and values.shape[1] > MAX_CURVES:
            lo, mid, hi = np.percentile(values, [5, 50, 95], axis=1)
            ax.fill_between(times, lo, hi, alpha=0.3, label="5% .. 95%")
            ax.plot(times, mid, label="median")
        else:
            for k in range(values.shape[1]):
                ax.plot(times, values[:, k], label=labels[k] or None, lw=1.2)
        unit = results.units.get(name)
        ax.set_ylabel(f"{name} [{unit}]" if unit else name)
        ax.grid(True, alpha=0.3)
        if values.shape[1] > 1 and values.shape[1] <= 12 or results.members.monte_carlo and \
                values.shape[1] > MAX_CURVES:
            ax.legend(fontsize="small", loc="best")
    axes[-1, 0].set_xlabel("time [s]")
    title = f"{results.component}: {results.title}" if results.title else results.component
    fig.suptitle(textwrap.fill(title, 90), fontsize="medium")
    fig.tight_layout()
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fig.savefig(path, format="svg" if path.endswith(".svg") else "png", dpi=110)
    plt.close(fig)
