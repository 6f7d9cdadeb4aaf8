"""Tracing a generated model into CasADi expressions: the model's own code executed once more
with CasADi symbols for the parameters, the time and the states (`numpy` and the runtime
replaced by the shims here), which records the model as an expression graph. The one tracer of
the native backend and the FMU exporter: both see the model exactly as the Python backend
computes it.
"""

from __future__ import annotations

import builtins
import math
import types

from .. import model_api, support, vocabulary
from ..errors import ModelError
from ..support import BlockInfo


class NotNative(Exception):
    """The model cannot run on the native backend; the message says why."""


def load_casadi():
    """CasADi, imported where a model is traced: it takes a third of a second to import, which
    a Python-backend run, a check or a plan should not pay."""
    import casadi

    return casadi


class Trace:
    """What tracing the model records: the algebraic variables (the blocks' tears) with their
    residuals, and the assertions."""

    def __init__(self, ca, kind=None):
        self.ca = ca
        # the symbols' kind: SX, an expression of scalars; MX, of whole vectors, for a model
        # that keeps arrays (a million elements would be a million nodes of SX)
        self.kind = kind or ca.SX
        self.tears: list = []          # symbols
        self.tear_names: list[str] = []
        self.residuals: list = []
        self.scales: list = []         # the sum of the magnitudes of each residual's terms
        self.checks: list = []         # (condition, message, place)
        self.blocks: dict = {}         # block number -> its tears
        self.infos: dict = {}          # block number -> its BlockInfo
        self.starts: dict = {}         # block number -> its start list, as bind() made it
        self.modes: dict = {}          # watched relation as written -> its parameter
        self.mode_values: list = []    # each watched relation's expression, in that order
        self.again = False             # tracing the code a second time
        # relations are held between events in the model's equations; in the parameters' and
        # the start values' code (of parameters alone, no event moves them) they are taken as
        # they are: held, they would read the modes before the start has captured any
        self.holding = True

    # the runtime's functions, as the generated code calls them
    def solve_block(self, fn, env, start, info: BlockInfo, t, checks=None, floats=None):
        again = info.number in self.blocks  # a second pass over the code: the same tears
        if not again:
            self.blocks[info.number] = [self.kind.sym(f"tear{len(self.tears) + k}")
                                        for k in range(len(info.tears))]
            self.infos[info.number] = info
            self.starts[info.number] = start
        tears = self.blocks[info.number]
        residuals, _, scales, values = fn(tears, env)
        if not again:
            self.tears.extend(tears)
            self.tear_names.extend(info.tears)
            self.residuals.extend(residuals)
            self.scales.extend(scales if scales is not None else [0.0] * len(residuals))
            if checks is not None:
                checks(*values)
        return values

    def check(self, condition, message, place, t):
        if not self.again:
            self.checks.append((condition, message, place))

    def mode(self, key, value):
        """A watched relation: a parameter of the graph, fixed between events as on the
        Python backend (its value at the last event)."""
        if not self.holding:
            return value
        if key not in self.modes:
            self.modes[key] = self.kind.sym(f"mode{len(self.modes)}")
            self.mode_values.append(value)
        return self.modes[key]

    def missing(self, name, place):
        raise NotNative(f"parameter `{name}` has no value")

    def call_host(self, *args):
        raise NotNative("a host function takes part")

    member_by_member = call_host


class StateVector:
    """x as the traced code of a model that keeps arrays reads it: its scalar states one by one
    (`u, y = x[:2]`), its arrays a part at a time (`rt.part`), one vector of MX throughout."""

    def __init__(self, ca, whole):
        self.ca, self.whole = ca, whole

    def __getitem__(self, key):
        if isinstance(key, slice):
            return self.ca.vertsplit(self.whole[key]) if self.whole[key].shape[0] else []
        return self.whole[key]


