"""Running a generated model: parameters, sweeps, the initial state, integration, recording."""

from __future__ import annotations

import time as clock
from dataclasses import dataclass, replace

import numpy as np

from . import model_api
from .engine import integrate
from .engine.events import EventLoop, corner_times, integrate as with_events
from .engine.results import TERMINATE, Results, results_of, stacked
from .engine.start import start_state, steady_state
from .engine.sweeps import Members, expand
from .errors import ModelError, interrupted
from .faults import told_as_model_errors
from .limits import beyond, how_many, limit
from .native import functions as native
from .native import run as native_run
from .native.events import simulate_events
from .native.run import IntegratorFailed

DEFAULTS = {"start": 0.0, "method": "lsoda", "rtol": 1e-6, "atol": 1e-9, "init": "rest",
            "seed": 0, "backend": "native"}
BACKENDS = ("native", "python")


@dataclass(frozen=True)
class Settings:
    start: float
    stop: float
    method: str
    step: float | None
    rtol: float
    atol: float
    output: float
    init: str
    seed: int
    eventtol: float | None = None
    maxevents: float | None = None
    events: bool = False  # rows on both sides of each event in the CSV
    backend: str = "native"


def read_settings(model, p, overrides: dict | None = None, named: dict | None = None
                  ) -> Settings:
    """The `simulate` settings with parameter values p; `overrides` replace some (an
    analysis's own times, a user's flags); an error about one of them is told as `named`
    names it (`--rtol -1`), else at the `simulate` block's setting."""
    raw = {**DEFAULTS, **model.settings(p), **(overrides or {})}
    places = model.SETTING_PLACES

    def fail(message, name):
        if named and name in named:
            raise ModelError(f"{named[name]}: {message}")
        raise ModelError(message, places.get(name))

    def scalar(name) -> float:
        array = np.asarray(raw[name], dtype=float)
        if array.ndim and np.ptp(array) != 0:
            fail(f"the setting `{name}` must be the same for every member of a sweep", name)
        return float(array.ravel()[0]) if array.ndim else float(array)

    if "stop" not in raw:
        raise ModelError("the component has no `simulate` block with a `stop` time")
    start, stop = scalar("start"), scalar("stop")
    if not stop > start:
        fail(f"`stop` ({stop:g}) must be after `start` ({start:g})", "stop")
    step = scalar("step") if "step" in raw else None
    if step is not None and not step > 0:
        fail(f"`step` must be positive, not {step:g}", "step")
    if raw["method"] in integrate.FIXED and step is None:
        fail(f"method `{raw['method']}` needs a `step`", "method")
    output = scalar("output") if "output" in raw else (stop - start) / 1000
    if not output > 0:
        fail(f"`output` must be positive, not {output:g}", "output")
    rtol, atol = scalar("rtol"), scalar("atol")
    if not (rtol > 0 and atol > 0):
        fail("`rtol` and `atol` must be positive", "rtol" if not rtol > 0 else "atol")
    eventtol = scalar("eventtol") if "eventtol" in raw else None
    if eventtol is not None and not eventtol > 0:
        fail(f"`eventtol` must be positive, not {eventtol:g}", "eventtol")
    points = (stop - start) / output
    if points > limit("OUTPUT_POINTS"):
        fail(f"`output` = {output:g} gives {how_many(points)} output points from {start:g} to "
             f"{stop:g} s; {beyond('OUTPUT_POINTS')}", "output")
    # a run keeps every state and recorded value at every output point of every member
    batch = max((np.size(v) for v in p.values()), default=1)
    values = (points + 1) * batch * (len(model.STATES) + len(model.RECORD))
    if values > limit("OUTPUT_VALUES"):
        members = f" for each of {batch} members" if batch > 1 else ""
        fail(f"`output` = {output:g} gives {how_many(points + 1)} output points of "
             f"{how_many(len(model.STATES))} states and {how_many(len(model.RECORD))} recorded "
             f"values{members}: {how_many(values)} values to keep, where "
             f"{beyond('OUTPUT_VALUES')}; a larger `output` keeps fewer", "output")
    if step is not None and (stop - start) / step > limit("STEPS"):
        fail(f"`step` = {step:g} takes {how_many((stop - start) / step)} steps from {start:g} to "
             f"{stop:g} s; {beyond('STEPS')}", "step")
    seed = scalar("seed")
    if not (seed == int(seed) and 0 <= seed < 2**63):
        fail(f"`seed` is a whole number from 0 to 2^63 - 1, not {seed:g}", "seed")
    maxevents = scalar("maxevents") if "maxevents" in raw else None
    if raw["backend"] not in BACKENDS:
        fail(f"`backend` is `native` or `python`, not `{raw['backend']}`", "backend")
    return Settings(start, stop, raw["method"], step, rtol, atol, output, raw["init"],
                    int(seed), eventtol, maxevents, bool(raw.get("events", False)),
                    raw["backend"])


