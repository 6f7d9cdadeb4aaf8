"""Flattening: the instance tree of a component becomes one flat `System`.

The symbolic work is done once per component *type* (templates.py, in the type's own names);
an instance is a template plus the prefix of its qualified names (`sv.nf.R2.`), so a chain of
100,000 resistors converts one resistor's equations to sympy once, not 100,000 times.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..front import syntax as ast
from ..diagnostics import Reporter, Span, error
from ...runtime.hosts import HostError, find_module, load_function
from .arrays import ArrayInfo, FlatArrayEquation, WholeArrays
from .connections import ConnectionSet
from .elaborate import Variant, root_variant as elaborated
from ..front.resolve import ComponentType, Program
from .symbolic import delays_in, der_name, symbol
from .templates import (ZERO, Assertion, DiscreteEquation, EquationTemplate, RelationTemplate,
                        TypeTemplates, WhenTemplate, build_templates, qualify, rename)


@dataclass(frozen=True, slots=True)
class FlatParam:
    name: str
    kind: str  # "param" or "const"
    value: sp.Expr | None  # in qualified names of other parameters; None: must be given
    unit: str | None
    doc: str
    span: Span
    instance: Span | None = None  # the instance declaration that gives it no value, if any
    type: str = "Real"  # "Real", "Integer" or "Boolean"


@dataclass(frozen=True, slots=True)
class FlatVar:
    name: str
    unit: str | None
    doc: str
    span: Span


@dataclass(frozen=True, slots=True)
class FlatEquation:
    template: EquationTemplate
    names: tuple[str, ...]  # the qualified names of template.symbols, in order
    variables: tuple[int, ...]  # variable ids, in the order of template.variables
    span: Span
    origin: str = ""  # what it came from, when not an equation as written: `connect(a, b)`

    def qualified(self, local: str) -> str:
        return self.names[self.template.symbols.index(local)]

    def rename(self, expr: sp.Expr) -> sp.Expr:
        mapping = dict(zip(self.template.symbols, self.names))
        return expr.xreplace({s: symbol(mapping[s.name]) for s in expr.free_symbols
                              if s.name in mapping})

    def residual(self) -> sp.Expr:
        return self.rename(self.template.residual)

    def solution(self, position: int) -> sp.Expr | None:
        solved = self.template.solution(self.template.variables[position])
        return None if solved is None else self.rename(solved)


@dataclass(frozen=True)
class FlatRelation:
    template: RelationTemplate
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    subtasks: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]

    @property
    def span(self) -> Span:
        return self.template.span


@dataclass
class System:
    root: ComponentType
    program: Program
    params: dict[str, FlatParam]
    variables: list[FlatVar]
    index: dict[str, int]  # variable name -> id
    states: list[str]
    equations: list[FlatEquation]
    relations: list[FlatRelation]
    asserts: list[Assertion]
    inits: dict[str, tuple[sp.Expr, Span]]
    tears: set[str]
    variant: Variant  # the root, elaborated: its goals and `simulate` with concrete names
    connections: list[tuple[str, ConnectionSet]]  # (prefix of the component, its set)
    unconnected: list[tuple[str, Span]]  # flow poles connected to nothing: their flows are 0
    state_hints: set[str] = field(default_factory=set)  # `state x;`: keep x a state if it can be
    initial: list[FlatEquation] = field(default_factory=list)  # `initial { ... }`, at the start
    whens: list[WhenTemplate] = field(default_factory=list)  # in qualified names
    discrete: set[str] = field(default_factory=set)  # variables that only events change
    # `y = expr;` of a discrete variable y, evaluated at the start and at every event, in
    # dependency order
    discrete_equations: list[DiscreteEquation] = field(default_factory=list)
    types: dict[str, str] = field(default_factory=dict)  # the Integer and Boolean names
    # each delay(e, T) of the model once (its number is its place here), with where it stands
    delays: list[tuple[sp.Expr, Span]] = field(default_factory=list)
    reduction: object = None  # what index reduction did (structure.Reduction), if anything
    # equations that bind their variables more often than there are variables, whatever is
    # differentiated (two voltage sources in parallel): for the planner's diagnostics
    overdetermined: tuple = ()
    # the arrays kept whole (arrays.py), by name; their equations; `init x = e;` of them
    arrays: dict[str, ArrayInfo] = field(default_factory=dict)
    array_equations: list[FlatArrayEquation] = field(default_factory=list)
    array_inits: dict[str, tuple[sp.Expr, Span]] = field(default_factory=dict)
    # every array of numbers the spec declares (kept whole or not), by name: its size
    array_sizes: dict[str, int] = field(default_factory=dict)

    @property
    def state_arrays(self) -> list[ArrayInfo]:
        """The arrays kept whole whose elements are states, in the order of x after the
        other states."""
        return [a for a in self.arrays.values() if a.state]

    def all_states(self) -> list[str]:
        """Every state's name in the order of x: the states, then each state array's
        elements."""
        return list(self.states) + [a.element(k) for a in self.state_arrays
                                    for k in range(a.size)]

    @property
    def simulate(self) -> ast.Simulate | None:
        return self.variant.simulate

    def var(self, name: str) -> FlatVar:
        return self.variables[self.index[name]]

    def event_reads(self) -> set[str]:
        """The variables the event iteration reads (`when` conditions and bodies, discrete
        equations), which every evaluation must compute."""
        return {s.name for expr in event_exprs(self.whens, self.discrete_equations)
                for s in expr.free_symbols if s.name in self.index}

    def delay_reads(self) -> set[str]:
        """The variables the delayed expressions read, which every evaluation computes: the
        run's history evaluates them at past instants."""
        return {s.name for node, _ in self.delays for s in node.args[0].free_symbols
                if s.name in self.index}

    def recorded(self) -> list[str]:
        """The recorded names: the `record` setting as written (paths or der(x)), or every
        state."""
        for s in self.simulate.settings if self.simulate is not None else ():
            if s.name == "record":
                items = s.value if isinstance(s.value, tuple) else (s.value,)
                return [f"der({item.arg.dotted})" if isinstance(item, ast.Der) else item.dotted
                        for item in items]
        return list(self.states)


