"""Tearing: pick few iteration variables for a block of simultaneous equations so that, given
them, the rest of the block is a sequence of explicit assignments.

The greedy scheme of Modelica compilers (after Cellier): chain through the block while some
equation has one unknown left that it can be solved for explicitly; when stuck, tear the variable
that unlocks the most explicit equations, preferring `tear` hints and variables with an `init`.
The equations that no assignment used are the residuals; there are as many as tear variables.
"""

from __future__ import annotations

from collections import deque


def tear_block(equations, variables, eq_vars, solvable, var_names, hints, has_init):
    """
    equations: ids of the block's equations; variables: ids of its unknowns.
    eq_vars(e) -> the variable ids of equation e; solvable(e, v) -> bool (explicitly).
    Returns (assignments [(e, v)], tears [v], residuals [e]).
    """
    unknown = set(variables)
    eqs_of = {v: [] for v in variables}
    count = {}
    for e in equations:
        inside = [v for v in eq_vars(e) if v in unknown]
        count[e] = len(inside)
        for v in inside:
            eqs_of[v].append(e)
    used: set[int] = set()
    assignments: list[tuple[int, int]] = []
    tears: list[int] = []
    queue = deque(sorted(e for e in equations if count[e] == 1))

    def the_unknown(e):
        for v in eq_vars(e):
            if v in unknown:
                return v
        return None

    def settle(v):
        unknown.discard(v)
        for e in eqs_of[v]:
            count[e] -= 1
            if count[e] == 1 and e not in used:
                queue.append(e)

    while unknown:
        while queue:
            e = queue.popleft()
            if e in used or count[e] != 1:
                continue
            v = the_unknown(e)
            if v is None or not solvable(e, v):
                continue
            used.add(e)
            assignments.append((e, v))
            settle(v)
        if not unknown:
            break
        v = _best_tear(unknown, eqs_of, count, used, eq_vars, solvable, var_names, hints,
                       has_init)
        tears.append(v)
        settle(v)
    residuals = sorted(e for e in equations if e not in used)
    return assignments, tears, residuals


def _best_tear(unknown, eqs_of, count, used, eq_vars, solvable, var_names, hints, has_init):
    def score(v):
        unlocked = 0
        for e in eqs_of[v]:
            if e in used or count[e] != 2:
                continue
            other = next((w for w in eq_vars(e) if w in unknown and w != v), None)
            if other is not None and solvable(e, other):
                unlocked += 1
        occurrences = sum(1 for e in eqs_of[v] if e not in used)
        name = var_names[v]
        return (name in hints, unlocked > 0, name in has_init, unlocked, occurrences, _neg(name))

    return max(sorted(unknown), key=score)


class _neg:
    """Orders names in reverse, so that `max` prefers the alphabetically first on a tie."""

    __slots__ = ("name",)

    def __init__(self, name):
        self.name = name

    def __lt__(self, other):
        return self.name > other.name

    def __eq__(self, other):
        return self.name == other.name
