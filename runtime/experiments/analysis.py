"""The analyses of a test bench's model (a module that compiler/opening and build's
`compile_bench` generate): operating points, the linear model from the generated derivatives,
frequency responses from it and by simulation, and steady characteristics by continuation.

A bench drives each input u as `u = op(u) + follow(u)*source(u) + amplitude(u)*sin(2*pi*
frequency(u)*time)`: the analyses set those parameters, a user names the inputs themselves."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .. import model_api
from ..engine.events import started
from ..engine.start import free_states, steady_state
from ..engine.sweeps import Members
from ..errors import ModelError
from ..faults import model_faults
from ..model_api import bench_parameter
from ..simulation import member_start, read_settings, run


def bench_values(model, at: dict) -> dict:
    """The parameter values of the bench for `at` (parameters and inputs by their names),
    the swept parameters at their defaults: an analysis runs one member."""
    out = {}
    for name, value in at.items():
        out[bench_parameter("op", name) if name in model.INPUTS else name] = value
    defaults = model.parameters(out)
    for name, *_ in model.sweeps(defaults):
        out.setdefault(name, float(np.ravel(defaults[name])[0]))
    return out


def _settings(model, p, **overrides):
    raw = model.settings(p)
    stop = raw.get("stop", float(raw.get("start", 0.0)) + 1.0)
    return read_settings(model, p, {"stop": stop, **overrides})


def _variable(model, evaluate, t, x, name: str) -> float:
    """A recorded variable's value (a bench records its outputs, inputs, states, sources)."""
    return float(np.asarray(evaluate(t, list(x), "record")[1][model.RECORD.index(name)]))


@dataclass
class Operating:
    """Where an analysis linearizes: the bench's parameter values, the time and the states."""

    values: dict  # the bench's parameter values, the inputs' operating values among them
    t: float
    x: np.ndarray  # (n,)
    steady: bool
    held: tuple = ()  # the states left out of the steady state (free_states), by name

    def inputs(self, model) -> list[float]:
        p = model.parameters(self.values)
        evaluate = model.bind(p)
        return [_variable(model, evaluate, self.t, self.x, name) for name in model.INPUTS]


def operating_point(model, at: dict, time: float | None = None, x=None) -> Operating:
    """The steady state with the inputs at their operating values (given in `at`; a source
    set aside gives its value at the start, an undetermined input its `init` or 0), from `x`
    (default: the start values); or, with `time`, the state of a run of the model as written
    at that time."""
    values = bench_values(model, at)
    p = model.parameters(values)
    if time is not None:
        values.update({bench_parameter("follow", n): 1.0 for n in model.SOURCES})
        values.update({bench_parameter("op", n): 0.0 for n in model.SOURCES})
        s = _settings(model, model.parameters(values))
        if not time > s.start:
            raise ModelError(f"--time {time:g}: the run starts at {s.start:g} s; linearize at a "
                             "later time, or at the steady state")
        results = run(model, values, settings={"stop": time}, times=[s.start, time])
        x = np.array([results.series[name][-1, 0] for name in model.STATES])
        return Operating(values, time, x, False)
    s = _settings(model, p, init="steady")
    evaluate = model.bind(p)
    missing = [n for n in model.SOURCES if bench_parameter("op", n) not in values]
    if missing:  # the sources' values at the start
        x0 = np.array(model.initial_state(p), dtype=float)
        values.update({bench_parameter("op", n): _variable(model, evaluate, s.start, x0, f"source({n})")
                       for n in missing})
        p = model.parameters(values)
        evaluate = model.bind(p)
    held: list[int] = []
    try:
        if not model.STATES:  # a static model: its operating point is its inputs'
            x0 = np.zeros(0)
        else:
            start = member_start(model, evaluate, p, replace(s, init="rest"))[:, 0] \
                if x is None else np.asarray(x, dtype=float)
            if x is None and model.DISCRETE and model_api.has_events(model):
                start = started(model, evaluate, p, s, start)  # the discrete values held
            x0, held = _steady(model, evaluate, start, s)
    except ModelError as exc:
        prefix = "init = steady: no steady state found: "
        if not exc.message.startswith(prefix):
            raise
        raise ModelError("no steady state at this operating point: "
                         + exc.message[len(prefix):] + "; give other values with --at, or "
                         "linearize at a time of a run with --time T", None, exc.time,
                         exc.member) from None
    return Operating(values, s.start, x0, True, tuple(model.STATES[k] for k in held))


