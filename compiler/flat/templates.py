"""The templates of a component type: its equations, relations, assertions, `when`s and
parameters in the type's own names, with the symbolic work done once per type.

An instance is a template plus the prefix of its qualified names (`sv.nf.R2.`): a chain of
100,000 resistors converts one resistor's equations to sympy, solves and differentiates them
once, not 100,000 times. Flattening (flatten.py) walks the instances and renames.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import sympy as sp

from ..diagnostics import Span, error
from ..front import builtins
from ..front import syntax as ast
from ..front.resolve import ComponentType, Program, UnknownName, lookup
from .arrays import ArrayTemplate, array_template
from .connections import Joined, join
from .elaborate import Variant
from .symbolic import (INITIAL, TIME, ToSympy, delay, delay_free, der_name, pre_name, solve_for,
                       symbol)


def qualify(prefix: str, local: str) -> str:
    """The qualified name of a type's local name inside the instance at `prefix`."""
    if not prefix or local in ("time", INITIAL.name):
        return local
    if local.startswith("der("):
        return der_name(prefix + local[4:-1])
    if local.startswith("pre("):
        return pre_name(prefix + local[4:-1])
    return prefix + local


def rename(expr: sp.Expr, prefix: str) -> sp.Expr:
    """An expression of a type's local names in those of the instance at `prefix`."""
    if not prefix:
        return expr
    mapping = {s: symbol(qualify(prefix, s.name)) for s in expr.free_symbols if s != TIME}
    return expr.xreplace(mapping)


def almost_everywhere(derivative: sp.Expr) -> sp.Expr:
    """A derivative as Newton needs it: of sign() and abs() the pointwise one (the Dirac delta at
    the jump is 0 everywhere else), of min() and max() the step written with sign()."""
    return derivative.replace(sp.DiracDelta, lambda *args: sp.S.Zero).replace(
        sp.Heaviside, lambda arg, *rest: (1 + sp.sign(arg)) / 2)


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
    has_delay: bool = field(init=False)  # it reads delay(...): the past's values

    def __post_init__(self):
        self.has_delay = self.residual.has(delay)

    def solution(self, local: str) -> sp.Expr | None:
        if local not in self._solutions:
            self._solutions[local] = solve_for(self.residual, symbol(local))
        return self._solutions[local]

    def partial(self, solved_for: str | None, wrt: str) -> sp.Expr:
        """d(solution for `solved_for`)/d(wrt), or d(residual)/d(wrt) when solved_for is None."""
        key = (solved_for or "", wrt)
        if key not in self._partials:
            expr = self.residual if solved_for is None else self.solution(solved_for)
            self._partials[key] = almost_everywhere(sp.diff(expr, symbol(wrt)))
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

    def derivative(self) -> "EquationTemplate":
        """The equation differentiated with respect to time, in the template's names: every
        variable u contributes d(residual)/du * der(u) (parameters are constant). Worked out once
        per template, so index reduction stays linear in the number of instances."""
        if "derivative" not in self._code:
            if self.has_delay:
                raise error("index reduction must differentiate this equation, and it reads "
                            "`delay(...)`, whose derivative is the past's: give the constrained "
                            "variables a state of their own, or move the delay out of the "
                            "constraint", self.span)
            total = sp.diff(self.residual, TIME)
            for u in self.variables:
                total += sp.diff(self.residual, symbol(u)) * symbol(der_name(u))
            total = almost_everywhere(total)
            variables = tuple(sorted(set(self.variables) | {der_name(u) for u in self.variables}))
            self._code["derivative"] = EquationTemplate(
                total, tuple(v for v in variables if total.has(symbol(v))), _symbols_of(total),
                self.span)
        return self._code["derivative"]

    @property
    def uses_time(self) -> bool:
        """It changes with time by itself: it reads `time`, or the past (`delay`)."""
        if "time" not in self._code:
            self._code["time"] = self.has_delay or self.residual.has(TIME)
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
class WhenTemplate:
    """`when cond { ... }` in a type's (or, flattened, qualified) names."""

    cond: sp.Expr | None  # None for `sample(t0, dt)`
    sample: tuple[sp.Expr, sp.Expr] | None
    actions: tuple[tuple[str, str | None, sp.Expr | str, Span], ...]  # (kind, target, value)
    span: Span
    # one `when` statement's branches (`elsewhen`) and the conditions of a list `{c1, c2}` are
    # a template each: the statement (numbered in the type, then in the system), the branch
    statement: int = 0
    branch: int = 0
    text: str = ""  # the branch's condition as written

    @property
    def at_start(self) -> bool:
        """Whether it may fire at the start: `when initial()` (and a `sample` at the start)."""
        return self.sample is not None or (self.cond is not None and self.cond.has(INITIAL))

    def renamed(self, prefix: str, statement: int) -> "WhenTemplate":
        return WhenTemplate(
            rename(self.cond, prefix) if self.cond is not None else None,
            tuple(rename(x, prefix) for x in self.sample) if self.sample else None,
            tuple((kind, qualify(prefix, target) if target else None,
                   value if kind == "terminate" else rename(value, prefix), span)
                  for kind, target, value, span in self.actions),
            self.span, statement, self.branch, self.text)


