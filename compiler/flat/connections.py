"""Connection sets: `connect(a, b, ...)` statements of one component become equations.

In a set, the across members (potential, pressure, velocity) of all its poles are equal and
each flow member (current, volume flow, force) sums to zero, counted positive into the
component whose pole it is. Seen from inside a component, its own poles' flows enter from
outside, so they take the opposite sign (as in Modelica). Sets that share a pole merge. A flow
pole of an instance that no `connect` reaches carries no flow; so does every flow pole of the
component that is run, which has nothing outside.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import Reporter, Span
from .elaborate import PoleElement, Variant
from ..front.units import describe


@dataclass(frozen=True)
class ConnectionSet:
    poles: tuple[str, ...]  # concrete pole names, as written in the component
    span: Span  # the first `connect` that joins them

    @property
    def text(self) -> str:
        return f"connect({', '.join(self.poles)})"


@dataclass(frozen=True)
class Joined:
    """What a component's connections say, in its own (concrete, local) names."""

    sets: tuple[ConnectionSet, ...]
    equal: tuple[tuple[str, str, ConnectionSet], ...]  # across members: a = b
    sums: tuple[tuple[tuple[tuple[int, str], ...], ConnectionSet], ...]  # sum of sign*flow = 0
    unconnected: tuple[tuple[str, PoleElement, Span], ...]  # instance flow poles, set to 0


def join(variant: Variant, program, reporter: Reporter) -> Joined:
    parent: dict[str, str] = {}

    def find(a: str) -> str:
        root = a
        while parent[root] != root:
            root = parent[root]
        while parent[a] != root:  # path halving keeps long chains of sets cheap
            parent[a], a = root, parent[a]
        return root

    first_span: dict[str, Span] = {}
    order: list[str] = []
    for stmt in variant.connects:
        names = [p.dotted for p in stmt.poles if variant.pole(p.dotted) is not None]
        for name in names:
            if name not in parent:
                parent[name] = name
                order.append(name)
                first_span[name] = stmt.span
        for other in names[1:]:
            a, b = find(names[0]), find(other)
            if a != b:
                parent[b] = a

    members: dict[str, list[str]] = {}
    for name in order:
        members.setdefault(find(name), []).append(name)

    sets, equal, sums = [], [], []
    for root, poles in members.items():
        joined = ConnectionSet(tuple(poles), first_span[poles[0]])
        sets.append(joined)
        resolved = [(name, *variant.pole(name)) for name in poles]
        if not _compatible(resolved, joined, variant, program, reporter):
            continue
        first_name, first_prefix, first_pole = resolved[0]
        for k, member in enumerate(first_pole.members):
            if first_pole.flows[k]:
                terms = tuple((-1 if name in variant.poles else 1, prefix + pole.members[k])
                              for name, prefix, pole in resolved)
                sums.append((terms, joined))
            else:
                for name, prefix, pole in resolved[1:]:
                    equal.append((first_prefix + member, prefix + pole.members[k], joined))

    unconnected = []
    for inst, element in variant.instances.items():
        for pole_name, pole in element.variant.poles.items():
            name = f"{inst}.{pole_name}"
            if pole.has_flow and name not in parent:
                unconnected.append((name, pole, element.decl.span))
    return Joined(tuple(sets), tuple(equal), tuple(sums), tuple(unconnected))


def _compatible(resolved, joined: ConnectionSet, variant: Variant, program,
                reporter: Reporter) -> bool:
    """The poles of a set have the same length, flows at the same places, and members of one
    dimension at each place (where both have a unit)."""
    first_name, first_prefix, first = resolved[0]
    ok = True
    for name, prefix, pole in resolved[1:]:
        if len(pole.members) != len(first.members) or pole.flows != first.flows:
            reporter.error(
                f"`{first_name}` and `{name}` cannot be connected: their members differ in "
                "number or in which are `flow`", joined.span,
                notes=[(f"`{first_name}` is declared here", first.decl.span),
                       (f"`{name}` is declared here", pole.decl.span)])
            ok = False
            continue
        for k in range(len(first.members)):
            a = dimension_of(variant, program, first_prefix + first.members[k])
            b = dimension_of(variant, program, prefix + pole.members[k])
            if a is not None and b is not None and a != b:
                reporter.error(
                    f"`{first_name}` and `{name}` cannot be connected: member {k + 1} is "
                    f"`{describe(a)}` in one and `{describe(b)}` in the other", joined.span,
                    notes=[(f"`{first_name}` is declared here", first.decl.span),
                           (f"`{name}` is declared here", pole.decl.span)])
                ok = False
                break
    return ok


def dimension_of(variant: Variant, program, name: str):
    """The dimension of the variable `name` (dotted through instances) of `variant`, or None."""
    *instances, var = name.split(".")
    for inst in instances:
        element = variant.instances.get(inst)
        if element is None:
            return None
        variant = element.variant
    decl = variant.vars.get(var)
    return program.dim(decl) if decl is not None else None
