"""Plots: of a run (one panel per recorded variable against time, one curve per member), of
frequency responses (Bode), of steady characteristics and of fits."""

from __future__ import annotations

import os
import textwrap
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # results.py imports this module to draw
    from .results import Results

MAX_CURVES = 200  # a Monte-Carlo study beyond this is drawn as a band


def _pyplot():
    import matplotlib  # deferred: 0.6 s to import, and only a plot needs it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # once the backend is chosen

    return plt


def _save(fig, path: str) -> None:
    fig.tight_layout()
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fig.savefig(path, format="svg" if path.endswith(".svg") else "png", dpi=110)
    _pyplot().close(fig)


# the time axis's unit by the run's length: (below this many seconds, the unit, its seconds)
TIME_UNITS = ((1.0, "ms", 1e-3), (300.0, "s", 1.0), (3 * 3600.0, "min", 60.0),
              (float("inf"), "h", 3600.0))


def time_unit(span: float) -> tuple[str, float]:
    """The unit a time axis of `span` seconds reads best in, and its length in seconds."""
    return next((unit, seconds) for below, unit, seconds in TIME_UNITS if span < below)


def plot(results: Results, path: str, names: list[str] | None = None, scheme=None) -> None:
    _save(figure(results, names, scheme), path)


def figure(results: Results, names: list[str] | None = None, scheme=None):
    """The figure of a run: one panel per recorded variable (those of `names`, in that order,
    where given), one curve per member; the time in ms, s, min or h by the run's length.
    `scheme`: (a function that draws the model's scheme into an Axes, the picture's height
    over its width) for a first panel above the others (`--plot-scheme`)."""
    plt = _pyplot()

    names = list(results.series) if names is None else list(names)
    times, series = results.with_event_rows()
    unit_of_time, seconds = time_unit(float(times[-1] - times[0]) if len(times) else 0.0)
    times = times / seconds
    top = min(max(8 * scheme[1], 1.5), 6.0) if scheme else 0.0
    fig, axes = plt.subplots(len(names) + bool(scheme), 1, figsize=(8, 2.4 * len(names) + 0.6
                                                                      + top), squeeze=False,
                             gridspec_kw={"height_ratios": [top / 2.4] * bool(scheme)
                                          + [1] * len(names)})
    if scheme:
        scheme[0](axes[0, 0])
        axes = axes[1:]
    for ax in axes[:-1, 0]:
        ax.sharex(axes[-1, 0])
        ax.tick_params(labelbottom=False)
    labels = results.members.labels
    for ax, name in zip(axes[:, 0], names):
        values, unit = results.shown(name, series[name])
        if results.members.monte_carlo and values.shape[1] > MAX_CURVES:
            lo, mid, hi = np.percentile(values, [5, 50, 95], axis=1)
            ax.fill_between(times, lo, hi, alpha=0.3, label="5% .. 95%")
            ax.plot(times, mid, label="median")
        else:
            for k in range(values.shape[1]):
                ax.plot(times, values[:, k], label=labels[k] or None, lw=1.2)
        ax.set_ylabel(f"{name} [{unit}]" if unit else name)
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", useOffset=False)  # a flat curve reads as its value
        if values.shape[1] > 1 and values.shape[1] <= 12 or results.members.monte_carlo and \
                values.shape[1] > MAX_CURVES:
            ax.legend(fontsize="small", loc="best")
    axes[-1, 0].set_xlabel(f"time [{unit_of_time}]")
    title = f"{results.component}: {results.title}" if results.title else results.component
    fig.suptitle(textwrap.fill(title, 90), fontsize="medium")
    fig.tight_layout()
    return fig


def surface_reason(results: Results) -> str | None:
    """Why a run has no 3-D plot (a family of one swept parameter has), or None."""
    if results.members.monte_carlo:
        return "a Monte-Carlo study's members have no order to draw a surface over"
    swept = list(results.members.values)
    if len(swept) != 1:
        return ("a 3-D plot draws a family of one swept parameter over time and that "
                f"parameter; this run sweeps {len(swept) or 'no'} parameter"
                + ("s" if len(swept) != 1 else ""))
    if results.members.size < 2:
        return "a 3-D plot needs at least two members"
    return None