def flatten(program: Program, root: ComponentType, import_hosts: bool = True,
            keep_arrays: bool = True) -> System:
    """The flat system of `root`. Host modules are imported (their top level runs) only with
    `import_hosts`; without it, only their existence is checked, as inspecting a spec must not
    run its code. `keep_arrays=False` unrolls every array equation."""
    reporter = Reporter()
    root_variant = elaborated(program, root, keep_arrays)
    templates: dict[int, TypeTemplates] = {}
    shared: dict[tuple, EquationTemplate] = {}

    def of(variant: Variant) -> TypeTemplates:
        if id(variant) not in templates:
            templates[id(variant)] = build_templates(program, variant, reporter, shared)
        return templates[id(variant)]

    params: dict[str, FlatParam] = {}
    variables: list[FlatVar] = []
    index: dict[str, int] = {}
    equations: list[FlatEquation] = []
    initial: list[FlatEquation] = []
    relations: list[FlatRelation] = []
    asserts: list[Assertion] = []
    inits: dict[str, tuple[sp.Expr, Span]] = {}
    tears: set[str] = set()
    state_hints: set[str] = set()
    whens: list[WhenTemplate] = []
    discrete: set[str] = set()
    discrete_equations: list[DiscreteEquation] = []
    types: dict[str, str] = {}
    der_of: set[str] = set()
    connections: list[tuple[str, ConnectionSet]] = []
    unconnected: list[tuple[str, Span]] = []
    whole = WholeArrays()
    array_sizes: dict[str, int] = {}

    # (variant, prefix, values given from outside: param path -> (value in qualified names,
    #  span), the span of the instance declaration)
    stack = [(root_variant, "", {}, None)]
    while stack:
        variant, prefix, given, instance_span = stack.pop()
        t = of(variant)
        kept = whole.add(t, prefix, qualify, rename)
        array_sizes.update({prefix + name: size for name, size in t.variant.arrays.items()
                            if name in t.ctype.params or name in t.ctype.vars})
        for name, p in t.params.items():
            q = prefix + name
            value = given[name][0] if name in given else (
                rename(p.default, prefix) if p.default is not None else None)
            params[q] = FlatParam(q, p.kind, value, p.unit, p.doc, p.span,
                                  instance_span if value is None else None, p.type)
        for name, v in t.variables.items():
            if kept and name.partition("[")[0] in kept:
                continue  # an element of an array kept whole: a variable where it is named
            q = prefix + name
            index[q] = len(variables)
            variables.append(FlatVar(q, v.unit.text if v.unit else None, v.doc, v.span))
            if v.discrete:
                discrete.add(q)
                if v.type != "Real":
                    types[q] = v.type
        statements = 1 + max((w.statement for w in whens), default=-1)
        whens.extend(w.renamed(prefix, statements + w.statement) for w in t.whens)
        discrete_equations.extend(d.renamed(prefix) for d in t.discrete_equations)
        for eq, names, span, origin in t.equations + t.initial:
            names = tuple(qualify(prefix, n) for n in (names or eq.symbols))
            for name in names:
                if name.startswith("der(") and origin != "initial" \
                        and whole.element(name) is None:
                    der_of.add(name[4:-1])
            (initial if origin == "initial" else equations).append(
                FlatEquation(eq, names, (), span, origin))  # ids filled in below
        connections.extend((prefix, c) for c in t.joined.sets)
        unconnected.extend((prefix + name, span) for name, _, span in t.joined.unconnected)
        for r in t.relations:
            relations.append(FlatRelation(
                r,
                tuple(qualify(prefix, n) for n in r.inputs),
                tuple(qualify(prefix, n) for n in r.outputs),
                tuple((tuple(qualify(prefix, n) for n in i), tuple(qualify(prefix, n) for n in o))
                      for i, o in r.subtasks),
            ))
        for a in t.asserts:
            asserts.append(Assertion(rename(a.cond, prefix),
                                      tuple(qualify(prefix, n) for n in a.variables),
                                      a.message, a.span))
        for target, value, span in t.inits + list(whole.element_inits(t, kept)):
            # an enclosing component's `init` wins
            inits.setdefault(prefix + target, (rename(value, prefix), span))
        tears.update(prefix + n for n in t.tears)
        state_hints.update(prefix + n for n in t.state_hints)
        children = []
        for name, element in variant.instances.items():
            below = {}
            for path, value, span in t.modifiers[name]:
                below[path] = (rename(value, prefix), span)
            # values handed from further out override this instance's own
            for path, value in given.items():
                if path.startswith(name + "."):
                    below[path[len(name) + 1:]] = value
            children.append((element.variant, f"{prefix}{name}.", below, element.decl.span))
        stack.extend(reversed(children))

    # The component that is run has nothing outside: its own flow poles carry no flow.
    for name, pole in root_variant.poles.items():
        if pole.has_flow:
            unconnected.append((name, pole.decl.span))
            for member, flow in zip(pole.members, pole.flows):
                if flow:
                    equations.append(FlatEquation(ZERO, (member,), (), pole.decl.span,
                                                  f"flow pole {name} of the component run"))
    reporter.raise_if_errors()

    der_of = {s for s in der_of if whole.element(s) is None}  # named before its array was seen
    for state in sorted(der_of):
        d = der_name(state)
        index[d] = len(variables)
        base = variables[index[state]]
        unit = f"({base.unit})/s" if base.unit else None
        variables.append(FlatVar(d, unit, f"time derivative of {state}", base.span))
    whole.name_elements([n for e in equations + initial for n in e.names]
                        + [n for a in asserts for n in a.variables]
                        + sorted({s.name for e in event_exprs(whens, discrete_equations)
                                  for s in e.free_symbols}), variables, index, FlatVar)
    for e in initial:
        for n in e.names:
            if n.startswith("der(") and n not in index:
                raise error(f"`{n}` in an initial equation: `{n[4:-1]}` is no state (no "
                            "equation of the model has its derivative)", e.span)
    equations, initial = ([
        FlatEquation(e.template, e.names,
                     tuple(index[e.qualified(n)] for n in e.template.variables), e.span, e.origin)
        for e in group] for group in (equations, initial))
    for w in whens:
        for kind, target, _, span in w.actions:
            if kind != "reinit" or target in der_of:
                continue
            element = whole.element(target)  # an element of a state array kept whole
            if element is None or not element.info.state:
                raise error(f"`reinit` changes a state, and `{target}` is none (no equation has "
                            f"`der({target.rpartition('.')[2]})`)", span)
    _one_definition(discrete_equations, whens)
    discrete_equations = _discrete_order(discrete_equations)
    types.update({q: p.type for q, p in params.items() if p.type != "Real"})
    system = System(root, program, params, variables, index, sorted(der_of), equations,
                    relations, asserts, inits, tears, root_variant, connections, unconnected,
                    state_hints, initial, whens=whens, discrete=discrete,
                    discrete_equations=discrete_equations, types=types,
                    delays=_delays(equations, discrete_equations, whens, params),
                    arrays=whole.arrays, array_equations=whole.equations,
                    array_inits=whole.inits, array_sizes=array_sizes)
    _check_relations(system, import_hosts)
    return system


