"""The agreement suite: every backend gives the same answer within the tolerances, or says
that it cannot.

Each case (a component with a `simulate` block: the project's specs, the finding specs of
tests/specs/, the examples of the docs, a generated corpus of hybrid models) is run on the
Python backend, the native backend and, with `--fmu`, as an FMU in Model Exchange and
Co-Simulation (FMPy), and each run is compared, member by member, with a reference run: the
Python backend at rtol 1e-10. A run agrees when

- it has the reference's events (their number, an instant where several things happen being
  one event; each time within 10 eventtol plus 1e-4 of the run's span: a slow crossing
  carries the integration's error as a signal does),
- its discrete variables that count or flag (whole numbers in the reference) equal the
  reference's exactly, at the output times not within that time of an event (a discrete
  variable that holds a sampled continuous value carries the run's error: it is a signal),
- every recorded signal lies in the tube of ../shared/msl/README.md around the reference
  (|y - y_ref| <= max(1e-3 max|y_ref|, 2e-3 |y_ref|, 10 atol), at the same output times but
  those within that time of an event).

A backend that refuses a model (the plan's `backend:` line, a fallback the run reports) is a
refusal, not a disagreement; where the reference fails, every backend must fail too.

    python tests/agreement.py [--fmu] [--corpus N] [--only TEXT] [--skip TEXT]    # `make agree`
"""

from __future__ import annotations

import argparse
import functools
import re
import sys
import tempfile
import time as clock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = {"rtol": 1e-10}
TUBE = (1e-3, 2e-3)  # of the largest magnitude, of the value
FLOOR = 10  # times the run's atol: the tube of a signal that stays at 0
# of the run's span: where a slow crossing lies carries the integration's error, as a signal
# does (a temperature that crosses its threshold at a shallow angle)
EVENT_TIME = 1e-4


@dataclass(frozen=True)
class Case:
    path: str
    component: str | None = None
    given: tuple = ()  # (name, value) pairs

    @property
    def name(self) -> str:
        label = Path(self.path).relative_to(ROOT) if Path(self.path).is_relative_to(ROOT) \
            else Path(self.path).name
        return f"{label}" + (f":{self.component}" if self.component else "") + (
            f" {dict(self.given)}" if self.given else "")


@dataclass
class Outcome:
    case: Case
    backend: str
    verdict: str  # "agrees", "refuses", "disagrees", "skipped"
    detail: str = ""
    seconds: float = 0.0


@dataclass
class Run:
    """What a backend gave: the series per member at the output times, the events."""
    times: np.ndarray
    series: dict  # name -> (samples, members)
    events: list | None  # per member: [time, ...]; None where the backend does not tell
    error: str | None = None
    refused: str | None = None
    discrete: set = field(default_factory=set)
    tube_used: float = 0.0  # the most of the tube a signal uses, once compared


# ---- the cases --------------------------------------------------------------------------------

_COMPONENT = re.compile(r"^\s*component\s+(\w+)", re.M)
_SIMULATE = re.compile(r"^\s*simulate\s*\{", re.M)


def spec_cases(folder: Path) -> list[Case]:
    """A case for each component of the specs under `folder` that has a `simulate` block."""
    out = []
    for path in sorted(folder.rglob("*.spec")):
        text = path.read_text()
        starts = [(m.start(), m.group(1)) for m in _COMPONENT.finditer(text)]
        owners = []
        for m in _SIMULATE.finditer(text):
            owner = [name for at, name in starts if at < m.start()]
            if owner:
                owners.append(owner[-1])
        last = starts[-1][1] if starts else None
        for name in dict.fromkeys(owners):
            out.append(Case(str(path), None if name == last else name))
    return out


def doc_cases(folder: Path) -> list[Case]:
    """The examples of the docs (```spec blocks with a `simulate` block), written out into a
    folder of their own beside the example specs they may import."""
    import shutil

    work = Path(tempfile.mkdtemp(prefix="polesynth-agree-docs-"))
    for f in (ROOT / "specs" / "examples").iterdir():
        shutil.copy(f, work / f.name)
    out = []
    for doc in sorted(folder.glob("*.md")):
        for k, block in enumerate(re.findall(r"```spec\n(.*?)```", doc.read_text(), re.S)):
            if _SIMULATE.search(block):
                path = work / f"{doc.stem}_{k}.spec"
                path.write_text(block)
                out.append(Case(str(path)))
    return out


def all_cases(corpus: int) -> list[Case]:
    from corpus import write_corpus

    cases = spec_cases(ROOT / "specs") + spec_cases(ROOT / "tests" / "specs")
    cases += doc_cases(ROOT / "docs")
    if corpus:
        folder = Path(tempfile.mkdtemp(prefix="polesynth-corpus-"))
        cases += [Case(str(p)) for p in write_corpus(folder, corpus)]
    return cases


# ---- running ----------------------------------------------------------------------------------

@functools.lru_cache(maxsize=8)
def _module(case: Case):
    from polesynth.compiler.build import compile_model

    return compile_model(case.path, case.component, "run").module