@dataclass(frozen=True)
class DiscreteEquation:
    """`y = expr;` of a discrete variable y: evaluated at the start and at every event."""

    target: str
    value: sp.Expr
    span: Span

    def renamed(self, prefix: str) -> "DiscreteEquation":
        return DiscreteEquation(qualify(prefix, self.target), rename(self.value, prefix),
                                self.span)


@dataclass(frozen=True)
class ParamTemplate:
    name: str
    kind: str  # "param" or "const"
    default: sp.Expr | None
    unit: str | None
    doc: str
    span: Span
    type: str = "Real"  # "Real", "Integer" or "Boolean"


@dataclass
class TypeTemplates:
    variant: Variant
    params: dict[str, ParamTemplate]  # by element name
    variables: dict[str, ast.Var]
    # (template, local names of its symbols (None: the template's own), span, where it came
    # from when not from an equation as written: a connection set, an unconnected flow pole)
    equations: list[tuple[EquationTemplate, tuple[str, ...] | None, Span, str]]
    relations: list[RelationTemplate]
    asserts: list[Assertion]
    inits: list[tuple[str, sp.Expr, Span]]
    tears: list[str]
    state_hints: list[str]
    modifiers: dict[str, list[tuple[str, sp.Expr, Span]]]  # instance -> (param path, value)
    joined: Joined
    initial: list[tuple[EquationTemplate, tuple[str, ...], Span, str]]  # `initial { ... }`
    whens: list[WhenTemplate]
    discrete_equations: list[DiscreteEquation] = field(default_factory=list)
    arrays: list[ArrayTemplate] = field(default_factory=list)  # the array equations
    array_inits: list[tuple[str, sp.Expr, Span]] = field(default_factory=list)  # of whole arrays

    @property
    def ctype(self) -> ComponentType:
        return self.variant.ctype


def _variables_of(expr: sp.Expr, is_var) -> tuple[str, ...]:
    """The unknowns of an expression: not those it reads only through delay(), which are the
    past's."""
    return tuple(sorted(s.name for s in delay_free(expr).free_symbols if is_var(s.name)))


# A flow sum's template, by the signs of its terms.
_FLOW_SUMS: dict[tuple[int, ...], EquationTemplate] = {}


def _flow_sum(signs: tuple[int, ...]) -> EquationTemplate:
    if signs not in _FLOW_SUMS:
        names = [f"f{k:06d}" for k in range(len(signs))]
        residual = sp.Add(*[sign * symbol(n) for sign, n in zip(signs, names)])
        _FLOW_SUMS[signs] = EquationTemplate(residual, tuple(names), tuple(names), Span("", 0, 0))
    return _FLOW_SUMS[signs]


ZERO = EquationTemplate(symbol("a"), ("a",), ("a",), Span("", 0, 0))