def traced_runtime(trace: Trace, ca) -> types.SimpleNamespace:
    """The `rt` the traced code sees: the sources on symbols, the rest from the trace."""
    where = ca.if_else

    def step(t, t0):
        return where(t >= t0, 1.0, 0.0)

    def ramp(t, t0, t1):
        width = t1 - t0
        rising = (t - t0) / where(width > 0, width, 1.0)
        return where(t < t0, 0.0, where(t >= t1, 1.0, rising))

    def cycle_start(t, period, t0):
        k = ca.fmax(ca.floor((t - t0) / period), 0.0)
        k = where(t >= t0 + (k + 1) * period, k + 1, where(t < t0 + k * period, k - 1, k))
        return t0 + ca.fmax(k, 0.0) * period

    def trapezoid(t, t0, rise, hold, fall, period=None):
        if period is not None:
            t0 = cycle_start(t, period, t0)
        t2 = t0 + rise + hold
        return ramp(t, t0, t0 + rise) - ramp(t, t2, t2 + fall)

    def pulse(t, width, period, t0):
        start = cycle_start(t, period, t0)
        return where(ca.logic_and(t >= start, t < start + width), 1.0, 0.0)

    def sawtooth(t, period, t0):
        start = cycle_start(t, period, t0)
        return where(t >= start, (t - start) / period, 0.0)

    def sine(t, f, phase):
        return ca.sin(2 * math.pi * f * t + phase)

    def interp(x, xs, ys):
        # right-continuous where a point is given twice, the end values outside
        out = ys[0]
        for k in range(len(xs) - 1):
            x0, x1, y0, y1 = xs[k], xs[k + 1], ys[k], ys[k + 1]
            slope = (y1 - y0) / where(x1 > x0, x1 - x0, 1.0)
            out = where(x >= x0, where(x1 > x0, y0 + slope * (x - x0), y1), out)
        return where(x >= xs[-1], ys[-1], out)

    def interp_slope(x, xs, ys):
        # the slope of the segment x is in, 0 outside (as runtime.sources.interp_slope)
        out = 0.0
        for k in range(len(xs) - 1):
            x0, x1, y0, y1 = xs[k], xs[k + 1], ys[k], ys[k + 1]
            slope = where(x1 > x0, (y1 - y0) / where(x1 > x0, x1 - x0, 1.0), 0.0)
            out = where(x >= x0, slope, out)
        return where(x >= xs[-1], 0.0, out)

    def tear_sensitivity(by_tears, by_states):
        """As the runtime's: -(dr/dtears)^-1 dr/dx, [tear][state]."""
        matrix = lambda rows: ca.vertcat(*[ca.horzcat(*row) for row in rows])  # noqa: E731
        moves = -ca.solve(matrix(by_tears), matrix(by_states))
        return [[moves[k, j] for j in range(moves.shape[1])] for k in range(moves.shape[0])]

    kind = trace.kind

    def part(x, start, n):
        return x.whole[start:start + n]

    def joined(scalars, arrays):  # der(x) as one vector
        return ca.vertcat(*scalars, *arrays)

    def gathered(p, name, n):  # a parameter array, its elements' symbols as one vector
        return ca.vertcat(*[kind(p[element]) for element in support.elements(name, n)])

    def take(a, where):
        return a[support.box(*where).tolist()]

    def put(a, where, value):
        elements = support.box(*where).tolist()
        value = kind(value)  # a number for all of them, or one an element
        a[elements] = value if value.shape[0] == len(elements) else ca.repmat(value,
                                                                              len(elements))

    return types.SimpleNamespace(
        elements=support.elements, ByArray=support.ByArray, part=part, gathered=gathered,
        joined=joined, take=take, put=put,
        buffer=lambda n, like: kind.zeros(n, 1),
        tear_sensitivity=tear_sensitivity,
        BlockInfo=BlockInfo, ModelError=ModelError, step=step, ramp=ramp, trapezoid=trapezoid,
        pulse=pulse, sawtooth=sawtooth, sine=sine, interp=interp,
        interp_slope=interp_slope, fsign=ca.sign,
        solve_block=trace.solve_block, check=trace.check, mode=trace.mode,
        missing=trace.missing, call_host=trace.call_host,
        member_by_member=trace.member_by_member, host=lambda *a: None)


def traced_numpy(ca) -> types.SimpleNamespace:
    """The `np` the traced code sees: the generated code's numpy functions as CasADi's
    (runtime/vocabulary.py spells each)."""
    return types.SimpleNamespace(
        **{name: getattr(ca, spelling) for name, spelling in vocabulary.casadi_spellings().items()},
        pi=math.pi, e=math.e, nan=math.nan, inf=math.inf,
        array=lambda values, dtype=None: list(values))  # the blocks' start lists


def traced_namespace(model, trace: Trace) -> dict:
    """The generated module's code executed once more, with `numpy` and the runtime replaced
    by the shims: its functions, called with CasADi symbols, record the expression graph."""
    ca = trace.ca
    rt, np_ = traced_runtime(trace, ca), traced_numpy(ca)

    def importer(name, globals=None, locals=None, fromlist=(), level=0):
        if name == "numpy":
            return np_
        if name == "polesynth":
            return types.SimpleNamespace(runtime=rt)
        return builtins.__import__(name, globals, locals, fromlist, level)

    namespace = {"__builtins__": {**vars(builtins), "__import__": importer},
                 "__name__": model.__name__ + "_traced"}
    for part in model_api.code_of(model):
        exec(part, namespace)
    return namespace


def bound_env(bound) -> tuple:
    """The values bind() computed once, as the function it returns holds them."""
    closure = dict(zip(bound.__code__.co_freevars, (c.cell_contents for c in
                                                    bound.__closure__ or ())))
    return closure.get("env", ())