def _steady(model, evaluate, x, s):
    """(the steady state from x, the states held): where all states cannot stand still, those
    that feed nothing (free_states: a shaft turning at its speed) are held, the others
    solved."""
    n = len(model.STATES)

    def rhs(t, xs):
        return np.array([[float(v)] for v in evaluate(t, list(np.ravel(xs)))]).reshape(n, 1)

    jacobian = (lambda t, xs: evaluate(t, list(np.ravel(xs)), "jacobian")) \
        if model.HAS_JACOBIAN else None
    discrete = list(model.DISCRETE)  # held at their values: only events change them
    places = model_api.derivative_places(model)
    try:
        return steady_state(rhs, x.reshape(n, 1), s.start, model.STATES, s.atol,
                            jacobian, discrete, places)[:, 0], []
    except ModelError:
        held = [k for k in free_states(rhs, x.reshape(n, 1), s.start, jacobian)
                if k not in discrete]
        if not held:
            raise
    return steady_state(rhs, x.reshape(n, 1), s.start, model.STATES, s.atol, jacobian,
                        sorted(held + discrete), places)[:, 0], held


@dataclass
class Linear:
    """dx/dt = A dx + B du, dy = C dx + D du around an operating point."""

    component: str
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x: np.ndarray  # the operating point: states, inputs, outputs
    u: np.ndarray
    y: np.ndarray
    t: float
    steady: bool
    exact: bool  # from the generated derivatives; else central differences
    units: dict
    held: tuple = ()  # the states left out of the steady state: they feed nothing

    @property
    def eigenvalues(self) -> np.ndarray:
        values = np.linalg.eigvals(self.A) if len(self.states) else np.zeros(0, complex)
        return values[np.lexsort((values.imag, values.real))]

    def response(self, input: str, output: str, frequencies) -> np.ndarray:
        """The complex frequency response of `output` to `input` at `frequencies` (Hz)."""
        i, o = self.inputs.index(input), self.outputs.index(output)
        n = len(self.states)
        out = np.empty(len(frequencies), complex)
        for k, f in enumerate(frequencies):
            s = 2j * math.pi * f
            through = self.C[o] @ np.linalg.solve(s * np.eye(n) - self.A, self.B[:, i]) \
                if n else 0.0
            out[k] = through + self.D[o, i]
        return out

    def static_gain(self, input: str, output: str) -> float | None:
        """dy/du at rest: D - C A^-1 B; where A is singular (a free integrator: a shaft's
        angle, a position), the limit of the response toward frequency 0 where it has one (the
        integrator that `output` does not see, or that a loop closes), else None."""
        i, o = self.inputs.index(input), self.outputs.index(output)
        if not len(self.states):
            return float(self.D[o, i])
        if np.linalg.cond(self.A) <= 1e14:
            return float(self.D[o, i] - self.C[o] @ np.linalg.solve(self.A, self.B[:, i]))
        rates = np.abs(self.eigenvalues)
        slowest = rates[rates > 1e-9 * max(rates.max(), 1e-300)].min() / (2 * math.pi) \
            if np.any(rates > 0) else 1.0
        near, nearer = self.response(input, output, [1e-6 * slowest, 1e-8 * slowest])
        if abs(nearer - near) > 1e-6 * max(abs(near), 1e-300):
            return None  # it grows toward 0: the integrator is on the path
        return float(nearer.real)


