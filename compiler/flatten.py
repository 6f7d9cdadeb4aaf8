"""Flattening: the instance tree of a component becomes one flat `System`.

The symbolic work is done once per component *type* (`TypeTemplates`, in the type's own names);
an instance is a template plus the prefix of its qualified names (`sv.nf.R2.`), so a chain of
100,000 resistors converts one resistor's equations to sympy once, not 100,000 times.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import sympy as sp

from . import builtins
from . import syntax as ast
from .diagnostics import Span, error
from ..runtime.hosts import HostError, find_module, load_function
from .resolve import ComponentType, Program, lookup
from .symbolic import TIME, ToSympy, der_name, solve_for, symbol


def qualify(prefix: str, local: str) -> str:
    """The qualified name of a type's local name inside the instance at `prefix`."""
    if not prefix or local == "time":
        return local
    if local.startswith("der("):
        return der_name(prefix + local[4:-1])
    return prefix + local


@dataclass
class EquationTemplate:
    """An equation in a component type's own names, with its solutions and partial derivatives
    worked out once and shared by every instance."""

    residual: sp.Expr
    variables: tuple[str, ...]  # local names of the unknowns it can involve (vars and der(x))
    symbols: tuple[str, ...]  # every local name in it (variables and parameters), sorted
    span: Span
    _solutions: dict[str, sp.Expr | None] = field(default_factory=dict)
    _code: dict[tuple, str] = field(default_factory=dict)

    _partials: dict[tuple[str, str], sp.Expr] = field(default_factory=dict)
    _awkward: dict[str, bool] = field(default_factory=dict)

    def solution(self, local: str) -> sp.Expr | None:
        if local not in self._solutions:
            self._solutions[local] = solve_for(self.residual, symbol(local))
        return self._solutions[local]

    def partial(self, solved_for: str | None, wrt: str) -> sp.Expr:
        """d(solution for `solved_for`)/d(wrt), or d(residual)/d(wrt) when solved_for is None."""
        key = (solved_for or "", wrt)
        if key not in self._partials:
            expr = self.residual if solved_for is None else self.solution(solved_for)
            self._partials[key] = _almost_everywhere(sp.diff(expr, symbol(wrt)))
        return self._partials[key]

    def awkward(self, variable: str) -> bool:
        """The solution for `variable` has a kink or a root (abs, sign, if, a fractional power):
        it is explicit, but Newton and the integrators like a plain one better."""
        if variable not in self._awkward:
            solved = self.solution(variable)
            self._awkward[variable] = solved is not None and (
                solved.has(sp.Abs, sp.sign, sp.Piecewise)
                or any(not p.exp.is_integer for p in solved.atoms(sp.Pow)))
        return self._awkward[variable]

    @property
    def uses_time(self) -> bool:
        if "time" not in self._code:
            self._code["time"] = self.residual.has(TIME)
        return self._code["time"]

    def code(self, key: tuple, expr_of, printer) -> str:
        """Python source of one of the template's expressions, with `{k}` for its k-th symbol:
        printed once per type, formatted per instance."""
        if key not in self._code:
            self._code[key] = printer.doprint(expr_of())
        return self._code[key]


def _symbols_of(expr: sp.Expr) -> tuple[str, ...]:
    return tuple(sorted(s.name for s in expr.free_symbols if s != TIME))


# A connection of two pole members: one template for all of them.
ALIAS = EquationTemplate(symbol("a") - symbol("b"), ("a", "b"), ("a", "b"), Span("", 0, 0))


@dataclass(frozen=True)
class RelationTemplate:
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    subtasks: tuple[tuple[tuple[str, ...], tuple[str, ...]], ...]
    module: str
    func: str
    scalar: bool
    directory: str  # where the spec file is: host modules are looked up there first
    span: Span


@dataclass(frozen=True)
class Assertion:
    """`assert cond "message";`, in a type's own names (a template) or in qualified names."""

    cond: sp.Expr
    variables: tuple[str, ...]
    message: str
    span: Span


@dataclass(frozen=True)
class ParamTemplate:
    name: str
    kind: str  # "param" or "const"
    default: sp.Expr | None
    unit: str | None
    doc: str
    span: Span


