"""The balance of a component, as `check` reports it and `plan --format json` writes it: how many
equations and how many unknowns (states, algebraic, discrete) it has, which variables no equation
can determine (its open inputs) and which equations are beyond what the unknowns need.

What counts is Modelica's rule, on the flat system as written:

- An unknown is every variable the component declares or its instances bring: a state (a
  variable whose `der` an equation writes), an algebraic variable or a discrete variable. A
  state's derivative is no unknown of its own: `der(x) = v` is one equation of the state x.
- An equation is every equation of the dynamics after unrolling (each element of a `for`),
  connections included (the equalities and the flow sums of a connection set, the zero flow of a
  pole connected to nothing); a discrete variable with its definition (its `when` bodies, or its
  start value where nothing changes it: the flat system's `der(d) = 0`) is one equation; a
  relation (a host function) determines its outputs and the inputs of its subtasks, one
  equation each. `init`s, `initial { ... }`, `assert`s and the `when` statements themselves are
  no equations of the dynamics, and an equation that index reduction differentiates counts once.

Which variables are open and which equations extra is structural, on integer graphs: equations
against unknowns, a state merged with its derivatives (Pantelides: a DAE can be solved after
differentiating equations exactly where this graph matches every equation and every variable).
A maximum matching leaves as many unknowns unmatched as the equations cannot determine, and as
many equations as are left without an unknown. Where several could be named, the names are
chosen as a user reads the spec: open, the inputs of the component's goals first, then its own
variables before those of its instances, fewest equations first, in declaration order (states
and recorded variables last); extra, the component's own equations before its connections and
before its instances', the last written first. Each choice re-routes the matching along an
alternating path (structure/matching.py's `augment`), so the result is a maximum matching still.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import Diagnostic, Span
from ..flat.flatten import System
from ..flat.spec_text import equation_text
from ..front.syntax import text_of
from ..structure.matching import augment, maximum_matching


@dataclass(frozen=True)
class OpenVariable:
    """A variable that no equation can determine: an input of the component."""

    name: str
    span: Span
    in_equations: bool  # False: no equation mentions it at all


@dataclass(frozen=True)
class ExtraEquation:
    """An equation beyond what the unknowns need: every unknown it has is determined by others."""

    name: str  # as written (`y = 2`), else as the plan writes it: `connect(a.p, b.p)`, `0 = ...`
    span: Span | None
    variables: tuple[str, ...]  # the unknowns it involves
    kind: str = "written"  # "written"; "made" (by a connection, a pole, a declaration); "relation"


@dataclass(frozen=True)
class Balance:
    component: str
    equations: int
    states: int
    algebraic: int
    discrete: int
    open: tuple[OpenVariable, ...]
    extra: tuple[ExtraEquation, ...]
    span: Span | None = None  # the component's declaration

    @property
    def unknowns(self) -> int:
        return self.states + self.algebraic + self.discrete

    @property
    def balanced(self) -> bool:
        return self.equations == self.unknowns

    def line(self) -> str:
        return (f"{self.component}: {self.equations} equations, {self.unknowns} unknowns "
                f"({self.states} states, {self.algebraic} algebraic, {self.discrete} discrete)")

    def as_json(self) -> dict:
        return {"equations": self.equations, "unknowns": self.unknowns, "states": self.states,
                "algebraic": self.algebraic, "discrete": self.discrete,
                "open": [v.name for v in self.open], "extra": [e.name for e in self.extra]}

    def report(self) -> Diagnostic | None:
        """What `check` says besides the line, as a note (an error with --strict where the
        component is not balanced): that it is not balanced, or balanced but structurally
        singular, with a note at each open variable and each extra equation; None where it is
        balanced and regular."""
        notes = tuple([(_open_note(v), v.span) for v in self.open]
                      + [(_extra_note(e), e.span) for e in self.extra])
        if not self.balanced:
            return Diagnostic("note", f"component `{self.component}` is not balanced: "
                              f"{_count(self.equations, 'equation')} for "
                              f"{_count(self.unknowns, 'unknown')}", self.span, notes)
        if notes:
            return Diagnostic("note", f"component `{self.component}` has as many equations as "
                              "unknowns, but is structurally singular: some equations determine "
                              "no unknown of their own, and some unknowns no equation", self.span,
                              notes)
        return None


@dataclass(frozen=True)
class _Row:
    """One equation of the balance: an equation of the system, or one output (or subtask
    input) of a relation; `unknowns` the merged unknowns it involves."""

    source: object  # the FlatEquation or the FlatRelation
    span: Span | None
    unknowns: tuple[int, ...]
    tier: int  # who wrote it, for choosing what to name extra: lower is named first
    kind: str  # as ExtraEquation's


def balance(system: System) -> Balance:
    """The balance of `system`'s component: of the flat system, or of the system index
    reduction made from it (its differentiated equations counted once)."""
    variables = system.variables
    merged = _merged_unknowns(system)
    unknowns = [v for v in range(len(variables)) if merged[v] == v]
    equations = _equations_as_written(system)
    written_states = {name[4:-1] for eq in equations for name in eq.names
                      if name.startswith("der(")}
    discrete = [v for v in unknowns if variables[v].name in system.discrete]
    states = [v for v in unknowns if variables[v].name in written_states
              and variables[v].name not in system.discrete]
    rows = _rows(system, equations, merged)
    match = _choose_extra(rows, len(variables))
    extra = [r for r, row in enumerate(rows) if r not in match]
    open_ids = _choose_open(system, rows, match, unknowns, set(extra), set(states))
    in_equations = {v for row in rows for v in row.unknowns}
    written: dict[Span, list] = {}  # the component's own equations, unrolled, by place
    for eq, _, names in system.variant.equations if extra else ():
        written.setdefault(eq.span, []).append((eq, set(names)))
    return Balance(
        system.root.name, len(rows), len(states), len(unknowns) - len(states) - len(discrete),
        len(discrete),
        tuple(OpenVariable(variables[v].name, variables[v].span, v in in_equations)
              for v in sorted(open_ids)),
        tuple(ExtraEquation(_name(rows[r], written), rows[r].span,
                            tuple(variables[v].name for v in rows[r].unknowns), rows[r].kind)
              for r in extra),
        system.root.decl.span)


def _open_note(v: OpenVariable) -> str:
    if not v.in_equations:
        return f"`{v.name}` is in no equation: nothing determines it; give it an equation"
    return (f"`{v.name}` is determined by no equation: an input of the component, to be driven "
            f"(`--input {v.name}=...`) or given an equation")


def _extra_note(e: ExtraEquation) -> str:
    if e.kind == "relation":
        return (f"the relation `{e.name}` determines `{e.variables[0]}`, which the other "
                "equations determine already: one equation too many")
    what = f"`{e.name}`" if e.kind == "written" else f"the equation of {e.name}"
    if not e.variables:
        return f"{what} is beyond what the unknowns need: it has no unknown"
    names = ", ".join(f"`{n}`" for n in e.variables)
    return (f"{what} is beyond what the unknowns need: the other equations determine {names} "
            "already")


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


# ---- the graph ---------------------------------------------------------------------------------


def _merged_unknowns(system: System) -> list[int]:
    """Each variable's unknown: itself, or for a derivative `der(x)` (`der(der(x))`) x."""
    index, merged = system.index, []
    for v in system.variables:
        name = v.name
        while name.startswith("der(") and name[4:-1] in index:
            name = name[4:-1]
        merged.append(index[name])
    return merged