@model_faults
def linearize(model, at: dict, time: float | None = None) -> Linear:
    point = operating_point(model, at, time)
    p = model.parameters(point.values)
    evaluate = model.bind(p)
    n, m, q = len(model.STATES), len(model.INPUTS), len(model.OUTPUTS)
    x = point.x
    if model.HAS_LINEAR:
        _, y, entries = evaluate(point.t, list(x), "linear")
        full = np.zeros((n + q, n + m))
        for (i, j), value in entries.items():
            full[i, j] = float(np.asarray(value))
        exact = True
    else:
        full = _differences(model, point, p)
        y = evaluate(point.t, list(x), "record")[1][:q]
        exact = False
    u = np.array(point.inputs(model))
    if not np.all(np.isfinite(full)):
        rows = [f"der({s})" for s in model.STATES] + list(model.OUTPUTS)
        bad = int(np.argwhere(~np.isfinite(full))[0][0])
        raise ModelError(f"the linear model is not finite: the derivatives of `{rows[bad]}` at "
                         "the operating point are NaN or infinite", None, point.t)
    units = dict(model.UNITS)
    # the discrete variables are held, not states: their rows (0) and columns leave the model
    keep = [k for k in range(n) if k not in set(model.DISCRETE)]
    rows = keep + list(range(n, n + q))
    full = full[rows][:, keep + list(range(n, n + m))]
    k = len(keep)
    return Linear(model.COMPONENT, [model.STATES[j] for j in keep], list(model.INPUTS),
                  list(model.OUTPUTS), full[:k, :k], full[:k, k:], full[k:, :k], full[k:, k:],
                  np.asarray(x)[keep], u, np.array([float(np.asarray(v)) for v in y]), point.t,
                  point.steady, exact, units, point.held)


def _differences(model, point: Operating, p) -> np.ndarray:
    """The linear model by central differences (a host function has no derivatives)."""
    n, m, q = len(model.STATES), len(model.INPUTS), len(model.OUTPUTS)

    def values(x, params):
        d, rec = model.bind(params)(point.t, list(x), "record")
        return np.array([float(np.asarray(v)) for v in list(d) + list(rec[:q])])

    full = np.zeros((n + q, n + m))
    for j in range(n):
        h = 1e-6 * max(abs(point.x[j]), 1e-6)
        up, down = point.x.copy(), point.x.copy()
        up[j] += h
        down[j] -= h
        full[:, j] = (values(up, p) - values(down, p)) / (2 * h)
    u = point.inputs(model)
    for j, name in enumerate(model.INPUTS):
        h = 1e-6 * max(abs(u[j]), 1e-6)
        key = bench_parameter("op", name)
        base = float(point.values.get(key, p[key]))
        shifted = [model.parameters({**point.values, key: base + sign * h}) for sign in (1, -1)]
        full[:, n + j] = (values(point.x, shifted[0]) - values(point.x, shifted[1])) / (2 * h)
    return full


# ---- frequency responses ------------------------------------------------------------------------


