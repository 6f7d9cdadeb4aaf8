"""Derivatives written out as code: forward-mode differentiation along the plan's steps.

Each assignment's partial derivatives (worked out once per component type) are combined in the
order of the steps, so the derivative of a variable by the seeds follows from those of what it
reads: the chain rule, never substitution, which grows exponentially on a chain. The seeds are
a loop block's tears (its Jacobian), or the states (the Jacobian of the derivatives, the start
problem's gradients) and a bench's inputs (the linearization); through a loop block the tears
move with the states by the implicit function theorem.
"""

from __future__ import annotations

import re

import sympy as sp

from ..flat.flatten import FlatEquation
from ..flat.templates import almost_everywhere
from ..flat.symbolic import symbol
from ..plan.steps import Assign, Block, Call
from .emitter import Emitter, magnitude
from .lines import Lines

# more states than the integrators' dense matrices are for: they take differences instead
MAX_JACOBIAN_STATES = 1000


class ForwardMode:
    """The lines of `body` that compute gradients, `{seed: code}` per variable, and the names
    it gave them (`named`)."""

    def __init__(self, emitter: Emitter, body: Lines):
        self.emitter = emitter
        self.body = body
        self.named: set[str] = set()

    def assign(self, s: Assign, gradient, letter: str) -> None:
        """gradient[s.target]: its derivatives by the seeds, from those of what it reads
        (forward mode), each written to the body as `<letter>_<target>_<seed>`."""
        e = self.emitter
        local_target = s.equation.template.variables[s.position]
        terms = self.terms(s.equation, local_target, gradient, e.ident(s.target))
        if all(len(parts) == 1 and (parts[0] in self.named or parts[0] == "1")
               for parts in terms.values()):
            # an alias, or a copy of one gradient: reuse it instead of naming it again
            gradient[s.target] = {k: parts[0] for k, parts in terms.items()}
        elif terms:
            gradient[s.target] = {}
            written: dict[str, str] = {}  # two seeds often reach a variable the same way
            for k, parts in sorted(terms.items()):
                total = sum_code(parts)
                if total not in written:
                    written[total] = e.fresh(f"{letter}_{e.ident(s.target)}_{k}")
                    self.body.line(f"{written[total]} = {total}")
                self.named.add(written[total])
                gradient[s.target][k] = written[total]

    def terms(self, eq: FlatEquation, local_target: str | None, gradient,
              prefix: str) -> dict[int, list[str]]:
        """Terms of d(expression)/d(seed k), by the chain rule through the variables that have
        a gradient; a partial that several terms share is written to the body once, named
        after `prefix`. The expression is the solution for `local_target`, or with None the
        residual."""
        e = self.emitter
        terms: dict[int, list[str]] = {}
        template = eq.template
        for local in template.variables:
            if local == local_target:
                continue
            name = eq.qualified(local)
            if name not in gradient:
                continue
            if template.partial(local_target, local) == 0:
                continue
            code = e.eq_code(eq, ("partial", local_target, local),
                             lambda: template.partial(local_target, local))
            if len(gradient[name]) > 1 and not _is_simple(code):
                # forward mode: a partial is computed once, however many seeds it carries
                shared = e.fresh(f"p_{prefix}_{e.ident(name)}")
                self.body.line(f"{shared} = {code}")
                self.named.add(shared)
                code = shared
            for k, g in gradient[name].items():
                terms.setdefault(k, []).append(product_code(code, g))
        return terms

    def through_block(self, block: Block, gradient, n: int) -> None:
        """The gradients of a block's unknowns by the states: through its explicit steps with
        the tears as extra seeds (columns n..), then d(tears)/dx = -(dr/dtears)^-1 dr/dx."""
        e = self.emitter
        tears = list(block.tears)
        inner = dict(gradient)
        for k, v in enumerate(tears):
            inner[v] = {n + k: "1"}
        for s in block.steps:
            self.assign(s, inner, "b")
        residual_terms = [self.terms(eq, None, inner, f"block{block.number}_residual{i}")
                          for i, eq in enumerate(block.residuals)]
        # only the states the residuals depend on move the tears: a large model has many more
        moving = sorted({j for terms in residual_terms for j in terms if j < n})
        by_tears = [[sum_code(terms.get(n + k, [])) for k in range(len(tears))]
                    for terms in residual_terms]
        by_states = [[sum_code(terms.get(j, [])) for j in moving] for terms in residual_terms]
        moves = e.fresh(f"j_block{block.number}_tears")
        if moving:
            self.body.line(f"{moves} = rt.tear_sensitivity({_nested(by_tears)}, "
                           f"{_nested(by_states)})  # by the states {moving}")
        for name in tears + [s.target for s in block.steps]:
            own = inner.get(name, {})
            total: dict[int, list[str]] = {}
            for j in sorted({j for j in own if j < n} | set(moving)):
                parts = [own[j]] if j in own else []
                if j in moving:
                    c = moving.index(j)
                    parts += [product_code(own[n + k], f"{moves}[{k}][{c}]")
                              for k in range(len(tears)) if n + k in own]
                if parts:
                    total[j] = parts
            if total:
                gradient[name] = {}
                for j, parts in total.items():
                    g = e.fresh(f"j_{e.ident(name)}_{j}")
                    self.body.line(f"{g} = {sum_code(parts)}")
                    gradient[name][j] = g


