"""The native backend's model: the generated module traced into CasADi functions (the DAE of the
states and the loop blocks' tears, the recording, the assertions, the events, Newton's method on
the tears), made once a process and reused by every run of it.
"""

from __future__ import annotations

import os
import types
import weakref

import numpy as np

from .. import model_api
from ..engine.integrate import FIXED
from ..newton import COMPILED
from .machine_code import Compiled
from .trace import NotNative, StateVector, Trace, bound_env, load_casadi, traced_namespace


# the tears solve their block where each residual is within this many times the tolerance of
# its terms and tears (IDAS solves them to about that; a source that jumps is far off)
CONSISTENT = 1.0
# (rtol, atol) of the last Newton step of a tear that counts as solved where it is recorded
SOLVED = np.array([1e-8, 1e-15])


# the segments of a run (from corner to corner) that are integrated in one call
CHAINED = 16
# the samples of a run from which on recording is worth machine code (built in the background)
MACHINE_CODE_SAMPLES = 1_000
# the fixed steps in one call (of each member)
STEPS = 4096


def static_reason(model) -> str | None:
    """reason() for a generated module."""
    return model_api.native_refusal(model_api.calls_hosts(model), len(model.STATES),
                                    len(model.PLACES), model_api.has_delays(model))


# each model's Native (or why it has none), traced once a process
_TRACED: "weakref.WeakKeyDictionary[types.ModuleType, Native | str]" = weakref.WeakKeyDictionary()


def traced(model, example: dict) -> "Native | str":
    """The model's Native, traced with the parameter values `example` the first time; or why
    the graph cannot hold it."""
    if model not in _TRACED:
        try:
            _TRACED[model] = Native(model, example)
        except NotNative as exc:
            _TRACED[model] = str(exc)
    return _TRACED[model]


