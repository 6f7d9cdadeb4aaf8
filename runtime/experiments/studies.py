"""Studies: the members of a sweep or a Monte-Carlo study in chunks, run in this process or on a
Dask cluster, gathered in member order.

A worker is sent the generated module's source, not the spec: it needs polesynth, not the
files. With a results folder, every chunk is written as it arrives (and a study interrupted is
continued with `resume`, without running its finished chunks again), and the summaries are
computed streaming: the memory of a study is that of its summary and of the chunks in flight,
not of every trajectory. A chunk's members integrate on their own steps on the native backend,
so that its results do not depend on how the members are chunked, nor on the number of workers.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import time as clock
import types
from dataclasses import dataclass

import numpy as np

from .. import model_api
from ..engine.results import Results, results_of, write_atomically
from ..engine.sweeps import Members
from ..errors import ModelError
from ..hosts import module_digest
from ..native.functions import threads
from ..simulation import members_of, read_settings, run

CHUNK = 250  # members a chunk, unless told
RESERVOIR = 4096  # members whose trajectories the percentiles come from, chosen at random
STATS = ("mean", "sd", "min", "p5", "p50", "p95", "max")


@dataclass(frozen=True)
class Chunk:
    number: int
    start: int
    stop: int

    @property
    def name(self) -> str:
        return f"chunk-{self.number:06d}.npz"


def chunks_of(size: int, chunk: int) -> list[Chunk]:
    return [Chunk(k, a, min(a + chunk, size)) for k, a in enumerate(range(0, size, chunk))]


# ---- on a worker -------------------------------------------------------------------------------

_MODULES: dict[str, types.ModuleType] = {}


def module_from_source(source: str, name: str) -> types.ModuleType:
    """The generated module of `source`, compiled once a process."""
    digest = hashlib.sha256(source.encode()).hexdigest()[:24]
    if digest not in _MODULES:
        _MODULES[digest] = model_api.load(model_api.compile_source(source, name),
                                          f"polesynth_model_{digest}", name, source)
    return _MODULES[digest]


def run_chunk(source: str, filename: str, given: dict, values: dict, labels: list[str],
              monte_carlo: bool, backend: str | None, settings: dict | None = None):
    """One chunk's run: (times, series, engine, fallback); `settings` override the model's
    `simulate` settings (a user's flags)."""
    model = module_from_source(source, filename)
    results = run(model, given, backend=backend, settings=settings,
                  members=Members(values, labels, monte_carlo))
    return results.times, results.series, results.backend, results.fallback


# ---- the summary, streaming --------------------------------------------------------------------


class Summary:
    """Mean and standard deviation over the members at every sample (Chan's merge of the
    chunks' moments, in chunk order, so that the figures do not depend on the order of
    arrival), minimum and maximum, percentiles from a reservoir of members chosen at random
    (exact while the study has at most RESERVOIR members), and every member's final values."""

    def __init__(self, names: list[str], samples: int, size: int):
        self.names, self.size = names, size
        rng = np.random.default_rng(12345)
        self.kept = np.sort(rng.choice(size, RESERVOIR, replace=False)) if size > RESERVOIR \
            else np.arange(size)
        self.count = 0
        self.mean = {n: np.zeros(samples) for n in names}
        self.m2 = {n: np.zeros(samples) for n in names}
        self.low = {n: np.full(samples, np.inf) for n in names}
        self.high = {n: np.full(samples, -np.inf) for n in names}
        self.final = {n: np.full(size, np.nan) for n in names}
        self.reservoir = {n: np.full((samples, len(self.kept)), np.nan) for n in names}
        self.pending: dict[int, tuple] = {}
        self.next = 0

    def partial(self, chunk: Chunk, series: dict) -> dict:
        """What a chunk adds, as arrays (what a chunk file holds)."""
        picks = (self.kept >= chunk.start) & (self.kept < chunk.stop)
        out = {"count": np.array(chunk.stop - chunk.start)}
        for n in self.names:
            values = series[n]
            mean = values.mean(axis=1)
            out[f"mean:{n}"] = mean
            out[f"m2:{n}"] = ((values - mean[:, None]) ** 2).sum(axis=1)
            out[f"min:{n}"] = values.min(axis=1)
            out[f"max:{n}"] = values.max(axis=1)
            out[f"final:{n}"] = values[-1]
            out[f"kept:{n}"] = values[:, self.kept[picks] - chunk.start]
        return out

    def add(self, chunk: Chunk, part: dict) -> None:
        picks = (self.kept >= chunk.start) & (self.kept < chunk.stop)
        for n in self.names:
            self.final[n][chunk.start:chunk.stop] = part[f"final:{n}"]
            self.reservoir[n][:, picks] = part[f"kept:{n}"]
            np.minimum(self.low[n], part[f"min:{n}"], out=self.low[n])
            np.maximum(self.high[n], part[f"max:{n}"], out=self.high[n])
        self.pending[chunk.number] = (int(part["count"]), {n: part[f"mean:{n}"] for n in
                                                           self.names},
                                      {n: part[f"m2:{n}"] for n in self.names})
        while self.next in self.pending:
            count, mean, m2 = self.pending.pop(self.next)
            total = self.count + count
            for n in self.names:
                delta = mean[n] - self.mean[n]
                self.mean[n] = self.mean[n] + delta * (count / total)
                self.m2[n] = self.m2[n] + m2[n] + delta ** 2 * (self.count * count / total)
            self.count = total
            self.next += 1

    def statistics(self) -> dict[str, dict[str, np.ndarray]]:
        """name -> statistic -> its value at every sample."""
        out = {}
        for n in self.names:
            p5, p50, p95 = np.percentile(self.reservoir[n], [5, 50, 95], axis=1)
            out[n] = {"mean": self.mean[n], "sd": np.sqrt(self.m2[n] / max(self.count, 1)),
                      "min": self.low[n], "p5": p5, "p50": p50, "p95": p95,
                      "max": self.high[n]}
        return out


# ---- the results folder ------------------------------------------------------------------------


def _atomic(path: str, write) -> None:
    """write(an open binary file) writes the file at `path`, seen whole or not at all."""
    def into(tmp):
        with open(tmp, "wb") as f:
            write(f)

    write_atomically(path, into)


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _differences(found: dict, manifest: dict) -> str:
    """What differs between the study of a folder's manifest and this one, in words."""
    theirs, ours = found.get("parts"), manifest["parts"]
    if not isinstance(theirs, dict):
        return "another spec, host module, parameters, members or chunks"
    out = []
    for name, value in ours.items():
        there = theirs.get(name)
        if json.loads(json.dumps(value)) == there:
            continue
        if name in ("model", "host modules"):
            out.append(f"another {name[:-1] if name.endswith('s') else name}"
                       + (" (the spec or the compiler changed)" if name == "model" else ""))
        else:
            out.append(f"the {name}: {_shown(there)} there, {_shown(value)} here")
    return "; ".join(out) or "another study"


def _shown(value) -> str:
    if isinstance(value, list):
        return ", ".join(f"{n}={v:g}" for n, v in value) or "none"
    return "none" if value is None else str(value)


class Folder:
    """A study's results folder: `manifest.json` (what the study is), a file per finished
    chunk (written whole or not at all, with the study's key), and at the end `summary.npz`.
    A chunk counts as finished only if it is intact and holds this study's key: a chunk of
    another study, or a damaged one, is run again, never mixed in."""

    def __init__(self, path: str, manifest: dict, resume: bool):
        self.path = path
        self.manifest = manifest
        self.key = manifest["key"]
        self.created = not os.path.exists(path)  # removed again if the study fails at once
        existing = os.path.join(path, "manifest.json")
        if os.path.exists(path) and not os.path.isdir(path):
            raise ModelError(f"--out {path}: a file, not a study folder; results folders are "
                             "for studies, a single run writes .csv or .npz")
        if resume:
            try:
                with open(existing) as f:
                    found = json.load(f)
            except (OSError, ValueError):
                found = None
            if not isinstance(found, dict):
                raise ModelError(f"--resume: {path} holds no study to continue (no readable "
                                 "manifest.json)")
            if found.get("key") != manifest["key"]:
                raise ModelError(f"--resume: {path} holds a different study "
                                 f"({_differences(found, manifest)}); "
                                 "continue it with the same command, or start this one in "
                                 "another folder")
        else:
            leftovers = sorted(n for n in os.listdir(path)
                               if n == "manifest.json" or n.startswith("chunk-")) \
                if os.path.isdir(path) else []
            if leftovers:
                raise ModelError(f"--out {path}: the folder holds a study already; --resume "
                                 f"continues it, or choose another folder (it has "
                                 f"{leftovers[-1]})")
            os.makedirs(path, exist_ok=True)
            _atomic(existing, lambda f: f.write(json.dumps(manifest, indent=1).encode()))

    def abandon(self) -> None:
        """A study that failed before it finished a chunk leaves no folder it created."""
        if self.created and not any(n.startswith("chunk-") for n in os.listdir(self.path)):
            shutil.rmtree(self.path, ignore_errors=True)

    def finished(self, chunks: list[Chunk]) -> list[Chunk]:
        return [c for c in chunks if self.read_chunk(c) is not None]

    def write_chunk(self, chunk: Chunk, arrays: dict) -> None:
        _atomic(os.path.join(self.path, chunk.name),
                lambda f: np.savez(f, key=np.array(self.key), **arrays))

    def read_chunk(self, chunk: Chunk) -> dict | None:
        """The chunk's arrays, or None where it is missing, damaged or of another study."""
        path = os.path.join(self.path, chunk.name)
        if not os.path.exists(path):
            return None
        try:
            with np.load(path, allow_pickle=False) as data:
                arrays = {k: data[k] for k in data.files}
        except Exception:  # a damaged file: numpy raises what its zip and format readers do
            return None
        if str(arrays.pop("key", "")) != self.key:
            return None
        return arrays

    def write_summary(self, arrays: dict) -> None:
        _atomic(os.path.join(self.path, "summary.npz"), lambda f: np.savez(f, **arrays))


# ---- the study ---------------------------------------------------------------------------------


@dataclass
class Study:
    """What a study ran: the samples' times, its members, the engine, and either every
    trajectory (`results`) or, with a results folder, the summary."""

    results: Results | None
    summary: Summary | None
    times: np.ndarray
    members: Members
    engine: str
    fallback: str | None
    seconds: float
    reused: int  # chunks found finished in the folder


def run_study(model, given: dict, chunk: int = CHUNK, workers: int | None = None,
              scheduler: str | None = None, folder: str | None = None, resume: bool = False,
              trajectories: bool = False, backend: str | None = None, progress=None,
              spec: str = "", settings: dict | None = None) -> Study:
    """The study of the model's sweeps, chunk by chunk; `settings` override its `simulate`
    settings in every chunk (and are part of a results folder's key)."""
    settings = dict(settings or {})
    began = clock.perf_counter()
    members = members_of(model, given)
    chunks = chunks_of(members.size, chunk)
    source = _source(model)
    names = list(model.RECORD)
    store = None
    if folder is not None:
        hosts = [module_digest(m, d) for m, d in model.HOSTS]
        key = hashlib.sha256(json.dumps([source, hosts, sorted(given.items()), members.size,
                                         chunk, backend, trajectories, sorted(settings.items())]
                                        ).encode()).hexdigest()[:24]
        # what the key is made of, each part on its own: a refused --resume says which differs
        parts = {"model": _digest(source), "host modules": _digest(json.dumps(hosts)),
                 "parameters set": sorted(given.items()), "members": members.size,
                 "chunk size": chunk, "backend": backend, "trajectories": trajectories,
                 "settings": sorted(settings.items())}
        store = Folder(folder, {"key": key, "spec": spec, "component": model.COMPONENT,
                                "given": given, "members": members.size, "chunk": chunk,
                                "record": names, "trajectories": trajectories,
                                "parts": parts}, resume)
    done = store.finished(chunks) if store is not None else []
    todo = [c for c in chunks if c not in done]
    summary = series = times = None
    state = {"engine": "python", "fallback": None}

    def arrived(c: Chunk, t, part_series, engine, fallback):
        nonlocal summary, series, times
        if times is None:
            times = t
            if store is not None:
                summary = Summary(names, len(times), members.size)
            else:
                series = {n: np.empty((len(times), members.size)) for n in names}
        state["engine"], state["fallback"] = engine, fallback or state["fallback"]
        if store is None:
            for n in names:
                series[n][:, c.start:c.stop] = part_series[n]
            return
        part = summary.partial(c, part_series)
        extra = {f"series:{n}": part_series[n] for n in names} if trajectories else {}
        store.write_chunk(c, {"time": times, "engine": np.array(engine), **part, **extra})
        summary.add(c, part)

    for c in done:  # what an interrupted study finished already
        data = store.read_chunk(c)
        if summary is None:
            times = data["time"]
            summary = Summary(names, len(times), members.size)
        state["engine"] = str(data["engine"])
        summary.add(c, data)
    if progress is not None:
        progress.begin(members.size, sum(c.stop - c.start for c in done))
    tasks = [(c, {k: v[c.start:c.stop] for k, v in members.values.items()},
              members.labels[c.start:c.stop]) for c in todo]
    run_all = _on_dask if (workers or scheduler) else _here
    try:
        run_all(model, source, given, tasks, members.monte_carlo, backend, workers, scheduler,
                arrived, progress, settings)
    except BaseException:
        if store is not None:
            store.abandon()
        raise
    results = None
    if store is None:
        results = results_of(model, times, series, members, began,
                             read_method(model, given, settings),
                             backend=state["engine"], fallback=state["fallback"])
    else:
        store.write_summary(_summary_arrays(summary, times, members))
    return Study(results, summary, times, members, state["engine"], state["fallback"],
                 clock.perf_counter() - began, len(done))


def read_method(model, given, settings: dict | None = None) -> str:
    return read_settings(model, model.parameters(given), settings).method


def _source(model) -> str:
    return model_api.source_of(model)


def _here(model, source, given, tasks, monte_carlo, backend, workers, scheduler, arrived,
          progress, settings):
    for c, values, labels in tasks:
        results = run(model, given, backend=backend, settings=settings,
                      members=Members(values, labels, monte_carlo))
        arrived(c, results.times, results.series, results.backend, results.fallback)
        if progress is not None:
            progress.advance(c.stop - c.start)


def _on_dask(model, source, given, tasks, monte_carlo, backend, workers, scheduler, arrived,
             progress, settings):
    try:
        from dask.distributed import Client, LocalCluster, as_completed  # an optional extra
    except ImportError:
        raise ModelError("studies on Dask need dask and distributed: pip install "
                         "'polesynth[dask]'") from None
    cluster = None
    try:
        if scheduler:
            client = Client(scheduler, timeout="20s")
        else:
            # each worker process its share of the cores, not every core for its threads

            share = max(1, threads() // workers)
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40,
                                   env={"POLESYNTH_THREADS": str(share)})
            client = Client(cluster)
    except (OSError, ValueError, TypeError) as exc:  # ValueError: an address it cannot read
        raise ModelError(f"cannot reach the Dask scheduler {scheduler or ''}: {exc}") from None
    try:
        shared = client.scatter(source, broadcast=True)
        futures = {client.submit(run_chunk, shared, model.__file__, given, values, labels,
                                 monte_carlo, backend, settings, pure=False): c
                   for c, values, labels in tasks}
        for future in as_completed(futures):
            c = futures[future]
            try:
                t, series, engine, fallback = future.result()
            except ModelError:
                raise
            except Exception as exc:  # a worker that died more often than Dask retries
                raise ModelError(f"chunk {c.number} (members {c.start}..{c.stop - 1}) failed on "
                                 f"the cluster: {type(exc).__name__}: {exc}") from None
            arrived(c, t, series, engine, fallback)
            if progress is not None:
                progress.advance(c.stop - c.start)
            del futures[future]
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _summary_arrays(summary: Summary, times, members: Members) -> dict:
    arrays = {"time": times, "labels": np.array(members.labels)}
    for name, values in members.values.items():
        arrays[f"param:{name}"] = values
    for name, stats in summary.statistics().items():
        for key, value in stats.items():
            arrays[f"summary:{name}:{key}"] = value
        arrays[f"final:{name}"] = summary.final[name]
    return arrays


def report(study: Study, component: str, method: str, units: dict) -> str:
    """The lines `polesynth run` prints for a study kept in a folder: the final values'
    statistics over the members."""
    size = study.members.size
    what = f"{size} members" + (" (Monte Carlo)" if study.members.monte_carlo else "")
    engine = f" (native: {study.engine})" if study.engine != "python" else ""
    lines = [f"{component}: {what}, t = {study.times[0]:g} .. {study.times[-1]:g} s, "
             f"{method}{engine}, {study.seconds:.2f} s"
             + (f", {study.reused} chunks already done" if study.reused else "")]
    for name, final in study.summary.final.items():
        p5, p95 = np.percentile(final, [5, 95])
        unit = f" {units[name]}" if name in units else ""
        lines.append(f"  {name} at the end: mean {np.mean(final):.6g}, sd {np.std(final):.3g}, "
                     f"5% {p5:.6g}, 95% {p95:.6g}{unit}")
    return "\n".join(lines)