def _delays(equations, discrete_equations, whens, params) -> list[tuple[sp.Expr, Span]]:
    """Each delay(e, T) of the model once, where it first stands; its delay time T must be
    known before the run (parameters and numbers)."""
    found: dict[sp.Expr, Span] = {}
    exprs = [(eq.residual(), eq.span) for eq in equations if eq.template.has_delay]
    exprs += [(d.value, d.span) for d in discrete_equations]
    for w in whens:
        exprs += [(w.cond, w.span)] + [(v, span) for kind, _, v, span in w.actions
                                       if kind != "terminate"]
    for expr, span in exprs:
        for node in delays_in(expr) if isinstance(expr, sp.Basic) else ():
            moving = sorted(s.name for s in node.args[1].free_symbols if s.name not in params)
            if moving:
                raise error(f"the delay time of `delay(...)` is known before the run "
                            f"(parameters and numbers), and `{moving[0]}` is not a parameter",
                            span)
            found.setdefault(node, span)
    return list(found.items())


def event_exprs(whens, discrete_equations) -> list[sp.Expr]:
    """What the event iteration evaluates: the `when` conditions (not `sample`'s), the values
    their bodies assign, the discrete equations' values."""
    exprs = [w.cond for w in whens if w.cond is not None]
    exprs += [value for w in whens for kind, _, value, _ in w.actions if kind != "terminate"]
    return exprs + [d.value for d in discrete_equations]


