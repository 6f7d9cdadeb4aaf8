"""The scheme of a component, as a diagram draws it: its instances with their poles, its own
poles, and what joins them, read from the compiler's elaborated component (the `Variant`).

What joins poles is what the compiler joins: the connection sets of `connect` (merged where they
share a pole, compiler/flat/connections.py) and v1's equalities of two poles (`tm.nf = nf.tm;`,
which the compiler turns into one equation a member). An equation that gives a variable of an
instance its value from variables of another (`valve.z = sv.z;`, `gain.u = sensor.T - 273;`)
is drawn too, as a signal line between variable ports: blocks and v1 models pass signals that
way. Nothing here is laid out; names are the component's own, concrete ones (`s[3]`,
`s[3].a`).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..compiler.diagnostics import Reporter, did_you_mean, error
from ..compiler.flat.connections import dimension_of, join
from ..compiler.flat.elaborate import Variant, root_variant
from ..compiler.front import syntax as ast
from ..compiler.front.units import UNITS, dimension_of_text

# the domain of a pole with a flow member, by that member's dimension
_FLOW_DOMAINS = ((UNITS["A"], "electrical"), (UNITS["N"], "translational"),
                 (UNITS["J"], "rotational"), (UNITS["W"], "thermal"),
                 (dimension_of_text("m^3/s"), "hydraulic"), (dimension_of_text("kg/s"),
                                                             "hydraulic"))
_MEMBER_DOMAINS = _FLOW_DOMAINS + tuple((dimension_of_text(unit), domain) for unit, domain in (
    ("V", "electrical"), ("m", "translational"), ("m/s", "translational"), ("N*m", "rotational"),
    ("1/s", "rotational"), ("K", "thermal"), ("Pa", "hydraulic")))
MAX_VALUES = 3  # parameter values written in a box: the first ones given to the instance


@dataclass(frozen=True)
class Port:
    name: str  # the pole's (or, for a signal line, the variable's) name
    side: str  # its `at` hint, or "" where the pole says none
    domain: str
    members: tuple[str, ...]  # what it carries, `flow q` for a flow member
    variable: bool = False  # a variable that an equation joins, not a pole


@dataclass(frozen=True)
class Box:
    name: str  # as in its component: `R1`, `s[3]`
    type_name: str
    values: tuple[str, ...]  # `R = 1000`, the values the instance gives
    ports: tuple[Port, ...]
    inner: "Scheme | None" = None  # its own scheme, drawn inside the box when expanded
    notes: tuple[str, ...] = ()  # what the plan says of it (overlay.py)

    def port(self, name: str) -> Port:
        return next(p for p in self.ports if p.name == name)


@dataclass(frozen=True)
class Net:
    """Ports joined into one: `ends` are (instance, port), instance "" for the component's own
    pole. `kind` says how: `connect`, `equal` (v1's pole equality) or `signal` (two variables)."""

    ends: tuple[tuple[str, str], ...]
    kind: str
    domain: str

    @property
    def name(self) -> str:
        return "+".join(_dotted(end) for end in self.ends)


@dataclass(frozen=True)
class Scheme:
    name: str  # the component's qualified name
    path: str  # the instance path from the drawn root ("" for the root, `nf`, `sv.nf`)
    ports: tuple[Port, ...]  # the component's own poles, on the frame
    boxes: tuple[Box, ...]
    nets: tuple[Net, ...]


def scheme_of(program, ctype, depth: int = 1, expand=()) -> Scheme:
    """The scheme of a component: `depth` levels of instances (1: only its own; 2: theirs drawn
    inside them too), and the instances of `expand` (paths: `nf`, `sv.nf`) drawn inside at any
    depth; SpecError where `expand` names no instance."""
    variant = root_variant(program, ctype)
    wanted = set()
    for path in expand:
        _check_instance_path(variant, path)
        parts = path.split(".")
        wanted.update(".".join(parts[:k]) for k in range(1, len(parts) + 1))
    return _scheme(program, variant, ctype.name, "", depth, frozenset(wanted))


def _check_instance_path(variant: Variant, path: str) -> None:
    inner = variant
    walked = []
    for part in path.split("."):
        element = inner.instances.get(part)
        if element is None:
            where = f"`{'.'.join(walked)}` ({inner.ctype.name})" if walked else \
                f"`{variant.ctype.name}`"
            raise error(f"--expand {path}: {where} has no instance named `{part}`"
                        + did_you_mean(part, inner.instances))
        walked.append(part)
        inner = element.variant


def _scheme(program, variant: Variant, name: str, path: str, depth: int,
            expand: frozenset[str]) -> Scheme:
    links = _signal_links(variant)
    variables: dict[str, list[str]] = {}
    for a, b in links:
        for end in (a, b):
            inst, var = end.split(".", 1)
            if var not in variables.setdefault(inst, []):
                variables[inst].append(var)
    boxes = []
    for inst, element in variant.instances.items():
        inner_path = f"{path}.{inst}" if path else inst
        inner = None
        if (depth > 1 or inner_path in expand) and element.variant.instances:
            inner = _scheme(program, element.variant, element.variant.ctype.name, inner_path,
                            depth - 1, expand)
        ports = [_port(program, element.variant, n, p) for n, p in element.variant.poles.items()]
        ports += [Port(v, "", "signal", (v,), True) for v in variables.get(inst, ())]
        boxes.append(Box(inst, element.variant.ctype.name.rpartition(".")[2],
                         _values(element.decl), tuple(ports), inner))
    own = tuple(_port(program, variant, n, p) for n, p in variant.poles.items())
    return Scheme(name, path, own, tuple(boxes), _nets(program, variant, boxes, own, links))


def _values(decl: ast.Instance) -> tuple[str, ...]:
    shown = [f"{m.target.dotted} = {ast.text_of(m.value)}" for m in decl.modifiers[:MAX_VALUES]]
    if len(decl.modifiers) > MAX_VALUES:
        shown[-1] += ", ..."
    return tuple(shown)


def _port(program, variant: Variant, name: str, pole) -> Port:
    members = tuple(("flow " if flow else "") + m for m, flow in zip(pole.members, pole.flows))
    return Port(name, pole.decl.side, _domain(program, variant, pole), members)


def _domain(program, variant: Variant, pole) -> str:
    """By the dimension of the pole's flow member; a v1 pole, which has none, by the members
    whose dimension belongs to one domain only: `(p, q)` of Pa and m^3/s is hydraulic,
    `(th1, Thd)` of rad and N*m rotational, a bundle of several domains a signal."""
    flows = [m for m, flow in zip(pole.members, pole.flows) if flow]
    if flows:
        dim = dimension_of(variant, program, flows[0])
        return next((domain for known, domain in _FLOW_DOMAINS if known == dim), "other")
    found = {domain for m in pole.members
             for known, domain in _MEMBER_DOMAINS if known == dimension_of(variant, program, m)}
    return found.pop() if len(found) == 1 else "signal"


def _signal_links(variant: Variant) -> list[tuple[str, str]]:
    """(source, target) of the equations that pass a signal from instance to instance: an
    equation whose left side is a variable of an instance (`valve.z`, `gain.u`) gets it from
    each variable of another instance that its right side reads (`valve.z = sv.z;`,
    `controller.u = resistor.T - 273.15;`), the way blocks and v1 models are joined."""
    links = []
    for eq, _, _ in variant.equations:
        target = _instance_variable(variant, eq.lhs)
        if target is None:
            continue
        stack = [eq.rhs]
        while stack:
            node = stack.pop()
            stack.extend(reversed(ast.children(node)))
            source = _instance_variable(variant, node)
            if source is not None and source.split(".")[0] != target.split(".")[0] \
                    and (source, target) not in links:
                links.append((source, target))
    return links


def _instance_variable(variant: Variant, e) -> str | None:
    """`a.x` where `e` names a variable (not a pole) of the instance `a`, else None."""
    if not isinstance(e, ast.Path) or len(e.parts) != 2:
        return None
    inst, var = e.parts
    element = variant.instances.get(inst)
    if element is None or var not in element.variant.vars or variant.pole(e.dotted):
        return None
    return e.dotted


def _nets(program, variant: Variant, boxes: list[Box], own: tuple[Port, ...],
          links: list[tuple[str, str]]) -> tuple[Net, ...]:
    """The connection sets, with v1's pole equalities merged in where they share a pole."""
    parent: dict[str, str] = {}
    kinds: dict[str, str] = {}

    def find(a: str) -> str:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    def unite(names: list[str], kind: str) -> None:
        for n in names:
            if n not in parent:
                parent[n] = n
                kinds[n] = kind
        for other in names[1:]:
            a, b = find(names[0]), find(other)
            if a != b:
                parent[b] = a
                if kinds[b] == "connect":
                    kinds[a] = "connect"

    for joined in join(variant, program, _Quiet()).sets:
        unite(list(joined.poles), "connect")
    for eq, _, _ in variant.equations:
        sides = [s.dotted for s in (eq.lhs, eq.rhs) if isinstance(s, ast.Path)]
        if len(sides) == 2 and all(variant.pole(s) is not None for s in sides):
            unite(sides, "equal")
    for a, b in links:
        unite([a, b], "signal")

    members: dict[str, list[str]] = {}
    for name in parent:  # in first-joined order: the spec's order
        members.setdefault(find(name), []).append(name)
    ports = {("", p.name): p for p in own}
    ports.update({(b.name, p.name): p for b in boxes for p in b.ports})
    nets = []
    for root, names in members.items():
        ends = tuple(_end(variant, n) for n in names)
        domains = sorted({ports[e].domain for e in ends if e in ports})
        nets.append(Net(ends, kinds[root], domains[0] if len(domains) == 1 else "other"))
    return tuple(nets)


def _end(variant: Variant, name: str) -> tuple[str, str]:
    if name in variant.poles:
        return "", name
    inst, _, pole = name.partition(".")
    return inst, pole


def _dotted(end: tuple[str, str]) -> str:
    return f"{end[0]}.{end[1]}" if end[0] else end[1]


class _Quiet(Reporter):
    """The connections' errors are the compiler's to report (`check`); a diagram draws what is
    written."""

    def error(self, message, span=None, notes=()) -> None:
        pass
