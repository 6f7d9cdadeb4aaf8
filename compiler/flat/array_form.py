"""Array equations: a `for` nest whose equation has the same form for every element, kept as one
equation over its index ranges instead of one equation an element.

A nest qualifies where its structure allows it: a rectangular nest of `for`s (bounds that do
not depend on an enclosing index) holding only equations, of at least ARRAY_MIN elements, whose
every index is affine in the loop indices (`x[k - 1]`, `T[(i - 1)*N*N + (j - 1)*N + k]`) on an
array variable of the component, and whose expressions are smooth arithmetic (no relations, no
`if`, no sources or events, no index used as a value). Anything else is unrolled element by
element, as before; so are the ends of a chain and the boundary cells, which are equations of
their own. Each access becomes a placeholder symbol `@k`; its elements, 0-based, are
`offset + sum(strides[l]*n_l)` for n_l counting each loop from 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..diagnostics import Span
from ..front import syntax as ast
from ...runtime.support import box

# a `for` nest of fewer elements is unrolled: the element-by-element form has every feature
# (events, index reduction, the Jacobian in the code) and costs little at that size
ARRAY_MIN = 100

# the functions an array equation may call: smooth, without events
SMOOTH = frozenset(("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh",
                    "tanh", "exp", "log", "log10", "sqrt"))


@dataclass(frozen=True)
class Access:
    """The elements of one array an array equation reads or writes, as written once."""

    array: str  # the array's name, in the component's names (then qualified by flattening)
    der: bool  # der(x[...])
    offset: int  # the 0-based element of the nest's first iteration
    strides: tuple[int, ...]  # how far one step of each loop index moves it

    def elements(self, counts: tuple[int, ...]):
        """The 0-based elements, in the nest's order (the last index fastest)."""
        return box(self.offset, counts, self.strides)


@dataclass(frozen=True)
class ArrayEquation:
    """An equation over a box of indices: `eq` with each access a placeholder `@k`."""

    eq: ast.Equation
    accesses: tuple[Access, ...]  # `@k` is accesses[k]
    loops: tuple[tuple[str, int, int], ...]  # (index, first, last), outermost first
    written: ast.Equation  # as written, for the plan and the messages
    span: Span

    @property
    def counts(self) -> tuple[int, ...]:
        return tuple(hi - lo + 1 for _, lo, hi in self.loops)

    @property
    def size(self) -> int:
        return math.prod(self.counts)


class _Irregular(Exception):
    """Not the same form for every element: the nest is unrolled."""


def array_equations(paths, stmt: ast.For, env: dict[str, int]) -> list[ArrayEquation] | None:
    """The array equations of a `for` nest, or None where it is unrolled. `paths` is the
    variant's elaborator of paths (its consts, arrays and integer evaluation)."""
    loops, body = [], stmt
    while True:
        names = _names_in(body.lo) | _names_in(body.hi)
        if names & {name for name, _, _ in loops}:
            return None  # a triangle, not a box
        # a bound that is no integer constant is an error at its place, as when unrolled
        lo = paths.e.integer(body.lo, paths.const, env, "a `for` bound")
        hi = paths.e.integer(body.hi, paths.const, env, "a `for` bound")
        if hi < lo:
            return None
        loops.append((body.index, lo, hi))
        if len(body.body) == 1 and isinstance(body.body[0], ast.For):
            body = body.body[0]
            continue
        break
    if math.prod(hi - lo + 1 for _, lo, hi in loops) < ARRAY_MIN:
        return None
    if not all(isinstance(s, ast.Equation) for s in body.body):
        return None
    try:
        return [_Converter(paths, tuple(loops), env).equation(s) for s in body.body]
    except _Irregular:
        return None


def _names_in(e) -> set[str]:
    if isinstance(e, ast.Path):
        return {e.parts[0]}
    out: set[str] = set()
    for child in ast.children(e):
        out |= _names_in(child)
    return out