def _one_definition(equations: list[DiscreteEquation], whens: list[WhenTemplate]) -> None:
    """A discrete variable is defined by one discrete equation or by `when` bodies, never
    both: an error that names the two places."""
    defined: dict[str, DiscreteEquation] = {}
    for d in equations:
        if d.target in defined:
            raise error(f"`{d.target}` has two discrete equations; a discrete variable has one "
                        "definition (one equation, or `when` bodies)", d.span,
                        notes=[("the first is here", defined[d.target].span)])
        defined[d.target] = d
    for w in whens:
        for kind, target, _, span in w.actions:
            if kind == "assign" and target in defined:
                raise error(f"`{target}` is assigned in a `when` body and defined by a discrete "
                            "equation; a discrete variable has one definition: either its "
                            "equation or `when` bodies", span,
                            notes=[("its discrete equation is here", defined[target].span)])


def _discrete_order(equations: list[DiscreteEquation]) -> list[DiscreteEquation]:
    """The discrete equations in dependency order (as the planner sorts equations): each after
    those whose variables it reads by plain name (`pre(y)` reads the value from before the
    round, and orders nothing). A cycle is an error that names the equations in it."""
    by_target = {d.target: d for d in equations}
    reads = {d.target: sorted(s.name for s in d.value.free_symbols if s.name in by_target)
             for d in equations}
    order, state = [], {}
    for first in by_target:
        stack = [(first, iter(reads[first]))]
        state.setdefault(first, 1)
        if state[first] == 2:
            continue
        while stack:
            name, deps = stack[-1]
            for dep in deps:
                if state.get(dep) == 1:
                    cycle = [n for n, _ in stack][[n for n, _ in stack].index(dep):]
                    raise error("these discrete equations read one another's new values in a "
                                "loop: " + " -> ".join(f"`{n}`" for n in cycle + [dep])
                                + "; read one of them with `pre(...)`", by_target[dep].span,
                                notes=[(f"`{n}` is defined here", by_target[n].span)
                                       for n in cycle])
                if dep not in state:
                    state[dep] = 1
                    stack.append((dep, iter(reads[dep])))
                    break
            else:
                stack.pop()
                state[name] = 2
                order.append(by_target[name])
    return order


def _check_relations(system: System, import_hosts: bool) -> None:
    checked = set()
    for r in system.relations:
        t = r.template
        if id(t) in checked:
            continue
        checked.add(id(t))
        try:
            if import_hosts:
                load_function(t.module, t.func, t.directory)
            else:
                find_module(t.module, t.directory)
        except HostError as exc:
            raise error(str(exc), t.span) from None


def parameter_order(params: dict[str, FlatParam]) -> list[str]:
    """Parameters in an order where each comes after those its value uses."""
    order, state = [], {}
    for start in params:
        if start in state:
            continue
        stack = [(start, iter(_param_deps(params[start])))]
        state[start] = 1
        while stack:
            name, deps = stack[-1]
            for dep in deps:
                if dep in params and dep not in state:
                    state[dep] = 1
                    stack.append((dep, iter(_param_deps(params[dep]))))
                    break
                if dep in params and state[dep] == 1:
                    raise error(
                        f"the value of parameter `{name}` depends on itself (through `{dep}`)",
                        params[name].span,
                    )
            else:
                stack.pop()
                state[name] = 2
                order.append(name)
    return order


def _param_deps(p: FlatParam) -> list[str]:
    return sorted(s.name for s in p.value.free_symbols) if p.value is not None else []
