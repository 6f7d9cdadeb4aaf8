"""The plan over the scheme (`polesynth diagram --plan`): which steps compute each box's
variables, which boxes each loop block spans and where its tears are, so that where the loops
are is seen on the scheme.

A variable belongs to the innermost box drawn whose path starts its name (`sv.nf.R2.q` to
`sv.nf.R2` when `nf` is expanded, else to `sv.nf`, else to `sv`); the component's own variables
to the frame. Each box gets a line `steps 20, 25-27` and, where a loop block's tear variables
are its own, `loop 1 tears q`; every box with an unknown of a loop block is outlined, and
below the frame a line a loop says what it is.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from html import escape

from ..compiler.plan.steps import Block, Plan, outputs_of
from .geometry import LINE, PAD, BoxAt, Drawing
from .scheme import Scheme
from .svg import LOOP_EDGE, LOOP_FILL, NOTE

GROW = 4.0  # how far a loop's outline stands off the box


@dataclass(frozen=True)
class Loop:
    number: int
    step: int
    unknowns: int
    tears: tuple[str, ...]
    boxes: tuple[str, ...]  # the ids of the boxes it spans


@dataclass(frozen=True)
class Overlay:
    problem: str
    steps: int
    loops: tuple[Loop, ...]
    own: tuple[int, ...]  # the steps that compute the component's own variables

    def captions(self) -> list[str]:
        head = f"plan ({self.problem}): {self.steps} steps, {len(self.loops)} loop block" \
            + ("" if len(self.loops) == 1 else "s")
        if self.own:
            head += f"; the component's own variables: steps {ranges(self.own)}"
        return [head] + [f"loop {loop.number} (step {loop.step}): {loop.unknowns} unknowns, "
                         f"{len(loop.tears)} tear" + ("" if len(loop.tears) == 1 else "s")
                         + f" ({', '.join(loop.tears)}) over {', '.join(loop.boxes) or '-'}"
                         for loop in self.loops]

    def height(self) -> float:
        return len(self.captions()) * LINE + PAD

    def outlines(self, d: Drawing) -> list[tuple[Loop, BoxAt]]:
        boxes = {b.id: b for b in _all_boxes(d)}
        return [(loop, boxes[i]) for loop in self.loops for i in loop.boxes if i in boxes]

    def svg(self, d: Drawing, y: float) -> list[str]:
        out = ['<g class="plan">']
        for loop, b in self.outlines(d):
            out.append(f'<rect class="loop" data-loop="{loop.number}" x="{b.x - GROW:.1f}" '
                       f'y="{b.y - GROW:.1f}" width="{b.w + 2 * GROW:.1f}" '
                       f'height="{b.h + 2 * GROW:.1f}"/>')
        for k, caption in enumerate(self.captions()):
            out.append(f'<text class="loop-label" x="{d.x:.1f}" y="{y + (k + 1) * LINE - 3:.1f}"'
                       f'>{escape(caption)}</text>')
        out.append("</g>")
        return out

    def paint(self, painter, d: Drawing, y: float) -> None:
        for loop, b in self.outlines(d):
            painter.rect(b.x - GROW, b.y - GROW, b.w + 2 * GROW, b.h + 2 * GROW,
                         LOOP_FILL + "1f", LOOP_EDGE, dashed=True)  # as the SVG's fill-opacity
        for k, caption in enumerate(self.captions()):
            painter.text(d.x, y + (k + 1) * LINE - 3, caption, bold=True, small=True,
                         colour=NOTE)


def ranges(numbers) -> str:
    """`3-5, 9` for 3, 4, 5, 9."""
    out, run = [], []
    for n in sorted(set(numbers)):
        if run and n == run[-1] + 1:
            run.append(n)
            continue
        if run:
            out.append(str(run[0]) if len(run) == 1 else f"{run[0]}-{run[-1]}")
        run = [n]
    if run:
        out.append(str(run[0]) if len(run) == 1 else f"{run[0]}-{run[-1]}")
    return ", ".join(out)


def plan_overlay(scheme: Scheme, plan: Plan) -> tuple[Scheme, Overlay]:
    """The scheme with each box's steps and tears as notes, and the overlay of the loops."""
    ids = set(_box_ids(scheme))

    def owner(variable: str) -> str:
        name = variable[4:-1] if variable.startswith("der(") else variable
        parts = name.split(".")[:-1]
        for k in range(len(parts), 0, -1):
            if ".".join(parts[:k]) in ids:
                return ".".join(parts[:k])
        return ""

    steps: dict[str, list[int]] = {}
    tears: dict[str, list[tuple[int, str]]] = {}
    loops = []
    for number, step in enumerate(plan.steps, start=1):
        for variable in outputs_of(step):
            steps.setdefault(owner(variable), []).append(number)
        if isinstance(step, Block):
            spanned = sorted({owner(v) for v in step.unknowns} - {""})
            for tear in step.tears:
                tears.setdefault(owner(tear), []).append((len(loops) + 1, tear))
            loops.append(Loop(len(loops) + 1, number, len(step.unknowns), step.tears,
                              tuple(spanned)))

    def noted(s: Scheme) -> Scheme:
        boxes = []
        for b in s.boxes:
            box_id = f"{s.path}.{b.name}" if s.path else b.name
            notes = []
            if steps.get(box_id):
                notes.append(f"steps {ranges(steps[box_id])}")
            for number in sorted({n for n, _ in tears.get(box_id, ())}):
                names = [t[len(box_id) + 1:] for n, t in tears[box_id] if n == number]
                notes.append(f"loop {number} tears {', '.join(names)}")
            boxes.append(replace(b, notes=tuple(notes),
                                 inner=noted(b.inner) if b.inner is not None else None))
        return replace(s, boxes=tuple(boxes))

    overlay = Overlay(plan.problem, len(plan.steps), tuple(loops), tuple(steps.get("", ())))
    return noted(scheme), overlay


def _box_ids(s: Scheme):
    for b in s.boxes:
        yield f"{s.path}.{b.name}" if s.path else b.name
        if b.inner is not None:
            yield from _box_ids(b.inner)


def _all_boxes(d: Drawing):
    for b in d.boxes:
        yield b
        if b.inner is not None:
            yield from _all_boxes(b.inner)
