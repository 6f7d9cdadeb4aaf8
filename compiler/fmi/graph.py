"""The model as the FMU's functions: the test bench's generated module traced into CasADi
expressions as the native backend traces it (the parameters too), the functions of the FMU all
of (t, x, z, theta, u, modes), and the tables the C needs beside them (the event iteration's
rows, where each Integer and Boolean is, the scales)."""

from __future__ import annotations

import heapq
import uuid

import numpy as np

from ...runtime import model_api
from ...runtime.errors import ModelError
from ...runtime.native import trace as trace_module
from ...runtime.simulation import member_start, read_settings, run
from ..diagnostics import SpecError, error

# the events the run that finds the scales may have (a chattering model stops there)
SCALE_EVENTS = 2000
# the Co-Simulation solver's iteration matrix is factored by its pattern unless its factors
# would fill more than this share of the dense matrix, where the dense LU is as fast
SPARSE_SHARE = 0.4


class _Round:
    """The `want` of a traced round of the event iteration: "round", and `want == "initial"`
    (what initial() is in a round) the symbol of the C's flag instead of a constant."""

    def __init__(self, initial):
        self.initial = initial

    def __eq__(self, other):
        return self.initial if other == "initial" else other == "round"

    __hash__ = None


class ModelGraph:
    """The model traced with symbols for the time, the states, the tears, the parameters, the
    inputs and the modes; the functions of the FMU, all of (t, x, z, theta, u, modes)."""

    def __init__(self, model):
        ca = self.ca = trace_module.load_casadi()
        trace = trace_module.Trace(ca)
        namespace = trace_module.traced_namespace(model, trace)
        own = [n for n in model.SETTABLE if not model_api.is_bench_parameter(n)]
        self.inputs = list(model.INPUTS)
        missing = list(model.REQUIRED)
        if missing:
            raise error(f"parameter `{missing[0]}` has no default; an FMU's parameters need "
                        "start values: give it one in the spec")
        self.independent = [n for n in own if n not in model.DERIVED]
        self.derived = [n for n in own if n in model.DERIVED]
        defaults = model.parameters({})
        # every parameter is the FMU's: those that follow others (`Spool sp(E = E)`) follow
        # them as on `--set`, until the importer sets them
        self.theta_start = [float(np.ravel(defaults[n])[0])
                            for n in self.independent + self.derived]
        self.u_start = [float(np.ravel(defaults[f"op({n})"])[0]) for n in self.inputs]
        settings = read_settings(model, defaults, {"stop": defaults_stop(model, defaults)})
        self.settings = settings
        self.steady = settings.init == "steady"

        t, initial = ca.SX.sym("t"), ca.SX.sym("initial")
        x = ca.SX.sym("x", len(model.STATES))
        theta = ca.SX.sym("theta", len(self.independent) + len(self.derived))
        u = ca.SX.sym("u", len(self.inputs))
        bench_values = {}
        for k, n in enumerate(self.inputs):
            bench_values[f"op({n})"] = u[k]
            for kind in ("follow", "amplitude", "frequency"):
                if f"{kind}({n})" in model.SETTABLE:
                    bench_values[f"{kind}({n})"] = 0.0
        independent = {n: theta[k] for k, n in enumerate(self.independent)}
        given = {**independent, **{n: theta[len(self.independent) + k]
                                   for k, n in enumerate(self.derived)}, **bench_values}
        try:
            trace.holding = False
            following = namespace["parameters"]({**independent, **bench_values})
            p = namespace["parameters"](given)
            x0 = namespace["initial_state"](p)
            samples = namespace["samples"](p)
            trace.holding = True
            bound = namespace["bind"](p)
            env = trace_module.bound_env(bound)
            derivatives, records = namespace["evaluate"](env, t, ca.vertsplit(x), "record")
            crossings, conditions, rounds = [], [], ([], [], [])
            if model_api.has_events(model):
                trace.again = True
                crossings, conditions = namespace["evaluate"](env, t, ca.vertsplit(x), "events")
            if model.WHENS or model.DISCRETE_EQUATIONS:
                trace.again = True
                rounds = namespace["evaluate"](env, t, ca.vertsplit(x), _Round(initial))
            start = None
            if model.START_EQUATIONS and model.START_FREE:
                trace.again = True
                residuals, _, _ = namespace["evaluate"](env, t, ca.vertsplit(x), "start")
                start = [residuals[k] for k in model.START_ROWS]
        except trace_module.NotNative as exc:
            raise error(f"the model cannot be exported: {exc}") from None
        except Exception as exc:
            raise error(f"the model's code does not trace into C ({type(exc).__name__}: "
                        f"{exc})") from None

        sx = lambda v: v if isinstance(v, ca.SX) else ca.SX(float(v))  # noqa: E731
        z = ca.vertcat(*trace.tears) if trace.tears else ca.SX(0, 1)
        m = ca.vertcat(*trace.modes.values()) if trace.modes else ca.SX(0, 1)
        self.nx, self.nz, self.nm = len(model.STATES), len(trace.tears), len(trace.modes)
        self.ni = len(crossings)
        args = [t, x, z, theta, u, m]
        names = ["t", "x", "z", "theta", "u", "modes"]
        ode = ca.vertcat(*[sx(v) for v in derivatives]) if derivatives else ca.SX(0, 1)
        g = ca.vertcat(*trace.residuals) if trace.tears else ca.SX(0, 1)
        Jz = ca.jacobian(g, z) if trace.tears else ca.SX(0, 0)

        def fn(name, outputs):
            # the outputs as they are: a Jacobian's zeros are not written (the C spreads the
            # nonzeros out by each output's sparsity)
            return ca.Function(name, args, outputs, names,
                               [f"out{k}" for k in range(len(outputs))], {"cse": True})

        record = ca.vertcat(*[sx(v) for v in records]) if records else ca.SX(0, 1)
        fx, ft = ca.jacobian(ode, x), ca.jacobian(ode, t)
        if trace.tears:  # d der(x)/d(x, t) through the blocks: the tears move along
            fz = ca.jacobian(ode, z)
            fx = fx - ca.mtimes(fz, ca.solve(Jz, ca.jacobian(g, x)))
            ft = ft - ca.mtimes(fz, ca.solve(Jz, ca.jacobian(g, t)))
        # d(der(x), recorded)/d(x, u) through the blocks: the directional derivatives
        F, V = ca.vertcat(ode, record), ca.vertcat(x, u)
        sens = ca.jacobian(F, V)
        if trace.tears:
            sens = sens - ca.mtimes(ca.jacobian(F, z), ca.solve(Jz, ca.jacobian(g, V)))
        derived_values = [sx(following[n]) for n in self.derived]
        self.functions = [
            fn("f_alg", [g, Jz]),
            fn("f_ode", [ode]),
            fn("f_out", [record]),
            fn("f_ind", [ca.vertcat(*[sx(c) for c in crossings]) if crossings else ca.SX(0, 1)]),
            fn("f_modes", [ca.vertcat(*[sx(v) for v in trace.mode_values])
                           if trace.modes else ca.SX(0, 1)]),
            fn("f_jac", [fx, ft]),
            fn("f_sens", [sens]),
            fn("f_derived", [ca.vertcat(*derived_values) if derived_values else ca.SX(0, 1)]),
            fn("f_x0", [ca.vertcat(*[sx(v) for v in x0]) if len(x0) else ca.SX(0, 1)]),
            fn("f_cond", [ca.vertcat(*[sx(c) for c in conditions]) if conditions
                          else ca.SX(0, 1)]),
        ]
        # a round of the event iteration (model_api's "round"; initial() the flag `initial`,
        # true in the start instant's): the discrete equations' values with the round's `pre`
        # values (the states before it), the `when` conditions after them, the values the
        # bodies assign
        values, now, actions = rounds
        out = [sx(v) for v in values] + [sx(c) for c in now] + \
            [sx(v) for row in actions for v in row]
        self.functions.append(ca.Function(
            "f_round", args + [initial], [ca.densify(ca.vertcat(*out)) if out else ca.SX(0, 1)],
            names + ["initial"], ["out0"], {"cse": True}))
        # what each value the bodies assign (f_round's last) does: (its `when`, the state it
        # sets, or -1: terminate)
        self.actions = [(k, target if kind != "terminate" else -1)
                        for k, (_, _, _, acts) in enumerate(model.WHENS)
                        for kind, target, _ in acts]
        self.nw = len(conditions)
        # the `sample(t0, dt)` instants: t0 and dt of each, and which `when` each drives
        self.functions.append(fn("f_samples", [ca.vertcat(*[sx(v) for pair in samples
                                                            for v in pair])
                                               if samples else ca.SX(0, 1)]))
        self.nsamples = len(samples)
        self.when_sample = [-1 if sample is None else sample
                            for _, _, sample, _ in model.WHENS]
        self.start_free = list(model.START_FREE) if start is not None else []
        if start is not None:
            free = ca.vertcat(*[x[k] for k in self.start_free])
            F = ca.vertcat(*[sx(r) for r in start], g)
            w = ca.vertcat(free, z)
            self.functions.append(fn("f_init", [F, ca.jacobian(F, w)]))
        else:
            self.functions.append(fn("f_init", [ca.SX(0, 1), ca.SX(0, 0)]))
        F = ca.vertcat(ode, g)
        self.functions.append(fn("f_steady", [F, ca.jacobian(F, ca.vertcat(x, z))]))
        self.z_start, self.z_scale, self.x_scale = _typical(model, trace.tear_names)
        # each state's scale as Modelica's `nominal`: importers take atol = rtol*nominal, and
        # the smallest nominal gives the spec's own atol at its rtol
        least = settings.atol / settings.rtol
        self.nominals = [max(float(v), least) if np.isfinite(v) else 1.0 for v in self.x_scale]
        token = uuid.uuid4()
        self.guid = "{" + str(token) + "}"  # this export's: the binary's and the XML's
        self.state_mark = token.int >> 64  # marks its FMU states (a 64-bit number)
        # affine in the tears, with the `if`s' branches held (as between events): one step
        self.linear = not trace.tears or not ca.depends_on(Jz, z)
        self.record = list(model.RECORD)
        # f_out's values: the recorded ones, then the residuals and scales of the LEFTOVERS
        self.nr = len(records)
        self.typed = self.typed_variables(model)

    def typed_variables(self, model) -> dict[str, tuple[str, int, int]]:
        """The Integer and Boolean parameters and discrete variables: name -> (type, value
        reference in its type's numbering, where its value is: k >= 0 theta[k], else
        x[-1 - k]), parameters first."""
        places = {n: k for k, n in enumerate(self.independent + self.derived)}
        places.update({n: -1 - k for k, n in enumerate(model.STATES)})
        out, counts = {}, {"Integer": 0, "Boolean": 0}
        for name in sorted((n for n in model.TYPES if n in places),
                           key=lambda n: (places[n] < 0, abs(places[n]))):
            kind, place = model.TYPES[name], places[name]
            if kind == "Integer" and place >= 0 and abs(self.theta_start[place]) > 2**31 - 1:
                raise error(f"Integer parameter `{name}` = {self.theta_start[place]:.0f} does "
                            "not fit an FMU's Integer (fmi2Integer, 32 bits): give it a "
                            "smaller default")
            out[name] = (kind, counts[kind], place)
            counts[kind] += 1
        return out

    def tables(self, model) -> dict:
        """What the C needs besides the functions and the sizes: for the event iteration the
        state each discrete equation sets (in a round's order), each `when` row's statement
        (numbered from 0), branch and whether it may fire at the start, and the texts its
        errors name; where each Integer and Boolean is, by its value reference."""
        statements = {s: k for k, s in enumerate(dict.fromkeys(s for s, _, _ in model.BRANCHES))}
        return dict(
            int_ref=[ref for kind, _, ref in self.typed.values() if kind == "Integer"],
            bool_ref=[ref for kind, _, ref in self.typed.values() if kind == "Boolean"],
            nde=len(model.DISCRETE_EQUATIONS),
            eq_target=[index for index, _, _ in model.DISCRETE_EQUATIONS],
            nstatements=len(statements),
            w_statement=[statements[s] for s, _, _ in model.BRANCHES],
            w_branch=[b for _, b, _ in model.BRANCHES],
            w_at_start=[int(bool(a)) for _, _, a in model.BRANCHES],
            when_text=[c_string(text) for text, _, _, _ in model.WHENS],
            terminate_text=[c_string(target) if kind == "terminate" else '""'
                            for _, _, _, acts in model.WHENS for kind, target, _ in acts],
            when_place=[c_string(f"{place[0]}:{place[1]}") if place else '""'
                        for _, place, _, _ in model.WHENS],
            state_name=[c_string(n) for n in model.STATES],
            **iteration_matrix_lu(self.jacobian_sparsity(), self.nx))

    def jacobian_sparsity(self):
        """The pattern of d der(x)/dx, f_jac's first output, as CasADi packs its nonzeros."""
        return next(f for f in self.functions if f.name() == "f_jac").sparsity_out(0)

    def output_columns(self, model) -> list[tuple[str, int]]:
        """The recorded outputs that are none of the states, derivatives and inputs: (name, its
        place among the recorded values)."""
        states = set(model.STATES)
        return [(n, self.record.index(n)) for n in model.OUTPUTS
                if n not in states and not (n.startswith("der(") and n[4:-1] in states)
                and n not in self.inputs]


