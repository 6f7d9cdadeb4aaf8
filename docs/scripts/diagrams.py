"""The schemes in the docs (docs/servovalve.md, docs/library.md, docs/diagrams.md), drawn by
`polesynth diagram` into docs/figures/. tests/test_diagram.py draws them again and compares,
so that a change of the layout or of a spec that leaves a picture stale fails there.

    .venv/bin/python docs/scripts/diagrams.py
"""

from __future__ import annotations

from pathlib import Path

from polesynth.compiler.front.resolve import load_program
from polesynth.diagram.draw import drawing_of
from polesynth.diagram.svg import svg

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ROOT / "docs" / "figures"
SPECS = ROOT / "specs"
LIBRARY_EXAMPLES = ("CauerLowPassAnalog", "ControlledTemperature", "CoupledClutches",
                    "DCPM_Start", "Filter", "First", "Friction", "Oscillator", "Rectifier")

# (file in docs/figures, spec, component (None: the last), depth, instances expanded, plan)
PICTURES = [
    ("scheme_servovalve.svg", SPECS / "servovalve" / "valve.spec", "Servovalve", 1, (), False),
    ("scheme_servovalve_nf.svg", SPECS / "servovalve" / "valve.spec", "Servovalve", 1, ("nf",),
     False),
    ("scheme_fig4_plan.svg", SPECS / "servovalve" / "fig4_step.spec", None, 3, (), True),
    ("scheme_servo_drive.svg", SPECS / "servovalve" / "drive_step.spec", None, 1, ("drive",),
     False),
] + [(f"scheme_{name}.svg", SPECS / "msl" / f"{name}.spec", None, 1, (), False)
     for name in LIBRARY_EXAMPLES] + [
    (f"scheme_{name}.svg", SPECS / "examples" / f"{name}.spec", None, 1, (), False)
    for name in ("pump_accumulator", "hydraulic_motor_speed")]


def pictures():
    """(path in docs/figures, the SVG) of every picture, as drawn now."""
    for name, spec, component, depth, expand, plan in PICTURES:
        program, _ = load_program(str(spec))
        drawing, overlay = drawing_of(program, program.component(component), depth, expand,
                                      plan)
        yield FIGURES / name, svg(drawing, overlay)


def main() -> None:
    for path, text in pictures():
        path.write_text(text, encoding="utf-8")
        print(f"wrote {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
