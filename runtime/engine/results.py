"""Results of a run: arrays in memory, CSV or NPZ on disk, a summary for people."""

from __future__ import annotations

import base64
import csv
import difflib
import html
import importlib
import io
import os
import tempfile
import time as clock
from dataclasses import dataclass, field

import numpy as np

from .plots import figure, plot
from .sweeps import Members


def event_times(log) -> list[float]:
    """The events of a member's log, (time, what, where) rows: its instants, each once (a
    branch that switches and the `when` that this fires are one event)."""
    out: list[float] = []
    for t, _, _ in log:
        if not out or out[-1] != t:
            out.append(t)
    return out


def temporary_beside(path: str) -> str:
    """A new empty file in the folder of `path` (made where missing), to be written and then
    published in its place: a file that is never seen half-written."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".polesynth-",
                               suffix=os.path.splitext(path)[1])
    os.close(fd)
    return tmp


def publish(tmp: str, path: str) -> None:
    """The written temporary file moved to `path`, with the mode an ordinary file of the user
    gets (the umask's, not mkstemp's private 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)


def write_atomically(path: str, writer) -> None:
    """writer(a temporary path) writes the file, then it takes the place of `path`; a writer
    that fails leaves nothing behind."""
    tmp = temporary_beside(path)
    try:
        writer(tmp)
        publish(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


# how the event log writes the end of a run by `terminate("message")`
TERMINATE = "terminate: "


def results_of(model, times, series, members: Members, began: float, method: str, *,
               events=None, event_rows=None, backend: str = "python", fallback=None) -> "Results":
    """The one place a run's Results are made: what the model says of itself (its component,
    units, title, documentation) with what the run found; `began` is the run's perf_counter at
    its start."""
    return Results(model.COMPONENT, times, series, members, model.UNITS,
                   clock.perf_counter() - began, method, model.TITLE, events, event_rows,
                   backend, fallback, model.DOCS)


def stacked(model, runs: list[dict]) -> dict[str, np.ndarray]:
    """The recorded series of members run one by one, as the columns of one family."""
    return {name: np.column_stack([r[name] for r in runs]) for name in model.RECORD}


@dataclass
class Results:
    component: str
    times: np.ndarray  # (m,)
    series: dict[str, np.ndarray]  # record entry as written -> (m, batch)
    members: Members
    units: dict[str, str]
    seconds: float
    method: str
    title: str = ""  # the first line of the component's documentation
    events: list | None = None  # per member: [(time, what fired, where)]
    # with `events = true`: per member, [(time, values just before, values just after)], each
    # a dict of the recorded names
    event_rows: list | None = None
    backend: str = "python"  # or the native engine that ran it: "IDAS", "CVODES"
    fallback: str | None = None  # why the native backend did not apply, where it was asked for
    docs: dict = field(default_factory=dict)  # name -> its documentation in the spec
    # name -> (display unit, its size in SI, its zero in SI): how the summary and the plots
    # show it (`--display sv.z=mm`); the data stay SI
    display: dict = field(default_factory=dict)

    def shown(self, name: str, values):
        """`values` of `name` in its display unit, and that unit (else as they are, in SI)."""
        if name in self.display:
            unit, size, zero = self.display[name]
            return (np.asarray(values) - zero) / size, unit
        return values, self.units.get(name)

    @property
    def terminated(self):
        """Where `terminate` ended the run: (time, message), or None; of a family, that of each
        member, in order."""
        ends = [next(((t, what[len(TERMINATE):]) for t, what, _ in reversed(log)
                      if what.startswith(TERMINATE)), None) for log in self.events or []]
        ends += [None] * (self.members.size - len(ends))
        return ends[0] if self.members.size == 1 else ends

    def column_names(self, name: str) -> list[str]:
        if self.members.size == 1 and not self.members.labels[0]:
            return [name]
        return [f"{name}[{label}]" for label in self.members.labels]

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.series:
            close = difflib.get_close_matches(str(name), list(self.series), n=1)
            raise KeyError(f"`{name}` is not recorded in this run"
                           + (f"; did you mean `{close[0]}`?" if close else "")
                           + " (the `record` of the `simulate` block chooses what is)")
        return self.series[name]

    def write(self, path: str, displayed: bool = False) -> None:
        """CSV for `.csv`, NumPy for `.npz`; written to a temporary file first, so that a run
        that fails midway never leaves a file that looks complete. `displayed`: the CSV's
        displayed variables in their display units (`sv.z [mm]`); NPZ is SI always."""
        if path.lower().endswith(".npz"):
            write_atomically(path, self._write_npz)
        else:
            write_atomically(path, lambda tmp: self._write_csv(tmp, displayed))

    def _write_csv(self, path, displayed: bool = False):
        with open(path, "w", newline="") as f:
            out = csv.writer(f)
            header = ["time"]
            for name in self.series:
                shown = displayed and name in self.display
                header += [f"{c} [{self.display[name][0]}]" if shown else c
                           for c in self.column_names(name)]
            out.writerow(header)
            table = np.column_stack([self.times] + [
                self.shown(n, self.series[n])[0] if displayed else self.series[n]
                for n in self.series])
            for row in self._with_event_rows(table):
                out.writerow([format(v, ".12g") for v in row])

    def with_event_rows(self):
        """(times, series) with the rows on both sides of each event (`events = true`), as
        the CSV has them and the plots draw them: a jump as a jump."""
        if not self.event_rows:
            return self.times, self.series
        table = np.array(self._with_event_rows(np.column_stack(
            [self.times] + [self.series[n] for n in self.series])), dtype=float)
        width = self.members.size
        series = {name: table[:, 1 + k * width: 1 + (k + 1) * width]
                  for k, name in enumerate(self.series)}
        return table[:, 0], series

    def _with_event_rows(self, table):
        """The rows, and with `events = true` a row just before and one just after each
        event (the time twice; an event on an output time replaces its row by the two). The
        other members' columns there are interpolated."""
        if not self.event_rows:
            return table
        names = list(self.series)
        width = self.members.size
        extra = []
        for member, rows in enumerate(self.event_rows):
            for t, before, after in rows:
                for side in (before, after):
                    row = [t]
                    for name in names:
                        for k in range(width):
                            row.append(side[name] if k == member else
                                       float(np.interp(t, self.times, self.series[name][:, k])))
                    extra.append(row)
        event_times = {row[0] for row in extra}
        kept = [list(r) for r in table if r[0] not in event_times]
        return sorted(kept + extra, key=lambda r: r[0])

    def _write_npz(self, path):
        arrays = {"time": self.times, "labels": np.array(self.members.labels)}
        if self.events is not None:  # member, time, what fired (as written, where)
            rows = [(k, t, f"{what} ({place[0]}:{place[1]})" if place else what)
                    for k, log in enumerate(self.events) for t, what, place in log]
            arrays["events_member"] = np.array([r[0] for r in rows], dtype=int)
            arrays["events_time"] = np.array([r[1] for r in rows], dtype=float)
            arrays["events_what"] = np.array([r[2] for r in rows], dtype=str)
        ends = [self.terminated] if self.members.size == 1 else self.terminated
        if any(end is not None for end in ends):  # a single run's as scalars, a family's by member
            times = [end[0] if end else np.nan for end in ends]
            messages = [end[1] if end else "" for end in ends]
            one = self.members.size == 1
            arrays["terminated_time"] = np.array(times[0] if one else times, dtype=float)
            arrays["terminated_message"] = np.array(messages[0] if one else messages, dtype=str)
        for name, values in self.series.items():
            arrays[name] = values
        for name, values in self.members.values.items():
            arrays[f"param:{name}"] = values
        for name, stats in self.summary().items():
            for key, value in stats.items():
                arrays[f"summary:{name}:{key}"] = value
        with open(path, "wb") as f:
            np.savez(f, **arrays)

    # ---- as data: pandas, xarray --------------------------------------------------------

    def to_pandas(self):
        """A DataFrame with the time as index and a column per record entry; a family's or a
        study's columns are a MultiIndex (variable, member, the swept parameters)."""
        pd = _need("pandas")
        index = pd.Index(self.times, name="time")
        names = list(self.series)
        if self.members.size == 1 and not self.members.labels[0]:
            return pd.DataFrame({n: self.series[n][:, 0] for n in names}, index=index)
        swept = list(self.members.values)
        tuples = [(n, k, *(float(self.members.values[p][k]) for p in swept))
                  for n in names for k in range(self.members.size)]
        columns = pd.MultiIndex.from_tuples(tuples, names=["variable", "member", *swept])
        table = np.column_stack([self.series[n] for n in names])
        return pd.DataFrame(table, index=index, columns=columns)

    def to_xarray(self):
        """A Dataset: a variable per record entry over (time, member), the swept parameters
        as coordinates along `member`, units and documentation as attributes."""
        xr = _need("xarray")
        coords = {"time": ("time", self.times, {"units": "s"}),
                  "member": ("member", np.arange(self.members.size)),
                  "label": ("member", np.array(self.members.labels, dtype=str))}
        for name, values in self.members.values.items():
            coords[name] = ("member", np.asarray(values, dtype=float),
                            _attributes(name, self.units, self.docs))
        data = {name: (("time", "member"), values, _attributes(name, self.units, self.docs))
                for name, values in self.series.items()}
        return xr.Dataset(data, coords=coords,
                          attrs={"component": self.component, "title": self.title,
                                 "method": self.method, "backend": self.backend})

    def plot(self, path: str | None = None, variables: list[str] | None = None):
        """The plot of `polesynth run --plot`: written to `path`, or returned as a matplotlib
        figure (in a notebook, shown); `variables` chooses the panels (default: every recorded
        variable)."""
        names = None if variables is None else self.recorded_names(variables, "variables")
        if path is not None:
            plot(self, path, names)
            return None
        return figure(self, names)

    def recorded_names(self, names, what: str) -> list[str]:
        """`names` checked to be recorded (a KeyError that suggests the nearest, else)."""
        for name in names:
            self[name]
        if not names:
            raise KeyError(f"{what}: name at least one recorded variable")
        return list(names)

    def _repr_html_(self) -> str:
        """In Jupyter: the summary as a table, and the plot."""
        rows = "".join(f"<tr><td>{html.escape(line.strip())}</td></tr>"
                       for line in self.report().splitlines()[1:])
        fig = figure(self)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=80)
        import matplotlib.pyplot as plt  # deferred: only a notebook's picture needs it

        plt.close(fig)
        image = base64.b64encode(buffer.getvalue()).decode()
        return (f"<div><b>{html.escape(self.report().splitlines()[0])}</b><table>{rows}</table>"
                f'<img src="data:image/png;base64,{image}"/></div>')

    def summary(self) -> dict[str, dict[str, float]]:
        """Statistics over the members of each recorded variable at the end of the run."""
        out = {}
        for name, values in self.series.items():
            end = values[-1]
            out[name] = {
                "mean": float(np.mean(end)), "std": float(np.std(end)),
                "min": float(np.min(end)), "p5": float(np.percentile(end, 5)),
                "p50": float(np.percentile(end, 50)), "p95": float(np.percentile(end, 95)),
                "max": float(np.max(end)),
            }
        return out

    def report(self) -> str:
        lines = []
        size = self.members.size
        what = "1 run" if size == 1 else f"{size} members" + (" (Monte Carlo)" if self.members.monte_carlo else "")
        events = ""
        if self.events is not None:
            count = sum(len(event_times(log)) for log in self.events)
            events = f", {count} event{'s' if count != 1 else ''}"
        engine = f" (native: {self.backend})" if self.backend != "python" else ""
        lines.append(f"{self.component}: {what}, t = {self.times[0]:g} .. {self.times[-1]:g} s, "
                     f"{self.method}{engine}{events}, {self.seconds:.2f} s")
        ends = [self.terminated] if size == 1 else self.terminated
        for label, end in zip(self.members.labels, ends):
            if end is not None:
                lines.append(f"terminated at t = {end[0]:.6g} s: {end[1]}"
                             + (f" (for {label})" if size > 1 else ""))
        if self.members.monte_carlo:
            for name, s in self.summary().items():
                unit = f" {self.units[name]}" if name in self.units else ""
                lines.append(f"  {name} at the end: mean {s['mean']:.6g}, sd {s['std']:.3g}, "
                             f"5% {s['p5']:.6g}, 95% {s['p95']:.6g}{unit}")
            return "\n".join(lines)
        for name, values in self.series.items():
            last, unit = self.shown(name, values[-1])
            unit = "" if unit is None else f" [{unit}]" if name in self.display else f" {unit}"
            for column, v in zip(self.column_names(name), last):
                lines.append(f"  {column} = {v:.6g}{unit}")
        return "\n".join(lines)


def _need(module: str):
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"{module} is not installed: pip install 'polesynth[data]'") from None


def _attributes(name: str, units: dict, docs: dict) -> dict:
    out = {}
    if name in units:
        out["units"] = units[name]
    if docs.get(name):
        out["long_name"] = docs[name]
    return out