def output_times(s: Settings) -> np.ndarray:
    count = int(np.floor((s.stop - s.start) / s.output + 1e-9))
    times = s.start + s.output * np.arange(count + 1)
    if s.stop - times[-1] > 1e-12 * max(1.0, abs(s.stop)):
        times = np.append(times, s.stop)
    times[-1] = min(times[-1], s.stop)
    return times


def members_of(model, given: dict) -> Members:
    """The sweeps of the model, less those that `given` fixes to a single value."""
    base = model.parameters(given)
    seed = read_settings(model, base).seed if "stop" in model.settings(base) else 0
    sweeps = [sw for sw in model.sweeps(base) if sw[0] not in given]
    return expand(sweeps, seed, model.TYPES)


def run(model, given: dict | None = None, progress=None, backend: str | None = None,
        settings: dict | None = None, times=None, members: Members | None = None) -> Results:
    """Simulate as the model's `simulate` block says; `given` overrides parameter values,
    `backend` the block's choice of backend, `settings` some of its settings, `times` the
    output times, `members` its sweeps (an analysis's own family)."""
    if backend is not None and backend not in BACKENDS:
        raise ModelError(f"the backend is `native` or `python`, not `{backend}`")
    given = dict(given or {})
    began = clock.perf_counter()
    # NaN and overflow are reported as errors, not as warnings
    with np.errstate(all="ignore"), told_as_model_errors(model):
        results = _run(model, given, began, progress, backend, settings, times, members)
    return results


def _check_points(model, p) -> None:
    """The points of an `interp` that are parameters must not decrease (for every member)."""
    for place, points in model.INTERP_POINTS:
        values = [np.ravel(p[a]) if isinstance(a, str) else np.array([a]) for a in points]
        for k in range(1, len(values)):
            if np.any(values[k] < values[k - 1]):
                name = lambda a: a if isinstance(a, str) else f"{a:g}"  # noqa: E731
                raise ModelError(f"the points of `interp` must not decrease, but "
                                 f"{name(points[k])} = {values[k].min():g} comes after "
                                 f"{name(points[k - 1])} = {values[k - 1].max():g}", place)


def _native(model, s: Settings, p: dict):
    """(the native model or None, why not where the native backend was asked for)."""
    if s.backend != "native":
        return None, None

    reason = native.static_reason(model)
    if reason is not None:
        return None, reason
    found = native.traced(model, _member(p, 0))
    return (None, found) if isinstance(found, str) else (found, None)


# Up to this many members, each runs on plain floats: on arrays this small, numpy's cost per
# operation exceeds what vectorizing saves.
SCALAR_BATCH = 8


