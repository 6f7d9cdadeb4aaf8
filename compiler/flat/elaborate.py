"""Arrays and `for` unrolled: a component type, with the values of its constants, becomes a
`Variant` whose every name is an element (`p[3]`, `s[2].a`) and whose statements are plain.

A variant is what flattening works on. Its statements are AST nodes again, with *concrete*
paths: every index evaluated and written into the part (`Path(("s[3]", "a"))`), every `for` index
used as a value replaced by its number, every reduction expanded. Each unrolled equation keeps a
key (the equation it came from and its expansion's shape), so that flattening converts one
equation of a loop to sympy once, not once per element.

Sizes and indices are checked here, where their values are known: a size below 1, an index out
of range, an index that is not a whole number, each at its place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from ..front import builtins, syntax as ast
from .array_form import ARRAY_MIN, array_equations
from .shapes import equation_shape
from ...runtime.limits import beyond, how_many, limit
from ..diagnostics import Reporter, Span
from ..front.resolve import ComponentType, Program

_RELATIONS = {"==": lambda a, b: a == b, "!=": lambda a, b: a != b, "<": lambda a, b: a < b,
              "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
              "and": lambda a, b: bool(a) and bool(b), "or": lambda a, b: bool(a) or bool(b)}


class _Stop(Exception):
    """An expression that cannot be elaborated; the reason is already reported."""


@dataclass
class InstanceElement:
    decl: ast.Instance
    variant: "Variant"
    # values given to the instance: (target relative to its type, value in this variant's
    # concrete names, where written)
    modifiers: list[tuple[str, ast.Expr, Span]]


@dataclass
class PoleElement:
    decl: ast.Pole
    members: tuple[str, ...]  # concrete names, relative to the component
    flows: tuple[bool, ...]

    @property
    def has_flow(self) -> bool:
        return any(self.flows)


@dataclass
class Variant:
    ctype: ComponentType
    consts: dict[str, float]
    params: dict[str, tuple[ast.Param, ast.Expr | None]] = field(default_factory=dict)
    vars: dict[str, ast.Var] = field(default_factory=dict)
    poles: dict[str, PoleElement] = field(default_factory=dict)
    instances: dict[str, InstanceElement] = field(default_factory=dict)
    # (equation, key of its symbolic template, the names it reads in first-occurrence order)
    equations: list[tuple[ast.Equation, tuple, tuple[str, ...]]] = field(default_factory=list)
    initial_equations: list[tuple[ast.Equation, tuple, tuple[str, ...]]] = field(
        default_factory=list)  # of `initial { ... }`
    inits: list[ast.Init] = field(default_factory=list)
    relations: list[ast.Relation] = field(default_factory=list)
    asserts: list[ast.Assert] = field(default_factory=list)
    tears: list[str] = field(default_factory=list)
    state_hints: list[str] = field(default_factory=list)
    connects: list[ast.Connect] = field(default_factory=list)
    goals: list[ast.Goal] = field(default_factory=list)
    simulate: ast.Simulate | None = None
    arrays: dict[str, int] = field(default_factory=dict)  # array name -> its size
    functions: dict[str, ast.FnDecl] = field(default_factory=dict)  # bodies with concrete paths
    whens: list[ast.When] = field(default_factory=list)
    # array parameters whose default list does not fit the size their consts give: an error
    # only where nothing gives them a value instead (name -> (message, place of the default))
    bad_defaults: dict[str, tuple[str, Span]] = field(default_factory=dict)
    array_equations: list = field(default_factory=list)  # array_form.ArrayEquation, kept whole
    array_inits: dict[str, tuple[ast.Expr, Span]] = field(default_factory=dict)  # `init x = e;`

    def pole(self, name: str) -> tuple[str, PoleElement] | None:
        """(prefix, pole) of a concrete pole name: `("", p)` for an own pole `p`, `("s[3].",
        b)` for the pole `b` of the instance `s[3]`."""
        if name in self.poles:
            return "", self.poles[name]
        inst, _, rest = name.rpartition(".")
        element = self.instances.get(inst)
        if element is None:
            return None
        inner = element.variant.pole(rest)
        return (f"{inst}.{inner[0]}", inner[1]) if inner is not None else None

    def elements(self, name: str) -> list[str]:
        """The concrete names of an array's elements (`p` -> p[1] ... p[n])."""
        size = self.arrays.get(name)
        return [name] if size is None else [f"{name}[{k}]" for k in range(1, size + 1)]


