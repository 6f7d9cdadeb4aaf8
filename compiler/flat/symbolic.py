"""The symbolic layer: spec expressions as sympy, and equations solved for their variables.

Everything here works in a component type's own names (`p_in`, `oil.rho`, `der(z)`), so that
it is done once per type and every instance reuses it by renaming.
"""

from __future__ import annotations

import csv
import math
import os
import re
import stat

import sympy as sp

from ...runtime import vocabulary
from ...runtime.limits import beyond, how_many, limit
from ..diagnostics import Span, did_you_mean, error
from ..front import syntax as ast



def symbol(name: str) -> sp.Symbol:
    """The symbol of a spec name. Every quantity is real: so |x| differentiates to sign(x)."""
    return sp.Symbol(name, real=True)


TIME = symbol("time")


def der_name(name: str) -> str:
    return f"der({name})"


def pre_name(name: str) -> str:
    """The symbol of `pre(y)`: y's value from before the event iteration's round (between
    events, y's own value)."""
    return f"pre({name})"


# initial(): true in the start instant's event iteration
INITIAL = symbol("initial()")


class unwatched(sp.Function):
    """The left side of a relation under `noEvent(...)`: the same value, but no event watches
    the relation (printed as its argument)."""

    nargs = 1

    def fdiff(self, argindex=1):
        return sp.S.One


def _unwatch(expr):
    """Every relation of a `noEvent` condition, marked as unwatched."""
    if isinstance(expr, sp.Rel):
        return type(expr)(unwatched(expr.lhs - expr.rhs), 0, evaluate=False)
    if isinstance(expr, (sp.And, sp.Or, sp.Not)):
        return type(expr)(*[_unwatch(a) for a in expr.args])
    return expr


class delay(sp.Function):
    """`delay(expr, T)`: expr's value at time - T, read from the run's history. It depends on
    no value of the present instant: differentiated by any of them it is 0, and the planner
    does not count expr's variables among the equation's unknowns (`delay_free`)."""

    nargs = 2

    def _eval_derivative(self, s):
        return sp.S.Zero


def delay_free(expr: sp.Expr) -> sp.Expr:
    """`expr` with each delay(e, T) replaced by its delay time T: what it depends on now."""
    if not expr.has(delay):
        return expr
    return expr.replace(lambda node: isinstance(node, delay), lambda node: node.args[1])


def delays_in(expr: sp.Expr) -> list:
    """The delay(e, T) calls of `expr`, each once, in a stable order."""
    return sorted(expr.atoms(delay), key=sp.default_sort_key) if expr.has(delay) else []


class Source(sp.Function):
    """A time source: kept as a call in expressions, evaluated by the runtime. Its derivatives
    matter where its argument is a variable of a loop block (`ramp(y, 0, 4)`): they are the
    slopes, almost everywhere; those with respect to the corner times are taken as 0."""

    nargs = None

    def fdiff(self, argindex=1):
        return sp.S.Zero


class step(Source):
    nargs = 2


class ramp(Source):
    nargs = 3

    def fdiff(self, argindex=1):
        return ramp_slope(*self.args) if argindex == 1 else sp.S.Zero


class ramp_slope(Source):
    """The slope of ramp(t, t0, t1): 1/(t1 - t0) between its corners, else 0."""

    nargs = 3


class trapezoid(Source):
    """trapezoid(t, t0, rise, hold, fall), and with a sixth argument repeated every `period`."""

    nargs = (5, 6)

    def fdiff(self, argindex=1):
        if argindex != 1:
            return sp.S.Zero
        if len(self.args) == 6:
            return trapezoid_slope(*self.args)
        t, t0, rise, hold, fall = self.args
        t2 = t0 + rise + hold
        return ramp_slope(t, t0, t0 + rise) - ramp_slope(t, t2, t2 + fall)


class trapezoid_slope(Source):
    """The slope of the periodic trapezoid."""

    nargs = 6