@dataclass
class Response:
    input: str
    output: str
    frequencies: np.ndarray  # Hz
    values: np.ndarray  # complex
    reference: complex  # the static gain (or the lowest frequency's value) the crossings use
    how: str  # "the linear model" or "simulation at amplitude A"
    static: bool  # the reference is a static gain, not a value of the response
    # the response at any frequency (the linear model's), to locate the crossings exactly
    at_frequency: object = None
    measured: bool = False  # values measured at the frequencies (drawn as points)
    phase: np.ndarray | None = None  # degrees, where the branch is known beyond the angle

    @property
    def magnitude_db(self) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return 20 * np.log10(np.abs(self.values))

    @property
    def phase_deg(self) -> np.ndarray:
        """Unwrapped from the branch of the reference's phase (a measured response: each on
        the branch of the linear model's)."""
        if self.phase is not None:
            return self.phase
        phase = np.unwrap(np.angle(self.values))
        start = np.angle(self.reference)
        phase += 2 * math.pi * round((start - phase[0]) / (2 * math.pi))
        return np.degrees(phase)

    def crossing(self, what: str) -> float | None:
        """The first frequency where the magnitude falls to half the reference's power
        ("db": 1/sqrt(2), the -3 dB of a bandwidth, exactly 1/(2 pi tau) for a lag), or the
        phase lags the reference's by 90 degrees ("phase"); log-interpolated."""
        if what == "db":
            with np.errstate(divide="ignore"):
                level = self.magnitude_db - 20 * np.log10(abs(self.reference))
            goal = 20 * math.log10(math.sqrt(0.5))
        else:
            level = self.phase_deg - round(math.degrees(np.angle(self.reference)) / 180) * 180
            goal = -90.0
        f = self.frequencies
        for k in range(1, len(f)):
            if level[k - 1] > goal >= level[k]:
                w = (goal - level[k - 1]) / (level[k] - level[k - 1])
                guess = float(10 ** (math.log10(f[k - 1]) + w * (math.log10(f[k]) -
                                                                   math.log10(f[k - 1]))))
                if self.at_frequency is None:
                    return guess
                return self._located(what, goal, float(f[k - 1]), float(f[k]),
                                     level[k - 1] - goal)
        return None

    def _located(self, what: str, goal: float, low: float, high: float, above: float) -> float:
        """The crossing between two frequencies of the grid, by bisection in log frequency on
        the response itself (to a relative 1e-9)."""
        offset = self.phase_deg[0] - math.degrees(np.angle(self.values[0]))

        def level(f):
            value = self.at_frequency(f)
            if what == "db":
                return 20 * math.log10(abs(value) / abs(self.reference)) - goal
            phase = math.degrees(np.angle(value)) + offset
            turns = round((phase - np.interp(math.log10(f), np.log10(self.frequencies),
                                             self.phase_deg)) / 360)
            return phase - 360 * turns - round(math.degrees(np.angle(self.reference)) / 180) \
                * 180 - goal

        for _ in range(60):
            if high / low - 1 < 1e-9:
                break
            middle = math.sqrt(low * high)
            if (level(middle) > 0) == (above > 0):
                low = middle
            else:
                high = middle
        return math.sqrt(low * high)


def linear_response(lin: Linear, input: str, output: str, frequencies) -> Response:
    values = lin.response(input, output, frequencies)
    gain = lin.static_gain(input, output)
    reference = gain if gain is not None and gain != 0 else values[0]
    return Response(input, output, np.asarray(frequencies, float), values, reference,
                    "the linear model", reference is gain,
                    lambda f: lin.response(input, output, [f])[0])


def default_range(lin: Linear) -> tuple[float, float]:
    """A decade below the slowest mode to a decade above the fastest, in whole decades."""
    rates = np.abs(lin.eigenvalues)
    rates = rates[rates > 0] / (2 * math.pi)
    if not len(rates):
        return 0.1, 100.0
    low = 10 ** math.floor(math.log10(rates.min() / 10))
    high = 10 ** math.ceil(math.log10(rates.max() * 10))
    return low, min(high, low * 1e6)


SAMPLES_PER_PERIOD = 64
PERIODS_ANALYSED = 4