def _run(model, given, began, progress, backend, overrides=None, times=None, members=None):
    members = members_of(model, given) if members is None else members
    p = model.parameters({**given, **members.values})
    _check_points(model, p)
    s = read_settings(model, p, overrides)
    if backend is not None:
        s = replace(s, backend=backend)
    times = output_times(s) if times is None else np.asarray(times, dtype=float)
    batch = members.size
    if progress is not None:
        progress.span(s.start, s.stop, batch)
    corners = corner_times(model, p, s)
    native, fallback = _native(model, s, p)
    if native is not None:
        try:
            if model_api.has_events(model):
                return _native_events(model, native, p, s, times, corners, progress, members,
                                      began)
            series = _simulate(model, p, s, times, corners, progress, batch, scalar=batch == 1,
                               native=native)
            return results_of(model, times, series, members, began, s.method,
                              backend=native.engine_of(s.method))
        except ModelError as exc:
            if interrupted():
                raise KeyboardInterrupt from None
            if exc.final:
                raise
            # the Python backend runs it instead: it checks at every evaluation, not at the
            # samples only, and so says exactly where and when a run fails (or, where SUNDIALS
            # gave up on a model that the Python backend's integrators get through, succeeds)
            fallback = exc.message if isinstance(exc, IntegratorFailed) else \
                f"the native run stopped ({exc.message})"
    if model_api.has_events(model) or model_api.has_delays(model):
        # events, and a past to keep: every member on its own
        runs, logs = [], []
        for k in range(batch):
            try:
                series, log, ended = _simulate_events(model, _member(p, k), s, times, corners,
                                                      progress)
                if batch == 1:  # a run ended by `terminate` ends there
                    times = ended
            except ModelError as exc:
                raise _for_member(exc, members, k) if batch > 1 else exc from None
            runs.append(series)
            logs.append(log)
        return results_of(model, times, stacked(model, runs), members, began, s.method,
                          events=[log for log, _ in logs],
                          event_rows=[rows for _, rows in logs] if s.events else None,
                          fallback=fallback)
    if batch <= SCALAR_BATCH:
        runs = []
        for k in range(batch):
            try:
                runs.append(_simulate(model, _member(p, k), s, times, corners, progress, 1,
                                      scalar=True))
            except ModelError as exc:
                raise _for_member(exc, members, k) from None
        series = stacked(model, runs)
    else:
        try:
            series = _simulate(model, p, s, times, corners, progress, batch, scalar=False)
        except ModelError as exc:
            raise (exc if exc.member is None else _for_member(exc, members, exc.member)) from None
    return results_of(model, times, series, members, began, s.method, fallback=fallback)


def _native_events(model, native, p, s, times, corners, progress, members, began):
    """Every member on its own with its events, on the native backend."""
    runs, logs, rows = [], [], []
    for k in range(members.size):
        pk = _member(p, k)
        evaluate = model.bind(pk)
        x0 = member_start(model, evaluate, pk, s)
        try:
            values, states, log, pairs, ended = simulate_events(
                native, model, pk, s, times, corners, x0[:, 0], progress)
        except ModelError as exc:
            raise _for_member(exc, members, k) if members.size > 1 else exc from None
        if members.size == 1:
            times = ended
        series = _store_all(model, evaluate, times, values[:, :, None], states[:, :, None],
                            s.rtol, s.atol)
        runs.append(series)
        logs.append(log)
        if s.events:
            rows.append(_event_rows(model, evaluate, pairs))
    return results_of(model, times, stacked(model, runs), members, began, s.method,
                      events=logs, event_rows=rows if s.events else None,
                      backend=native.engine_of(s.method))


def _for_member(exc: ModelError, members: Members, k: int) -> ModelError:
    """The error, saying which member of a family or study it concerns."""
    if members.size == 1:
        return exc
    label = members.labels[k]
    which = f"member {label}" if label.startswith("#") else label
    return ModelError(f"{exc.message} (for {which})", exc.place, exc.time, k)


def _member(p: dict, k: int) -> dict:
    """The parameter values of member k, as floats."""
    return {name: float(np.asarray(v).ravel()[k]) if np.ndim(v) else v for name, v in p.items()}


