"""The drawing as SVG. Every element that a reader (or a test) may want to find carries a class
and an id: `<g class="instance" id="nf.R1">`, `<rect class="port" id="nf.R1.a">`, `<path
class="edge" data-from="nf.R1.b" data-to="nf.IE1.trunk">`, `<circle class="junction">`. Numbers
are written with one decimal at most and attributes in a fixed order, so that the same drawing
gives the same bytes."""

from __future__ import annotations

from html import escape

from .geometry import LINE, PAD, BoxAt, Drawing, EdgeAt, PortAt, moved

COLOURS = {"electrical": "#1f5fcc", "translational": "#2e8b57", "rotational": "#555555",
           "thermal": "#cc3311", "hydraulic": "#0098a6", "signal": "#7b3fa0",
           "other": "#999999"}
LOOP_FILL, LOOP_EDGE, NOTE = "#ffcc00", "#d08000", "#b05a00"  # the plan's overlay
OUTSIDE = 10.0  # around the frame
LEGEND = 24.0  # the height of the legend's row
PORT = 6.0  # the side of a port's square
# scoped to the picture: an SVG inline in a page (a notebook) must not restyle the page
STYLE = """
.polesynth-scheme text { font-family: monospace; font-size: 12px; fill: #222; }
.polesynth-scheme text.type { font-style: italic; fill: #555; }
.polesynth-scheme text.value { font-size: 10px; fill: #555; }
.polesynth-scheme text.title, .polesynth-scheme text.name { font-weight: bold; }
.polesynth-scheme rect.frame { fill: #fcfcfc; stroke: #888; stroke-width: 1; }
.polesynth-scheme rect.box { fill: #ffffff; stroke: #333; stroke-width: 1.2; }
.polesynth-scheme g.expanded > rect.box { fill: #f4f6fa; stroke-dasharray: 5 3; }
.polesynth-scheme path.edge { fill: none; stroke-width: 1.6; }
.polesynth-scheme path.signal-line { stroke-dasharray: 5 3; }
.polesynth-scheme circle.junction { stroke: none; }
.polesynth-scheme rect.loop { fill: #ffcc00; fill-opacity: 0.12; stroke: #d08000;
    stroke-width: 1.5; stroke-dasharray: 6 3; }
.polesynth-scheme text.step { font-size: 10px; fill: #b05a00; }
.polesynth-scheme text.loop-label { font-size: 10px; fill: #b05a00; font-weight: bold; }
"""


def attr(text: str) -> str:
    """An attribute's value, quoted."""
    return f'"{escape(text)}"'


def number(v: float) -> str:
    text = f"{v:.1f}"
    return text[:-2] if text.endswith(".0") else text


def svg(drawing: Drawing, overlay=None) -> str:
    """The SVG document of a drawing (its frame at the origin), with its legend below and the
    plan's overlay where one is given."""
    d = moved(drawing, OUTSIDE, OUTSIDE)
    width, height, domains, signals = svg_size(d, overlay)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="polesynth-scheme" '
           f'width="{number(width)}" '
           f'height="{number(height)}" viewBox="0 0 {number(width)} {number(height)}">',
           f"<title>{escape(d.name)}</title>", f"<style>{STYLE}</style>",
           f'<g class="scheme" id="scheme" data-component={attr(d.name)}>',
           _rect("frame", d.x, d.y, d.w, d.h),
           _text("title", d.x + PAD, d.y + LINE, d.name)]
    out += _content(d)
    out += [_port(p, "port frame-port") for p in d.ports]
    out.append("</g>")
    if overlay is not None:
        out += overlay.svg(d, d.y + d.h + OUTSIDE)
    out += _legend(domains, signals, OUTSIDE, height - LEGEND / 2 - 4)
    out.append("</svg>")
    return "\n".join(out) + "\n"


def svg_size(d: Drawing, overlay=None) -> tuple[float, float, list[str], bool]:
    """(width, height, domains, whether there are signal lines) of the picture of a drawing
    already moved into place: the frame, the overlay's notes and the legend."""
    domains = sorted(_domains(d), key=list(COLOURS).index)
    signals = _has_signal_lines(d)
    width = max(d.w + 2 * OUTSIDE, _legend_width(domains, signals) + 2 * OUTSIDE)
    height = d.h + 2 * OUTSIDE + LEGEND + (overlay.height() if overlay else 0.0)
    return width, height, domains, signals


def _content(d: Drawing) -> list[str]:
    out = [_edge(e) for e in d.edges]
    out += [f'<circle class="junction" id={attr(j.id)} cx="{number(j.x)}" '
            f'cy="{number(j.y)}" r="3.5" fill="{COLOURS[j.domain]}"/>' for j in d.junctions]
    for b in d.boxes:
        out += _box(b)
    return out


