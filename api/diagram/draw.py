"""A component's diagram from its spec, end to end: the scheme, the plan's overlay where asked
for, the layout, and the SVG or PNG. The command `polesynth diagram`, the notebook's
`Model._repr_svg_` and `polesynth run --plot-scheme` all come here."""

from __future__ import annotations

import os

from ..compiler import compiling
from ..compiler.diagnostics import error
from ..compiler.front.resolve import load_program
from .geometry import Drawing, lay_out, moved
from .png import png
from .scheme import scheme_of
from .svg import OUTSIDE, svg, svg_size

FORMATS = (".svg", ".png")


def drawing_of(program, ctype, depth: int = 1, expand=(), plan: bool = False,
               goal: str | None = None):
    """(the drawing, the plan's overlay or None) of a component of a loaded program; with
    `plan`, the plan of the dynamics or of `goal` (default: the component's only goal)."""
    if goal is not None and not plan:
        raise error("--goal chooses the plan that --plan draws: give --plan too")
    if depth < 1:
        raise error(f"--depth {depth}: the depth is at least 1 (the component's own instances)")
    with compiling():
        scheme = scheme_of(program, ctype, depth, tuple(expand))
        overlay = None
        if plan:
            scheme, overlay = _planned(program, ctype, scheme, goal)
        return lay_out(scheme), overlay


def _planned(program, ctype, scheme, goal):
    # deferred: planning imports the compiler's symbolic passes (sympy, 0.3 s), which a
    # diagram without its plan does not need
    from ..compiler.pipeline import DYNAMICS, choose_problem, plan_problem, reduced_system
    from .overlay import plan_overlay
    problem = DYNAMICS if goal is None and not ctype.goals else \
        choose_problem(program, ctype, goal)
    system = reduced_system(program, ctype, import_hosts=False)
    return plan_overlay(scheme, plan_problem(system, problem))


def check_output(path: str) -> str:
    """The format of an output file, by its extension; an error for any other."""
    extension = os.path.splitext(path)[1].lower()
    if extension not in FORMATS:
        raise error(f"-o {path}: a diagram is written as .svg or .png")
    return extension


def write(drawing: Drawing, overlay, path: str) -> None:
    extension = check_output(path)
    try:
        if extension == ".svg":
            with open(path, "w", encoding="utf-8", newline="\n") as f:
                f.write(svg(drawing, overlay))
        else:
            png(drawing, path, overlay)
    except OSError as exc:
        raise error(f"-o {path}: cannot write it: {exc.strerror or exc}") from None


def scheme_panel(path: str, component: str | None = None, lib=()):
    """(a function that draws the component's scheme into a matplotlib Axes, the picture's
    height over its width): the first panel of `polesynth run --plot-scheme`."""
    with compiling():
        program, _ = load_program(path, lib)
    drawing, _ = drawing_of(program, program.component(component))
    width, height = svg_size(moved(drawing, OUTSIDE, OUTSIDE))[:2]
    return (lambda axes: png(drawing, "", axes=axes)), height / width


def diagram_svg(path: str, component: str | None = None, lib=(), depth: int = 1,
                expand=()) -> str:
    """The SVG of a component of the spec at `path` (no plan)."""
    with compiling():
        program, _ = load_program(path, lib)
    drawing, _ = drawing_of(program, program.component(component), depth, expand)
    return svg(drawing)
