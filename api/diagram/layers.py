"""The layered (Sugiyama) part of the layout: which column each box goes to, on which side each
port is, and in what order the boxes stand in a column; no coordinates yet.

1. Direction. A connection runs from a port on the right towards one on the left: the `at` hints
   say so, else the pole order does (a box's first poles lean left, its last right, as a
   two-pole's `a`/`b` or `p`/`n`). Where both ends lean the same way, the one that leans less
   firmly gives way (a tee's branch to a resistor's `b`); where they lean alike, the
   connection runs from the instance declared first. A signal runs from the variable read to
   the variable it gives a value (`valve.z = sv.z;`: from `sv` to `valve`).
   A connection set of more than two poles is a junction node of its own.
2. Layers: cycles broken by depth-first search (back edges reversed), then the longest path from
   the sources; a source is pulled right next to its first successor.
3. Sides: a port without a hint goes to the side where the other ends of its connection are.
4. Long edges: a connection passes every column between its ends through a dummy node there, so
   that it is routed between the boxes, never through one.
5. Order: barycentre sweeps, left to right and back, ties kept in the previous order.

Everything is ordered by the spec's order and by index, never by a hash: the same scheme gives
the same layers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .scheme import Box, Scheme

SWEEPS = 6  # barycentre passes each way: more rarely remove another crossing


@dataclass(frozen=True)
class End:
    """One end of a connection: a box's port, a junction (`box` is the junction's key, `port`
    empty) or a pole of the frame (`box` empty)."""

    box: str
    port: str

    @property
    def is_frame(self) -> bool:
        return not self.box

    @property
    def is_junction(self) -> bool:
        return self.box.startswith("j:")


@dataclass
class Connection:
    a: End
    b: End
    net: int  # index in the scheme's nets
    dummies: list[str] = field(default_factory=list)  # the nodes it passes, from a to b
    channels: list[int] = field(default_factory=list)  # the gaps it runs in, one more


@dataclass
class Layered:
    columns: list[list[str]]  # node keys (`b:R1`, `j:3`, `d:7:0`) in order, column by column
    column_of: dict[str, int]
    sides: dict[tuple[str, str], str]  # (box, port) -> side
    frame_sides: dict[str, str]  # own pole -> left or right
    connections: list[Connection]
    # (box, port) -> the place in its column of the node its line goes to next: the ports of
    # a side stand in this order, so that their lines do not cross on leaving
    port_order: dict[tuple[str, str], float] = field(default_factory=dict)

    def channel(self, end: End, toward: int) -> int:
        """The gap between columns an end reaches: gap k lies left of column k; `toward` is
        the gap of the other end, for the ends that may leave either way."""
        if end.is_frame:
            return 0 if self.frame_sides[end.port] == "left" else len(self.columns)
        column = self.column_of[key_of(end)]
        side = "junction" if end.is_junction else self.sides[(end.box, end.port)]
        if side == "left":
            return column
        if side == "right":
            return column + 1
        return column if toward <= column else column + 1


def key_of(end: End) -> str:
    """The node of an end: its box's (`b:R1`) or the junction's."""
    return end.box if end.is_junction else f"b:{end.box}"


def lean(box: Box, port: str) -> int:
    """Where a port leans, and how firmly: negative left, positive right, 0 neither (a box's
    only pole, a top or bottom). A hint is firmest (3), then the order of a two-pole's poles
    (2), then that of more poles (1: a tee's three are alike, any may be its inlet)."""
    found = box.port(port)
    if found.side:
        return {"left": -3, "right": 3}.get(found.side, 0)
    poles = [p for p in box.ports if not p.variable]
    if found.variable or len(poles) < 2:
        return 0
    firmness = 2 if len(poles) == 2 else 1
    return -firmness if poles.index(found) < len(poles) / 2 else firmness


def frame_sides(scheme: Scheme, given: dict[str, str] | None) -> dict[str, str]:
    """The frame's poles: as the enclosing diagram drew them, else by hint (top counts as left,
    bottom as right), else the first half left."""
    out = {}
    for k, port in enumerate(scheme.ports):
        if given and port.name in given:
            out[port.name] = given[port.name]
        elif port.side:
            out[port.name] = "left" if port.side in ("left", "top") else "right"
        else:
            out[port.name] = "left" if k < len(scheme.ports) / 2 else "right"
    return out


def layer(scheme: Scheme, given_frame: dict[str, str] | None = None) -> Layered:
    boxes = {b.name: b for b in scheme.boxes}
    rank = {f"b:{b.name}": k for k, b in enumerate(scheme.boxes)}
    connections: list[Connection] = []
    arcs: list[tuple[str, str]] = []

    def weight(end: End) -> int:
        return lean(boxes[end.box], end.port)

    for n, net in enumerate(scheme.nets):
        ends = [End(box, port) for box, port in net.ends]
        inner = [e for e in ends if not e.is_frame]
        if len(ends) > 2:
            junction = f"j:{n}"
            rank[junction] = len(rank)
            ordered = inner if net.kind == "signal" else \
                sorted(inner, key=lambda e: (-weight(e), rank[key_of(e)]))
            for k, e in enumerate(ordered):
                w = weight(e)
                before = w > 0 or (w == 0 and k == 0 and all(weight(o) == 0 for o in ordered))
                arcs.append((key_of(e), junction) if before else (junction, key_of(e)))
            connections.extend(Connection(e, End(junction, ""), n) for e in ends)
            continue
        if len(inner) == 2:
            a, b = inner  # a signal runs from its first end, the variable read, to its second
            if net.kind != "signal" and \
                    (weight(a), -rank[key_of(a)]) < (weight(b), -rank[key_of(b)]):
                a, b = b, a
            if a.box != b.box:
                arcs.append((key_of(a), key_of(b)))
        if len(ends) == 2:
            connections.append(Connection(ends[0], ends[1], n))
    column_of = _columns(list(rank), arcs)
    frames = frame_sides(scheme, given_frame)
    sides = _sides(scheme, connections, column_of, frames)
    count = max(column_of.values(), default=-1) + 1
    layered = Layered([[] for _ in range(count)], column_of, sides, frames, connections)
    _add_dummies(layered)
    for key in sorted(column_of, key=lambda k: (column_of[k], _node_rank(k, rank))):
        layered.columns[column_of[key]].append(key)
    _order(layered)
    _order_ports(layered)
    return layered


def _node_rank(key: str, rank: dict[str, int]) -> tuple:
    if key.startswith("d:"):
        _, connection, k = key.split(":")
        return (1, int(connection), int(k))
    return (0, rank[key], 0)


def _columns(nodes: list[str], arcs: list[tuple[str, str]]) -> dict[str, int]:
    succ: dict[str, list[str]] = {n: [] for n in nodes}
    for a, b in arcs:
        if b not in succ[a]:
            succ[a].append(b)
    # depth-first, iteratively: a back edge (to a node on the stack) closes a cycle: reversed
    state: dict[str, int] = {}
    kept: dict[str, list[str]] = {n: [] for n in nodes}
    for root in nodes:
        if root in state:
            continue
        state[root] = 1
        stack = [(root, iter(succ[root]))]
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[node] = 2
                stack.pop()
            elif state.get(nxt) == 1:
                kept[nxt].append(node)
            else:
                kept[node].append(nxt)
                if nxt not in state:
                    state[nxt] = 1
                    stack.append((nxt, iter(succ[nxt])))
    preds: dict[str, list[str]] = {n: [] for n in nodes}
    for a in nodes:
        for b in kept[a]:
            if a not in preds[b]:
                preds[b].append(a)
    column: dict[str, int] = {}
    for node in _topological(nodes, kept, preds):
        column[node] = max((column[p] + 1 for p in preds[node]), default=0)
    for node in reversed(_topological(nodes, kept, preds)):
        if not preds[node] and kept[node]:
            column[node] = min(column[s] for s in kept[node]) - 1
    return column


def _topological(nodes, succ, preds) -> list[str]:
    waiting = {n: len(set(preds[n])) for n in nodes}
    ready = [n for n in nodes if waiting[n] == 0]
    out = []
    while ready:
        node = ready.pop(0)
        out.append(node)
        for s in dict.fromkeys(succ[node]):
            waiting[s] -= 1
            if waiting[s] == 0:
                ready.append(s)
    return out


def _sides(scheme: Scheme, connections: list[Connection], column_of: dict[str, int],
           frames: dict[str, str]) -> dict[tuple[str, str], str]:
    last = max(column_of.values(), default=0) + 1

    def where(end: End) -> float:
        if end.is_frame:
            return -1 if frames[end.port] == "left" else last
        return column_of[key_of(end)]

    others: dict[tuple[str, str], list[float]] = {}
    for c in connections:
        for me, other in ((c.a, c.b), (c.b, c.a)):
            if not me.is_frame and not me.is_junction:
                others.setdefault((me.box, me.port), []).append(where(other))
    sides = {}
    for box in scheme.boxes:
        here = column_of[f"b:{box.name}"]
        for port in box.ports:
            if port.side and box.inner is not None:  # its inside has poles left and right only
                sides[(box.name, port.name)] = "left" if port.side in ("left", "top") else "right"
                continue
            if port.side:
                sides[(box.name, port.name)] = port.side
                continue
            seen = others.get((box.name, port.name), [])
            mean = sum(seen) / len(seen) if seen else here
            if mean != here:
                sides[(box.name, port.name)] = "left" if mean < here else "right"
            else:
                sides[(box.name, port.name)] = "left" if lean(box, port.name) < 0 else "right"
    return sides


def _add_dummies(layered: Layered) -> None:
    for k, c in enumerate(layered.connections):
        start = layered.channel(c.a, 0)
        end = layered.channel(c.b, start)
        start = layered.channel(c.a, end)
        step = 1 if end >= start else -1
        crossed = range(start, end) if step == 1 else range(start - 1, end - 1, -1)
        for j, column in enumerate(crossed):
            key = f"d:{k}:{j}"
            layered.column_of[key] = column
            c.dummies.append(key)
        c.channels = list(range(start, end + step, step))


def chains(layered: Layered) -> list[list[str | None]]:
    """Per connection, the nodes it passes from end to end (None for a pole of the frame)."""
    return [[None if c.a.is_frame else key_of(c.a)] + c.dummies
            + [None if c.b.is_frame else key_of(c.b)] for c in layered.connections]


def _neighbours(layered: Layered) -> dict[str, list[str]]:
    near: dict[str, list[str]] = {}
    for chain in chains(layered):
        for x, y in zip(chain, chain[1:]):
            if x is not None and y is not None:
                near.setdefault(x, []).append(y)
                near.setdefault(y, []).append(x)
    return near


def _order_ports(layered: Layered) -> None:
    position = {key: i for column in layered.columns for i, key in enumerate(column)}
    for chain, c in zip(chains(layered), layered.connections):
        for end, nxt in ((c.a, chain[1]), (c.b, chain[-2])):
            if not end.is_frame and not end.is_junction and nxt is not None:
                layered.port_order[(end.box, end.port)] = position[nxt]


def _order(layered: Layered) -> None:
    near = _neighbours(layered)
    columns = layered.columns
    position = {key: i for column in columns for i, key in enumerate(column)}
    for sweep in range(2 * SWEEPS):
        forward = sweep % 2 == 0
        indices = range(1, len(columns)) if forward else range(len(columns) - 2, -1, -1)
        for k in indices:
            reference = k - 1 if forward else k + 1

            def centre(key: str, i: int) -> float:
                seen = [position[n] for n in near.get(key, ())
                        if layered.column_of[n] == reference]
                return sum(seen) / len(seen) if seen else i

            scored = [(centre(key, i), i, key) for i, key in enumerate(columns[k])]
            columns[k] = [key for _, _, key in sorted(scored)]
            position.update((key, i) for i, key in enumerate(columns[k]))