class pulse(Source):
    """pulse(t, width, period, t0): 1 for `width` in each period from t0; its slope is 0."""

    nargs = 4


class sawtooth(Source):
    """sawtooth(t, period, t0): from 0 up to 1 in each period from t0."""

    nargs = 3

    def fdiff(self, argindex=1):
        t, period, t0 = self.args
        return step(t, t0) / period if argindex == 1 else sp.S.Zero


class interp(Source):
    """interp(x, (x1, ..., xn), (y1, ..., yn)): piecewise linear, the end values outside. The
    points are parameters: the only derivative is the slope along x."""

    nargs = 3

    def fdiff(self, argindex=1):
        return interp_slope(*self.args) if argindex == 1 else sp.S.Zero

    def _eval_derivative(self, s):
        return self.fdiff(1) * sp.diff(self.args[0], s)


class interp_slope(Source):
    nargs = 3

    def _eval_derivative(self, s):
        return sp.S.Zero


class sine(Source):
    nargs = 3

    def fdiff(self, argindex=1):
        t, f, phase = self.args
        if argindex == 1:
            return 2 * sp.pi * f * sp.cos(2 * sp.pi * f * t + phase)
        return sp.S.Zero


SOURCES = {"step": step, "ramp": ramp, "trapezoid": trapezoid, "sine": sine, "pulse": pulse,
           "sawtooth": sawtooth, "interp": interp}

_FUNCTIONS = {name: getattr(sp, b.sympy) for name, b in vocabulary.FUNCTIONS.items()
              if b.language and b.sympy}


EVENT_CALLS = ("pre", "edge", "change", "initial")