class Elaborator:
    """Makes the variants of a program's types, each once per set of constant values."""

    def __init__(self, program: Program, reporter: Reporter, keep_arrays: bool = True):
        self.program = program
        self.reporter = reporter
        self.keep_arrays = keep_arrays  # large regular `for` nests stay array equations
        self.variants: dict[tuple, Variant] = {}
        self._reported: set[tuple] = set()
        self.unrolled = 0  # elements and `for`/reduction iterations so far: ELEMENTS at most

    def error(self, message: str, span: Span | None, notes=()) -> None:
        key = (message, span)
        if key not in self._reported:  # a loop or many instances repeat the same mistake
            self._reported.add(key)
            self.reporter.error(message, span, notes)

    def unroll(self, lo: int, hi: int, span: Span, what: str) -> range:
        """lo..hi for an array, a `for` or a reduction: every element and iteration is unrolled
        (a variable or an equation of its own), so all of them together have a limit."""
        count = max(hi - lo + 1, 0)
        self.unrolled += count
        if self.unrolled > limit("ELEMENTS"):
            self.error(f"{what} unrolls {how_many(count)} elements; with those before it, that "
                       f"is more than this compiler unrolls: {beyond('ELEMENTS')}", span)
            raise _Stop
        return range(lo, hi + 1)

    # ---- constants and integer expressions ---------------------------------------------------

    def const_values(self, ctype: ComponentType, given: dict[str, float]) -> dict[str, float]:
        values: dict[str, float] = dict(given)
        state: dict[str, int] = {}

        def value(name: str) -> float:
            if name in values:
                return values[name]
            decl = ctype.consts[name]
            if state.get(name) == 1:
                self.error(f"the value of const `{name}` depends on itself", decl.span)
                raise _Stop
            state[name] = 1
            values[name] = self.number(decl.value, lambda n: value(n) if n in ctype.consts
                                       else None, {})
            state[name] = 2
            return values[name]
        for name in ctype.consts:
            try:
                value(name)
            except _Stop:
                values[name] = math.nan
        return values

    def number(self, e, const, env: dict[str, int]) -> float:
        """The value of a constant expression: numbers, consts (`const(name)`), `for` indices
        (`env`), arithmetic, and the functions that make sense on integers and constants."""
        if isinstance(e, (ast.Number, ast.Bool)):  # a Boolean constant as 0 or 1
            return float(e.value)
        if isinstance(e, ast.Path):
            if len(e.parts) == 1 and not e.is_indexed:
                name = e.parts[0]
                if name in env:
                    return env[name]
                found = const(name)
                if found is not None:
                    if math.isnan(found):
                        raise _Stop
                    return found
                if name in builtins.CONSTANTS:
                    return builtins.CONSTANTS[name]
            self.error(f"`{e.dotted}` is not a constant: this needs a value known when compiling",
                       e.span)
            raise _Stop
        if isinstance(e, ast.Unary) and e.op == "-":
            return -self.number(e.operand, const, env)
        if isinstance(e, ast.Unary) and e.op == "not":
            return float(not self.number(e.operand, const, env))
        if isinstance(e, ast.IfExpr):
            chosen = e.then if self.number(e.cond, const, env) else e.else_
            return self.number(chosen, const, env)
        if isinstance(e, ast.Binary) and e.op in _RELATIONS:
            a, b = self.number(e.left, const, env), self.number(e.right, const, env)
            return float(_RELATIONS[e.op](a, b))
        if isinstance(e, ast.Binary) and e.op in "+-*/^":
            a, b = self.number(e.left, const, env), self.number(e.right, const, env)
            try:
                return {"+": a + b, "-": a - b, "*": a * b}[e.op] if e.op in "+-*" else \
                    (a / b if e.op == "/" else a ** b)
            except (ZeroDivisionError, OverflowError):
                self.error("this constant expression divides by zero or overflows", e.span)
                raise _Stop from None
        if isinstance(e, ast.Reduction):
            lo = self.number(e.lo, const, env)
            hi = self.number(e.hi, const, env)
            if not (float(lo).is_integer() and float(hi).is_integer()):
                self.error("the bounds of a reduction are whole numbers", e.span)
                raise _Stop
            terms = [self.number(e.body, const, {**env, e.index: i})
                     for i in self.unroll(int(lo), int(hi), e.span, "this reduction")]
            if not terms and e.op in ("min", "max"):
                self.error(f"`{e.op}` over an empty range has no value", e.span)
                raise _Stop
            return {"sum": sum, "prod": math.prod, "min": min, "max": max}[e.op](terms)
        if isinstance(e, ast.Call) and e.func in ("min", "max", "abs") and e.args:
            args = [self.number(a, const, env) for a in e.args]
            return {"min": min, "max": max, "abs": lambda *a: abs(a[0])}[e.func](*args)
        self.error("this needs a constant expression (numbers, consts and `for` indices with "
                   "+ - * / ^, relations and `if`)", e.span)
        raise _Stop

    def integer(self, e, const, env, what: str) -> int:
        value = self.number(e, const, env)
        if not float(value).is_integer():
            self.error(f"{what} is a whole number, but `{ast.text_of(e)}` is {value:g}"
                       + _at(env), e.span)
            raise _Stop
        return int(value)

    # ---- variants ---------------------------------------------------------------------------

    def variant(self, ctype: ComponentType, given: dict[str, float] | None = None) -> Variant:
        consts = self.const_values(ctype, given or {})
        key = (ctype.name, tuple(sorted(consts.items())))
        found = self.variants.get(key)
        if found is None:
            found = Variant(ctype, consts)
            self.variants[key] = found  # before its body: a failed one is not tried again
            _Unroller(self, found).run()
        return found