def iteration_matrix_lu(sparsity, n: int) -> dict:
    """The pattern of the LU factors of the Co-Simulation solver's iteration matrix
    W = I/(h gamma) - df/dx, for core.c.j2's sparse LU (sparse_factor), which eliminates in a
    fixed order without pivoting: a minimum degree order of the pattern of W + W' (eliminating
    a state makes its neighbours one another's, the fill; the state of fewest neighbours goes
    first, as AMD approximates it), each row of the factors in that order with its columns
    ascending, and where each nonzero of df/dx (CasADi's order) goes. nlu 0 (the dense LU)
    where the factors would fill more than SPARSE_SHARE of the dense matrix."""
    dense = dict(nlu=0, njac=sparsity.nnz(), lu_order=[], lu_start=[], lu_col=[], lu_diag=[],
                 jac_at=[])
    neighbours: list[set[int]] = [set() for _ in range(n)]
    for r, c in zip(sparsity.row(), sparsity.get_col()):
        if r != c:
            neighbours[r].add(c)
            neighbours[c].add(r)
    if n + sum(len(around) for around in neighbours) > SPARSE_SHARE * n * n:
        return dense  # before the elimination, whose cost grows with the square of the degrees
    heap = [(len(around), k) for k, around in enumerate(neighbours)]
    heapq.heapify(heap)
    order, later, filled, eliminated = [], [frozenset()] * n, n, [False] * n
    while heap:
        degree, k = heapq.heappop(heap)
        if eliminated[k] or degree != len(neighbours[k]):
            continue  # eliminated, or an entry of an older degree
        eliminated[k] = True
        order.append(k)
        later[k] = around = frozenset(neighbours[k])
        filled += 2 * len(around)
        if filled > SPARSE_SHARE * n * n:
            return dense
        for j in around:
            neighbours[j] |= around
            neighbours[j] -= {j, k}
            heapq.heappush(heap, (len(neighbours[j]), j))
        neighbours[k] = set()
    place = {k: i for i, k in enumerate(order)}
    rows = [{i} for i in range(n)]
    for i, k in enumerate(order):
        for j in later[k]:
            rows[i].add(place[j])  # U's row i
            rows[place[j]].add(i)  # L's column i
    start, columns, diagonal, at = [0], [], [], {}
    for i, row in enumerate(rows):
        for j in sorted(row):
            at[i, j] = len(columns)
            columns.append(j)
        diagonal.append(at[i, i])
        start.append(len(columns))
    jac_at = [at[place[r], place[c]] for r, c in zip(sparsity.row(), sparsity.get_col())]
    return dict(nlu=len(columns), njac=sparsity.nnz(), lu_order=order, lu_start=start,
                lu_col=columns, lu_diag=diagonal, jac_at=jac_at)