class ToSympy:
    """Converts expressions of one component type. `name_of(path)` gives the local name of a
    path that denotes a variable, parameter or constant (and None for a built-in constant)."""

    def __init__(self, name_of, functions: dict[str, ast.FnDecl], directory: str = ".",
                 constants: dict[str, float] | None = None):
        self.name_of = name_of
        self.functions = functions
        self.directory = directory  # where `table` finds its files
        self.constants = constants or {}  # the component's `const`s, folded in as numbers
        self.inlined: dict[tuple, sp.Expr] = {}  # a call with the same arguments is inlined once
        # pre(y) is y: in the equations the run evaluates between events, where pre(y) = y
        # (edge and change are false there)
        self.held = False

    def __call__(self, e, bound: dict[str, sp.Expr] | None = None) -> sp.Expr:
        bound = bound or {}
        if isinstance(e, ast.Number):
            text = e.text
            if not any(c in text for c in ".eE"):
                return sp.Integer(int(text))
            return sp.Float(e.value)
        if isinstance(e, ast.Path):
            if len(e.parts) == 1 and e.parts[0] in bound:
                return bound[e.parts[0]]
            if len(e.parts) == 1 and not e.is_indexed and e.parts[0] in self.constants:
                value = self.constants[e.parts[0]]
                return sp.Integer(int(value)) if float(value).is_integer() else sp.Float(value)
            local = self.name_of(e)
            if local is None:
                return sp.pi if e.parts[0] == "pi" else sp.E
            return symbol(local)
        if isinstance(e, ast.Time):
            return TIME
        if isinstance(e, ast.Bool):
            return sp.true if e.value else sp.false
        if isinstance(e, ast.Call) and e.func in EVENT_CALLS and e.func not in self.functions:
            return self.event_call(e)
        if isinstance(e, ast.Der):
            return symbol(der_name(self.name_of(e.arg)))
        if isinstance(e, ast.Unary):
            inner = self(e.operand, bound)
            return -inner if e.op == "-" else sp.Not(inner)
        if isinstance(e, ast.IfExpr):
            return sp.Piecewise((self(e.then, bound), self(e.cond, bound)),
                                (self(e.else_, bound), True))
        if isinstance(e, ast.ArrayLit):
            return sp.Tuple(*[self(a, bound) for a in e.items])
        if isinstance(e, ast.Call) and e.func == "delay" and e.func not in self.functions:
            return delay(self(e.args[0], bound), self(e.args[1], bound))
        if isinstance(e, ast.Call) and e.func == "table" and e.func not in self.functions:
            times, values = read_table(self.directory, e)
            return interp(self(e.args[0], bound), sp.Tuple(*times), sp.Tuple(*values))
        if isinstance(e, ast.Call):
            args = [self(a, bound) for a in e.args]
            fn = self.functions.get(e.func)
            if fn is not None:
                return self.inline(e, fn, args)
            if e.func == "log10":
                return sp.log(args[0]) / sp.log(10)
            if e.func in ("div", "mod"):  # Modelica's, as runtime/vocabulary.py writes them
                a, b = args
                if e.func == "mod":
                    return _defined(a - sp.floor(a / b) * b, e.span)
                return _defined(sp.sign(a / b) * sp.floor(sp.Abs(a / b)), e.span)
            if e.func == "noEvent":
                return _unwatch(args[0])
            if e.func == "interp":
                _check_points(e, *args[1:])
            if e.func in SOURCES:
                return SOURCES[e.func](*args)
            return _defined(_FUNCTIONS[e.func](*args), e.span)
        a, b = self(e.left, bound), self(e.right, bound)
        if e.op in ARITHMETIC:
            for side, node in ((a, e.left), (b, e.right)):
                if isinstance(side, (sp.core.relational.Relational, sp.logic.boolalg.BooleanFunction,
                                     sp.logic.boolalg.BooleanAtom)):
                    raise error(f"`{ast.text_of(node)}` is a condition, not a number; write "
                                f"`(if {ast.text_of(node)} then 1 else 0)` for a number",
                                node.span)
        return _defined(self._binary(e.op, a, b), e.span)

    def event_call(self, e: ast.Call) -> sp.Expr:
        """pre(y) as the symbol `pre(y)` (y itself where `held`: in the equations, between
        events), edge(b) as `b and not pre(b)`, change(v) as `v != pre(v)`, initial()."""
        if e.func == "initial":
            return INITIAL
        value = self(e.args[0])
        before = value if self.held else symbol(pre_name(value.name))
        if e.func == "pre":
            return before
        if e.func == "edge":
            return sp.And(value, sp.Not(before)) if not self.held else sp.false
        return sp.Ne(value, before, evaluate=False) if not self.held else sp.false

    def inline(self, call: ast.Call, fn: ast.FnDecl, args: list) -> sp.Expr:
        """The body of `fn` with the arguments in place. Expressions share what they repeat,
        but the generated code writes them out: an `fn` that calls another twice, nested,
        doubles at every level, so the written size has a limit."""
        key = (call.func, tuple(args))
        if key not in self.inlined:
            body = self(fn.body, dict(zip(fn.params, args)))
            size = written_size(body)
            if size > limit("INLINING"):
                raise error(f"inlining `{call.func}` here gives an expression of "
                            f"{how_many(size)} terms; {beyond('INLINING')}", call.span)
            self.inlined[key] = body
        return self.inlined[key]

    @staticmethod
    def _binary(op, a, b):
        if op == "+":
            return a + b
        if op == "-":
            return a - b
        if op == "*":
            return a * b
        if op == "/":
            return a / b
        if op == "^":
            return a ** b
        if op == "and":
            return sp.And(a, b)
        if op == "or":
            return sp.Or(a, b)
        relation = {"==": sp.Eq, "!=": sp.Ne, "<": sp.Lt, "<=": sp.Le, ">": sp.Gt, ">=": sp.Ge}[op]
        # a relation of constants is decided now (a `const` choosing a branch); others are kept
        # as written, to be watched
        return relation(a, b, evaluate=bool(a.is_number and b.is_number))


_TABLES: dict[tuple, tuple[list, list]] = {}


ARITHMETIC = ("+", "-", "*", "/", "^")
_FLOAT_MAX = sp.Float(1.7976931348623157e308)


