"""The emitter's shared state: what the parts of code generation all read and write.

The spec's names as Python identifiers, the aliases (`a := b` is not written out: a's uses
read b, Modelica's alias elimination), the printers, and what the module collects on the way
(host functions, block infos, the loop blocks' functions, the place of each computed name).
The code of an equation's expression is printed once per component type, with placeholders,
and formatted with each instance's names.
"""

from __future__ import annotations

import sympy as sp

from ..flat.flatten import FlatEquation, System
from ..flat.symbolic import INITIAL, TIME, pre_name, symbol
from ..plan.steps import Assign, Plan
from .array_code import ArrayCode
from .codeprint import ModelPrinter, Names, PlaceholderPrinter


class Emitter:
    """The state one module's code generation shares (see the module's docstring)."""

    def __init__(self, system: System, plan: Plan, keep=()):
        self.system = system
        self.plan = plan
        self.keep = set(keep)  # names that must stay variables of their own
        # and the names of the event iteration: pre(y) of each discrete variable, initial()
        everything = list(system.params) + [v.name for v in system.variables] + [
            pre_name(n) for n in sorted(system.discrete)] + [INITIAL.name]
        self.names = Names(everything)
        self.aliases: dict[str, str] = {}  # spec name -> the identifier its uses read
        self.printer = ModelPrinter(self.names, self.aliases,
                                    {node: k for k, (node, _) in enumerate(system.delays)})
        self.hosts: dict[tuple, str] = {}
        self.blocks: list[str] = []  # module-level constants for the blocks
        self.subtask_counter = 0
        self.places: dict[str, str] = {}  # identifier -> place of the step computing it
        self.functions: list[str] = []  # module-level functions of the loop blocks
        self.placeholders: dict[int, PlaceholderPrinter] = {}
        self._taken: set[str] | None = None  # the spec names' identifiers, for fresh()
        self._solution_reads: dict[tuple[int, str], tuple[tuple[int, ...], bool]] = {}
        self.arrays = ArrayCode(self) if system.arrays else None  # the arrays kept whole

    def code(self, expr: sp.Expr) -> str:
        return self.printer.doprint(expr)

    def eq_code(self, eq: FlatEquation, key: tuple, expr_of) -> str:
        """An expression of an equation's template, printed once per type, named per instance."""
        template = eq.template
        if template.has_delay:  # its delays are numbered in the model: printed in its names
            return self.code(eq.rename(expr_of()))
        printer = self.placeholders.get(id(template))
        if printer is None:
            printer = self.placeholders[id(template)] = PlaceholderPrinter(template.symbols)
        code = template.code(key, expr_of, printer)
        return code.format(*[self.ident(n) for n in eq.names])

    def solution_code(self, step: Assign) -> str:
        template = step.equation.template
        local = template.variables[step.position]
        return self.eq_code(step.equation, ("solution", local), lambda: template.solution(local))

    def residual_code(self, eq: FlatEquation) -> str:
        return self.eq_code(eq, ("residual",), lambda: eq.template.residual)

    def scale_code(self, eq: FlatEquation) -> str:
        return self.eq_code(eq, ("scale",), lambda: magnitude(eq.template.residual))

    def solution_reads(self, step: Assign) -> set[str]:
        """The spec names (and `time`) that the code of an assignment reads: those in its
        solution, which need not be every name of its equation (`c*(y - x) = 0` gives y := x),
        found once per type."""
        template = step.equation.template
        local = template.variables[step.position]
        key = (id(template), local)
        if key not in self._solution_reads:
            symbols = template.solution(local).free_symbols
            self._solution_reads[key] = (
                tuple(k for k, name in enumerate(template.symbols) if symbol(name) in symbols),
                TIME in symbols)
        positions, uses_time = self._solution_reads[key]
        names = {step.equation.names[k] for k in positions}
        return (names | {"time"}) if uses_time else names

    def fresh(self, local: str) -> str:
        """A name for a value of the generated code's own that no spec name has taken."""
        if self._taken is None:
            self._taken = set(self.names.identifier.values())
        while local in self._taken:
            local += "_"
        return local

    def ident(self, name: str) -> str:
        return self.aliases.get(name) or self.names[name]


def magnitude(residual: sp.Expr) -> sp.Expr:
    """The sum of the magnitudes of a residual's terms: the scale its round-off is measured by."""
    terms = residual.args if residual.is_Add else (residual,)
    return sp.Add(*[sp.Abs(t) for t in terms], evaluate=False)
