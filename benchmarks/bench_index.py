"""Index reduction on a chain of N inertias coupled by gears: N - 1 constraints among the
states, each differentiated twice; flatten, reduce and plan timed in process, and `polesynth
run` end to end. The cost must stay linear in N."""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

from chain_spec import gear_chain_spec
from common import table, timed_cli


def stages(path: Path):
    from polesynth.compiler import compiling
    from polesynth.compiler.flat.flatten import flatten
    from polesynth.compiler.plan.planner import plan_dynamics
    from polesynth.compiler.front.resolve import load_program
    from polesynth.compiler.structure.index_reduction import reduce_index

    with compiling():
        program, _ = load_program(str(path))
        system = flatten(program, program.component(None))
        t0 = time.perf_counter()
        reduced = reduce_index(system)
        t1 = time.perf_counter()
        plan_dynamics(reduced, reduced.recorded())
        t2 = time.perf_counter()
    return t1 - t0, t2 - t1, len(reduced.reduction.differentiated), len(reduced.states)


def main(sizes):
    rows, previous = [], None
    folder = Path(tempfile.mkdtemp(prefix="gears-"))
    for n in sizes:
        path = folder / f"gears{n}.spec"
        path.write_text(gear_chain_spec(n))
        reduce, plan, differentiated, states = min((stages(path) for _ in range(2)),
                                                   key=lambda r: r[0])
        total, _ = timed_cli("run", path)
        growth = "" if previous is None else \
            f"{math.log(reduce / previous[1]) / math.log(n / previous[0]):.2f}"
        previous = (n, reduce)
        rows.append((n, differentiated, states, f"{reduce:.2f}", growth, f"{plan:.2f}",
                     f"{total:.1f}"))
        print(rows[-1], flush=True)
    print()
    print(table(rows, ("inertias", "equations differentiated", "states kept", "reduce s",
                       "growth exponent", "plan s", "run end to end s")))


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [1000, 10000])
