"""The inputs of an analysis (linearize, freqresp, steady, fit), and the system that a test bench
drives through them.

An input is a variable the component leaves undetermined (the servovalve's `U`), or a variable
named with `--input` that a *source* gives: an equation that computes it from time and parameters
alone (`sv.U = Uamp*ramp(time, 0, tstep)`). The source is set aside, as Modelica's linearize and
ModelingToolkit's `linearize(sys, inputs, outputs)` cut a signal open, and the bench drives the
input instead:

    u = op(u) + follow(u)*source(u) + amplitude(u)*sin(2*pi*frequency(u)*time)

with `op`, `follow`, `amplitude` and `frequency` parameters of the bench and `source(u)` a
variable that the set-aside equation now computes. `follow = 1, op = 0` is the model as written
(a linearization at a time of its run); `amplitude = 0` holds the input at its operating value;
a sine is a test bench's excitation. The analyses differentiate by the inputs, not through the
bench: its equation is held, not chained (see emit's `linear`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from ...runtime import model_api
from ..diagnostics import Span, did_you_mean, error
from ..flat.flatten import FlatEquation, FlatParam, FlatVar, System
from ..flat.symbolic import TIME, interp, symbol
from ..flat.templates import EquationTemplate
from ..structure.index_reduction import reduce_index
from ..structure.matching import maximum_matching
from .planner import step_inputs, synthesize
from .steps import Assign, Block, outputs_of


def source_variable(name: str) -> str:
    return f"source({name})"


def _bench_template(with_source: bool) -> EquationTemplate:
    u, op, amp, freq = (symbol(n) for n in ("u", "op", "amplitude", "frequency"))
    drive = op + amp * sp.sin(2 * sp.pi * freq * TIME)
    names = ["amplitude", "frequency", "op", "u"]
    variables = ("u",)
    if with_source:
        drive += symbol("follow") * symbol("source")
        names = ["amplitude", "follow", "frequency", "op", "source", "u"]
        variables = ("source", "u")

    return EquationTemplate(u - drive, variables, tuple(names), Span("", 0, 0))


_TEMPLATES = {True: _bench_template(True), False: _bench_template(False)}


@dataclass
class Opened:
    system: System  # the bench's system, not yet reduced
    inputs: list[str]
    sources: dict[str, FlatEquation]  # input -> its source equation, set aside
    outputs: list[str]


def open_inputs(flat: System, requested: list[str], outputs: list[str] | None) -> Opened:
    """The system a bench drives through the inputs: `requested` (in order), then whatever
    the component leaves undetermined besides. `outputs` default to the recorded variables, or
    else the component's own variables that are not inputs."""

    reduced = reduce_index(flat)
    for name in requested:
        _check_input(reduced, name)
    if outputs is None and reduced.simulate is not None:
        outputs = [n for n in reduced.recorded()
                   if n not in requested and n in reduced.index]
    for name in outputs or []:
        _check_output(reduced, name)
    targets = [f"der({s})" for s in reduced.states] + (outputs or [])
    chosen = [n for n in requested if _is_free(reduced, n)]
    if outputs is not None:  # what is measured is no input: the outputs are not given
        free = undetermined(reduced, chosen, targets, avoid=set(outputs))
    else:  # the component's own variables are the outputs, but for those it leaves open
        own = [v.name for v in reduced.variables
               if "." not in v.name and not v.name.startswith("der(")]
        free = undetermined(reduced, chosen, targets + own)
        outputs = [n for n in own if n not in requested + free]
    inputs = list(dict.fromkeys(requested + free))
    sources = {}
    determined = [n for n in requested if n not in free]
    if determined:
        targets = [f"der({s})" for s in reduced.states] + outputs
        plan = synthesize(reduced, "dynamics", list(reduced.states) + free,
                          [t for t in targets if t not in determined] + determined, [], None)
        for name in determined:
            sources[name] = _source_of(reduced, plan, name)
    return Opened(_bench(flat, inputs, sources), inputs, sources, outputs)


