"""The code of a model's events: what the runtime's event loop evaluates and steps onto.

The zero-crossing functions (the relations of the equations' `if`s and of the `when`
conditions), the `when` conditions, the values each `when` body assigns, the samples, and the
times a run must stop at: the corners of its sources and the time events, relations of `time`
and parameters only. Which relations these are is a fact of the plan (plan/events.py); here
they are printed.
"""

from __future__ import annotations

import sympy as sp

from ..flat.flatten import System
from ..flat.spec_text import expr_text
from ..flat.symbolic import INITIAL, TIME, Source, pre_name, symbol
from ..plan.events import discrete_crossings, equation_crossings, relations_of, time_root
from ..plan.steps import Assign, Block, Call, Plan
from .emitter import Emitter
from .lines import comment_of, place_of


def when_code(e: Emitter, system: System, plan: Plan):
    """(zero-crossing codes, condition codes, action value codes per when, the module's WHENS
    rows, the sample rows, the CROSSINGS rows, each crossing's time where it is a time event,
    else None): what the event loop of the runtime needs. The relations of the equations'
    `if`s are crossings too, under a `when` of their own that does nothing: an event where the
    branch changes; so are those of the discrete equations."""
    states = system.all_states()  # the order of x: a `reinit` sets an element of an array too
    crossings, conditions, values, rows, samples, owners, relations = [], [], [], [], [], [], []
    for g, span, rel in equation_crossings(plan, system):
        relations.append(g)
        crossings.append(e.code(g))
        text = f"a branch of an `if` changes: {expr_text(rel)}"
        owners.append(f"({text!r}, {place_of(span)})")
    for g, span, rel, d in discrete_crossings(system):
        relations.append(g)
        crossings.append(e.code(g))
        text = f"a discrete equation's relation changes: {expr_text(rel)}"
        owners.append(f"({text!r}, {place_of(span)})")
    for w in system.whens:
        sample = None
        if w.sample is not None:
            sample = len(samples)
            samples.append(f"({e.code(w.sample[0])}, {e.code(w.sample[1])})")
            conditions.append("False")
        else:
            conditions.append(e.code(w.cond))
            text = f"when {expr_text(w.cond)}"
            for g in relations_of(w.cond):
                relations.append(g)
                crossings.append(e.code(g))
                owners.append(f"({text!r}, {place_of(w.span)})")
        actions, codes = [], []
        for kind, target, value, span in w.actions:
            if kind == "terminate":
                actions.append(f"({kind!r}, {value!r}, {place_of(span)})")
                codes.append("0.0")
            else:
                actions.append(f"({kind!r}, {states.index(target)}, {place_of(span)})")
                codes.append(e.code(value))
        values.append("[" + ", ".join(codes) + "]")
        text = "when sample(...)" if w.sample is not None else f"when {expr_text(w.cond)}"
        if w.branch:
            text = "else" + text
        rows.append(f"({text!r}, {place_of(w.span)}, {sample!r}, [{', '.join(actions)}])")
    roots = [time_root(g, system) for g in relations]
    return crossings, conditions, values, rows, samples, owners, roots


def round_code(e: Emitter, system: System) -> dict:
    """What the event iteration's round needs of the module (model_api's "round"): the
    discrete equations in dependency order (their lines, each assigning its variable, and the
    rows of DISCRETE_EQUATIONS), each `when` branch's (statement, branch, whether it may fire
    at the start), and the `pre` values held."""
    states = list(system.states)
    order = system.discrete_equations
    exprs = [d.value for d in order]
    for w in system.whens:
        exprs += [w.cond] + [v for kind, _, v, _ in w.actions if kind != "terminate"]
    used = {s.name for x in exprs if x is not None for s in x.free_symbols}
    return {
        "lines": [f"{e.ident(d.target)} = {e.code(d.value)}  {comment_of(d.span)}"
                  for d in order],
        "targets": [e.ident(d.target) for d in order],
        "rows": [(states.index(d.target), f"{d.target} = {expr_text(d.value)}",
                  place_of(d.span)) for d in order],
        "branches": [(w.statement, w.branch, w.at_start) for w in system.whens],
        "pre": [(e.ident(pre_name(n)), e.ident(n)) for n in sorted(system.discrete)
                if pre_name(n) in used],
        "initial": e.ident(INITIAL.name) if INITIAL.name in used else None,
    }


def time_events(roots, e: Emitter) -> list[str]:
    """The times where a relation of `time` and parameters only (`if time >= t0 + 1`, `when
    time > t1`) changes (when_code's roots): time events, which the integration steps onto."""
    return [f"[{e.code(root)}]" for root in roots if root is not None]


def source_corners(plan: Plan, system: System, e: Emitter) -> list[str]:
    """The source corner times whose arguments are parameters only."""
    out = []
    seen = set()

    def visit(steps):
        for step in steps:
            exprs = []
            if isinstance(step, Assign) and step.equation.template.residual.has(Source):
                exprs = [step.expr]
            elif isinstance(step, Block):
                exprs = [s.expr for s in step.steps if s.equation.template.residual.has(Source)]
                exprs += [r.residual() for r in step.residuals if r.template.residual.has(Source)]
            for expr in exprs:
                for src in sorted(expr.atoms(Source), key=sp.default_sort_key):
                    if src.args[0] != TIME or any(a.has(TIME) for a in src.args[1:]):
                        continue
                    if any(a.free_symbols - {symbol(n) for n in system.params}
                           for a in src.args[1:]):
                        continue
                    key = str(src)
                    if key not in seen:
                        seen.add(key)
                        args = ", ".join(["None"] + [e.code(a) for a in src.args[1:]])
                        out.append(f"rt.corners({type(src).__name__!r}, ({args}), start, stop)")
            if isinstance(step, Call):
                for sub in step.subplans:
                    visit(sub.steps)

    visit(plan.steps)
    return out