def jacobian_body(e: Emitter, steps, states: list[str], budget: int) -> str | None:
    """The body of `want == "jacobian"` in evaluate: d der(x)/dx by forward mode over the
    dynamic steps, through each loop block by the implicit function theorem (the tears
    move with the states so that the residuals stay 0), as {(row, column): value} for the
    entries that are not 0. None where a host function takes part (it has no derivatives),
    where the code would exceed `budget` lines or the states are too many for the dense
    matrices of the integrators: then they take differences."""
    found = _state_gradients(e, steps, states, budget)
    if found is None:
        return None
    body, gradient = found
    entries = [f"({i}, {j}): {g}" for i, s in enumerate(states)
               for j, g in sorted(gradient.get(f"der({s})", {}).items())]
    body.line(f"return {{{', '.join(entries)}}}")
    return body.text()


def linear_body(e: Emitter, steps, states: list[str], inputs: list[str], outputs: list[str],
                budget: int) -> str | None:
    """The body of `want == "linear"` in evaluate: the derivatives and the outputs, and
    their derivatives by the states and the inputs ({(row, column): value}, rows der(x)
    then the outputs, columns the states then the inputs), by the same forward mode as
    the Jacobian; the inputs are held where the bench's equations compute them. None as
    in jacobian_body."""
    found = _state_gradients(e, steps, states + inputs, budget, held=set(inputs))
    if found is None:
        return None
    body, gradient = found
    rows = [f"der({s})" for s in states] + outputs
    entries = [f"({i}, {j}): {g}" for i, name in enumerate(rows)
               for j, g in sorted(gradient.get(name, {}).items())]
    values = ", ".join(e.ident(name) for name in outputs)
    body.line(f"return derivatives, [{values}], {{{', '.join(entries)}}}")
    return body.text()


def start_body(e: Emitter, steps, states: list[str], start, budget: int) -> str:
    """The body of `want == "start"` in evaluate: the residuals of the start equations,
    their scales, and their derivatives by the states ({(row, state): value}, or None
    where the states' gradients cannot be generated: then Newton takes differences)."""
    found = _state_gradients(e, steps, states, budget)
    body = found[0] if found is not None else Lines(2)
    residuals, scales, entries = [], [], []
    for i, eq in enumerate(start.equations):
        residuals.append(e.code(eq.residual))
        scales.append(e.code(magnitude(eq.residual)))
        if found is None:
            continue
        terms: dict[int, list[str]] = {}
        for name in eq.variables:
            partial = almost_everywhere(sp.diff(eq.residual, symbol(name)))
            if partial == 0 or name not in found[1]:
                continue
            code = e.code(partial)
            for j, g in found[1][name].items():
                terms.setdefault(j, []).append(product_code(code, g))
        entries += [f"({i}, {j}): {sum_code(t)}" for j, t in sorted(terms.items())]
    jacobian = "{" + ", ".join(entries) + "}" if found is not None else "None"
    body.line(f"return [{', '.join(residuals)}], {jacobian}, [{', '.join(scales)}]")
    return body.text()


def _state_gradients(e: Emitter, steps, states: list[str], budget: int, held=frozenset()):
    """(code, gradient): the code that computes the derivatives of every variable of the
    steps by the states (the seeds), forward mode, and the names it gives them; None as in
    jacobian_body. The steps that compute a `held` seed leave it a seed."""
    n = len(states)
    if n > MAX_JACOBIAN_STATES:
        return None
    forward = ForwardMode(e, Lines(2))
    gradient: dict[str, dict[int, str]] = {s: {j: "1"} for j, s in enumerate(states)}
    for step in steps:
        if isinstance(step, Call):
            return None
        if isinstance(step, Assign) and step.target in held:
            continue
        if isinstance(step, Assign):
            forward.assign(step, gradient, "j")
        elif isinstance(step, Block):
            forward.through_block(step, gradient, n)
        if len(forward.body.lines) > budget:
            return None
    return forward.body, gradient


def _is_simple(code: str) -> bool:
    """A name or a number: nothing to compute twice."""
    return code.lstrip("-").isidentifier() or bool(re.fullmatch(r"-?[\d.]+(e-?\d+)?", code))


def product_code(partial: str, gradient: str) -> str:
    """partial * gradient, written as a person would: no `1*`, no `(-1)*`."""
    if gradient == "1":
        return partial
    if partial == "1":
        return gradient
    if partial == "-1":
        return f"-{gradient}"
    if partial.isidentifier():
        return f"{partial}*{gradient}"
    return f"({partial})*{gradient}"


def sum_code(terms: list[str]) -> str:
    """The terms added up, `a - b` rather than `a + -b`; 0.0 for none."""
    if not terms:
        return "0.0"
    out = terms[0]
    for term in terms[1:]:
        out += f" - {term[1:]}" if term.startswith("-") else f" + {term}"
    return out


def _nested(rows: list[list[str]]) -> str:
    return "[" + ", ".join("[" + ", ".join(row) + "]" for row in rows) + "]"