def drive_inputs(flat: System, drives: dict) -> System:
    """`flat` with each variable of `drives` (name -> a function giving the times and values of
    its table, read once the variable is known to be one an input may drive) driven by it, as `table()` interpolates one: a variable the component leaves
    undetermined gets the table's equation; one that a source gives from time and parameters
    alone has its source set aside for it (as the analyses' inputs); anything else is an error
    that says what computes it (`--input`)."""
    reduced = reduce_index(flat)
    for name in drives:
        _check_input(reduced, name)
    free = [n for n in drives if _is_free(reduced, n)]
    set_aside = set()
    determined = [n for n in drives if n not in free]
    if determined:
        targets = [f"der({s})" for s in reduced.states] + list(reduced.recorded())
        # what else is left open counts as given here: the run's own plan tells of it
        known = list(dict.fromkeys(free + undetermined(reduced, free, targets)))
        plan = synthesize(reduced, "dynamics", list(reduced.states) + known,
                          [t for t in targets if t not in determined and t in reduced.index]
                          + determined, [], None)
        for name in determined:
            eq = _source_of(reduced, plan, name)
            set_aside.add((eq.span, eq.names))
            swept = {sw.target.dotted for sw in (reduced.simulate.sweeps
                                                 if reduced.simulate else ())}
            for q in eq.names:
                if q in swept:
                    raise error(f"--input {name}: its source sets aside the swept parameter "
                                f"`{q}`, which then sweeps nothing; an input drives every "
                                "member alike", eq.span)
    equations = [eq for eq in flat.equations if (eq.span, eq.names) not in set_aside]
    for name, table_of in drives.items():
        times, values, span = table_of()
        u = symbol("u")
        table = interp(TIME, sp.Tuple(*times), sp.Tuple(*values))
        template = EquationTemplate(u - table, ("u",), ("u",), span or flat.var(name).span)
        equations.append(FlatEquation(template, (name,), (flat.index[name],),
                                      span or flat.var(name).span, f"--input {name}"))
    return replace(flat, equations=equations)


def _is_free(system: System, name: str) -> bool:
    targets = [f"der({s})" for s in system.states]
    return bool(undetermined(system, [name], targets, only=[name]))


def _check_input(system: System, name: str) -> None:
    if name in system.params:
        raise error(f"--input {name}: `{name}` is a parameter; an input is a variable "
                    f"(give the operating point's parameter values with --at {name}=VALUE)")
    if name not in system.index:
        raise error(f"--input {name}: no variable named `{name}` in `{system.root.name}`"
                    + did_you_mean(name, [v.name for v in system.variables]))
    if name in system.states or name.startswith("der("):
        raise error(f"--input {name}: `{name}` is a "
                    f"{'state' if name in system.states else 'derivative'}; an input is a "
                    "variable that the component leaves undetermined or that a source equation "
                    "gives from time and parameters", system.var(name).span)


def _check_output(system: System, name: str) -> None:
    if name in system.index:
        return
    if name in system.params:
        raise error(f"--output {name}: `{name}` is a parameter; an output is a variable")
    raise error(f"--output {name}: no variable named `{name}` in `{system.root.name}`"
                + did_you_mean(name, [v.name for v in system.variables]))


def _source_of(system: System, plan, name: str) -> FlatEquation:
    """The equation that computes `name` from time and parameters only, else an error that
    says what the plan computes it from."""
    state_dependent = set(system.states)
    for step in plan.steps:
        reads = _reads(step, system)
        if reads & state_dependent:
            state_dependent |= set(outputs_of(step))
        if name not in outputs_of(step):
            continue
        why = None
        if isinstance(step, Block):
            why = f"it is solved in loop block {step.number} together with " \
                  f"{len(step.unknowns) - 1} other unknowns"
        elif not isinstance(step, Assign):
            why = "a host function's relation computes it"
        elif reads & state_dependent:
            why = "it depends on the states"
        if why is None:
            return step.equation
        raise error(f"--input {name}: `{name}` is computed by the plan ({why}); an input is a "
                    "variable that the component leaves undetermined or that a source equation "
                    "gives from time and parameters alone", step.span)
    raise error(f"--input {name}: nothing that the analysis computes depends on `{name}`")


def _reads(step, system: System) -> set[str]:
    return {system.variables[v].name for v in step_inputs(step, system)}


