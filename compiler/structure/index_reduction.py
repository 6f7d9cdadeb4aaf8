"""Index reduction: which equations to differentiate, and which variables stay states.

Two inertias on a gear (`phi_a = ratio*phi_b`), a loop of capacitors, a cut set of inductors:
the states are bound by equations among themselves, and the derivatives cannot all be solved
for. Pantelides' algorithm (1988) finds, on the integer graph of equations and variables, the
smallest sets of equations to differentiate (as often as needed) until every equation can be
matched to a highest derivative or an algebraic variable; the dummy derivative method (Mattsson
and Söderlind, 1993) then chooses, level by level, which derivatives become algebraic "dummies",
so that as many states remain as the model has degrees of freedom, and the whole system (the
equations as written and their derivatives) is square with the chosen states known.

The graphs are integers, as in StateSelection.jl: `var_to_diff[v]` is the variable that is the
derivative of v (or -1), `eq_to_diff[e]` the equation that is the derivative of e. The symbolic
derivative of an equation is its type's template differentiated once (`EquationTemplate.
derivative`), so the work stays linear in the number of instances.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..diagnostics import Diagnostic, SpecError
from ..flat.flatten import FlatEquation, FlatVar, System
from ..flat.symbolic import der_name
from .matching import augment, maximum_matching

MAX_DIFFERENTIATIONS = 8


@dataclass(frozen=True)
class Reduction:
    """What index reduction did, for `plan` to show."""

    differentiated: tuple[tuple[FlatEquation, int], ...]  # equation as written, how often
    states: tuple[str, ...]  # the states kept
    demoted: tuple[str, ...]  # the variables that were states and are algebraic now
    involved: frozenset[int]  # id() of the equations differentiated and of their derivatives


def reduce_index(system: System) -> System:
    """The system with the equations that index reduction differentiates and the states it
    keeps; the system itself where every derivative can be solved for as written."""
    if not system.states:
        return system
    graph = _Graph(system)
    if not graph.pantelides():
        return replace(system, overdetermined=tuple(getattr(graph, "overdetermined", ())))
    dummies = graph.dummy_derivatives()
    return graph.reduced(dummies)


class _Graph:
    def __init__(self, system: System):
        self.system = system
        self.equations: list[FlatEquation] = list(system.equations)
        self.variables: list[FlatVar] = list(system.variables)
        self.index = dict(system.index)
        n = len(self.variables)
        self.var_to_diff = [-1] * n
        self.diff_to_var = [-1] * n
        for s in system.states:
            v, d = self.index[s], self.index[der_name(s)]
            self.var_to_diff[v], self.diff_to_var[d] = d, v
        self.eq_to_diff = [-1] * len(self.equations)
        self.diff_to_eq = [-1] * len(self.equations)
        self.eq_vars = [list(e.variables) for e in self.equations]
        # a relation computes its outputs and nothing else: a pseudo-equation per output
        self.relation_eqs = []
        for r in system.relations:
            for name in r.outputs:
                self.relation_eqs.append((r, self.index[name]))
        self.assign: dict[int, int] = {}  # variable -> equation (or relation: -1 - k)

    # ---- Pantelides ---------------------------------------------------------------------------

    def neighbours(self, e: int) -> list[int]:
        if e < 0:
            return [self.relation_eqs[-1 - e][1]]
        return [v for v in self.eq_vars[e] if self.var_to_diff[v] == -1]

    def augment(self, root: int):
        """An alternating path from equation `root` to a free highest derivative (the matching
        updated), or the equations and variables it visited in vain."""
        return augment(root, self.neighbours, self.assign)

    def pantelides(self) -> bool:
        """Differentiate until every equation has a highest derivative of its own; False when
        nothing needed it. SpecError where a relation would have to be differentiated, or an
        equation more often than any physical model needs (a singular system)."""
        overdetermined = self._overdetermined()
        if overdetermined:
            self.overdetermined = overdetermined
            return False  # structurally singular as written: the planner says where
        changed = False
        roots = list(range(len(self.equations))) + [-1 - k for k in range(len(self.relation_eqs))]
        for e in roots:  # a greedy start: most equations have a free variable of their own
            for v in self.neighbours(e):
                if v not in self.assign:
                    self.assign[v] = e
                    break
        matched = set(self.assign.values())
        for k in roots:
            if k in matched:
                continue
            i = k
            while True:
                failed = self.augment(i)
                if failed is None:
                    break
                eqs, vars_ = failed
                relations = [e for e in eqs if e < 0]
                if relations:
                    r = self.relation_eqs[-1 - relations[0]][0]
                    raise SpecError(Diagnostic(
                        "error", "index reduction would have to differentiate this relation, "
                        "which has no derivative: its outputs are bound to states by other "
                        "equations", r.span))
                changed = True
                for v in sorted(vars_):
                    self.new_derivative_var(v)
                for e in sorted(set(eqs)):
                    self.differentiate(e)
                for v in sorted(vars_):
                    self.assign[self.var_to_diff[v]] = self.eq_to_diff[self.assign[v]]
                i = self.eq_to_diff[i]
        return changed

    def _overdetermined(self) -> list[FlatEquation]:
        """The equations that bind fewer variables than they are when a variable and its
        derivatives count as one (no differentiation can help them): those a maximum matching
        leaves out, and those their alternating paths reach. Empty for a regular system."""
        base = list(range(len(self.variables)))
        for v in range(len(self.variables)):
            while self.diff_to_var[base[v]] != -1:
                base[v] = self.diff_to_var[base[v]]
        eqs = list(range(len(self.equations))) + [-1 - k for k in range(len(self.relation_eqs))]

        def classes(e):
            if e < 0:
                return [base[self.relation_eqs[-1 - e][1]]]
            return sorted({base[v] for v in self.eq_vars[e]})

        matched = maximum_matching(eqs, classes)
        if len(matched) == len(eqs):
            return []
        owner = {v: e for e, v in matched.items()}
        seen = [e for e in eqs if e not in matched]
        reached, k = set(seen), 0
        while k < len(seen):
            for c in classes(seen[k]):
                e = owner.get(c)
                if e is not None and e not in reached:
                    reached.add(e)
                    seen.append(e)
            k += 1
        out = []
        for e in sorted(reached):
            eq = self.equations[e] if e >= 0 else None
            if eq is not None:
                out.append(eq)
        return out

    def new_derivative_var(self, v: int) -> int:
        if self.var_to_diff[v] != -1:
            return self.var_to_diff[v]
        base = self.variables[v]
        name = der_name(base.name)
        d = self.index.get(name)
        if d is None:
            d = len(self.variables)
            self.index[name] = d
            unit = f"({base.unit})/s" if base.unit else None
            self.variables.append(FlatVar(name, unit, f"time derivative of {base.name}",
                                          base.span))
            self.var_to_diff.append(-1)
            self.diff_to_var.append(-1)
        self.var_to_diff[v], self.diff_to_var[d] = d, v
        return d

    def differentiate(self, e: int) -> int:
        if self.eq_to_diff[e] != -1:
            return self.eq_to_diff[e]
        level, origin = 1, e
        while self.diff_to_eq[origin] != -1:
            origin, level = self.diff_to_eq[origin], level + 1
        eq = self.equations[e]
        if level > MAX_DIFFERENTIATIONS:
            raise SpecError(Diagnostic(
                "error", f"index reduction differentiated this equation {MAX_DIFFERENTIATIONS} "
                "times and the system is still singular: it has no solution for its "
                "derivatives", eq.span))
        template = eq.template.derivative()
        local = dict(zip(eq.template.symbols, eq.names))
        names = tuple(local[s] if s in local else der_name(local[s[4:-1]])
                      for s in template.symbols)
        for name in names:
            if name not in self.index and name.startswith("der("):
                self.new_derivative_var(self.index[name[4:-1]])
        unlinked = FlatEquation(template, names, (), eq.span, eq.origin)
        derived = replace(unlinked, variables=tuple(self.index[unlinked.qualified(u)]
                                                    for u in template.variables))
        d = len(self.equations)
        self.equations.append(derived)
        self.eq_vars.append(list(derived.variables))
        self.eq_to_diff.append(-1)
        self.diff_to_eq.append(e)
        self.eq_to_diff[e] = d
        return d

    # ---- dummy derivatives ------------------------------------------------------------------

    def dummy_derivatives(self) -> set[int]:
        """Level by level from the highest: the differentiated equations of a level are matched
        to derivatives among those of the level; each derivative so chosen is a dummy (an
        algebraic variable), and its own variable is no state."""
        hints = self.system.state_hints

        def lowest(v: int) -> int:
            while self.diff_to_var[v] != -1:
                v = self.diff_to_var[v]
            return v

        inits, written = self.system.inits, set(self.system.states)

        def preference(v: int):
            """Chosen first: derivatives of the variables that differentiation made, then of
            those whose derivative the spec does not write, then of those without an `init` (so
            that the states of the spec stay states); last: those with a `state` hint."""
            base = self.variables[lowest(v)].name
            antiderivative = self.variables[self.diff_to_var[v]].name
            return (antiderivative in hints or base in hints,
                    not antiderivative.startswith("der("), antiderivative in written,
                    base in inits, v)

        dummies: set[int] = set()
        level_eqs = [e for e in range(len(self.equations))
                     if self.diff_to_eq[e] != -1 and self.eq_to_diff[e] == -1]
        level_vars = {v for e in level_eqs for v in self.eq_vars[e]
                      if self.diff_to_var[v] != -1 and self.var_to_diff[v] == -1}
        while level_eqs:
            rank = {v: k for k, v in enumerate(sorted(level_vars, key=preference))}
            chosen = maximum_matching(
                level_eqs, lambda e: sorted((v for v in self.eq_vars[e] if v in rank),
                                            key=rank.__getitem__))
            if len(chosen) < len(level_eqs):
                unmatched = next(e for e in level_eqs if e not in chosen)
                raise SpecError(Diagnostic(
                    "error", "index reduction found no variables that this differentiated "
                    "equation determines: the constraint it writes does not bind the states",
                    self.equations[unmatched].span))
            selected = set(chosen.values())
            dummies |= selected
            level_eqs = [self.diff_to_eq[e] for e in level_eqs
                         if self.diff_to_eq[self.diff_to_eq[e]] != -1]
            level_vars = {self.diff_to_var[v] for v in selected
                          if self.diff_to_var[self.diff_to_var[v]] != -1}
        return dummies

    def reduced(self, dummies: set[int]) -> System:
        names = [v.name for v in self.variables]
        old_states = list(self.system.states)
        candidates = [v for v in range(len(self.variables))
                      if self.var_to_diff[v] != -1 and self.var_to_diff[v] not in dummies]
        states = [s for s in old_states if self.index[s] in set(candidates)]
        states += sorted(names[v] for v in candidates if names[v] not in set(states))
        demoted = [s for s in old_states if s not in set(states)]
        counts: dict[int, int] = {}
        for e in range(len(self.system.equations)):
            n, d = 0, e
            while self.eq_to_diff[d] != -1:
                d, n = self.eq_to_diff[d], n + 1
            if n:
                counts[e] = n
        involved = frozenset(id(self.equations[e]) for e in range(len(self.equations))
                             if self.eq_to_diff[e] != -1 or self.diff_to_eq[e] != -1)
        reduction = Reduction(
            tuple((self.system.equations[e], n) for e, n in sorted(counts.items())),
            tuple(states), tuple(demoted), involved)
        return replace(self.system, variables=self.variables, index=self.index,
                       equations=self.equations, states=states, reduction=reduction)
