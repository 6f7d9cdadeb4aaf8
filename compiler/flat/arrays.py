"""Array equations in sympy (converted once each) and in the flat system's qualified names; and
the arrays they keep whole. An element of such an array is a variable of the flat system only
where a plain equation, an assertion or the record names it (`p[1]` at a chain's end); the rest
live in the array alone."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import NamedTuple

import sympy as sp

from ..diagnostics import Span
from ...runtime.support import element_of
from ..front import syntax as ast
from .array_form import Access, ArrayEquation
from .symbolic import der_name, solve_for, symbol


class NotArrayForm(Exception):
    """The model cannot keep its arrays whole (the message says why): it is unrolled."""


@dataclass(frozen=True)
class ArrayTemplate:
    """An array equation's residual in sympy: the accesses as symbols `@k`, the other names in
    the component's own names."""

    residual: sp.Expr
    accesses: tuple[Access, ...]
    loops: tuple[tuple[str, int, int], ...]
    written: ast.Equation
    span: Span


def array_template(eq: ArrayEquation, convert) -> ArrayTemplate:
    residual = convert(eq.eq.lhs) - convert(eq.eq.rhs)
    return ArrayTemplate(residual, eq.accesses, eq.loops, eq.written, eq.span)


@dataclass(frozen=True)
class ArrayInfo:
    """An array kept whole: its size, what the spec says of it, whether its elements are
    states (some array equation has their derivative)."""

    name: str
    size: int
    unit: str | None
    doc: str
    span: Span
    state: bool = False
    param: bool = False  # a parameter array: its elements are the parameters A[1] ... A[n]

    def element(self, k: int) -> str:
        """The name of the 0-based element k."""
        return f"{self.name}[{k + 1}]"


@dataclass(frozen=True)
class FlatArrayEquation:
    """An array equation in the flat system: its accesses on qualified arrays, its other names
    qualified."""

    template: ArrayTemplate
    accesses: tuple[Access, ...]
    names: dict[str, str]  # local name of a scalar symbol -> qualified name

    @property
    def span(self) -> Span:
        return self.template.span

    @property
    def counts(self) -> tuple[int, ...]:
        return tuple(hi - lo + 1 for _, lo, hi in self.template.loops)

    @property
    def size(self) -> int:
        n = 1
        for c in self.counts:
            n *= c
        return n

    def qualified(self, expr: sp.Expr) -> sp.Expr:
        """An expression of the template in qualified names (the accesses stay `@k`)."""
        return expr.xreplace({s: symbol(self.names[s.name]) for s in expr.free_symbols
                              if s.name in self.names})

    def scalar_names(self) -> set[str]:
        """The qualified names of the scalars it reads (parameters and variables)."""
        return set(self.names.values())

    def solution(self, k: int) -> sp.Expr | None:
        """The equation solved for access k, in qualified names, or None."""
        solved = solve_for(self.template.residual, symbol(f"@{k}"))
        return None if solved is None else self.qualified(solved)

    def access_name(self, k: int) -> str:
        """Access k as a name: `line.p` or `der(line.p)`."""
        return array_key(self.accesses[k].array, self.accesses[k].der)


def flat_array_equation(template: ArrayTemplate, prefix: str, qualify) -> FlatArrayEquation:
    accesses = tuple(replace(a, array=prefix + a.array) for a in template.accesses)
    names = {s.name: qualify(prefix, s.name) for s in template.residual.free_symbols
             if not s.name.startswith("@") and s.name != "time"}
    return FlatArrayEquation(template, accesses, names)


class Element(NamedTuple):
    """An element of an array kept whole, or of its derivative, as a name stands for it."""

    info: ArrayInfo
    index: int  # 0-based
    der: bool

    @property
    def key(self) -> str:
        """The array it belongs to: `line.p`, or `der(line.p)` for a derivative."""
        return array_key(self.info.name, self.der)


def array_key(name: str, der: bool) -> str:
    """An array as the plan and the code key it: `x`, or `der(x)` for its derivatives."""
    return der_name(name) if der else name


def array_of(name: str, arrays: dict[str, ArrayInfo]) -> Element | None:
    """The Element of a name (`line.p[3]`, `der(line.p[3])`) where its array is kept whole,
    else None."""
    at = element_of(name)
    info = arrays.get(at[0]) if at is not None else None
    if info is None or not 1 <= at[1] <= info.size:
        return None
    return Element(info, at[1] - 1, at[2])


class WholeArrays:
    """What flattening collects, instance by instance, of the arrays kept whole."""

    def __init__(self):
        self.arrays: dict[str, ArrayInfo] = {}
        self.equations: list[FlatArrayEquation] = []
        self.inits: dict[str, tuple[sp.Expr, Span]] = {}

    def add(self, t, prefix: str, qualify, rename) -> set[str]:
        """Adds the array equations of `t` (a TypeTemplates) at `prefix`: the local names of
        its arrays kept whole."""
        kept = {a.array for eq in t.arrays for a in eq.accesses}
        states = {a.array for eq in t.arrays for a in eq.accesses if a.der}
        for local in sorted(kept):
            param = local in t.ctype.params
            decl = t.ctype.params[local] if param else t.ctype.vars[local]
            self.arrays[prefix + local] = ArrayInfo(
                prefix + local, t.variant.arrays[local], decl.unit.text if decl.unit else None,
                decl.doc, decl.span, local in states, param)
        self.equations.extend(flat_array_equation(eq, prefix, qualify) for eq in t.arrays)
        for name, value, span in t.array_inits:
            if name in kept:  # an enclosing component's `init` wins
                self.inits.setdefault(prefix + name, (rename(value, prefix), span))
        return kept

    def element_inits(self, t, kept: set[str]):
        """The `init`s of whole arrays of `t` that are not kept whole, element by element."""
        for name, value, span in t.array_inits:
            if name not in kept:
                for k in range(t.variant.arrays[name]):
                    yield f"{name}[{k + 1}]", value, span

    def element(self, name: str):
        return array_of(name, self.arrays)

    def name_elements(self, names, variables: list, index: dict, flat_var) -> None:
        """Makes the elements the other equations name variables of their own."""
        for name in names:
            if name in index:
                continue
            found = self.element(name)
            if found is None or found.info.param:  # a parameter's element is a parameter
                continue
            info, _, der = found
            unit = (f"({info.unit})/s" if info.unit else None) if der else info.unit
            index[name] = len(variables)
            variables.append(flat_var(name, unit, info.doc, info.span))