def defaults_stop(model, p) -> float:
    raw = model.settings(p)
    return float(raw.get("stop", float(raw.get("start", 0.0)) + 1.0))


def c_string(text: str) -> str:
    """A C string literal of `text` (its UTF-8 bytes; quotes, backslashes, `?` and the bytes
    outside printable ASCII escaped)."""
    return '"' + "".join(chr(b) if 32 <= b < 127 and chr(b) not in '"\\?' else f"\\{b:03o}"
                         for b in text.encode()) + '"'


def c_list(values) -> str:
    return ", ".join(repr(float(v)) for v in values) or "0"


def _typical(model, names: list[str]):
    """(the tears where a run with the default parameters starts, the largest magnitude of
    each tear and of each state over that run): the FMU's first guess of the tears, and the
    scales below which Newton's steps are noise (Modelica's `nominal`)."""
    p = model.parameters({})
    s = read_settings(model, p, {"stop": defaults_stop(model, p)})
    evaluate = model.bind(p)
    x0 = member_start(model, evaluate, p, s)[:, 0]
    by_name = {name: ident for ident, name in model.NAMES.items()}

    def tears_at(t, x):
        every = evaluate(t, list(x), "all")
        return [float(np.ravel(every[by_name[n]])[0]) if by_name.get(n) in every else 0.0
                for n in names]

    start = tears_at(s.start, x0)
    z_scale, x_scale = np.abs(start), np.abs(x0)
    if "stop" in model.settings(p) and model.STATES:
        try:  # the default backend, within a bound of events: only the scales are wanted
            results = run(model, {}, settings={"maxevents": SCALE_EVENTS})
        except (ModelError, SpecError):
            # a run that fails (a model that chatters beyond the bound) leaves the scales
            # of the start: the importer's run says what it says
            return start, list(z_scale), list(x_scale)
        states = np.array([results.series[n][:, 0] for n in model.STATES]).T
        x_scale = np.maximum(x_scale, np.abs(states).max(axis=0))
        for k in np.linspace(0, len(results.times) - 1, min(len(results.times), 200)):
            k = int(k)
            z_scale = np.maximum(z_scale, np.abs(tears_at(results.times[k], states[k])))
    return start, list(z_scale), list(x_scale)