def run_backend(case: Case, backend: str, settings: dict | None = None) -> Run:
    from polesynth.compiler.diagnostics import SpecError
    from polesynth.runtime.errors import ModelError
    from polesynth.runtime.engine.results import event_times
    from polesynth.runtime.simulation import run

    module = _module(case)
    discrete = {module.STATES[i] for i in getattr(module, "DISCRETE", [])}
    try:
        r = run(module, dict(case.given), None, backend, settings)
    except (ModelError, SpecError) as exc:
        return Run(np.zeros(0), {}, None, error=str(exc), discrete=discrete)
    refused = r.fallback if backend == "native" else None
    events = [event_times(log) for log in r.events] if r.events is not None else \
        [[] for _ in range(r.members.size)]
    return Run(np.asarray(r.times), {k: np.asarray(v) for k, v in r.series.items()}, events,
               refused=refused, discrete=discrete)


def run_fmu(case: Case, kind: str, fmu: str, like: Run, settings) -> Run:
    """The FMU in FMPy: ME with FMPy's CVode at a tenth of the run's rtol (its error control
    is the importer's, not the model's: FMPy's atol follows rtol), CS with the FMU's own solver
    at the run's rtol; each member with its parameters as start values."""
    import fmpy

    from polesynth.runtime.simulation import members_of

    module = _module(case)
    members = members_of(module, dict(case.given))
    interval = float(like.times[1] - like.times[0]) if len(like.times) > 1 else None
    columns = {name: [] for name in like.series}
    for k in range(members.size):
        start = {**dict(case.given), **{n: float(np.ravel(v)[k])
                                        for n, v in members.values.items()}}
        try:
            result = fmpy.simulate_fmu(
                fmu, fmi_type=kind, output=list(like.series), start_values=start,
                start_time=settings.start, stop_time=float(like.times[-1]),
                output_interval=interval, relative_tolerance=settings.rtol / (
                    10 if kind == "ModelExchange" else 1))
        except Exception as exc:  # the importer's own words
            return Run(np.zeros(0), {}, None, error=f"{type(exc).__name__}: {exc}")
        for name in like.series:
            columns[name].append(np.interp(like.times, result["time"], result[name]))
    return Run(like.times, {n: np.column_stack(v) for n, v in columns.items()}, None,
               discrete=like.discrete)


# ---- comparing --------------------------------------------------------------------------------

def compare(reference: Run, run: Run, time_tolerance: float, atol: float = 0.0) -> str | None:
    """Why `run` does not agree with `reference`, or None where it does."""
    if reference.error is not None:
        return None if run.error is not None else \
            f"the reference fails ({reference.error.splitlines()[0]}) but this run does not"
    if run.error is not None:
        return f"fails: {run.error.splitlines()[0]}"
    if len(run.times) != len(reference.times) or not np.allclose(run.times, reference.times):
        return f"ends at t = {run.times[-1]:g} s, the reference at {reference.times[-1]:g} s"
    near = np.zeros(len(reference.times), dtype=bool)
    for k, ref_events in enumerate(reference.events or []):
        if run.events is not None:
            # events closer together than the time tolerance are one instant to it: where the
            # Python backend meets a relation exactly at 0 (a speed at rest when a stuck mass
            # breaks away) it fires again a round-off later, where the native loop takes the
            # relation as it leaves 0 in the same instant
            events, ref_events = (_instants(e, time_tolerance) for e in (run.events[k],
                                                                          ref_events))
            if len(events) != len(ref_events):
                return (f"member {k}: {len(events)} events, the reference {len(ref_events)}"
                        + _first_difference(events, ref_events, time_tolerance))
            worst = max((abs(a - b) for a, b in zip(events, ref_events)), default=0.0)
            if worst > time_tolerance:
                return f"member {k}: an event {worst:.3g} s from the reference's" + \
                    _first_difference(events, ref_events, time_tolerance)
        for t in ref_events:
            near |= np.abs(reference.times - t) <= time_tolerance + 1e-15 * abs(t)
    run.tube_used = 0.0
    for name, ref in reference.series.items():
        values = run.series[name]
        keep = ~near
        if name in reference.discrete and np.all(ref == np.round(ref)):
            off = (values != ref)[keep]
            if np.any(off):
                i = int(np.flatnonzero(np.any(values != ref, axis=1) & keep)[0])
                return (f"discrete `{name}` is {values[i].tolist()} at t = "
                        f"{reference.times[i]:g} s, the reference {ref[i].tolist()}")
            continue
        tube = np.maximum(np.maximum(TUBE[0] * np.max(np.abs(ref), axis=0),
                                     TUBE[1] * np.abs(ref)), FLOOR * atol)
        used = np.where(keep[:, None], np.abs(values - ref) / np.maximum(tube, 1e-300), 0.0)
        used = np.where(np.isnan(used), np.inf, used)
        run.tube_used = max(run.tube_used, float(np.max(used, initial=0.0)))
        if np.any(used > 1):
            i, k = np.unravel_index(int(np.argmax(used)), used.shape)
            return (f"`{name}` leaves the tube at t = {reference.times[i]:g} s: "
                    f"{values[i, k]:.6g} against {ref[i, k]:.6g} ({used[i, k]:.3g} of the "
                    "tube)" + (f", member {k}" if used.shape[1] > 1 else ""))
    return None


