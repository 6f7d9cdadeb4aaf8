"""The events of a model, facts of its plan: the relations whose sign changes are events
(crossings of the `if`s the run evaluates and of the `when` conditions), the relations of
`time` and parameters only that are time events, and the `interp` points to check at the
start."""

from __future__ import annotations

import sympy as sp

from ..flat.flatten import System
from ..flat.symbolic import TIME, interp, symbol, unwatched
from .steps import Assign, Block, Plan


def relations_of(expr: sp.Expr) -> list[sp.Expr]:
    """The relations of a condition whose sign changes are events: lhs - rhs of each (not
    those under `noEvent`)."""
    return [g for g, _ in watched(expr)]


def watched(expr: sp.Expr) -> list[tuple[sp.Expr, sp.Expr]]:
    """(lhs - rhs, the relation) of each relation of relations_of(), in its order."""
    out = {}
    for rel in sorted(expr.atoms(sp.Rel), key=sp.default_sort_key):
        if isinstance(rel, (sp.StrictLessThan, sp.LessThan, sp.StrictGreaterThan,
                            sp.GreaterThan)) and not rel.lhs.has(unwatched):
            out.setdefault(rel.lhs - rel.rhs, rel)
    return sorted(out.items(), key=lambda item: str(item[0]))


def equation_crossings(plan: Plan, system: System) -> list[sp.Expr]:
    """(lhs - rhs, where, the relation) of the relations in the `if` conditions of the
    equations the run evaluates, where they depend on the states, variables or time (not on
    parameters only)."""
    seen, out = set(), []
    params = {symbol(n) for n in system.params}
    for step in plan.steps:
        if step.static:
            continue
        for eq in _equations(step):
            if not eq.template.residual.has(sp.Piecewise):
                continue
            for piece in sorted(eq.residual().atoms(sp.Piecewise), key=sp.default_sort_key):
                for _, cond in piece.args:
                    if cond in (sp.true, sp.false):
                        continue
                    for g, rel in watched(cond):
                        if (g.free_symbols - params or g.has(TIME)) and g not in seen:
                            seen.add(g)
                            out.append((g, eq.span, rel))
    return out


def discrete_crossings(system: System) -> list[tuple]:
    """(lhs - rhs, where, the relation) of the relations of the discrete equations that
    depend on more than parameters: watched, so that each changes exactly where they cross."""
    params = {symbol(n) for n in system.params}
    out = []
    for d in system.discrete_equations:
        for g, rel in watched(d.value):
            if g.free_symbols - params or g.has(TIME):
                out.append((g, d.span, rel, d))
    return out


def time_root(g: sp.Expr, system: System) -> sp.Expr | None:
    """The one time where the relation of crossing g (lhs - rhs) changes, where it is a
    relation of `time` and parameters only: a time event, which the integration steps onto,
    never watched as a state event. None for any other relation."""
    if not g.has(TIME) or not g.free_symbols - {TIME} <= {symbol(n) for n in system.params}:
        return None
    solutions = sp.solve(g, TIME)
    return solutions[0] if len(solutions) == 1 else None


def interp_points(plan: Plan) -> list[tuple]:
    """(where, the points) of each `interp` whose points are parameters: a point a name, or a
    number. The compiler checked the points that are numbers; these are checked when a run
    starts, with the parameters' values (a `--set` may put them out of order)."""
    seen, out = set(), []
    for step in plan.steps:
        for eq in _equations(step):
            if not eq.template.residual.has(interp):
                continue
            for call in sorted(eq.residual().atoms(interp), key=sp.default_sort_key):
                xs = call.args[1]
                if not xs.free_symbols or (xs, eq.span) in seen:
                    continue
                seen.add((xs, eq.span))
                out.append(((eq.span.file, eq.span.line, eq.span.column),
                            [a.name if a.is_Symbol else float(a) for a in xs]))
    return out


def _equations(step) -> list:
    """The equations a step of the plan solves: an assignment's, a block's."""
    if isinstance(step, Assign):
        return [step.equation]
    return list(step.equations) if isinstance(step, Block) else []
