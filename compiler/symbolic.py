"""The symbolic layer: spec expressions as sympy, and equations solved for their variables.

Everything here works in a component type's own names (`p_in`, `oil.rho`, `der(z)`), so that
it is done once per type and every instance reuses it by renaming.
"""

from __future__ import annotations

import sympy as sp

from . import syntax as ast
from .diagnostics import error



def symbol(name: str) -> sp.Symbol:
    """The symbol of a spec name. Every quantity is real: so |x| differentiates to sign(x)."""
    return sp.Symbol(name, real=True)


TIME = symbol("time")


def der_name(name: str) -> str:
    return f"der({name})"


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

_FUNCTIONS = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "asin": sp.asin, "acos": sp.acos,
    "atan": sp.atan, "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh, "exp": sp.exp,
    "log": sp.log, "sqrt": sp.sqrt, "abs": sp.Abs, "sign": sp.sign, "atan2": sp.atan2,
    "min": sp.Min, "max": sp.Max,
}


class ToSympy:
    """Converts expressions of one component type. `name_of(path)` gives the local name of a
    path that denotes a variable, parameter or constant (and None for a built-in constant)."""

    def __init__(self, name_of, functions: dict[str, ast.FnDecl], directory: str = ".",
                 constants: dict[str, float] | None = None):
        self.name_of = name_of
        self.functions = functions
        self.directory = directory  # where `table` finds its files
        self.constants = constants or {}  # the component's `const`s, folded in as numbers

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
        if isinstance(e, ast.Call) and e.func == "table":
            times, values = read_table(self.directory, e)
            return interp(self(e.args[0], bound), sp.Tuple(*times), sp.Tuple(*values))
        if isinstance(e, ast.Call):
            args = [self(a, bound) for a in e.args]
            fn = self.functions.get(e.func)
            if fn is not None:
                return self(fn.body, dict(zip(fn.params, args)))
            if e.func == "log10":
                return sp.log(args[0]) / sp.log(10)
            if e.func == "noEvent":
                return _unwatch(args[0])
            if e.func in SOURCES:
                return SOURCES[e.func](*args)
            return _FUNCTIONS[e.func](*args)
        a, b = self(e.left, bound), self(e.right, bound)
        result = self._binary(e.op, a, b)
        if result.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
            raise error("this expression is undefined: it divides by zero or overflows", e.span)
        return result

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


def read_table(directory: str, call: ast.Call) -> tuple[list, list]:
    """The (times, values) of `table(t, "file.csv", "column")`: a CSV file beside the spec with
    a header row, the time in its first column, not decreasing (a time written twice is a
    jump). SpecError at the call for a missing file, column or a malformed row."""
    import csv
    import os

    file, column = call.args[1].value, call.args[2].value
    path = os.path.join(directory, file)
    try:
        stamp = os.stat(path).st_mtime_ns
    except (OSError, ValueError):  # ValueError: a NUL in the name
        raise error(f"table file `{file}` not found (looked for `{path}`)", call.args[1].span) \
            from None
    key = (path, column, stamp)
    if key in _TABLES:
        return _TABLES[key]
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise error(f"cannot read table file `{file}`: {exc}", call.args[1].span) from None
    if not rows:
        raise error(f"table file `{file}` is empty; it needs a header row", call.args[1].span)
    header = [h.strip() for h in rows[0]]
    if column not in header[1:]:
        from .diagnostics import did_you_mean

        raise error(f"table file `{file}` has no column `{column}`; its columns are "
                    + ", ".join(f"`{h}`" for h in header[1:]) + did_you_mean(column, header[1:]),
                    call.args[2].span)
    k = header.index(column)
    times, values = [], []
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        try:
            t, y = float(row[0]), float(row[k])
        except (ValueError, IndexError):
            raise error(f"table file `{file}`, line {number}: `{','.join(row)}` is not a row "
                        "of numbers", call.args[1].span) from None
        if times and t < times[-1]:
            raise error(f"table file `{file}`, line {number}: the time {t:g} comes before "
                        f"{times[-1]:g}; times must not decrease", call.args[1].span)
        times.append(t)
        values.append(y)
    if not times:
        raise error(f"table file `{file}` has no rows", call.args[1].span)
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