def build_templates(program: Program, variant: Variant, reporter,
                    shared: dict[tuple, EquationTemplate]) -> TypeTemplates:
    """The templates of one variant; `shared` holds the symbolic templates of unrolled
    equations, one per equation and shape of its expansion, for every variant of a flatten."""
    ctype = variant.ctype

    def local(path: ast.Path) -> str | None:
        if len(path.parts) == 1 and path.parts[0] in builtins.CONSTANTS \
                and ctype.member(path.parts[0]) is None:
            return None
        return path.dotted

    directory = os.path.dirname(os.path.abspath(ctype.file))
    convert = ToSympy(local, variant.functions, directory, variant.consts)

    def is_var(name: str) -> bool:
        if name.startswith("der("):
            return True
        if name == "time":
            return False
        return lookup(program, ctype, _path(name)).kind == "var"

    params = {}
    for name, (p, default) in variant.params.items():
        params[name] = ParamTemplate(name, "param", convert(default) if default else None,
                                     p.unit.text if p.unit else None, p.doc, p.span, p.type)
    for name, k in ctype.consts.items():
        params[name] = ParamTemplate(name, "const", sp.Float(variant.consts[name]),
                                     k.unit.text if k.unit else None, k.doc, k.span)

    folded = tuple(sorted(variant.consts.items()))  # consts are numbers in the templates

    def template_of(eq: ast.Equation, key, names) -> EquationTemplate:
        key = (key, folded) if folded else key
        template = shared.get(key)
        if template is None:
            slots = {name: f"%{k}" for k, name in enumerate(names)}

            def slot(path: ast.Path) -> str | None:
                name = local(path)
                return slots.get(name, name) if name is not None else None

            placeholder = ToSympy(slot, variant.functions, directory, variant.consts)
            placeholder.held = True  # an equation the run evaluates between events
            residual = placeholder(eq.lhs) - placeholder(eq.rhs)
            template = EquationTemplate(
                residual, _variables_of(residual, lambda n: is_var(_unslot(n, names))),
                _symbols_of(residual), eq.span)
            shared[key] = template
        return template

    asserts = []
    for a in variant.asserts:
        cond = convert(a.cond)
        if cond is sp.true:  # decided by consts: holds in every run
            continue
        if cond is sp.false:
            # before the equations, which its consts may well make undefined
            raise error(f"this assertion fails whatever the run: {a.message}", a.span)
        asserts.append(Assertion(cond, _variables_of(cond, is_var), a.message, a.span))
    equations: list = []
    discrete_equations = []
    for eq, key, names in variant.equations:
        target = _discrete_target(program, ctype, eq)
        if target is not None:
            discrete_equations.append(DiscreteEquation(target, convert(eq.rhs), eq.span))
            continue
        pairs = _pole_pairs(variant, eq)
        if pairs is not None:
            equations.extend((ALIAS, pair, eq.span, "") for pair in pairs)
            continue
        template = template_of(eq, key, names)
        if template.residual == 0 and _chosen_by_consts(eq):
            continue  # `0 = if useInput then 0 else u - u0`: the option takes the equation away
        equations.append((template, tuple(_unslot(n, names) for n in template.symbols),
                          eq.span, ""))
    initial = []
    for eq, key, names in variant.initial_equations:
        template = template_of(eq, key, names)
        initial.append((template, tuple(_unslot(n, names) for n in template.symbols),
                        eq.span, "initial"))

    joined = join(variant, program, reporter)
    for a, b, joined_set in joined.equal:
        equations.append((ALIAS, (a, b), joined_set.span, joined_set.text))
    for terms, joined_set in joined.sums:
        template = _flow_sum(tuple(sign for sign, _ in terms))
        equations.append((template, tuple(name for _, name in terms), joined_set.span,
                          joined_set.text))
    for name, pole, span in joined.unconnected:
        prefix = name.rpartition(".")[0] + "."
        for member, flow in zip(pole.members, pole.flows):
            if flow:
                equations.append((ZERO, (prefix + member,), span,
                                  f"flow pole {name}, connected to nothing"))

    relations = [
        RelationTemplate(
            tuple(p.dotted for p in r.inputs),
            tuple(p.dotted for p in r.outputs),
            tuple((tuple(p.dotted for p in s.inputs), tuple(p.dotted for p in s.outputs))
                  for s in r.subtasks),
            r.module, r.func, r.scalar, directory, r.span,
        )
        for r in variant.relations
    ]
    inits = [(i.target.dotted, convert(i.value), i.span) for i in variant.inits]
    modifiers = {
        name: [(target, convert(value), span) for target, value, span in element.modifiers]
        for name, element in variant.instances.items()
    }
    whens = [template for number, w in enumerate(variant.whens)
             for template in _when_templates(w, number, convert)]
    for name, var in variant.vars.items():  # a discrete variable: a state that only events move
        if var.discrete:
            start = convert(var.start) if var.start is not None else sp.Integer(0)
            inits.append((name, start, var.span))
            equations.append((ZERO, (der_name(name),), var.span, f"discrete {name}"))
    return TypeTemplates(variant, params, dict(variant.vars), equations, relations, asserts,
                         inits, list(variant.tears), list(variant.state_hints), modifiers, joined,
                         initial, whens, discrete_equations,
                         [array_template(eq, convert) for eq in variant.array_equations],
                         [(name, convert(value), span)
                          for name, (value, span) in variant.array_inits.items()])