def surfaces(results: Results, path: str) -> None:
    """One 3-D panel per recorded variable: its value over time and the swept parameter, the
    members in the parameter's order (CoCoViLa's Process 3D)."""
    plt = _pyplot()
    (name_p, values_p), = results.members.values.items()
    order = np.argsort(np.asarray(values_p, dtype=float))
    names = list(results.series)
    unit_of_time, seconds = time_unit(float(results.times[-1] - results.times[0]))
    fig = plt.figure(figsize=(8, 4.8 * len(names) + 0.6))
    shown_p, unit_p = results.shown(name_p, np.asarray(values_p, dtype=float))
    T, P = np.meshgrid(results.times / seconds, np.asarray(shown_p)[order])
    for k, name in enumerate(names):
        ax = fig.add_subplot(len(names), 1, k + 1, projection="3d")
        values, unit = results.shown(name, results.series[name])
        ax.plot_surface(T, P, np.asarray(values)[:, order].T, cmap="viridis", linewidth=0,
                        antialiased=True)
        ax.set_xlabel(f"time [{unit_of_time}]")
        ax.set_ylabel(f"{name_p} [{unit_p}]" if unit_p else name_p)
        ax.set_zlabel(f"{name} [{unit}]" if unit else name)
    title = f"{results.component}: {results.title}" if results.title else results.component
    fig.suptitle(textwrap.fill(title, 90), fontsize="medium")
    with np.errstate(over="ignore"):  # mplot3d's projection of the layout's probe points
        _save(fig, path)


def bode(responses, path: str, title: str, labels=None) -> None:
    """Magnitude (dB) and phase (degrees) against frequency, one curve per response."""
    plt = _pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for k, r in enumerate(responses):
        label = labels[k] if labels else r.how
        style = dict(marker="o", ms=4) if r.measured else {}  # a measured point is a point
        top.semilogx(r.frequencies, r.magnitude_db, label=label, **style)
        bottom.semilogx(r.frequencies, r.phase_deg, label=label, **style)
    top.set_ylabel("magnitude [dB]")
    bottom.set_ylabel("phase [deg]")
    bottom.set_xlabel("frequency [Hz]")
    for ax in (top, bottom):
        ax.grid(True, which="both", alpha=0.3)
    if len(responses) > 1:
        top.legend(fontsize="small")
    fig.suptitle(title, fontsize="medium")
    _save(fig, path)


def characteristic(values, table: dict, name: str, units: dict, path: str, title: str) -> None:
    """The steady states of each recorded variable against the swept value."""
    plt = _pyplot()
    fig, axes = plt.subplots(len(table), 1, sharex=True, figsize=(7, 2.4 * len(table) + 0.6),
                             squeeze=False)
    for ax, (record, column) in zip(axes[:, 0], table.items()):
        ax.plot(values, column, marker=".", lw=1.2)
        ax.set_ylabel(f"{record} [{units[record]}]" if record in units else record)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel(f"{name} [{units[name]}]" if name in units else name)
    fig.suptitle(f"{title}: steady states", fontsize="medium")
    _save(fig, path)


def fitted(result, path: str, title: str, units: dict) -> None:
    """Each fitted column: the data as points, the run at the fitted values as a line."""
    plt = _pyplot()
    columns = result.columns
    fig, axes = plt.subplots(len(columns), 1, sharex=True, figsize=(8, 2.4 * len(columns) + 0.6),
                             squeeze=False)
    runs = {}
    for record in result.results.series:
        for k, column in enumerate(result.results.column_names(record)):
            runs[column] = result.results.series[record][:, k]
    unit_of_time, seconds = time_unit(float(result.results.times[-1] - result.results.times[0]))
    for ax, column in zip(axes[:, 0], columns):
        times, values = result.data[column]
        ax.plot(times / seconds, values, ".", ms=3, label="data")
        ax.plot(result.results.times / seconds, runs[column], lw=1.4, label="fit")
        record = column.partition("[")[0]
        ax.set_ylabel(f"{column} [{units[record]}]" if record in units else column)
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="y", useOffset=False)
        ax.legend(fontsize="small")
    axes[-1, 0].set_xlabel(f"time [{unit_of_time}]")
    fig.suptitle(f"{title}: fitted", fontsize="medium")
    _save(fig, path)