def root_variant(program: Program, root: ComponentType, keep_arrays: bool = True) -> Variant:
    """The variant of the component a command works on (its constants at their defaults),
    made once per program and form; SpecError with every problem of sizes and indices."""
    key = root.name if keep_arrays else (root.name, "unrolled")
    if key not in program.variants:
        reporter = Reporter()
        variant = Elaborator(program, reporter, keep_arrays).variant(root)
        for message, span in dict.fromkeys(variant.bad_defaults.values()):
            reporter.error(message, span)
        reporter.raise_if_errors()
        program.variants[key] = variant
    return program.variants[key]


def _reads_arrays(e, variant: Variant) -> bool:
    """Whether an expression names an array or an element (an `init` value element by
    element): otherwise one value for every element."""
    if isinstance(e, ast.Path):
        return e.is_indexed or e.parts[0] in variant.arrays
    return any(_reads_arrays(c, variant) for c in ast.children(e))


def _range_span(stmt: ast.For) -> Span:
    lo, hi = stmt.lo.span, stmt.hi.span
    return Span(lo.file, lo.line, lo.column, hi.end_line, hi.end_column)


def _at(env: dict[str, int]) -> str:
    return (" (at " + ", ".join(f"{k} = {v}" for k, v in env.items()) + ")") if env else ""


def _balanced(op: str, terms: list, span: Span):
    """terms joined by a binary operator as a balanced tree: a sum of 100,000 terms must not
    nest 100,000 deep."""
    while len(terms) > 1:
        paired = [ast.Binary(op, terms[k], terms[k + 1], span) for k in range(0, len(terms) - 1, 2)]
        if len(terms) % 2:
            paired.append(terms[-1])
        terms = paired
    return terms[0]