def _box(b: BoxAt) -> list[str]:
    kind = "instance expanded" if b.inner is not None else "instance"
    out = [f'<g class="{kind}" id={attr(b.id)} data-type={attr(b.type_name)}>',
           _rect("box", b.x, b.y, b.w, b.h)]
    y = b.y + LINE
    out.append(_text("name", b.x + PAD, y, b.name))
    out.append(_text("type", b.x + PAD, y + LINE, b.type_name))
    if b.inner is not None:
        for k, note in enumerate(b.notes):
            out.append(_text("step", b.x + PAD, y + (k + 2) * LINE, note))
        out += _content(b.inner)
    else:
        for k, value in enumerate(b.values):
            out.append(_text("value", b.x + PAD, y + (k + 2) * LINE, value))
        for k, note in enumerate(b.notes):
            out.append(_text("step", b.x + PAD, y + (k + 2 + len(b.values)) * LINE, note))
    out += [_port(p, "port variable" if p.variable else "port") for p in b.ports]
    out.append("</g>")
    return out


def _port(p: PortAt, kind: str) -> str:
    carried = "" if p.variable else f" = ({', '.join(p.members)})"
    tip = f"<title>{escape(p.id + carried)}</title>"
    if p.variable:
        return (f'<circle class="{kind}" id={attr(p.id)} data-side="{p.side}" '
                f'cx="{number(p.x)}" cy="{number(p.y)}" r="3" fill="#ffffff" '
                f'stroke="{COLOURS[p.domain]}">{tip}</circle>')
    return (f'<rect class="{kind}" id={attr(p.id)} data-side="{p.side}" '
            f'x="{number(p.x - PORT / 2)}" y="{number(p.y - PORT / 2)}" width="{number(PORT)}" '
            f'height="{number(PORT)}" fill="{COLOURS[p.domain]}">{tip}</rect>')


def _edge(e: EdgeAt) -> str:
    path = " ".join(("M" if k == 0 else "L") + f"{number(x)},{number(y)}"
                    for k, (x, y) in enumerate(e.points))
    kind = "edge signal-line" if e.kind == "signal" else "edge"
    return (f'<path class="{kind}" id={attr(e.id)} data-from={attr(e.source)} '
            f'data-to={attr(e.target)} data-domain="{e.domain}" data-kind="{e.kind}" '
            f'stroke="{COLOURS[e.domain]}" d="{path}"/>')


def _rect(kind: str, x: float, y: float, w: float, h: float) -> str:
    return (f'<rect class="{kind}" x="{number(x)}" y="{number(y)}" width="{number(w)}" '
            f'height="{number(h)}"/>')


def _text(kind: str, x: float, y: float, text: str) -> str:
    return f'<text class="{kind}" x="{number(x)}" y="{number(y - 3)}">{escape(text)}</text>'


def _domains(d: Drawing) -> set[str]:
    """The domains of the poles and lines drawn (a signal line has its own entry)."""
    found = {e.domain for e in d.edges if e.kind != "signal"} | {p.domain for p in d.ports}
    for b in d.boxes:
        found |= {p.domain for p in b.ports if not p.variable}
        if b.inner is not None:
            found |= _domains(b.inner)
    return found


def _has_signal_lines(d: Drawing) -> bool:
    return any(e.kind == "signal" for e in d.edges) or any(
        b.inner is not None and _has_signal_lines(b.inner) for b in d.boxes)


def legend_items(domains: list[str], signals: bool) -> list[tuple[str, str, bool]]:
    """(label, colour, dashed) of each entry of the legend."""
    items = [(domain, COLOURS[domain], False) for domain in domains]
    if signals:
        items.append(("signal by an equation", COLOURS["signal"], True))
    return items


def _legend_width(domains: list[str], signals: bool) -> float:
    return sum(30 + 7.2 * len(label) + 16 for label, _, _ in legend_items(domains, signals))


def _legend(domains: list[str], signals: bool, x: float, y: float) -> list[str]:
    out = ['<g class="legend">']
    for label, colour, dashed in legend_items(domains, signals):
        dash = ' stroke-dasharray="5 3"' if dashed else ""
        out.append(f'<path d="M{number(x)},{number(y)} L{number(x + 24)},{number(y)}" '
                   f'stroke="{colour}" stroke-width="2.5"{dash}/>')
        out.append(f'<text x="{number(x + 30)}" y="{number(y + 4)}">{escape(label)}</text>')
        x += 30 + 7.2 * len(label) + 16
    out.append("</g>")
    return out