def undetermined(system: System, chosen: list[str], targets: list[str], only=None,
                 avoid=frozenset()) -> list[str]:
    """The variables to give so that the equations determine every other one that the
    `targets` depend on (the states are given): `chosen` first, then the component's own
    variables before those of its parts, in declaration order. Structural: a variable can be
    given where a maximum matching of equations to the other unknowns still matches every
    equation."""
    index = system.index
    given = {index[n] for n in system.states}
    rows = [eq.variables for eq in system.equations]
    for r in system.relations:  # each output of a relation: one equation of its arguments
        args = tuple(index[n] for n in r.inputs + r.outputs if n in index)
        rows += [args] * len(r.outputs)
    # only what the targets are connected to counts (an unused variable is no input)
    by_var: dict[int, list[int]] = {}
    for e, vs in enumerate(rows):
        for v in vs:
            by_var.setdefault(v, []).append(e)
    seen = {index[n] for n in targets + chosen if n in index} - given
    stack, used = list(seen), set()
    while stack:
        for e in by_var.get(stack.pop(), ()):
            if e not in used:
                used.add(e)
                for w in rows[e]:
                    if w not in seen and w not in given:
                        seen.add(w)
                        stack.append(w)
    unknown = sorted(seen)
    rows = [rows[e] if e in used else () for e in range(len(rows))]
    removed: set[int] = set()

    def neighbours(e):
        return [v for v in rows[e] if v not in given and v not in removed]

    match = maximum_matching(range(len(rows)), neighbours)
    matched = set(match.values())
    deficit = len(unknown) - len(match)
    if deficit <= 0:
        return []
    # an open end first: a variable of the component itself, in fewest equations (a force
    # that only drives a mass, not the reaction that also enters the gear's balance)
    rank = {v: (system.variables[v].name.count("."), len(by_var.get(v, ())), v) for v in unknown}
    candidates = [index[n] for n in chosen if n in index] + sorted(
        (v for v in unknown if system.variables[v].name not in chosen
         and system.variables[v].name not in avoid
         and not system.variables[v].name.startswith("der(")), key=rank.__getitem__)
    if only is not None:
        candidates = [index[n] for n in only]
    out = []
    for v in candidates:
        if deficit == 0:
            break
        removed.add(v)
        if v not in matched:
            out.append(system.variables[v].name)
            deficit -= 1
            continue
        trial = maximum_matching(range(len(rows)), neighbours)
        if len(trial) == len(match):
            match, matched = trial, set(trial.values())
            out.append(system.variables[v].name)
            deficit -= 1
        else:
            removed.discard(v)
    return out


def _bench(flat: System, inputs: list[str], sources: dict[str, FlatEquation]) -> System:
    """`flat` with the bench's parameters and equations, and each source computing its
    `source(u)` instead of u."""
    params = dict(flat.params)
    variables = list(flat.variables)
    index = dict(flat.index)
    equations = []
    source_of = {(e.span, e.names): name for name, e in sources.items()}
    for eq in flat.equations:
        name = source_of.get((eq.span, eq.names))
        if name is None:
            equations.append(eq)
            continue
        if source_variable(name) not in index:
            var = flat.var(name)
            index[source_variable(name)] = len(variables)
            variables.append(FlatVar(source_variable(name), var.unit,
                                     f"the source of {name}, set aside", var.span))
        names = tuple(source_variable(name) if n == name else n for n in eq.names)
        ids = tuple(index[source_variable(name)] if v == flat.index[name] else v
                    for v in eq.variables)
        equations.append(FlatEquation(eq.template, names, ids, eq.span, eq.origin))
    for name in inputs:
        var = flat.var(name)
        init = flat.inits.get(name)
        start = init[0] if init is not None and not init[0].free_symbols - {
            symbol(p) for p in flat.params} else sp.Integer(0)
        defaults = {"op": sp.Integer(0) if name in sources else start,
                    "follow": sp.Integer(0), "amplitude": sp.Integer(0),
                    "frequency": sp.Integer(0)}
        docs = {"op": f"the operating value of {name}",
                "follow": f"1: {name} follows its source as the model has it",
                "amplitude": f"the amplitude of the bench's sine on {name}",
                "frequency": f"the frequency of the bench's sine on {name}"}
        units = {"op": var.unit, "follow": None, "amplitude": var.unit, "frequency": "Hz"}
        for kind in model_api.BENCH_PARAMETERS:
            if kind == "follow" and name not in sources:
                continue
            q = model_api.bench_parameter(kind, name)
            params[q] = FlatParam(q, "param", defaults[kind], units[kind], docs[kind], var.span)
        with_source = name in sources
        template = _TEMPLATES[with_source]
        local = {"u": name, "op": model_api.bench_parameter("op", name),
                 "amplitude": model_api.bench_parameter("amplitude", name),
                 "frequency": model_api.bench_parameter("frequency", name),
                 "follow": model_api.bench_parameter("follow", name), "source": source_variable(name)}
        names = tuple(local[s] for s in template.symbols)
        ids = tuple(index[local[v]] for v in template.variables)
        equations.append(FlatEquation(template, names, ids, var.span, f"the bench's drive of {name}"))
    return replace(flat, params=params, variables=variables, index=index, equations=equations)
