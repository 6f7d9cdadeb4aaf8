"""`polesynth diagram` end to end (the whole process: start, load, layout, SVG): the servovalve
(target 0.5 s), its nozzle-flapper inside too, and a generated circuit of 200 instances
(target 3 s), with the layout's share measured in-process.

    python benchmarks/bench_diagram.py
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from common import ROOT, best_of, fresh_cache, table, timed_cli

VALVE = ROOT / "specs" / "servovalve" / "valve.spec"
SECTIONS = 99  # an RC ladder: a source, a ground and 99 sections of R and C: 200 instances


def ladder_spec(sections: int) -> str:
    """A source, `sections` R-C sections (each node a set of three pins) and one ground that
    every capacitor returns to (a set of `sections` + 2 pins)."""
    lines = ["import electrical;", "", f"/// {2 * sections + 2} instances: an RC ladder.",
             "component Ladder {", "    electrical.ConstantVoltage source(V = 1);",
             "    electrical.Ground ground;"]
    for k in range(1, sections + 1):
        lines += [f"    electrical.Resistor r{k}(R = {k});",
                  f"    electrical.Capacitor c{k}(C = 1e-3);"]
    lines.append("    connect(source.p, r1.p);")
    for k in range(1, sections):
        lines.append(f"    connect(r{k}.n, c{k}.p, r{k + 1}.p);")
    lines.append(f"    connect(r{sections}.n, c{sections}.p);")
    lines.append("    connect(source.n, ground.p, "
                 + ", ".join(f"c{k}.n" for k in range(1, sections + 1)) + ");")
    lines.append("}")
    return "\n".join(lines) + "\n"


def in_process(path: Path, *flags) -> tuple[float, float]:
    """(seconds to load and elaborate, seconds to lay out and write the SVG), best of 3."""
    from polesynth.compiler.front.resolve import load_program
    from polesynth.diagram.draw import drawing_of
    from polesynth.diagram.svg import svg

    def load():
        began = time.perf_counter()
        program, _ = load_program(str(path))
        return time.perf_counter() - began, program

    loading, program = min((load() for _ in range(3)), key=lambda r: r[0])
    depth = int(flags[1]) if flags else 1

    def draw():
        began = time.perf_counter()
        svg(drawing_of(program, program.component(None), depth)[0])
        return time.perf_counter() - began
    return loading, best_of(3, draw)


def main() -> None:
    folder = Path(tempfile.mkdtemp(prefix="polesynth-diagram-"))
    ladder = folder / "ladder.spec"
    ladder.write_text(ladder_spec(SECTIONS))
    rows = []
    for label, spec, flags, target in (("servovalve (Valve)", VALVE, (), 0.5),
                                       ("servovalve, NF inside (--depth 2)", VALVE,
                                        ("--depth", "2"), 0.5),
                                       (f"RC ladder, {2 * SECTIONS + 2} instances", ladder, (),
                                        3.0)):
        env = fresh_cache()
        out = folder / "scheme.svg"
        cold, _ = timed_cli("diagram", spec, *flags, "-o", out, env=env)
        warm = best_of(3, lambda: timed_cli("diagram", spec, *flags, "-o", out, env=env)[0])
        loading, drawing = in_process(spec, *flags)
        rows.append((label, f"{cold:.2f}", f"{warm:.2f}", f"{loading:.3f}", f"{drawing:.3f}",
                     f"{target:g}"))
    print(table(rows, ("`polesynth diagram`", "s, cold cache", "s, warm (best of 3)",
                       "s, load in-process", "s, layout + SVG in-process", "target s")))


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).parent))
    main()