def _simulate(model, p, s: Settings, times, corners, progress, batch: int, scalar: bool,
              native=None):
    """The recorded series, (len(times), batch) each, of one run of `batch` members (on the
    native backend where `native` is given)."""
    evaluate = model.bind(p)
    n = len(model.STATES)
    x0 = np.empty((n, batch))
    for i, v in enumerate(model.initial_state(p)):
        x0[i] = v
    as_input = (lambda x: x[:, 0].tolist()) if scalar else (lambda x: x)

    def rhs(t, x):
        d = evaluate(t, as_input(x))
        out = np.empty((n, x.shape[1]))
        for i, v in enumerate(d):
            out[i] = v
        if not np.all(np.isfinite(out)):
            _explain_nonfinite(model, evaluate, t, x)
        return out

    jacobian = ((lambda t, x: evaluate(t, as_input(x), "jacobian"))
                if model.HAS_JACOBIAN else None)

    if model.START_EQUATIONS:
        x0 = start_state(model, lambda t, x, want: evaluate(t, as_input(x), want), x0, s.start,
                         s.rtol, s.atol)
    # the pattern of the Jacobian, for those that take differences of it (on the native
    # backend only the steady start does)
    implicit = native is None and s.method in ("bdf", "radau", "lsoda")
    pattern = _pattern(model, p) if jacobian is None and (
        s.init == "steady" or implicit) else None
    if s.init == "steady":
        x0 = _steady_start(model, rhs, x0, s, jacobian, pattern)
    if native is not None:
        values, states = native_run.simulate(native, model, evaluate, p, s, times, corners,
                                             x0, batch, progress)
        return _store_all(model, evaluate, times, values, states, s.rtol, s.atol)
    if implicit and jacobian is None and (pattern is None or s.method == "lsoda"):
        integrate.check_dense(f"`method = {s.method}`", n, batch, integrate.IMPLICIT_WAYS,
                              model.SETTING_PLACES.get("method"))
    states = integrate.integrate(rhs, x0, times, corners, s.method, s.step, s.rtol, s.atol,
                                 progress, jacobian, pattern)
    # Recording solves the loop blocks again, sample after sample from the start: bound anew,
    # their iterations start where the integration started, not where it ended (a constraint
    # block with two roots, x = +-sqrt(1 - y^2), would otherwise record the other branch).
    return _record(model, model.bind(p), times, states, batch, as_input, s.rtol, s.atol)


def _pattern(model, p: dict):
    """Where the model's arrays are kept whole (their elements too many for a dense Jacobian),
    the pattern of d der(x)/dx, from the model traced as the native backend traces it (None
    where it does not trace)."""
    if not model.KEEPS_ARRAYS or native.static_reason(model) is not None:
        return None
    found = native.traced(model, _member(p, 0))
    return None if isinstance(found, str) else found.state_pattern()


def _steady_start(model, rhs, x0, s: Settings, jacobian, pattern=None):
    """`init = steady`: the states where their derivatives are 0, from the `init` values."""
    try:
        return steady_state(rhs, x0, s.start, model.STATES, s.atol, jacobian,
                            places=model_api.derivative_places(model), pattern=pattern)
    except ModelError as exc:  # at the `init = steady` setting, unless it is the model's own
        place = exc.place or model.SETTING_PLACES.get("init")
        raise ModelError(exc.message, place, exc.time, exc.member) from None