def _instants(events, tolerance) -> list[float]:
    """The events, each run of events within `tolerance` of its first one as that one."""
    out: list[float] = []
    for t in events:
        if not out or t - out[-1] > tolerance:
            out.append(t)
    return out


def _first_difference(events, ref_events, tolerance) -> str:
    for a, b in zip(events, ref_events):
        if abs(a - b) > tolerance:
            return f" (first apart: {a:.9g} s against {b:.9g} s)"
    longer, which = (events, "this run") if len(events) > len(ref_events) else \
        (ref_events, "the reference")
    extra = longer[min(len(events), len(ref_events)):]
    return f" ({which} also at {extra[0]:.9g} s)" if extra else ""


def check_case(case: Case, fmu: bool = False) -> list[Outcome]:
    from polesynth.compiler.diagnostics import SpecError
    from polesynth.runtime.simulation import read_settings

    try:
        module = _module(case)
        settings = read_settings(module, module.parameters(dict(case.given)))
    except SpecError as exc:
        return [Outcome(case, "all", "skipped", str(exc).splitlines()[0])]
    except Exception as exc:  # a case whose settings are themselves the error
        return [Outcome(case, "all", "skipped", f"{type(exc).__name__}: {exc}")]
    span = settings.stop - settings.start
    eventtol = settings.eventtol if settings.eventtol is not None else 1e-12 * span + 1e-14
    tolerance = 10 * eventtol + EVENT_TIME * span
    reference = run_backend(case, "python", {**REFERENCE, "atol": settings.atol * 1e-3})
    outcomes = []
    runs = [("python", lambda: run_backend(case, "python")),
            ("native", lambda: run_backend(case, "native"))]
    if fmu:
        runs += _fmu_runs(case, reference, settings)
    for backend, make in runs:
        start = clock.perf_counter()
        got = make()
        seconds = clock.perf_counter() - start
        if got.refused:
            outcomes.append(Outcome(case, backend, "refuses", got.refused, seconds))
            continue
        why = compare(reference, got, tolerance, settings.atol)
        outcomes.append(Outcome(case, backend, "disagrees" if why else "agrees",
                                why or f"{got.tube_used:.2f} of the tube", seconds))
    return outcomes


def _fmu_runs(case: Case, reference: Run, settings) -> list:
    """The FMU's two kinds as runs, exported once; a refusal where it cannot be exported or
    built."""
    from polesynth.compiler.diagnostics import SpecError
    from polesynth.compiler.fmi.export import export

    if reference.error is not None:
        return []
    folder = Path(tempfile.mkdtemp(prefix="polesynth-agree-fmu-"))
    path = str(folder / "model.fmu")
    try:
        exported = export(case.path, case.component, path)
        refused = None if exported.binary else f"no binary: {exported.why_not}"
    except SpecError as exc:
        refused = str(exc).splitlines()[0]
    if refused is not None:
        refusal = Run(np.zeros(0), {}, None, refused=refused)
        return [("fmu-me", lambda: refusal), ("fmu-cs", lambda: refusal)]
    return [(name, lambda kind=kind: run_fmu(case, kind, path, reference, settings))
            for name, kind in (("fmu-me", "ModelExchange"), ("fmu-cs", "CoSimulation"))]


# ---- the command ------------------------------------------------------------------------------

def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", action="store_true", help="also as an FMU (ME and CS)")
    parser.add_argument("--corpus", type=int, default=40, help="generated models (default 40)")
    parser.add_argument("--only", help="only the cases whose name contains this")
    parser.add_argument("--skip", action="append", default=[],
                        help="not the cases whose name contains this (repeatable)")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(Path(__file__).parent))
    cases = [c for c in all_cases(args.corpus) if (not args.only or args.only in c.name)
             and not any(text in c.name for text in args.skip)]
    counts: dict[str, int] = {}
    began = clock.perf_counter()
    for case in cases:
        for o in check_case(case, args.fmu):
            counts[o.verdict] = counts.get(o.verdict, 0) + 1
            mark = {"agrees": "ok", "refuses": "refuses", "disagrees": "DISAGREES",
                    "skipped": "skipped"}[o.verdict]
            detail = f": {o.detail}" if o.detail else ""
            print(f"{mark:9} {o.backend:7} {o.case.name}{detail} ({o.seconds:.1f} s)",
                  flush=True)
    print(f"{len(cases)} cases in {clock.perf_counter() - began:.0f} s: "
          + ", ".join(f"{n} {v}" for v, n in sorted(counts.items())))
    return 1 if counts.get("disagrees") else 0


if __name__ == "__main__":
    sys.exit(main())