def _defined(result: sp.Expr, span) -> sp.Expr:
    """A number that a float can hold, or an error at the expression: a division by zero,
    a complex value (`sqrt(-0.5)`), a number beyond the floats (`2^100000`, `1e308*10`)."""
    if result.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise error("this expression has no finite value: it divides by zero, takes the "
                    "logarithm of 0 or overflows", span)
    if isinstance(result, sp.Expr) and result.is_number:
        if result.has(sp.I) or result.is_extended_real is False:
            raise error(f"this expression has no real value ({sp.N(result, 6)})", span)
        if abs(result) > _FLOAT_MAX:
            raise error("this expression's value is too large for a float (more than "
                        "1.8e308): it overflows", span)
    return result


def written_size(e: sp.Basic) -> int:
    """The number of nodes of `e` written out as a tree (shared subexpressions counted at each
    place), in time proportional to its distinct nodes."""
    sizes: dict[sp.Basic, int] = {}
    stack = [e]
    while stack:
        node = stack[-1]
        pending = [a for a in node.args if a not in sizes]
        if pending:
            stack.extend(pending)
            continue
        stack.pop()
        sizes[node] = 1 + sum(sizes[a] for a in node.args)
    return sizes[e]


def _check_points(call: ast.Call, xs, ys) -> None:
    """interp's points: as many xs as ys, the xs not decreasing where they are numbers (a
    parameter's value is checked when the run starts)."""
    if not isinstance(xs, sp.Tuple) or not isinstance(ys, sp.Tuple):
        raise error("`interp(x, xs, ys)` takes the points as arrays", call.span)
    if len(xs) != len(ys):
        raise error(f"`interp` has {len(xs)} points `xs` but {len(ys)} values `ys`; give each "
                    "point one value", call.span)
    for k in range(1, len(xs)):
        if xs[k].is_number and xs[k - 1].is_number and bool(xs[k] < xs[k - 1]):
            raise error(f"the points of `interp` must not decrease, but {xs[k]} comes after "
                        f"{xs[k - 1]}", call.args[1].span)


_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def read_table(directory: str, call: ast.Call) -> tuple[list, list]:
    """The (times, values) of `table(t, "file.csv", "column")`: a regular CSV file beside the
    spec with a header row, the time in its first column, not decreasing (a time written twice
    is a jump), every cell a finite decimal number. SpecError at the call for a missing file or
    column, at the file's line for a malformed row."""
    file, column = call.args[1].value, call.args[2].value
    path = os.path.join(directory, file)
    at_call = call.args[1].span
    try:
        info = os.stat(path)
    except (OSError, ValueError):  # ValueError: a NUL in the name
        raise error(f"table file `{file}` not found (looked for `{path}`)", at_call) from None
    if not stat.S_ISREG(info.st_mode):
        raise error(f"table file `{file}` is not a regular file; tables are read only from "
                    "regular files (not folders, devices or pipes)", at_call)
    if info.st_size > limit("TABLE_BYTES"):
        raise error(f"table file `{file}` has {info.st_size:,} bytes; {beyond('TABLE_BYTES')}",
                    at_call)
    key = (path, column, info.st_mtime_ns)
    if key in _TABLES:
        return _TABLES[key]
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:  # -sig: a byte-order mark
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise error(f"cannot read table file `{file}`: {exc}", at_call) from None
    if not rows:
        raise error(f"table file `{file}` is empty; it needs a header row", at_call)

    def at_line(number: int, message: str, cell: int = 0):
        row = rows[number - 1]
        column_at = sum(len(c) + 1 for c in row[:cell]) + 1
        width = len(row[cell]) if cell < len(row) else 1
        return error(message,
                     Span(path, number, column_at, number, column_at + max(width, 1)),
                     notes=[("read for this table", at_call)])

    header = [h.strip() for h in rows[0]]
    if len(header) == 1 and any(sep in header[0] for sep in ";\t"):
        sep = "`;`" if ";" in header[0] else "tabs"
        raise at_line(1, f"the columns of this table are separated by {sep}; a table's columns "
                         "are separated by commas")
    for k, name in enumerate(header):
        if name in header[:k]:
            raise at_line(1, f"the column `{name}` is written twice in the header", k)
    if column not in header[1:]:
        raise error(f"table file `{file}` has no column `{column}`; its columns are "
                    + (", ".join(f"`{h}`" for h in header[1:]) or "none but the time")
                    + did_you_mean(column, header[1:]), call.args[2].span)
    k = header.index(column)
    times, values = [], []
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        for cell in (0, k):
            if cell >= len(row):
                raise at_line(number, f"the row has {len(row)} cells, the header {len(header)}",
                              len(row) - 1)
            if not _NUMBER.fullmatch(row[cell].strip()):
                raise at_line(number, f"`{row[cell].strip()}` is not a finite decimal number",
                              cell)
        t, y = float(row[0]), float(row[k])
        if not (math.isfinite(t) and math.isfinite(y)):
            raise at_line(number, "a number too large for a float", 0 if math.isinf(t) else k)
        if times and t < times[-1]:
            raise at_line(number, f"the time {t:g} comes before {times[-1]:g}; times must not "
                                  "decrease")
        times.append(t)
        values.append(y)
    if not times:
        raise error(f"table file `{file}` has no rows", at_call)
    _TABLES[key] = ([sp.Float(t) for t in times], [sp.Float(y) for y in values])
    return _TABLES[key]