def _simulate_events(model, p, s: Settings, times, corners, progress):
    """One member with its events: (the recorded series, its event log)."""
    evaluate = model.bind(p)
    x0 = member_start(model, evaluate, p, s)
    n = len(model.STATES)
    rhs = _member_rhs(model, evaluate)
    loop = EventLoop(model, lambda t, x, want: evaluate(t, x, want), p, s)
    if model.HAS_JACOBIAN:
        loop.jacobian = lambda t, y: integrate.jacobian_matrix(
            evaluate(t, list(y), "jacobian"), n, 1)[:, :, 0]
    history = getattr(evaluate, "history", None)
    states, end = with_events(loop, rhs, x0[:, 0], times, corners, s.method, s.step, s.rtol,
                              s.atol, progress, history)
    if loop.terminated is not None:
        keep = times < end
        times = np.append(times[keep], end)
        states = np.vstack([states[keep], states[-1:]])
    states = states[:, :, None]
    recorder = model.bind(p)
    if history is not None:  # the recording reads the past the run kept
        recorder.history.share(history)
    series = _record(model, recorder, times, states, 1, lambda x: x[:, 0].tolist(),
                     s.rtol, s.atol)
    log = [(t, text, place) for t, text, place in loop.log] + (
        [(end, TERMINATE + loop.terminated, None)] if loop.terminated is not None else [])
    rows = _event_rows(model, evaluate, loop.pairs) if s.events else []
    return series, (log, rows), times


def _member_rhs(model, evaluate):
    """der(x) of one member as a column (n, 1), with a NaN named where it arises."""
    n = len(model.STATES)

    def rhs(t, x):
        out = np.array([[float(v)] for v in evaluate(t, list(np.ravel(x)))]).reshape(n, 1)
        if not np.all(np.isfinite(out)):
            _explain_nonfinite(model, evaluate, t, list(np.ravel(x)))
        return out

    return rhs


def member_start(model, evaluate, p, s: Settings):
    """The states (n, 1) where one member's run starts: the `init` values, the start problem
    solved, and with `init = steady` the steady state from there."""
    x0 = np.array([[v] for v in model.initial_state(p)], dtype=float).reshape(-1, 1)
    if model.START_EQUATIONS:
        x0 = start_state(model, lambda t, x, want: evaluate(t, list(np.ravel(x)), want), x0,
                         s.start, s.rtol, s.atol)
    if s.init == "steady":
        jacobian = (lambda t, x: evaluate(t, list(np.ravel(x)), "jacobian")) \
            if model.HAS_JACOBIAN else None
        x0 = _steady_start(model, _member_rhs(model, evaluate), x0, s, jacobian)
    return x0


def _event_rows(model, evaluate, pairs) -> list:
    """The recorded values on both sides of each event: (t, before, after), each a dict."""
    return [(t, *(dict(zip(model.RECORD, map(float, evaluate(t, list(x), "record")[1])))
                  for x in (before, after))) for t, before, after in pairs]


def _record(model, evaluate, times, states, batch, as_input, rtol, atol):
    series = {name: np.empty((len(times), batch)) for name in model.RECORD}
    for k, t in enumerate(times):
        if not np.all(np.isfinite(states[k])):
            _diverged(model, states[k], t)
        _, values = evaluate(t, as_input(states[k]), "record")
        _store(model, evaluate, series, k, t, values, states[k], rtol, atol)
    return series