def _chosen_by_consts(eq: ast.Equation) -> bool:
    """Whether an `if` of the equation as written took a branch (its condition of constants):
    where that leaves `0 = 0`, the constants have taken the equation away, as a Modelica
    option (`useExcitationInput`, `usePressureInput`) takes away the one that fixes an input."""
    return any(isinstance(node, ast.IfExpr) for side in (eq.lhs, eq.rhs)
               for node in ast.walk(side))


def _when_templates(w: ast.When, number: int, convert) -> list[WhenTemplate]:
    """The templates of a `when` statement: one a condition of each branch, in order."""
    out = []
    for branch, b in enumerate((w,) + w.elsewhen):
        actions = tuple((a.kind, a.target.dotted if a.target else None,
                         a.value.value if a.kind == "terminate" else convert(a.value), a.span)
                        for a in b.body)
        conds = b.cond.items if isinstance(b.cond, ast.CondList) else (b.cond,)
        for cond in conds:
            sample = None
            if isinstance(cond, ast.Call) and cond.func == "sample":
                sample = (convert(cond.args[0]), convert(cond.args[1]))
            out.append(WhenTemplate(None if sample else convert(cond), sample, actions, b.span,
                                    number, branch, ast.text_of(cond)))
    return out


def _discrete_target(program: Program, ctype: ComponentType, eq: ast.Equation) -> str | None:
    """The discrete variable an equation defines (its left-hand side, a plain name), or
    None for an equation of the continuous part."""
    if not isinstance(eq.lhs, ast.Path):
        return None
    try:
        found = lookup(program, ctype, _path(eq.lhs.dotted))
    except UnknownName:  # reported when resolving
        return None
    return eq.lhs.dotted if found.kind == "var" and found.decl.discrete else None


def _unslot(name: str, names: tuple[str, ...]) -> str:
    """The local name of a template symbol: `%k` is the k-th name an equation reads."""
    if name.startswith("%"):
        return names[int(name[1:])]
    if name.startswith("der(%"):
        return der_name(names[int(name[5:-1])])
    if name.startswith("pre(%"):
        return pre_name(names[int(name[5:-1])])
    return name


def _path(dotted: str) -> ast.Path:
    return ast.Path(tuple(dotted.split(".")), Span("", 0, 0))


def _pole_pairs(variant: Variant, eq: ast.Equation) -> list[tuple[str, str]] | None:
    """For an equation of two poles, the local names it equates member by member; else None."""
    poles = []
    for side in (eq.lhs, eq.rhs):
        found = variant.pole(side.dotted) if isinstance(side, ast.Path) else None
        if found is None:
            return None
        poles.append(found)
    (left_prefix, left), (right_prefix, right) = poles
    return [(left_prefix + a, right_prefix + b) for a, b in zip(left.members, right.members)]
