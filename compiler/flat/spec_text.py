"""Expressions and equations of the flat system as the spec language writes them (`^`, `abs`,
`if c then a else b`): the text of plans, messages and the generated code's comments."""

from __future__ import annotations

import sympy as sp
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter


class SpecPrinter(StrPrinter):
    """Expressions as the spec language writes them: `abs`, `min`, `if c then a else b`, `^`."""

    def _print_Pow(self, expr, rational=False):
        return super()._print_Pow(expr, rational).replace("**", "^")

    def _print_unwatched(self, expr):
        return self._print(expr.args[0])

    def _print_Abs(self, expr):
        return f"abs({self._print(expr.args[0])})"

    def _print_Min(self, expr):
        return f"min({', '.join(self._print(a) for a in expr.args)})"

    def _print_Max(self, expr):
        return f"max({', '.join(self._print(a) for a in expr.args)})"

    def _print_Piecewise(self, expr):
        *branches, (last, last_cond) = expr.args
        out = self._print(last)
        if last_cond != sp.true:  # no branch holds: NaN, as the generated code says
            out = f"(if {self._print(last_cond)} then {out} else nan)"
        for value, cond in reversed(branches):
            out = f"(if {self._print(cond)} then {self._print(value)} else {out})"
        return out

    def _print_Relational(self, expr):
        if expr.rel_op in ("==", "!="):  # sympy's own text is Eq(a, b) and Ne(a, b)
            level = PRECEDENCE["Relational"]
            return f"{self.parenthesize(expr.lhs, level)} {expr.rel_op} " \
                f"{self.parenthesize(expr.rhs, level)}"
        return super()._print_Relational(expr)

    def _print_And(self, expr):
        return " and ".join(self.parenthesize(a, PRECEDENCE["And"]) for a in expr.args)

    def _print_Or(self, expr):
        return " or ".join(self.parenthesize(a, PRECEDENCE["Or"]) for a in expr.args)

    def _print_Not(self, expr):
        return f"not {self.parenthesize(expr.args[0], PRECEDENCE['Not'])}"


_PRINTER = SpecPrinter({"order": "none"})


def expr_text(expr: sp.Expr) -> str:
    """An expression as the spec language writes it."""
    return _PRINTER.doprint(expr)


def residual_text(eq) -> str:
    return f"0 = {expr_text(eq.residual())}"


def equation_text(eq) -> str:
    """An equation as `0 = residual`; the one a `connect` made as its connection set."""
    return eq.origin if eq.origin else residual_text(eq)