def _store_all(model, evaluate, times, values, states, rtol, atol):
    """The recorded series from every sample's values at once (values, samples, members), once
    the states are numbers and the equations left over by the plan hold; a sample where one of
    these fails is looked at as the Python backend looks at it, to say what and where."""
    leftovers = model.LEFTOVERS
    n = len(model.RECORD)
    bad = ~np.isfinite(states).all(axis=(1, 2)) | ~np.isfinite(values[:n]).all(axis=(0, 2))
    rest = values[n:]
    for j in range(len(leftovers)):
        off, scale = np.abs(rest[2 * j]), np.abs(rest[2 * j + 1])
        bad |= (off > atol + rtol * scale).any(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        series = {name: np.empty((len(times), values.shape[2])) for name in model.RECORD}
        _store(model, evaluate, series, k, float(times[k]), list(values[:, k]), states[k], rtol,
               atol)
    return {name: values[i] for i, name in enumerate(model.RECORD)}


def _diverged(model, x, t):
    bad = [n for n, row in zip(model.STATES, x) if not np.all(np.isfinite(row))]
    raise ModelError(f"state `{bad[0]}` is not a finite number (the integration diverged)",
                     None, t)


def _store(model, evaluate, series, k, t, values, x, rtol, atol):
    """Sample k's recorded values into `series`, once the equations left over by the plan are
    seen to hold there and every value is a number."""
    if not np.all(np.isfinite(x)):
        _diverged(model, x, t)
    rest = values[len(model.RECORD):]
    for (text, place), residual, scale in zip(model.LEFTOVERS, rest[::2],
                                              rest[1::2]):
        off = np.abs(np.asarray(residual, dtype=float))
        if np.any(~(off <= atol + rtol * np.abs(np.asarray(scale, dtype=float)))):
            member = int(np.argmax(off)) if np.ndim(off) else None
            raise ModelError(
                f"this equation does not hold: its variables are all computed by other "
                f"equations, and `{text}` is {float(np.max(off)):.3g} off (more than atol + "
                "rtol times its terms)",
                place, t, member)
    for name, v in zip(model.RECORD, values):
        series[name][k] = v
        if not np.all(np.isfinite(series[name][k])):
            _explain_nonfinite(model, evaluate, t, x)


def _explain_nonfinite(model, evaluate, t, x):
    """Name the first variable, in the order of the plan, that is NaN or infinite."""
    values = evaluate(t, x, "all")
    for ident, place in model.PLACES.items():
        if ident in values and not np.all(np.isfinite(values[ident])):
            raise ModelError(f"`{model.NAMES[ident]}` is not a finite number (NaN or infinite)",
                             place, t)
    raise ModelError("a derivative is not a finite number (NaN or infinite)", None, t)


def start_values(model, values: dict) -> dict[str, float]:
    """Every variable at the start of a single run of a dynamics module: the states as its
    start problem solves them, and what the plan computes from them."""
    with told_as_model_errors(model):
        p = model.parameters({n: v for n, v in values.items() if n in model.SETTABLE})
        s = read_settings(model, p)
        evaluate = model.bind(p)
        x0 = np.array([[v] for v in model.initial_state(p)], dtype=float).reshape(-1, 1)
        x0 = start_state(model, lambda t, x, want: evaluate(t, x[:, 0].tolist(), want), x0,
                         s.start, s.rtol, s.atol)
        every = evaluate(s.start, x0[:, 0].tolist(), "all")
    out = {model.NAMES[ident]: float(np.asarray(value)) for ident, value in every.items()
           if ident in model.NAMES}
    out.update({name: float(x0[i, 0]) for i, name in enumerate(model.STATES)})
    return out


def compute(model, values: dict, start: dict | None = None) -> dict[str, float]:
    """A goal module on the numbers: `values` holds parameters and goal inputs. States hold
    their init values (or, given `start`, the values of the dynamics' start problem) unless
    the goal names them as inputs and `values` gives them; the time is the `start` of the
    simulate block (or 0)."""
    with np.errstate(all="ignore"), told_as_model_errors(model):
        p = model.parameters({n: v for n, v in values.items() if n in model.SETTABLE})
        inputs = dict(zip(model.STATES, model.initial_state(p)))
        if start is not None:
            inputs.update({n: start[n] for n in model.STATES if n in start})
        for name in model.GOAL_INPUTS:
            if name in values:
                inputs[name] = values[name]
            elif name in p:
                inputs[name] = p[name]
            elif name not in inputs:  # a state keeps its init value
                raise ModelError(f"goal input `{name}` needs a value: --set {name}=...")
        outputs = model.bind(p)(model.settings(p).get("start", 0.0), inputs)
        results = {}
        for name in model.GOAL_OUTPUTS:
            value = float(outputs[name] if name in outputs else p[name])
            if not np.isfinite(value):
                ident = next((i for i, n in model.NAMES.items() if n == name), None)
                raise ModelError(f"`{name}` is not a finite number ({value})",
                                 model.PLACES.get(ident))
            results[name] = value
        return results