class Native:
    """The model as CasADi functions: the DAE (states x, tears z, parameters p, time t), the
    recorded values and the assertions."""

    def __init__(self, model, example: dict):
        ca = self.ca = load_casadi()
        kind = self.kind = ca.MX if model.KEEPS_ARRAYS else ca.SX
        trace = Trace(ca, kind)
        self.states = list(model.STATES)
        self.record = list(model.RECORD)
        self.discrete = list(model.DISCRETE)
        t, x = kind.sym("t"), kind.sym("x", len(self.states))
        t_cap = kind.sym("t_cap")  # the end of the segment, just before it: the left limit
        env, symbols, held, (derivatives, records, crossings, conditions) = self._trace(
            model, example, trace, ca.fmin(t, t_cap), x)
        z = ca.vertcat(*trace.tears) if trace.tears else kind(0, 1)
        self.tear_names = trace.tear_names
        self.engine = "IDAS" if trace.tears else "CVODES"
        self.mode_keys = list(trace.modes)
        pp = ca.vertcat(*symbols, *trace.modes.values(), *held, t_cap)
        ode = self.column(derivatives)
        self.dae = {"x": x, "z": z, "p": pp, "t": t, "ode": ode}
        # each block's start list as bind() makes it: its place among bind()'s values
        self.blocks = [(len(tears), next((k for k, v in enumerate(env) if v is trace.starts[b]),
                                         None)) for b, tears in trace.blocks.items()]
        self.constraints = any(info.constraint for info in trace.infos.values())
        self.block_rows, first = [], 0  # each block's rows of the residuals (and its tears)
        for size, _ in self.blocks:
            self.block_rows.append(slice(first, first + size))
            first += size
        self._made: dict = {}  # the functions made from these, by what they are for
        self._machine = None  # `sample`'s machine code, once a run has many samples
        self._samples(trace, records)
        self._events(trace, crossings, conditions)
        # the DAE as SUNDIALS calls it, its common subexpressions computed once
        self.dae_function = ca.Function(
            "dae", [t, x, z, pp, kind(0, 1)],
            [ode, self.dae.get("alg", kind(0, 1)), kind(0, 1), kind(0, 1)],
            ca.dyn_in(), ca.dyn_out(), {"cse": True})

    def _trace(self, model, example, trace, t, x):
        """The model's code run on symbols: (bind()'s values with symbols for its numbers,
        those symbols, the symbols of the held discrete states, what evaluate() gives)."""
        ca = self.ca
        namespace = traced_namespace(model, trace)
        # what bind() computes once from the parameters (on the Python backend, static loop
        # blocks and assertions included) is the graph's parameters: `values_of` reads them
        env, symbols, self.positions = [], [], []
        for k, value in enumerate(bound_env(model.bind(example))):
            if isinstance(value, (int, float, np.ndarray)) and not isinstance(value, bool):
                size = int(np.size(value))  # > 1: a parameter array, gathered once by bind()
                symbols.append(self.kind.sym(f"e{k}", size) if size > 1
                               else self.kind.sym(f"e{k}"))
                self.positions.append((k, size))
                env.append(symbols[-1])
            else:
                env.append(value)
        # a discrete variable is a parameter of the graph, its value held since the last
        # event: as a state of the integrator it would drift by round-off, and an `==` on it
        # would take the other branch
        held = [self.kind.sym(f"held{k}") for k in range(len(self.discrete))]
        seen = ca.vertsplit(x) if self.kind is ca.SX else ca.MX(x)
        for k, i in enumerate(self.discrete):
            seen[i] = held[k]
        if self.kind is ca.MX:
            seen = StateVector(ca, seen)
        try:
            derivatives, records = namespace["evaluate"](tuple(env), t, seen, "record")
            crossings, conditions = [], []
            if model_api.has_events(model):
                trace.again = True
                crossings, conditions = namespace["evaluate"](tuple(env), t, seen, "events")
        except NotNative:
            raise
        except Exception as exc:  # a construct the graph cannot hold
            raise NotNative(f"the generated code does not trace ({type(exc).__name__}: "
                            f"{exc})") from None
        return env, symbols, held, (derivatives, records, crossings, conditions)

    def parameter_rows(self, env, batch: int) -> np.ndarray:
        """bind()'s values `env` that are the graph's parameters, as the rows of a (len, batch)
        array: a number (or an array over the members) a row, a parameter array of n elements
        (n, or n by the members) n rows."""
        rows = [np.broadcast_to(np.asarray(env[k], dtype=float).reshape(size, -1), (size, batch))
                for k, size in self.positions]
        return np.vstack(rows) if rows else np.empty((0, batch))

    def _tears(self, trace, tol):
        """The functions of the loop blocks' tears: how consistent they are at a segment's
        start, how far from solved, one Newton step; (whether IDAS's tears are close enough to
        record as they are, the tears polished by two chord-Newton steps, whether those are
        solved)."""
        ca, d = self.ca, self.dae
        t, x, z, pp = d["t"], d["x"], d["z"], d["p"]
        g = d["alg"] = ca.vertcat(*trace.residuals)
        self.terms = ca.vertcat(*[ca.fabs(v) for v in trace.scales])
        J = self.jacobian = ca.jacobian(g, z)  # of the residuals by the tears
        # at a segment's start, the tears are consistent where each residual is within rtol of
        # its terms plus what moving the tears by their tolerance (rtol of each, or atol)
        # changes it by: IDAS's own tolerance
        slack = ca.mtimes(ca.fabs(J), tol[0] * ca.fabs(z) + tol[1])
        off = ca.fabs(g) / (tol[0] * self.terms + slack + 1e-300)
        self.consistency = ca.Function("consistency", [t, x, z, pp, tol], [off])
        # how far the tears are from solving their blocks, by the Python backend's measure:
        # each residual against its terms and what a relative change of its block's tears
        # changes it by
        scale = self.terms + ca.vertcat(*[
            ca.mtimes(ca.fabs(J[rows, rows]), ca.fabs(z[rows])) for rows in self.block_rows])
        self.error = ca.if_else(g == 0, 0, ca.fabs(g) / scale)
        # at a sample, IDAS's tears are recorded as they are where that is within rtol: atol
        # says nothing of a tear whose error a large gain carries into the record
        close = ca.mmax(self.error) <= tol[0]
        # elsewhere (a kink crossed between IDAS's steps, a tear of tiny magnitude), two
        # chord-Newton steps on the tears at fixed states (one Jacobian) to the block's solution
        residual = ca.Function("residual", [t, x, z, pp], [g])
        once = z - equilibrated_solve(ca, J, g)
        self.newton = ca.Function("newton", [t, x, z, pp], [once])  # one Newton step
        last = equilibrated_solve(ca, J, residual(t, x, once, pp))  # what is left
        polished = once - last
        solved = ca.mmax(ca.fabs(last) - SOLVED[0] * ca.fabs(polished) - SOLVED[1]) <= 0
        return close, polished, solved

    def _samples(self, trace, records):
        """`sample` (a sample in one call: whether IDAS's tears are recorded as they are, the
        recorded values and the assertions) and, with tears, `repair` (the same from the
        polished tears)."""
        ca, d = self.ca, self.dae
        t, x, z, pp = d["t"], d["x"], d["z"], d["p"]
        tol = self.kind.sym("tol", 2)  # rtol, atol
        no_tears = (self.kind(1), None, None)
        close, polished, solved = self._tears(trace, tol) if trace.tears else no_tears
        self.output = ca.Function("record", [t, x, z, pp], [self.column(records)])
        self.checks = trace.checks  # those on the parameters alone bind() checked
        if self.checks:
            self.check_values = ca.Function("checks", [t, x, z, pp],
                                            [ca.vertcat(*[c for c, _, _ in self.checks])])
        recorded = lambda tears: [  # noqa: E731
            self.output(t, x, tears, pp),
            self.check_values(t, x, tears, pp) if self.checks else self.kind(0, 1)]
        self.sample = ca.Function("sample", [t, x, z, pp, tol], [close, *recorded(z)],
                                  {"cse": True})
        if trace.tears:
            self.repair = ca.Function("repair", [t, x, z, pp], [solved, *recorded(polished)],
                                      {"cse": True})

    def _events(self, trace, crossings, conditions):
        """`events` (the crossing functions and the `when` conditions, for the event loop) and
        `relations` (each watched relation as computed now, not as held, those it reads
        computed now too: its branch from here on)."""
        ca, d = self.ca, self.dae
        t, x, z, pp = d["t"], d["x"], d["z"], d["p"]
        column = self.column
        self.events = ca.Function("events", [t, x, z, pp],
                                  [column(crossings), column(conditions)])
        fresh = column(trace.mode_values)
        held_modes = ca.vertcat(*trace.modes.values()) if trace.modes else self.kind(0, 1)
        for _ in range(len(trace.modes)):
            if not ca.depends_on(fresh, held_modes):
                break
            fresh = ca.substitute(fresh, held_modes, fresh)
        self.relations = ca.Function("relations", [t, x, z, pp], [fresh])

    def column(self, values):
        """Traced values as one column of the graph's kind: a list of them (a number the code
        computed on the side a constant), or a column already."""
        if isinstance(values, (self.ca.SX, self.ca.MX)):
            return values
        if not len(values):
            return self.kind(0, 1)
        return self.ca.vertcat(*[v if isinstance(v, (self.ca.SX, self.ca.MX))
                                 else self.kind(float(v)) for v in values])

    def state_pattern(self):
        """The entries of d der(x)/dx that may not be 0, as a scipy sparse matrix (the Python
        backend's implicit methods take differences of the columns it says are independent):
        those of the derivatives' own reading of the states, and where a derivative reads a
        tear, every state a residual of the loop blocks reads (the tears follow those)."""
        from scipy.sparse import csc_matrix  # deferred: only the Python backend asks

        ca, d = self.ca, self.dae

        def pattern(expr, of):
            sparsity = ca.jacobian_sparsity(expr, of)
            return csc_matrix((np.ones(sparsity.nnz(), dtype=bool), sparsity.row(),
                               sparsity.colind()), shape=sparsity.shape)

        found = pattern(d["ode"], d["x"])
        if d["z"].shape[0]:  # (sparse, not np.outer: a million states would be 1e12 entries)
            by_tears = csc_matrix(pattern(d["ode"], d["z"]).getnnz(axis=1)[:, None] > 0)
            read = csc_matrix(pattern(d["alg"], d["x"]).getnnz(axis=0)[None, :] > 0)
            found = found + by_tears @ read
        return found.astype(bool).tocsc()

    def engine_of(self, method: str) -> str:
        """What integrates a run of `method`: SUNDIALS, or the compiled steps."""
        return "CasADi" if method in FIXED else self.engine

    def made(self, key, make):
        """make(), made once a process for each key."""
        if key not in self._made:
            self._made[key] = make()
        return self._made[key]

    def events_over(self, count: int):
        """`events` over `count` samples of one member, the parameters given once."""
        return self.made(("events", count),
                         lambda: self.events.map("events", "serial", count, [3], []))

    def over_members(self, count: int, batch: int):
        """`sample` over `count` samples of each of `batch` members (their parameters given
        once each), the members in threads where there is enough work for them."""
        f = self._recording(count * batch)
        machine = f is not self.sample
        return self.made(("members", count, batch, machine), lambda: members_of(
            f.map("samples", "serial", count, [3, 4], []), batch,
            count * batch >= (20_000 if machine else 1_000)))

    def samples_of(self, count: int):
        """`sample` over `count` samples, each with its own parameters."""
        f = self._recording(count)
        return self.made(("samples", count, f is not self.sample),
                         lambda: f.map("samples", "serial", count, [4], []))

    def _recording(self, samples: int):
        """`sample`, or its machine code where it is built: a run of many samples has it
        built (in the background, for the runs after)."""
        if self._machine is None and samples >= MACHINE_CODE_SAMPLES:
            self._machine = Compiled(self.ca, self.sample)
        return self._machine.function() if self._machine is not None else self.sample

    def consistency_of(self, batch: int):
        """`consistency` of each of `batch` members."""
        return self.made(("consistency", batch), lambda: self.consistency.map(
            "consistency", "serial", batch, [4], []))

    def repaired(self, count: int):
        """`repair` over `count` samples, each with its own parameters."""
        return self.made(("repair", count), lambda: self.repair.map(count))

    def tear_solver(self, batch: int):
        """(t, x, guess, p) -> (the tears, solved): each loop block in turn by Newton's method
        from the guess, COMPILED.iterations full steps of it in compiled code. Solved where no
        step made the block's error (the Python backend's measure: each residual against its terms and
        what its tears change it by) worse and the last one is at round-off: the Python
        backend's damped Newton takes those same full steps to the same solution. Elsewhere
        (a step that made things worse, a singular Jacobian, too few steps) its solve is the
        one to use. Mapped over `batch` members; made once a process."""
        return self.made(("tears", batch),
                         lambda: members_of(self._tear_solver(), batch, batch >= 16))

    def _tear_solver(self):
        ca = self.ca
        d = self.dae
        t, x, z, pp = d["t"], d["x"], d["z"], d["p"]
        g, J = d["alg"], self.jacobian
        T, X, P = ca.MX.sym("t"), ca.MX.sym("x", x.shape[0]), ca.MX.sym("p", pp.shape[0])
        guess = tears = ca.MX.sym("guess", z.shape[0])
        solved = ca.MX(1)
        every = ca.vertsplit(z)  # (a slice of a 1-by-1 SX is not empty)
        for rows in self.block_rows:
            error = ca.Function("error", [t, x, z, pp], [ca.mmax(self.error[rows])])
            e, ok = self.kind.sym("e"), self.kind.sym("ok")
            moved = ca.vertcat(*every[:rows.start],
                               z[rows] - equilibrated_solve(ca, J[rows, rows], g[rows]),
                               *every[rows.stop:])
            e_new = error(t, x, moved, pp)
            better = ca.logic_or(e_new <= e * (1 + 1e-9), e <= 1e-6)
            step = ca.Function("newton", [ca.vertcat(z, e, ok), ca.vertcat(t, x, pp)], [
                ca.vertcat(moved, e_new, ca.logic_and(ok, ca.logic_and(e_new < ca.inf,
                                                                       better)))],
                {"cse": True})
            where = ca.vertcat(T, X, P)
            steps = COMPILED.iterations
            last = step.fold(steps)(ca.vertcat(tears, error(T, X, tears, P), 1),
                                    ca.repmat(where, 1, steps))
            tears = last[:z.shape[0]]
            solved = ca.logic_and(solved, ca.logic_and(last[-1], last[-2] <= COMPILED.round_off))
        return ca.Function("tears", [T, X, guess, P], [tears, solved])