def _equations_as_written(system: System) -> list:
    """The equations of the dynamics as flattening made them: without the derivatives that
    index reduction added (the equations it differentiated stay, once)."""
    reduction = system.reduction
    if reduction is None:
        return list(system.equations)
    differentiated = {id(eq) for eq, _ in reduction.differentiated}
    added = reduction.involved - differentiated
    return [eq for eq in system.equations if id(eq) not in added]


def _rows(system: System, equations, merged: list[int]) -> list[_Row]:
    variant = system.variant
    written = {eq.span for eq, _, _ in variant.equations} | {r.span for r in variant.relations}
    own_places = {c.span for c in variant.connects} | {p.decl.span for p in variant.poles.values()}

    def tier(span, origin: str) -> int:
        if origin.startswith("discrete "):
            return 3  # a discrete variable's definition: named last
        if not origin and span in written:
            return 0
        return 1 if span in own_places else 2

    rows = [_Row(eq, eq.span, tuple(dict.fromkeys(merged[v] for v in eq.variables)),
                 tier(eq.span, eq.origin), "made" if eq.origin else "written")
            for eq in equations]
    index = system.index
    for r in system.relations:
        determined = list(r.outputs) + [n for inputs, _ in r.subtasks for n in inputs]
        for n in dict.fromkeys(n for n in determined if n in index):
            rows.append(_Row(r, r.span, (merged[index[n]],), tier(r.span, ""), "relation"))
    return rows


