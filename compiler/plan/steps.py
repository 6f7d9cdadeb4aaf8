"""The plan: what the planner found, as plain data that can be printed, diffed and emitted."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from ..diagnostics import Diagnostic, Span
from ..flat.arrays import FlatArrayEquation
from ..flat.flatten import FlatEquation, FlatRelation
from ..flat.templates import Assertion


@dataclass(frozen=True, slots=True)
class Assign:
    """`target := expr`, the equation solved for one of its variables."""

    target: str
    equation: FlatEquation
    position: int  # of the target in equation.variables
    static: bool  # depends on parameters only: computed once per run

    @property
    def variable(self) -> int:
        """The target's variable id."""
        return self.equation.variables[self.position]

    @property
    def expr(self) -> sp.Expr:
        return self.equation.solution(self.position)

    @property
    def span(self) -> Span:
        return self.equation.span


@dataclass(frozen=True)
class Call:
    """A relation: the host function computes the outputs from the inputs (and subtasks)."""

    relation: FlatRelation
    subplans: tuple["Plan", ...]
    static: bool

    @property
    def span(self) -> Span:
        return self.relation.span


@dataclass(frozen=True)
class Block:
    """Simultaneous equations, solved by Newton iteration on the tear variables: given them,
    `steps` compute the other unknowns explicitly and `residuals` must vanish."""

    number: int
    unknowns: tuple[str, ...]
    tears: tuple[str, ...]
    no_start: tuple[str, ...]  # tear variables without an `init`: they start at 0
    steps: tuple[Assign, ...]
    residuals: tuple[FlatEquation, ...]
    static: bool

    @cached_property
    def equations(self) -> tuple[FlatEquation, ...]:
        return tuple(s.equation for s in self.steps) + self.residuals

    @cached_property
    def span(self) -> Span:
        return min((e.span for e in self.equations), key=lambda s: (s.file, s.line, s.column))

    @cached_property
    def linear(self) -> bool:
        """Every equation is affine in the block's unknowns (no partial derivative by one of
        them depends on one of them, nor a branch): one Newton step solves it, exactly."""
        unknowns = set(self.tears) | {s.target for s in self.steps}
        solved = [(s.equation, s.equation.template.variables[s.position]) for s in self.steps]
        for eq, target in solved + [(r, None) for r in self.residuals]:
            template = eq.template
            for local in template.variables:
                if local == target or eq.qualified(local) not in unknowns:
                    continue
                partial = template.partial(target, local)
                if any(eq.qualified(sym.name) in unknowns for sym in partial.free_symbols
                       if sym.name in template.symbols):
                    return False
        return True


@dataclass(frozen=True)
class Check:
    """An assertion, checked as soon as its variables are computed."""

    assertion: Assertion
    static: bool

    @property
    def span(self) -> Span:
        return self.assertion.span


@dataclass(frozen=True)
class ArrayStep:
    """An array equation solved for one of its accesses, over its whole box at once."""

    equation: FlatArrayEquation
    target: int  # the access it computes
    static: bool = False

    @property
    def expr(self) -> sp.Expr:
        """The solution, in qualified names, the accesses as `@k`."""
        return self.equation.solution(self.target)

    @property
    def span(self) -> Span:
        return self.equation.span


Step = Assign | Call | Block | Check | ArrayStep


@dataclass
class Plan:
    problem: str  # "dynamics" or the goal as written
    inputs: tuple[str, ...]  # given: states (dynamics) or goal inputs
    targets: tuple[str, ...]
    steps: tuple[Step, ...]
    warnings: list[Diagnostic] = field(default_factory=list)
    # equations whose variables are all computed by other means: checked at every sample
    leftovers: tuple = ()

    def computed(self) -> list[str]:
        out = []
        for step in self.steps:
            out.extend(outputs_of(step))
        return out


def outputs_of(step: Step) -> tuple[str, ...]:
    if isinstance(step, Assign):
        return (step.target,)
    if isinstance(step, Call):
        return step.relation.outputs
    if isinstance(step, Block):
        return step.unknowns
    return ()