def members_of(f, batch: int, threaded: bool):
    """f over `batch` members: in threads where there is enough work for them (a thread's
    start and end cost about a tenth of a millisecond here), else one after the other."""
    if batch == 1:
        return f
    return f.map(batch, "thread", min(threads(), batch)) if threaded else f.map(batch)


def equilibrated_solve(ca, A, b):
    """A^-1 b with A's rows, then its columns, scaled to 1 first: the symbolic solve does not
    pivot, and a block's Jacobian spans many decades (a pressure's against a flow's)."""
    n = A.shape[0]
    rows = ca.vertcat(*[1 / (ca.mmax(ca.fabs(A[i, :])) + 1e-300) for i in range(n)])
    scaled = ca.diag(rows) @ A
    columns = ca.vertcat(*[1 / (ca.mmax(ca.fabs(scaled[:, j])) + 1e-300) for j in range(n)])
    return columns * ca.solve(scaled @ ca.diag(columns), rows * b)


# each function's shapes, read once (CasADi's own answers cost a call each)
_SHAPES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def evaluate(f, *args, outputs: int | None = None) -> list:
    """f at numbers (each a scalar, a column its calls repeat, or f's input as it is), its
    first `outputs` outputs (all by default) as numpy arrays of their shapes. Through a buffer
    of f's own: CasADi's own call converts every number to and from its matrices, at about
    50 ns a number each way, more than a sample's whole evaluation."""
    shapes = _SHAPES.get(f)
    if shapes is None:  # (its inputs' shapes, its outputs' shapes, whether they are dense)
        shapes = _SHAPES[f] = (
            [f.size_in(i) for i in range(f.n_in())], [f.size_out(i) for i in range(f.n_out())],
            [f.sparsity_out(i).is_dense() for i in range(f.n_out())])
    sizes_in, sizes_out, dense = shapes
    count = len(sizes_out) if outputs is None else outputs
    if not all(dense[:count]):
        out = f.call([np.asarray(a, dtype=float) for a in args])
        return [np.array(v) for v in out[:count]]
    buffer, run = f.buffer()
    held = []
    for i, a in enumerate(args):
        rows, columns = sizes_in[i]
        if rows * columns == 0:
            continue
        a = np.asarray(a, dtype=float)
        if a.ndim < 2 and a.size == rows * columns:
            values = a.reshape(columns, rows).T
        else:  # as it is, or a column for each call of a mapped function
            values = np.broadcast_to(a if a.ndim == 2 else a.reshape(rows, -1), (rows, columns))
        held.append(np.ravel(values, order="F"))
        buffer.set_arg(i, memoryview(held[-1]))
    results = []
    for i in range(count):
        results.append(np.empty(sizes_out[i], order="F"))
        if results[-1].size:
            buffer.set_res(i, memoryview(results[-1].reshape(-1, order="F")))
    run()
    return results


def threads() -> int:
    """The threads a family's members run in: every core, or POLESYNTH_THREADS (a Dask
    worker of a local cluster takes one core's share)."""
    given = os.environ.get("POLESYNTH_THREADS", "")
    if given.isdigit() and int(given) > 0:
        return int(given)
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
               else os.cpu_count() or 1)