@dataclass
class TypeTemplates:
    ctype: ComponentType
    params: dict[str, ParamTemplate]
    variables: dict[str, ast.Var]
    equations: list[tuple[EquationTemplate, tuple[str, ...] | None, Span]]  # (template, alias, span)
    relations: list[RelationTemplate]
    asserts: list[Assertion]
    inits: list[tuple[str, sp.Expr, Span]]
    tears: list[str]
    modifiers: dict[str, list[tuple[str, sp.Expr, Span]]]  # instance -> (param path, value)
    convert: ToSympy


def _variables_of(expr: sp.Expr, is_var) -> tuple[str, ...]:
    return tuple(sorted(s.name for s in expr.free_symbols if is_var(s.name)))


def build_templates(program: Program, ctype: ComponentType) -> TypeTemplates:
    def name_of(path: ast.Path) -> str | None:
        if len(path.parts) == 1 and path.parts[0] in builtins.CONSTANTS \
                and ctype.member(path.parts[0]) is None:
            return None
        return path.dotted

    convert = ToSympy(name_of, ctype.functions)

    def is_var(local: str) -> bool:
        if local.startswith("der("):
            return True
        if local == "time":
            return False
        return lookup(program, ctype, _path(local)).kind == "var"

    params = {}
    for name, p in ctype.params.items():
        params[name] = ParamTemplate(name, "param", convert(p.default) if p.default else None,
                                     p.unit.text if p.unit else None, p.doc, p.span)
    for name, k in ctype.consts.items():
        params[name] = ParamTemplate(name, "const", convert(k.value),
                                     k.unit.text if k.unit else None, k.doc, k.span)

    equations: list[tuple[EquationTemplate, tuple[str, ...] | None, Span]] = []
    for eq in ctype.equations:
        pairs = _pole_pairs(program, ctype, eq)
        if pairs is not None:
            equations.extend((ALIAS, pair, eq.span) for pair in pairs)
            continue
        residual = convert(eq.lhs) - convert(eq.rhs)
        template = EquationTemplate(residual, _variables_of(residual, is_var),
                                    _symbols_of(residual), eq.span)
        equations.append((template, None, eq.span))

    directory = os.path.dirname(os.path.abspath(ctype.file))
    relations = [
        RelationTemplate(
            tuple(p.dotted for p in r.inputs),
            tuple(p.dotted for p in r.outputs),
            tuple((tuple(p.dotted for p in s.inputs), tuple(p.dotted for p in s.outputs))
                  for s in r.subtasks),
            r.module, r.func, r.scalar, directory, r.span,
        )
        for r in ctype.relations
    ]
    asserts = []
    for a in ctype.asserts:
        cond = convert(a.cond)
        asserts.append(Assertion(cond, _variables_of(cond, is_var), a.message, a.span))
    inits = [(i.target.dotted, convert(i.value), i.span) for i in ctype.inits]
    tears = [p.dotted for t in ctype.tears for p in t.names]
    modifiers = {
        name: [(m.target.dotted, convert(m.value), m.span) for m in inst.modifiers]
        for name, inst in ctype.instances.items()
    }
    return TypeTemplates(ctype, params, dict(ctype.vars), equations, relations, asserts, inits,
                         tears, modifiers, convert)


def _path(dotted: str) -> ast.Path:
    return ast.Path(tuple(dotted.split(".")), Span("", 0, 0))


def _pole_pairs(program, ctype, eq: ast.Equation) -> list[tuple[str, str]] | None:
    """For an equation of two poles, the local names it equates member by member; else None."""
    poles = []
    for side in (eq.lhs, eq.rhs):
        found = lookup(program, ctype, side) if isinstance(side, ast.Path) else None
        if found is None or found.kind != "pole":
            return None
        poles.append(found.decl)
    return [(".".join(eq.lhs.parts[:-1] + left.parts), ".".join(eq.rhs.parts[:-1] + right.parts))
            for left, right in zip(poles[0].members, poles[1].members)]