@model_faults
def simulated_response(model, at: dict, input: str, output: str, frequencies,
                       amplitude: float, lin: Linear, progress=None) -> Response:
    """The response as a test bench measures it: at each frequency a sine of `amplitude` on
    the input around the operating point, from its steady state; the transients of the
    slowest mode left to decay (eight time constants, at least two periods), then the
    fundamentals of output and input over the last four periods, by least squares. The
    frequencies run as families, those within an octave whose runs last within a factor of two
    of each other together: one run, each member on its own steps (in threads, natively)."""
    point = operating_point(model, at)
    decaying = [-v.real for v in lin.eigenvalues if v.real < 0]
    settle = 8 / min(decaying) if decaying else 0.0
    frequencies = np.asarray(frequencies, dtype=float)
    lasting = np.array([(max(2, math.ceil(settle * f)) + PERIODS_ANALYSED) / f
                        for f in frequencies])
    key = bench_parameter("frequency", input)
    values = np.empty(len(frequencies), complex)
    order = list(np.argsort(-lasting))  # the longest runs first
    while order:
        first = order[0]  # a family shares its output times: within an octave, too
        group = [k for k in order if lasting[k] >= lasting[first] / 2
                 and frequencies[first] / 2 <= frequencies[k] <= 2 * frequencies[first]]
        order = [k for k in order if k not in group]
        stop = point.t + float(lasting[group[0]])
        step = 1 / (SAMPLES_PER_PERIOD * frequencies[group].max())
        times = np.append(np.arange(point.t, stop, step), stop)
        family = Members({key: frequencies[group]},
                         [f"{key}={f:.6g}" for f in frequencies[group]], False)
        given = {**point.values, bench_parameter("amplitude", input): amplitude}
        given.pop(key, None)
        try:
            results = run(model, given, settings={"start": point.t, "stop": stop,
                                                  "init": "steady"}, times=times,
                          members=family)
        except ModelError as exc:
            raise ModelError(f"{exc.message} (the bench's sine on `{input}`)", exc.place,
                             exc.time, exc.member) from None
        for j, k in enumerate(group):
            window = times >= stop - PERIODS_ANALYSED / frequencies[k] - 1e-12 * stop
            t = times[window]
            y = _fundamental(t, results.series[output][window, j], frequencies[k])
            u = _fundamental(t, results.series[input][window, j], frequencies[k])
            values[k] = y / u
        if progress is not None:
            progress(len(frequencies) - len(order), len(frequencies))
    # each measured angle on the branch nearest to the linear model's phase there: above a
    # lightly damped resonance the measured angle alone cannot tell -340 deg from +20 deg
    model_phase = np.radians(linear_response(lin, input, output, frequencies).phase_deg)
    angle = np.angle(values)
    angle += 2 * math.pi * np.round((model_phase - angle) / (2 * math.pi))
    gain = _large_signal_gain(model, at, point, input, output, amplitude)
    return Response(input, output, frequencies, values,
                    values[0] if gain is None else gain,
                    f"simulation at amplitude {amplitude:g}", gain is not None,
                    measured=True, phase=np.degrees(angle))


def _fundamental(t, y, f) -> complex:
    """The complex amplitude of y's component at frequency f (y ~ c + Re(a e^(j w t))), by
    least squares over whole periods."""
    w = 2 * math.pi * f
    basis = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    (_, a, b), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return complex(a, -b)


def _large_signal_gain(model, at, point: Operating, input, output, amplitude) -> float | None:
    """The static gain over the sine's swing: the steady states at the operating value plus
    and minus the amplitude (None where one of them does not exist)."""
    op = model.parameters(point.values)[bench_parameter("op", input)]
    ends = []
    for sign in (1, -1):
        try:
            end = operating_point(model, {**at, input: op + sign * amplitude}, x=point.x)
        except ModelError:
            return None
        evaluate = model.bind(model.parameters(end.values))
        ends.append(_variable(model, evaluate, end.t, end.x, output))
    gain = (ends[0] - ends[1]) / (2 * amplitude)
    return gain if gain != 0 else None


# ---- steady characteristics ---------------------------------------------------------------------


@model_faults
def steady_sweep(model, at: dict, name: str, points, record: list[str]):
    """The steady states at each value of `name` (a parameter or an input), each Newton
    solve starting from the last one's solution; where it fails, the step to the value is
    halved (continuation), down to a 256th. (values, {record name: array}, the states left
    out of the steady states: they feed nothing, free_states)."""
    first = operating_point(model, {**at, name: float(points[0])})
    held = dict.fromkeys(first.held)
    x, last = first.x, float(points[0])
    out = {r: [] for r in record}
    values = first.values
    for target in points:
        target = float(target)
        step = target - last
        value = last
        while value != target:
            trial = target if abs(step) >= abs(target - value) else value + step
            try:
                point = operating_point(model, {**at, name: trial}, x=x)
            except ModelError as exc:
                if abs(step) < abs(target - last) / 256 or abs(step) == 0:
                    raise ModelError(f"no steady state at {name} = {target:g}: "
                                     + exc.message.replace("no steady state at this operating "
                                                           "point: ", "").split("; give ")[0],
                                     None, exc.time) from None
                step /= 2
                continue
            x, value, values = point.x, trial, point.values
            held.update(dict.fromkeys(point.held))
        last = target
        evaluate = model.bind(model.parameters(values))
        for r in record:
            out[r].append(_variable(model, evaluate, first.t, x, r) if r not in model.STATES
                          else float(x[model.STATES.index(r)]))
    return (np.array([float(v) for v in points]), {r: np.array(v) for r, v in out.items()},
            tuple(held))