# ---- solving an equation for one variable ----------------------------------------------------

_INVERSE = {
    sp.exp: sp.log,
    sp.log: sp.exp,
    sp.sinh: sp.asinh,
    sp.tanh: sp.atanh,
    sp.atan: sp.tan,
    sp.asin: sp.sin,
    sp.acos: sp.cos,
}


def solve_for(residual: sp.Expr, var: sp.Symbol) -> sp.Expr | None:
    """The unique explicit solution of `residual = 0` for `var`, or None if there is none.

    First by inverting the expression tree along the path to `var` where it occurs once (cheap,
    as CoCoViLa does), then by sympy where the equation is linear in `var`. Non-unique inversions
    (an even power, `abs`, a periodic function) are refused: the equation is then solved
    numerically, in a block, where the iteration decides the branch.
    """
    if residual.count(var) == 1:
        inverted = _invert(residual, sp.S.Zero, var)
        if inverted is not None:
            return inverted
    if residual.has(sp.Piecewise, sp.Abs, sp.sign, sp.Min, sp.Max, Source):
        return None
    derivative = sp.diff(residual, var)
    if derivative.has(var) or derivative == 0:
        return None
    solution = sp.solve(residual, var, dict=False)
    if len(solution) == 1 and not solution[0].has(var):
        return solution[0]
    return None


def _invert(expr: sp.Expr, target: sp.Expr, var: sp.Symbol) -> sp.Expr | None:
    """Solve expr = target for var, where var occurs exactly once in expr."""
    while expr != var:
        if expr.is_Add:
            inner = [a for a in expr.args if a.has(var)][0]
            target = target - (expr - inner)
            expr = inner
        elif expr.is_Mul:
            inner = [a for a in expr.args if a.has(var)][0]
            rest = expr / inner
            target = target / rest
            expr = inner
        elif expr.is_Pow:
            base, exponent = expr.args
            if exponent.has(var):
                if base.has(var):
                    return None
                target = sp.log(target) / sp.log(base)
                expr = exponent
            elif exponent == -1:
                target = 1 / target
                expr = base
            elif exponent == sp.Rational(1, 2):
                target = target ** 2
                expr = base
            elif exponent.is_Integer and int(exponent) % 2 == 1:
                target = sp.sign(target) * sp.Abs(target) ** (sp.Integer(1) / exponent)
                expr = base
            else:
                return None
        elif expr.func in _INVERSE and len(expr.args) == 1:
            target = _INVERSE[expr.func](target)
            expr = expr.args[0]
        else:
            return None
    return target