# ---- the flat system -------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class FlatParam:
    name: str
    kind: str  # "param" or "const"
    value: sp.Expr | None  # in qualified names of other parameters; None: must be given
    unit: str | None
    doc: str
    span: Span
    instance: Span | None = None  # the instance declaration that gives it no value, if any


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

    def var(self, name: str) -> FlatVar:
        return self.variables[self.index[name]]


def rename(expr: sp.Expr, prefix: str) -> sp.Expr:
    if not prefix:
        return expr
    mapping = {s: symbol(qualify(prefix, s.name)) for s in expr.free_symbols if s != TIME}
    return expr.xreplace(mapping)


def flatten(program: Program, root: ComponentType, import_hosts: bool = True) -> System:
    """The flat system of `root`. Host modules are imported (their top level runs) only with
    `import_hosts`; without it, only their existence is checked, as inspecting a spec must not
    run its code."""
    templates: dict[str, TypeTemplates] = {}

    def of(ctype: ComponentType) -> TypeTemplates:
        if ctype.name not in templates:
            templates[ctype.name] = build_templates(program, ctype)
        return templates[ctype.name]

    params: dict[str, FlatParam] = {}
    variables: list[FlatVar] = []
    index: dict[str, int] = {}
    equations: list[FlatEquation] = []
    relations: list[FlatRelation] = []
    asserts: list[Assertion] = []
    inits: dict[str, tuple[sp.Expr, Span]] = {}
    tears: set[str] = set()
    der_of: set[str] = set()

    # (type, prefix, values given from outside: param path -> (value in qualified names, span),
    #  the span of the instance declaration)
    stack = [(root, "", {}, None)]
    while stack:
        ctype, prefix, given, instance_span = stack.pop()
        t = of(ctype)
        for name, p in t.params.items():
            q = prefix + name
            value = given[name][0] if name in given else (
                rename(p.default, prefix) if p.default is not None else None)
            params[q] = FlatParam(q, p.kind, value, p.unit, p.doc, p.span,
                                  instance_span if value is None else None)
        for name, v in t.variables.items():
            q = prefix + name
            index[q] = len(variables)
            variables.append(FlatVar(q, v.unit.text if v.unit else None, v.doc, v.span))
        for eq, pair, span in t.equations:
            names = tuple(prefix + n for n in pair) if pair else tuple(
                qualify(prefix, n) for n in eq.symbols)
            for name in names:
                if name.startswith("der("):
                    der_of.add(name[4:-1])
            equations.append(FlatEquation(eq, names, (), span))  # ids filled in below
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
        for target, value, span in t.inits:
            inits[prefix + target] = (rename(value, prefix), span)
        tears.update(prefix + n for n in t.tears)
        children = []
        for name, inst in ctype.instances.items():
            inner = program.types[inst.type_name]
            below = {}
            for path, value, span in t.modifiers[name]:
                below[path] = (rename(value, prefix), span)
            # values handed from further out override this instance's own
            for path, value in given.items():
                if path.startswith(name + "."):
                    below[path[len(name) + 1:]] = value
            children.append((inner, f"{prefix}{name}.", below, inst.span))
        stack.extend(reversed(children))

    for state in sorted(der_of):
        d = der_name(state)
        index[d] = len(variables)
        base = variables[index[state]]
        unit = f"({base.unit})/s" if base.unit else None
        variables.append(FlatVar(d, unit, f"time derivative of {state}", base.span))
    equations = [
        FlatEquation(e.template, e.names,
                     tuple(index[e.qualified(n)] for n in e.template.variables), e.span)
        for e in equations
    ]
    system = System(root, program, params, variables, index, sorted(der_of), equations,
                    relations, asserts, inits, tears)
    _check_relations(system, import_hosts)
    return system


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


def _almost_everywhere(derivative: sp.Expr) -> sp.Expr:
    """A derivative as Newton needs it: of sign() and abs() the pointwise one (the Dirac delta at
    the jump is 0 everywhere else), of min() and max() the step written with sign()."""
    return derivative.replace(sp.DiracDelta, lambda *args: sp.S.Zero).replace(
        sp.Heaviside, lambda arg, *rest: (1 + sp.sign(arg)) / 2)
