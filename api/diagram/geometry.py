"""Coordinates and routes: the layered scheme (layers.py) becomes boxes, ports, junctions and
orthogonal lines at positions, which the SVG and PNG writers only draw.

- Sizes: a box fits its text (a fixed-width font, so widths are exact without measuring) and its
  ports; an expanded box is the drawing of its inside, laid out first with its poles on the sides
  the outer layout chose for them.
- Heights: the nodes of a column stand in their order with gaps; each is pulled towards the
  ports it connects to (a few passes each way), and the column's positions closest to those
  wishes that keep the order and the gaps come from isotonic regression (pool adjacent
  violators): chains of two-poles come out straight.
- Widths: a column is as wide as its widest box; a gap between columns as its vertical tracks
  need. Every vertical piece of a line runs on a track of its own in a gap, every horizontal
  piece at a port's height or at its dummy node's (whose place in the column's order keeps it
  clear of the boxes): no line passes through a box.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from .layers import End, Layered, chains, key_of, layer
from .scheme import Box, Scheme

CHAR = 7.2  # width of a character of the 12 px monospace font
LINE = 15.0  # height of a line of text
PAD = 8.0
PORT_GAP = 18.0  # between two ports on a side
BOX_GAP = 30.0  # between two boxes of a column
SMALL_GAP = 12.0  # between a box and a line's dummy node, or two dummies
TRACK = 8.0  # between two vertical tracks of a gap
MIN_CHANNEL = 40.0
STUB = 4.0  # how far a top or bottom port's line leaves the box before it turns, per port
MARGIN = 12.0
PASSES = 8


@dataclass(frozen=True)
class PortAt:
    id: str
    name: str
    side: str
    x: float
    y: float
    domain: str
    variable: bool
    members: tuple[str, ...]  # what the pole carries: its tooltip


@dataclass(frozen=True)
class BoxAt:
    id: str
    name: str
    type_name: str
    values: tuple[str, ...]
    notes: tuple[str, ...]
    x: float
    y: float
    w: float
    h: float
    ports: tuple[PortAt, ...]
    inner: "Drawing | None" = None


@dataclass(frozen=True)
class JunctionAt:
    id: str
    x: float
    y: float
    domain: str


@dataclass(frozen=True)
class EdgeAt:
    id: str
    source: str  # the id of the port (or junction) it starts on
    target: str
    domain: str
    kind: str
    points: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Drawing:
    """A scheme laid out in its frame, (x, y) its top-left corner."""

    path: str
    name: str
    x: float
    y: float
    w: float
    h: float
    ports: tuple[PortAt, ...]
    boxes: tuple[BoxAt, ...]
    junctions: tuple[JunctionAt, ...]
    edges: tuple[EdgeAt, ...]


def text_width(text: str) -> float:
    return len(text) * CHAR


def lay_out(scheme: Scheme, sides: dict[str, str] | None = None,
            header: tuple[str, ...] | None = None) -> Drawing:
    """The drawing of a scheme; `sides`: where the enclosing drawing put its poles; `header`:
    the lines of text at the top of the frame (default: the component's name)."""
    header = (scheme.name,) if header is None else header
    layered = layer(scheme, sides)
    shapes = {b.name: _shape(b, layered) for b in scheme.boxes}
    heights = {key: (shapes[key[2:]].h if key.startswith("b:") else 0.0)
               for key in layered.column_of}
    offsets = _attach_offsets(layered, shapes)
    reach = {f"b:{name}": (shape.reach("top"), shape.reach("bottom"))
             for name, shape in shapes.items()}
    top = _heights(layered, heights, offsets, reach)
    content = MARGIN + len(header) * LINE + PAD
    lowest = min(top.values(), default=0.0)
    top = {k: v - lowest + content for k, v in top.items()}
    frame_y = _frame_ports(scheme, layered, top, offsets, content)
    bottom = max([top[k] + heights[k] for k in top] + list(frame_y.values()) + [content],
                 default=content)
    return _route(scheme, layered, shapes, top, frame_y, bottom + MARGIN + PAD,
                  max(text_width(t) for t in header) + 2 * PAD)


# ---- sizes -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Shape:
    """A box's size and its ports' places relative to its top-left corner."""

    w: float
    h: float
    ports: dict[str, tuple[str, float, float]]  # name -> (side, dx, dy)
    inner: Drawing | None = None
    stubs: dict[str, float] = field(default_factory=dict)  # top and bottom ports: how far out

    def reach(self, side: str) -> float:
        """How far the lines of the ports of a side (top or bottom) leave the box."""
        return max((s for n, s in self.stubs.items() if self.ports[n][0] == side), default=0.0)


def _shape(box: Box, layered: Layered) -> _Shape:
    sides = {p.name: layered.sides[(box.name, p.name)] for p in box.ports}
    if box.inner is not None:
        inner = lay_out(box.inner, sides, (box.name, box.type_name, *box.notes))
        ports = {p.name: (p.side, p.x, p.y) for p in inner.ports}
        # the variables a signal line joins have no pole inside: at the side's lower end
        extra = [p.name for p in box.ports if p.name not in ports]
        for j, name in enumerate(extra):
            side = sides[name] if sides[name] in ("left", "right") else "right"
            ports[name] = (side, 0.0 if side == "left" else inner.w,
                           inner.h - (len(extra) - j) * PORT_GAP)
        return _Shape(inner.w, inner.h, ports, inner)
    lines = [box.name, box.type_name, *box.values, *box.notes]
    order = layered.port_order
    per_side = {s: sorted((p.name for p in box.ports if sides[p.name] == s),
                          key=lambda n: order.get((box.name, n), -1.0)) for s in
                ("left", "right", "top", "bottom")}
    w = max([text_width(t) for t in lines] + [0.0]) + 2 * PAD
    w = max(w, (max(len(per_side["top"]), len(per_side["bottom"])) + 1) * PORT_GAP)
    h = max(len(lines) * LINE + PAD, (max(len(per_side["left"]), len(per_side["right"])) + 1)
            * PORT_GAP)
    ports = {}
    for side, names in per_side.items():
        for j, name in enumerate(names):
            along = (j + 1) / (len(names) + 1)
            ports[name] = (side, {"left": 0.0, "right": w}.get(side, round(w * along)),
                           {"top": 0.0, "bottom": h}.get(side, round(h * along)))
    return _Shape(w, h, ports, stubs=_stubs(box, layered, ports))


def _stubs(box: Box, layered: Layered, ports) -> dict[str, float]:
    """Each top or bottom port's line turns at its own distance from the box, the one that
    passes over the others farthest out, so that no two of them run on one another."""
    column = layered.column_of[f"b:{box.name}"]
    leaving = {}
    for c in layered.connections:
        for end, channel in ((c.a, c.channels[0]), (c.b, c.channels[-1])):
            if end.box == box.name and ports.get(end.port, ("",))[0] in ("top", "bottom"):
                leaving[end.port] = "left" if channel == column else "right"
    stubs = {}
    for side in ("top", "bottom"):
        for way, sign in (("left", 1), ("right", -1)):
            names = sorted((n for n, w in leaving.items() if w == way and ports[n][0] == side),
                           key=lambda n: sign * ports[n][1])
            stubs.update((n, STUB * (k + 1)) for k, n in enumerate(names))
    return stubs


def _attach_offsets(layered: Layered, shapes: dict[str, _Shape]) -> list[tuple[float, float]]:
    """Per connection, how far below the top of its first and last node it attaches."""
    out = []
    for c in layered.connections:
        out.append(tuple(_offset(end, shapes) for end in (c.a, c.b)))
    return out


def _offset(end: End, shapes: dict[str, _Shape]) -> float:
    if end.is_frame or end.is_junction:
        return 0.0
    shape = shapes[end.box]
    side, _, dy = shape.ports[end.port]
    stub = shape.stubs.get(end.port, 0.0)
    return dy - stub if side == "top" else dy + stub if side == "bottom" else dy


# ---- heights ----------------------------------------------------------------------------------


def _gap(a: str, b: str, reach: dict[str, tuple[float, float]]) -> float:
    """Between a node and the one below it, room for the lines of their bottom and top ports."""
    boxes = a.startswith("b:") + b.startswith("b:")
    base = BOX_GAP if boxes == 2 else SMALL_GAP if boxes == 1 else SMALL_GAP * 0.8
    if boxes == 1 and "j:" in (a[:2], b[:2]):  # a dot close to a box would look like its port
        base = BOX_GAP
    return base + reach.get(a, (0.0, 0.0))[1] + reach.get(b, (0.0, 0.0))[0]


def _heights(layered: Layered, heights: dict[str, float], offsets,
             reach: dict[str, tuple[float, float]]) -> dict[str, float]:
    wishes: dict[str, list[tuple[str, float]]] = {}  # node -> (neighbour, neighbour's offset
    for chain, (first, last) in zip(chains(layered), offsets):  # minus this node's)
        attach = [first] + [0.0] * (len(chain) - 2) + [last]
        for (x, ox), (y, oy) in zip(zip(chain, attach), zip(chain[1:], attach[1:])):
            if x is None or y is None or layered.column_of[x] == layered.column_of[y]:
                continue
            wishes.setdefault(x, []).append((y, oy - ox))
            wishes.setdefault(y, []).append((x, ox - oy))
    top: dict[str, float] = {}
    for column in layered.columns:
        y = 0.0
        for k, key in enumerate(column):
            if k:
                y += heights[column[k - 1]] + _gap(column[k - 1], key, reach)
            top[key] = y
    order = list(range(len(layered.columns)))
    for p in range(PASSES):
        for k in (order if p % 2 == 0 else order[::-1]):
            column = layered.columns[k]
            wanted, weights = [], []
            for key in column:
                seen = [top[n] + d for n, d in wishes.get(key, ())]
                wanted.append(sum(seen) / len(seen) if seen else top[key])
                weights.append(float(len(seen)) or 0.01)
            gaps = [heights[a] + _gap(a, b, reach) for a, b in zip(column, column[1:])]
            for key, y in zip(column, _isotonic(wanted, weights, gaps)):
                top[key] = y
    return {k: round(v, 1) for k, v in top.items()}


def _isotonic(wanted: list[float], weights: list[float], gaps: list[float]) -> list[float]:
    """The y closest (least squares) to `wanted` with y[i+1] >= y[i] + gaps[i]."""
    shift = [0.0]
    for g in gaps:
        shift.append(shift[-1] + g)
    blocks: list[list[float]] = []  # [mean, weight, count]
    for target, w in zip((t - s for t, s in zip(wanted, shift)), weights):
        blocks.append([target, w, 1])
        while len(blocks) > 1 and blocks[-2][0] > blocks[-1][0]:
            m2, w2, n2 = blocks.pop()
            m1, w1, n1 = blocks.pop()
            blocks.append([(m1 * w1 + m2 * w2) / (w1 + w2), w1 + w2, n1 + n2])
    out = []
    for mean, _, n in blocks:
        out.extend([mean] * n)
    return [z + s for z, s in zip(out, shift)]


def _frame_ports(scheme: Scheme, layered: Layered, top: dict[str, float], offsets,
                 content: float) -> dict[str, float]:
    """The heights of the frame's poles: level with what they connect to where they can be."""
    wanted: dict[str, list[float]] = {}
    for c, (first, last) in zip(layered.connections, offsets):
        for me, other, off in ((c.a, c.b, last), (c.b, c.a, first)):
            if me.is_frame:
                node = c.dummies[0 if me is c.a else -1] if c.dummies else \
                    None if other.is_frame else key_of(other)
                here = off if not c.dummies else 0.0
                if node is not None:
                    wanted.setdefault(me.port, []).append(top[node] + here)
    out = {}
    for side in ("left", "right"):
        names = [p.name for p in scheme.ports if layered.frame_sides[p.name] == side]
        wishes = [sum(wanted[n]) / len(wanted[n]) if n in wanted else content for n in names]
        ys = _isotonic(wishes, [1.0] * len(names), [PORT_GAP] * (len(names) - 1))
        lowest = min(ys, default=content)
        ys = [y - lowest + content for y in ys] if lowest < content else ys
        out.update((n, round(y, 1)) for n, y in zip(names, ys))
    return out


# ---- widths and routes ------------------------------------------------------------------------


@dataclass
class _Gaps:
    """The vertical pieces of the lines in each gap between columns, and their tracks."""

    pieces: dict[int, list[tuple[float, float, int, int]]] = field(default_factory=dict)
    tracks: dict[tuple[int, int], int] = field(default_factory=dict)  # (connection, k) -> track
    count: dict[int, int] = field(default_factory=dict)

    def assign(self) -> None:
        for channel, pieces in sorted(self.pieces.items()):
            ends: list[float] = []
            for lo, hi, c, k in sorted(pieces):
                free = next((t for t, end in enumerate(ends) if end + TRACK <= lo), None)
                if free is None:
                    ends.append(hi)
                    free = len(ends) - 1
                ends[free] = hi
                self.tracks[(c, k)] = free
            self.count[channel] = len(ends)

    def width(self, channel: int) -> float:
        return max(MIN_CHANNEL, (self.count.get(channel, 0) + 1) * TRACK)


def _route(scheme: Scheme, layered: Layered, shapes: dict[str, _Shape], top: dict[str, float],
           frame_y: dict[str, float], height: float, least_width: float) -> Drawing:
    widths = [max([shapes[k[2:]].w for k in column if k.startswith("b:")] + [PAD])
              for column in layered.columns]

    def attach_y(end: End) -> float:
        if end.is_frame:
            return frame_y[end.port]
        if end.is_junction:
            return top[end.box]
        return top[key_of(end)] + _offset(end, shapes)

    gaps = _Gaps()
    levels = []
    for n, c in enumerate(layered.connections):
        ys = [attach_y(c.a)] + [top[d] for d in c.dummies] + [attach_y(c.b)]
        levels.append(ys)
        for k, channel in enumerate(c.channels):
            lo, hi = sorted((ys[k], ys[k + 1]))
            if hi > lo:
                gaps.pieces.setdefault(channel, []).append((lo, hi, n, k))
    gaps.assign()
    gap_x, column_x = [], []
    x = 0.0
    for k in range(len(layered.columns) + 1):
        gap_x.append(x)
        x += gaps.width(k)
        if k < len(layered.columns):
            column_x.append(x)
            x += widths[k]
    frame_w = max(x, least_width)

    def track_x(channel: int, n: int, k: int) -> float:
        count = gaps.count.get(channel, 0)
        start = gap_x[channel] + (gaps.width(channel) - (count - 1) * TRACK) / 2
        return start + gaps.tracks.get((n, k), (count - 1) / 2) * TRACK

    boxes = {}
    for b in scheme.boxes:
        key = f"b:{b.name}"
        column = layered.column_of[key]
        shape = shapes[b.name]
        bx = round(column_x[column] + (widths[column] - shape.w) / 2, 1)
        boxes[b.name] = _place(b, shape, bx, top[key], scheme.path)
    prefix = f"{scheme.path}." if scheme.path else ""
    frame_ports = tuple(
        PortAt(prefix + p.name, p.name, layered.frame_sides[p.name],
               0.0 if layered.frame_sides[p.name] == "left" else frame_w, frame_y[p.name],
               p.domain, False, p.members) for p in scheme.ports)
    frame_at = {p.name: p for p in frame_ports}
    junctions = {}
    for key in sorted(k for k in layered.column_of if k.startswith("j:")):
        column = layered.column_of[key]
        net = scheme.nets[int(key[2:])]
        junctions[key] = JunctionAt(f"{prefix}{net.name}", column_x[column] + widths[column] / 2,
                                    top[key], net.domain)

    def lead(end: End, channel: int) -> list[tuple[float, float]]:
        """From the end's port to where it enters its gap."""
        if end.is_frame:
            p = frame_at[end.port]
            return [(p.x, p.y)]
        if end.is_junction:
            j = junctions[end.box]
            column = layered.column_of[end.box]
            edge = column_x[column] if channel == column else column_x[column] + widths[column]
            return [(j.x, j.y), (edge, j.y)]
        box = boxes[end.box]
        port = next(p for p in box.ports if p.name == end.port)
        column = layered.column_of[key_of(end)]
        edge = column_x[column] if channel == column else column_x[column] + widths[column]
        if port.side in ("left", "right"):
            return [(port.x, port.y), (edge, port.y)]
        stub = shapes[end.box].stubs[end.port]
        turn = port.y - stub if port.side == "top" else port.y + stub
        return [(port.x, port.y), (port.x, turn), (edge, turn)]

    def end_id(end: End) -> str:
        if end.is_frame:
            return frame_at[end.port].id
        if end.is_junction:
            return junctions[end.box].id
        return f"{prefix}{end.box}.{end.port}"

    edges = []
    for n, (c, ys) in enumerate(zip(layered.connections, levels)):
        points = lead(c.a, c.channels[0])
        for k, channel in enumerate(c.channels):
            tx = track_x(channel, n, k)
            points += [(tx, ys[k]), (tx, ys[k + 1])]
        points += lead(c.b, c.channels[-1])[::-1]
        net = scheme.nets[c.net]
        edges.append(EdgeAt(f"{prefix}edge{n}", end_id(c.a), end_id(c.b), net.domain, net.kind,
                            _simplified(points)))
    return Drawing(scheme.path, scheme.name, 0.0, 0.0, round(frame_w, 1), round(height, 1),
                   frame_ports, tuple(boxes[b.name] for b in scheme.boxes),
                   tuple(junctions[k] for k in sorted(junctions, key=lambda k: int(k[2:]))),
                   tuple(edges))


def _place(box: Box, shape: _Shape, x: float, y: float, path: str) -> BoxAt:
    box_id = f"{path}.{box.name}" if path else box.name
    ports = tuple(PortAt(f"{box_id}.{p.name}", p.name, shape.ports[p.name][0],
                         round(x + shape.ports[p.name][1], 1), round(y + shape.ports[p.name][2], 1),
                         p.domain, p.variable, p.members) for p in box.ports)
    inner = moved(shape.inner, x, y) if shape.inner is not None else None
    return BoxAt(box_id, box.name, box.type_name, box.values, box.notes, x, y, shape.w, shape.h,
                 ports, inner)


def moved(d: Drawing, dx: float, dy: float) -> Drawing:
    """The drawing shifted by (dx, dy)."""
    def port(p: PortAt) -> PortAt:
        return replace(p, x=round(p.x + dx, 1), y=round(p.y + dy, 1))

    def box(b: BoxAt) -> BoxAt:
        return replace(b, x=round(b.x + dx, 1), y=round(b.y + dy, 1),
                       ports=tuple(port(p) for p in b.ports),
                       inner=moved(b.inner, dx, dy) if b.inner is not None else None)
    return replace(d, x=round(d.x + dx, 1), y=round(d.y + dy, 1),
                   ports=tuple(port(p) for p in d.ports), boxes=tuple(box(b) for b in d.boxes),
                   junctions=tuple(replace(j, x=round(j.x + dx, 1), y=round(j.y + dy, 1))
                                   for j in d.junctions),
                   edges=tuple(replace(e, points=tuple((round(x + dx, 1), round(y + dy, 1))
                                                       for x, y in e.points)) for e in d.edges))


def _simplified(points: list[tuple[float, float]]) -> tuple[tuple[float, float], ...]:
    """Without repeated points and the middle points of straight runs, rounded."""
    out: list[tuple[float, float]] = []
    for x, y in points:
        p = (round(x, 1), round(y, 1))
        if out and out[-1] == p:
            continue
        if len(out) >= 2 and (out[-2][0] == out[-1][0] == p[0] or out[-2][1] == out[-1][1] == p[1]):
            out[-1] = p
            continue
        out.append(p)
    return tuple(out)