def _name(row: _Row, written: dict[Span, list]) -> str:
    """A relation as written; the component's own equation as written (an element of a `for`
    with its indices, found among `written`: by place, with the names it reads); any other
    equation as the plan writes it."""
    source = row.source
    if row.kind == "relation":
        return (f"{', '.join(source.inputs)} -> {', '.join(source.outputs)} "
                f"{{{source.template.module}.{source.template.func}}}").lstrip()
    if row.kind == "written":
        read = {n[4:-1] if n.startswith("der(") else n for n in source.names}
        for eq, names in written.get(source.span, ()):
            if read <= names:
                return f"{text_of(eq.lhs)} = {text_of(eq.rhs)}"
    return equation_text(source)


def _choose_extra(rows: list[_Row], n_variables: int) -> dict[int, int]:
    """A maximum matching (row -> unknown) whose unmatched rows are those to name extra."""
    match = maximum_matching(range(len(rows)), lambda r: rows[r].unknowns)
    missing = len(rows) - len(match)
    if not missing:
        return match
    rows_of: list[list[int]] = [[] for _ in range(n_variables)]
    for r, row in enumerate(rows):
        for v in row.unknowns:
            rows_of[v].append(r)
    owner = {v: r for r, v in match.items()}
    candidates = _alternating_reach([r for r in range(len(rows)) if r not in match],
                                    lambda r: rows[r].unknowns, owner)
    removed: set[int] = set()

    def others(v: int) -> list[int]:
        return [r for r in rows_of[v] if r not in removed]

    def preference(r: int):  # the component's own first, the last written first
        span = rows[r].span
        return (rows[r].tier, -span.line if span else 0, -span.column if span else 0, -r)

    for r in sorted(candidates, key=preference):
        if missing == 0:
            break
        removed.add(r)
        if r not in match:
            missing -= 1
            continue
        v = match.pop(r)
        if augment(v, others, match) is None:  # another row takes v, one left over took its
            missing -= 1
        else:
            match[r] = v
            removed.discard(r)
    return match


def _choose_open(system: System, rows: list[_Row], match: dict[int, int], unknowns: list[int],
                 extra: set[int], states: set[int]) -> list[int]:
    """The unknowns to name open: those a maximum matching, re-routed towards the preferred
    ones, leaves unmatched."""
    owner = {v: r for r, v in match.items()}  # unknown -> row
    free = [v for v in unknowns if v not in owner]
    if not free:
        return []
    rows_of: dict[int, list[int]] = {}
    for r, row in enumerate(rows):
        if r not in extra:
            for v in row.unknowns:
                rows_of.setdefault(v, []).append(r)
    candidates = _alternating_reach(free, lambda v: rows_of.get(v, ()), match)
    variables = system.variables
    goal_inputs = {p.dotted for g in system.variant.goals for p in g.inputs}
    outputs = {p.dotted for g in system.variant.goals for p in g.outputs}
    if system.simulate is not None:
        outputs |= set(system.recorded())

    def preference(v: int):
        name = variables[v].name
        return (name not in goal_inputs, v in states, name in outputs, name.count("."),
                len(rows_of.get(v, ())), v)

    removed: set[int] = set()

    def unknowns_of(r: int) -> list[int]:
        return [v for v in rows[r].unknowns if v not in removed]

    chosen, missing = [], len(free)
    for v in sorted(candidates, key=preference):
        if missing == 0:
            break
        removed.add(v)
        if v not in owner:
            chosen.append(v)
            missing -= 1
            continue
        r = owner.pop(v)
        if augment(r, unknowns_of, owner) is None:  # r takes another unknown, a free one
            chosen.append(v)
            missing -= 1
        else:
            owner[v] = r
            removed.discard(v)
    return chosen


def _alternating_reach(start: list[int], neighbours, owner: dict[int, int]) -> set[int]:
    """The nodes reached from the unmatched `start` along alternating paths (any edge out, the
    matched edge back): the nodes that some maximum matching leaves unmatched instead."""
    reached, stack = set(start), list(start)
    while stack:
        for w in neighbours(stack.pop()):
            back = owner.get(w)
            if back is not None and back not in reached:
                reached.add(back)
                stack.append(back)
    return reached