class _Paths:
    """One variant's paths and expressions made concrete: indices evaluated and checked,
    `for` indices as numbers, reductions expanded, whole arrays as their elements."""

    def __init__(self, elaborator: Elaborator, variant: Variant):
        self.e = elaborator
        self.v = variant
        self.ctype = variant.ctype

    def const(self, name: str) -> float | None:
        return self.v.consts.get(name) if name in self.ctype.consts else None

    def whole(self, path: ast.Path) -> list[ast.Path]:
        """A path to a whole array (of the component or of an instance) as its elements."""
        variant = self.v
        for part in path.parts[:-1]:
            element = variant.instances.get(part)
            if element is None:
                return [path]
            variant = element.variant
        last = path.parts[-1]
        if last not in variant.arrays or last in variant.instances:
            return [path]
        head = path.parts[:-1]
        return [ast.Path(head + (name,), path.span) for name in variant.elements(last)]

    # ---- expressions --------------------------------------------------------------------

    def paths(self, paths, env) -> tuple[ast.Path, ...]:
        return tuple(self.path(p, env) for p in paths)

    def path(self, path: ast.Path, env: dict[str, int]) -> ast.Path:
        """The path with its indices evaluated and checked: parts like `s[3]`."""
        if not path.indices:
            return path
        parts = []
        owner_variant = self.v
        for k, part in enumerate(path.parts):
            index = path.index(k)
            if index is None:
                parts.append(part)
            else:
                i = self.e.integer(index, self.const, env, "an index")
                size = owner_variant.arrays.get(part) if owner_variant is not None else None
                shown = ".".join(path.parts[: k] + (part,))
                if size is not None and not 1 <= i <= size:
                    self.e.error(f"index {i} is out of range: `{shown}` has indices 1 to {size}"
                                 + _at(env), index.span)
                    raise _Stop
                parts.append(f"{part}[{i}]")
            element = owner_variant.instances.get(parts[-1]) if owner_variant else None
            owner_variant = element.variant if element is not None else None
        return ast.Path(tuple(parts), path.span)

    def expr(self, e, env: dict[str, int], element: tuple[int, int] | None = None):
        """The expression with concrete paths, `for` indices as numbers, reductions expanded.
        With `element = (n, k)`, a whole array of n elements stands for its k-th."""
        if isinstance(e, ast.Path):
            if len(e.parts) == 1 and not e.is_indexed and e.parts[0] in env:
                return ast.Number(float(env[e.parts[0]]), str(env[e.parts[0]]), e.span)
            if element is not None and not e.is_indexed and len(e.parts) == 1 \
                    and self.v.arrays.get(e.parts[0]) == element[0] \
                    and e.parts[0] not in self.v.instances:
                return ast.Path((f"{e.parts[0]}[{element[1]}]",), e.span)
            return self.path(e, env)
        if isinstance(e, ast.Reduction):
            lo = self.e.integer(e.lo, self.const, env, "a reduction bound")
            hi = self.e.integer(e.hi, self.const, env, "a reduction bound")
            terms = [self.expr(e.body, {**env, e.index: i}, element)
                     for i in self.e.unroll(lo, hi, e.span, "this reduction")]
            if not terms:
                if e.op in ("min", "max"):
                    self.e.error(f"`{e.op}` over an empty range ({lo}:{hi}) has no value"
                                 + _at(env), e.span)
                    raise _Stop
                return ast.Number(0.0 if e.op == "sum" else 1.0, "0" if e.op == "sum" else "1",
                                  e.span)
            if e.op in ("min", "max"):
                return terms[0] if len(terms) == 1 else ast.Call(e.op, tuple(terms), e.span)
            return _balanced("+" if e.op == "sum" else "*", terms, e.span)
        if isinstance(e, ast.Binary):
            return replace(e, left=self.expr(e.left, env, element),
                           right=self.expr(e.right, env, element))
        if isinstance(e, ast.Unary):
            return replace(e, operand=self.expr(e.operand, env, element))
        if isinstance(e, ast.IfExpr):
            return replace(e, cond=self.expr(e.cond, env, element),
                           then=self.expr(e.then, env, element),
                           else_=self.expr(e.else_, env, element))
        if isinstance(e, ast.Call) and e.func == "interp" and e.func not in self.ctype.functions:
            # the points may be whole array parameters: their elements, as a literal
            args = [self.expr(e.args[0], env, element)] + [
                ast.ArrayLit(tuple(ast.Path((n,), a.span) for n in self.v.elements(a.parts[0])),
                             a.span)
                if isinstance(a, ast.Path) and not a.is_indexed and len(a.parts) == 1
                and a.parts[0] in self.v.arrays else self.expr(a, env, element)
                for a in e.args[1:]]
            return replace(e, args=tuple(args))
        if isinstance(e, ast.Call):
            return replace(e, args=tuple(self.expr(a, env, element) for a in e.args))
        if isinstance(e, ast.Der):
            return replace(e, arg=self.expr(e.arg, env, element))
        if isinstance(e, (ast.ArrayLit, ast.CondList)):
            return replace(e, items=tuple(self.expr(i, env, element) for i in e.items))
        return e