class _Converter:
    def __init__(self, paths, loops, env):
        self.paths = paths
        self.loops = loops
        self.index = {name: k for k, (name, _, _) in enumerate(loops)}
        self.env = env
        self.accesses: list[Access] = []

    def equation(self, eq: ast.Equation) -> ArrayEquation:
        converted = ast.Equation(self.expr(eq.lhs), self.expr(eq.rhs), eq.span)
        if not self.accesses:
            raise _Irregular  # the same equation every time: the unrolling says so
        return ArrayEquation(converted, tuple(self.accesses), self.loops, eq, eq.span)

    def placeholder(self, path: ast.Path, der: bool) -> ast.Path:
        access = self.access(path, der)
        if access not in self.accesses:
            self.accesses.append(access)
        return ast.Path((f"@{self.accesses.index(access)}",), path.span)

    def access(self, path: ast.Path, der: bool) -> Access:
        v = self.paths.v
        name = path.parts[0]
        variable = name in v.ctype.vars and not v.ctype.vars[name].discrete
        if len(path.parts) != 1 or name not in v.arrays \
                or not (variable or name in v.ctype.params and not der):
            raise _Irregular  # an instance's member, a discrete variable's element: unrolled
        offset, coefficients = self.affine(path.index(0))
        size = v.arrays[name]
        low = high = offset
        for c, (_, lo, hi) in zip(coefficients, self.loops):
            low += min(c * lo, c * hi)
            high += max(c * lo, c * hi)
        if low < 1 or high > size:
            raise _Irregular  # out of range somewhere: the unrolling says where
        first = offset + sum(c * lo for c, (_, lo, _) in zip(coefficients, self.loops))
        return Access(name, der, first - 1, coefficients)

    def affine(self, e) -> tuple[int, tuple[int, ...]]:
        """(constant, coefficient of each loop index) of an integer index expression."""
        zero = (0,) * len(self.loops)
        if isinstance(e, ast.Number):
            if not float(e.value).is_integer():
                raise _Irregular
            return int(e.value), zero
        if isinstance(e, ast.Path) and len(e.parts) == 1 and not e.is_indexed:
            if e.parts[0] in self.index:
                unit = list(zero)
                unit[self.index[e.parts[0]]] = 1
                return 0, tuple(unit)
            if e.parts[0] in self.env:
                return self.env[e.parts[0]], zero
            value = self.paths.const(e.parts[0])
            if value is None or not float(value).is_integer():
                raise _Irregular
            return int(value), zero
        if isinstance(e, ast.Unary) and e.op == "-":
            c, k = self.affine(e.operand)
            return -c, tuple(-x for x in k)
        if isinstance(e, ast.Binary) and e.op in "+-":
            (a, ka), (b, kb) = self.affine(e.left), self.affine(e.right)
            sign = 1 if e.op == "+" else -1
            return a + sign * b, tuple(x + sign * y for x, y in zip(ka, kb))
        if isinstance(e, ast.Binary) and e.op == "*":
            (a, ka), (b, kb) = self.affine(e.left), self.affine(e.right)
            if any(ka) and any(kb):
                raise _Irregular  # a product of indices
            if any(ka):
                return a * b, tuple(b * x for x in ka)
            return a * b, tuple(a * y for y in kb)
        raise _Irregular

    def expr(self, e):
        if isinstance(e, ast.Number) or isinstance(e, ast.Time):
            return e
        if isinstance(e, ast.Path):
            if e.is_indexed:
                return self.placeholder(e, der=False)
            if len(e.parts) == 1 and (e.parts[0] in self.index or e.parts[0] in self.env):
                raise _Irregular  # an index as a value
            if len(e.parts) == 1 and e.parts[0] in self.paths.v.arrays:
                raise _Irregular  # a whole array: the unrolling's error
            return e
        if isinstance(e, ast.Der):
            if not isinstance(e.arg, ast.Path):
                raise _Irregular
            if e.arg.is_indexed:
                return self.placeholder(e.arg, der=True)
            return e
        if isinstance(e, ast.Binary) and e.op in ("+", "-", "*", "/", "^"):
            return ast.Binary(e.op, self.expr(e.left), self.expr(e.right), e.span)
        if isinstance(e, ast.Unary) and e.op == "-":
            return ast.Unary(e.op, self.expr(e.operand), e.span)
        if isinstance(e, ast.Call) and e.func in SMOOTH \
                and e.func not in self.paths.ctype.functions:
            return ast.Call(e.func, tuple(self.expr(a) for a in e.args), e.span)
        raise _Irregular
