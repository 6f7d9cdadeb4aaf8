"""`polesynth diagram`: the component's scheme as SVG or PNG (api/diagram, docs/diagrams.md)."""

from __future__ import annotations

import sys

from ..compiler import compiling
from ..compiler.diagnostics import Diagnostic, SpecError, render
from ..compiler.front.resolve import load_program
from ..diagram.draw import check_output, drawing_of, write
from ..diagram.svg import svg


def diagram(args) -> int:
    program, ctype = _front_end(args)
    output = args.output or f"{ctype.name.rpartition('.')[2]}.svg"
    if output != "-":
        check_output(output)
    drawing, overlay = drawing_of(program, ctype, args.depth, args.expand, args.plan, args.goal)
    if output == "-":
        sys.stdout.write(svg(drawing, overlay))
        return 0
    write(drawing, overlay, output)
    print(f"wrote {output}", file=sys.stderr)
    return 0


def _front_end(args):
    """As commands.front_end, without importing commands.py: it brings the runtime's
    simulation and plots (60 ms of a diagram's half second) that a diagram does not use."""
    with compiling():
        program, reporter = load_program(args.file, args.lib)
    warnings = reporter.warnings()
    if args.strict and warnings:
        raise SpecError([Diagnostic("error", w.message, w.span, w.notes) for w in warnings])
    for w in warnings:
        print(render(w), file=sys.stderr)
    return program, program.component(args.component)
