"""Planning time of chains of resistors: forward chaining (one end and the current given) and a
loop through the whole chain (both ends given, the current wanted), with the growth exponent."""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

from chain_spec import chain_spec
from common import table, timed_cli


def stages(path: Path, goal: str):
    """Seconds of parse+resolve, flatten, plan (in this process), and the whole command."""
    from polesynth.compiler import compiling
    from polesynth.compiler.pipeline import choose_problem
    from polesynth.compiler.flat.flatten import flatten
    from polesynth.compiler.plan.planner import plan_goal
    from polesynth.compiler.front.resolve import load_program

    with compiling():  # as the command line does
        t0 = time.perf_counter()
        program, _ = load_program(str(path))
        ctype = program.component(None)
        t1 = time.perf_counter()
        system = flatten(program, ctype)
        t2 = time.perf_counter()
        problem = choose_problem(program, ctype, goal)
        plan = plan_goal(system, problem.inputs, problem.outputs, problem.text, None)
        t3 = time.perf_counter()
    tears = sum(len(s.tears) for s in plan.steps if hasattr(s, "tears"))
    return t1 - t0, t2 - t1, t3 - t2, tears


def main(sizes):
    rows = []
    folder = Path(tempfile.mkdtemp(prefix="chains-"))
    previous = {}
    for n in sizes:
        path = folder / f"chain{n}.spec"
        path.write_text(chain_spec(n))
        for kind, goal, sets in (("forward", "u0, i -> un", ("u0=1", "i=1")),
                                 ("loop", "u0, un -> i", ("u0=1", "un=0"))):
            runs = [stages(path, goal) for _ in range(3)]
            parse, flat, plan, tears = min(runs, key=lambda r: r[2])  # best of 3
            args = ["compute", path, "--goal", goal]
            for s in sets:
                args += ["--set", s]
            total, _ = timed_cli(*args)
            growth = ""
            if kind in previous:
                m, p = previous[kind]
                growth = f"{math.log(plan / p) / math.log(n / m):.2f}"
            previous[kind] = (n, plan)
            rows.append((n, kind, f"{parse:.2f}", f"{flat:.2f}", f"{plan:.2f}", growth, tears,
                         f"{total:.1f}"))
            print(rows[-1], flush=True)
    print()
    print(table(rows, ("components", "problem", "parse s", "flatten s", "plan s",
                       "plan growth exponent", "tear variables", "compute end to end s")))


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [1000, 10000, 100000])
