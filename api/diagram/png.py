"""The drawing as PNG, by matplotlib from the same geometry as the SVG (no system program). One
unit of the drawing is one pixel at `DPI`."""

from __future__ import annotations

from .geometry import LINE, PAD, BoxAt, Drawing, moved
from .svg import COLOURS, NOTE, LEGEND, OUTSIDE, PORT, legend_items, svg_size

DPI = 100
SCALE = 2  # pixels of the PNG per unit of the drawing: sharp text


def png(drawing: Drawing, path: str, overlay=None, axes=None) -> None:
    """Write the drawing to `path` as PNG; or, with `axes` (a matplotlib Axes), draw it there."""
    d = moved(drawing, OUTSIDE, OUTSIDE)
    width, height, domains, signals = svg_size(d, overlay)
    if axes is None:
        # deferred: matplotlib takes a third of a second to import, which an SVG does not need
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.figure import Figure
        figure = Figure(figsize=(width * SCALE / DPI, height * SCALE / DPI), dpi=DPI)
        ax = figure.add_axes((0, 0, 1, 1))
    else:
        figure, ax = None, axes
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.set_aspect("equal")
    ax.set_axis_off()
    points = 12 * 72 / DPI * (SCALE if figure is not None else _scale(ax, width, height))
    painter = _Painter(ax, points)
    painter.rect(d.x, d.y, d.w, d.h, "#fcfcfc", "#888888")
    painter.text(d.x + PAD, d.y + LINE - 3, d.name, bold=True)
    painter.content(d)
    for p in d.ports:
        painter.port(p)
    if overlay is not None:
        overlay.paint(painter, d, d.y + d.h + OUTSIDE)
    x, y = OUTSIDE, height - LEGEND / 2 - 4
    for label, colour, dashed in legend_items(domains, signals):
        ax.plot([x, x + 24], [y, y], color=colour, linewidth=2.5 * points / 9,
                linestyle="--" if dashed else "-")
        painter.text(x + 30, y + 4, label)
        x += 30 + 7.2 * len(label) + 16
    if figure is not None:
        figure.savefig(path, dpi=DPI, metadata={"Software": None})


def _scale(ax, width: float, height: float) -> float:
    """Pixels of the axes per unit of the drawing (at `DPI`), so that the text fits its boxes
    there: the drawing keeps its proportions, so the narrower way counts."""
    box = ax.get_window_extent()
    return min(box.width / width, box.height / height) / (ax.figure.dpi / DPI)


class _Painter:
    """The few shapes a drawing is made of, in matplotlib."""

    def __init__(self, ax, points: float):
        self.ax = ax
        self.points = points

    def rect(self, x, y, w, h, fill, edge, dashed=False):
        # deferred with the figure: see png()
        from matplotlib.patches import Rectangle
        self.ax.add_patch(Rectangle((x, y), w, h, facecolor=fill, edgecolor=edge,
                                    linewidth=self.points / 9, linestyle="--" if dashed else "-"))

    def text(self, x, y, text, bold=False, italic=False, small=False, colour="#222222"):
        self.ax.text(x, y, text, fontsize=self.points * (10 / 12 if small else 1),
                     family="monospace", weight="bold" if bold else "normal",
                     style="italic" if italic else "normal", color=colour, va="baseline")

    def line(self, points, colour, dashed=False, width=1.6):
        xs, ys = zip(*points)
        self.ax.plot(xs, ys, color=colour, linewidth=width * self.points / 9,
                     linestyle="--" if dashed else "-", solid_joinstyle="miter")

    def port(self, p):
        if p.variable:
            self.ax.plot([p.x], [p.y], marker="o", markersize=self.points / 2,
                         markerfacecolor="#ffffff", markeredgecolor=COLOURS[p.domain])
        else:
            self.rect(p.x - PORT / 2, p.y - PORT / 2, PORT, PORT, COLOURS[p.domain],
                      COLOURS[p.domain])

    def content(self, d: Drawing):
        for e in d.edges:
            self.line(e.points, COLOURS[e.domain], dashed=e.kind == "signal")
        for j in d.junctions:
            self.ax.plot([j.x], [j.y], marker="o", markersize=self.points * 0.6,
                         color=COLOURS[j.domain])
        for b in d.boxes:
            self.box(b)

    def box(self, b: BoxAt):
        expanded = b.inner is not None
        self.rect(b.x, b.y, b.w, b.h, "#f4f6fa" if expanded else "#ffffff", "#333333",
                  dashed=expanded)
        self.text(b.x + PAD, b.y + LINE - 3, b.name, bold=True)
        self.text(b.x + PAD, b.y + 2 * LINE - 3, b.type_name, italic=True, colour="#555555")
        shown = () if expanded else b.values
        for k, value in enumerate(shown):
            self.text(b.x + PAD, b.y + (k + 3) * LINE - 3, value, small=True, colour="#555555")
        for k, note in enumerate(b.notes):
            self.text(b.x + PAD, b.y + (k + 3 + len(shown)) * LINE - 3, note, small=True,
                      colour=NOTE)
        if expanded:
            self.content(b.inner)
        for p in b.ports:
            self.port(p)