class _Unroller(_Paths):
    """Fills one variant: declarations per element, statements with concrete paths."""

    # ---- declarations -------------------------------------------------------------------

    def size(self, decl) -> int | None:
        if decl.size is None:
            return None
        n = self.e.integer(decl.size, self.const, {}, "an array size")
        if n < 1:
            self.e.error(f"an array size is at least 1, but `{ast.text_of(decl.size)}` is {n}",
                         decl.size.span)
            raise _Stop
        self.e.unroll(1, n, decl.size.span, "this array")
        return n

    def run(self) -> None:
        c, v = self.ctype, self.v
        for name, decl in list(c.params.items()) + list(c.vars.items()) + \
                list(c.instances.items()):
            try:
                n = self.size(decl)
            except _Stop:
                n = 1
            if n is not None:
                v.arrays[name] = n
        for name, p in c.params.items():
            misfit = isinstance(p.default, ast.ArrayLit) and name in v.arrays \
                and len(p.default.items) != v.arrays[name]
            for k, element in enumerate(v.elements(name), start=1):
                default = None
                if misfit:
                    v.bad_defaults[element] = (
                        f"`{name}` has {v.arrays[name]} elements, but {len(p.default.items)} "
                        "values are given", p.default.span)
                elif p.default is not None:
                    default = self.guarded(lambda: self.element_value(p.default, name, k))
                v.params[element] = (p, default)
        for name, var in c.vars.items():
            for element in v.elements(name):
                v.vars[element] = var
        for name, pole in c.poles.items():
            members = []
            for m in pole.members:
                concrete = self.guarded(lambda: self.path(m, {}))
                members.append(concrete.dotted if concrete is not None else m.dotted)
            flows = pole.flows or (False,) * len(members)
            v.poles[name] = PoleElement(pole, tuple(members), tuple(flows))
        for name, inst in c.instances.items():
            inner = self.e.program.type_of(inst)
            if inner is None:
                continue
            for k, element in enumerate(v.elements(name), start=1):
                self.guarded(lambda: self.instance(inst, inner, element, name, k))
        for name, fn in c.functions.items():
            body = self.guarded(lambda: self.expr(fn.body, {}))
            v.functions[name] = replace(fn, body=body) if body is not None else fn
        for stmt in c.equations + c.inits + c.relations + c.asserts + c.tears + c.state_hints \
                + c.connects + c.loops + c.initials + c.whens:
            self.statement(stmt, {})
        v.goals = [g for g in (self.guarded(lambda g=g: replace(
            g, inputs=self.paths(g.inputs, {}), outputs=self.paths(g.outputs, {})))
            for g in c.goals) if g is not None]
        if c.simulate is not None:
            v.simulate = self.guarded(lambda: self.simulate(c.simulate))

    def guarded(self, make):
        try:
            return make()
        except _Stop:
            return None

    def element_value(self, value, array: str, k: int, whole_ok: bool = False):
        """The value of element k of `array` (a parameter array or an instance array) from a
        value given for the whole: one value each, or one expression for every element (in
        which a whole array of the same size stands for its k-th element). With `whole_ok`,
        a list of another size is kept whole (an instance value for an array parameter)."""
        n = self.v.arrays.get(array)
        if isinstance(value, ast.ArrayLit):
            if n is not None and len(value.items) == n:
                return self.expr(value.items[k - 1], {})
            if whole_ok:
                return self.expr(value, {})
            if n is None:
                self.e.error(f"`{array}` is not an array; give it one value, not a list",
                             value.span)
            else:
                self.e.error(f"`{array}` has {n} elements, but {len(value.items)} values are "
                             "given", value.span)
            raise _Stop
        return self.expr(value, {}, element=(n, k) if n is not None else None)

    def instance(self, inst: ast.Instance, inner: ComponentType, element: str, array: str,
                 k: int) -> None:
        picked = []  # (target, value for this element), in this variant's concrete names
        for mod in inst.modifiers:
            value = self.guarded(lambda: self.element_value(mod.value, array, k, whole_ok=True))
            if value is not None:
                picked.append((self.path(mod.target, {}).dotted, value, mod.span))
        given_consts = {}
        for target, value, span in picked:
            if target in inner.consts:
                number = self.guarded(lambda: self.e.number(value, self.const, {}))
                if number is not None:
                    given_consts[target] = number
        inner_variant = self.e.variant(inner, given_consts)
        modifiers = []
        for target, value, span in picked:
            size = inner_variant.arrays.get(target)
            if size is None or target in inner_variant.instances:
                if isinstance(value, ast.ArrayLit):
                    self.e.error(f"`{target}` is not an array; give it one value", value.span)
                else:
                    modifiers.append((target, value, span))
                continue
            if isinstance(value, ast.ArrayLit) and len(value.items) != size:
                self.e.error(f"`{target}` has {size} elements, but {len(value.items)} values are "
                             "given", value.span)
                continue
            for j, name in enumerate(inner_variant.elements(target), start=1):
                item = value.items[j - 1] if isinstance(value, ast.ArrayLit) else \
                    self.guarded(lambda: self.expr(value, {}, element=(size, j)))
                if item is not None:
                    modifiers.append((name, item, span))
        given = {name for name, _, _ in modifiers}
        for name, (message, span) in inner_variant.bad_defaults.items():
            if name not in given:
                array = name.split("[")[0]
                self.e.error(message, span, [(f"the instance `{element}` gives `{array}` no "
                                              "value of its own", inst.span)])
        self.v.instances[element] = InstanceElement(inst, inner_variant, modifiers)

    # ---- statements ---------------------------------------------------------------------

    def when(self, w: ast.When, env: dict[str, int]) -> ast.When:
        return replace(w, cond=self.expr(w.cond, env), elsewhen=tuple(
            self.when(b, env) for b in w.elsewhen), body=tuple(replace(a, value=self.expr(
                a.value, env), target=a.target and self.path(a.target, env)) for a in w.body))

    def statement(self, stmt, env: dict[str, int], initial: bool = False) -> None:
        v = self.v
        try:
            if isinstance(stmt, ast.Equation):
                eq = ast.Equation(self.expr(stmt.lhs, env), self.expr(stmt.rhs, env), stmt.span)
                shape, names = equation_shape(eq)
                (v.initial_equations if initial else v.equations).append(
                    (eq, (id(stmt), shape), names))
            elif isinstance(stmt, ast.Initial):
                for s in stmt.body:
                    self.statement(s, env, initial=True)
            elif isinstance(stmt, ast.When):
                v.whens.append(self.when(stmt, env))
            elif isinstance(stmt, ast.Init):
                target = self.path(stmt.target, env)
                elements = self.whole(target)
                array = elements != [target]  # a whole array, of one element too
                if array and len(elements) >= ARRAY_MIN and self.e.keep_arrays \
                        and len(target.parts) == 1 and not _reads_arrays(stmt.value, v):
                    v.array_inits[target.dotted] = (self.expr(stmt.value, env), stmt.span)
                    return
                for k, element in enumerate(elements, start=1):
                    value = self.expr(stmt.value, env, (len(elements), k) if array else None)
                    v.inits.append(ast.Init(element, value, stmt.span))
            elif isinstance(stmt, ast.Relation):
                v.relations.append(replace(
                    stmt, inputs=self.paths(stmt.inputs, env),
                    outputs=self.paths(stmt.outputs, env),
                    subtasks=tuple(replace(s, inputs=self.paths(s.inputs, env),
                                           outputs=self.paths(s.outputs, env))
                                   for s in stmt.subtasks)))
            elif isinstance(stmt, ast.Assert):
                v.asserts.append(replace(stmt, cond=self.expr(stmt.cond, env)))
            elif isinstance(stmt, (ast.Tear, ast.StateHint)):
                names = v.tears if isinstance(stmt, ast.Tear) else v.state_hints
                names.extend(e.dotted for p in self.paths(stmt.names, env) for e in self.whole(p))
            elif isinstance(stmt, ast.Connect):
                v.connects.append(replace(stmt, poles=self.paths(stmt.poles, env)))
            elif isinstance(stmt, ast.For):
                kept = array_equations(self, stmt, env) if self.e.keep_arrays and not initial \
                    else None
                if kept is not None:
                    v.array_equations.extend(kept)
                    return
                lo = self.e.integer(stmt.lo, self.const, env, "a `for` bound")
                hi = self.e.integer(stmt.hi, self.const, env, "a `for` bound")
                reported = len(self.e.reporter.diagnostics)
                for i in self.e.unroll(lo, hi, _range_span(stmt), "this `for`"):
                    inner = {**env, stmt.index: i}
                    for s in stmt.body:
                        self.statement(s, inner, initial)
                    if len(self.e.reporter.diagnostics) > reported:
                        break  # the next iterations would repeat the mistake
        except _Stop:
            pass

    def simulate(self, sim: ast.Simulate) -> ast.Simulate:
        settings = []
        for s in sim.settings:
            if s.name == "record":
                items = s.value if isinstance(s.value, tuple) else (s.value,)
                expanded = []
                for item in items:
                    if isinstance(item, ast.Der):
                        expanded.append(replace(item, arg=self.path(item.arg, {})))
                    elif isinstance(item, ast.Path):
                        expanded.extend(self.whole(self.path(item, {})))
                    else:
                        expanded.append(item)
                settings.append(replace(s, value=tuple(expanded)))
            elif s.name in ("method", "init", "events"):
                settings.append(s)
            else:
                settings.append(replace(s, value=self.expr(s.value, {})))
        sweeps = [replace(sw, target=self.path(sw.target, {}),
                          args=tuple(self.expr(a, {}) for a in sw.args)) for sw in sim.sweeps]
        return replace(sim, settings=tuple(settings), sweeps=tuple(sweeps))
