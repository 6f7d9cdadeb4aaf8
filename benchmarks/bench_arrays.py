"""An array chain of N stages written with `for`, against the same chain written out: each
stage of the compiler, and `polesynth run` end to end. Unrolling must keep the cost linear."""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from chain_spec import array_chain_spec
from common import table, timed_cli


def stages(path: Path):
    """Seconds of parse+resolve, flatten (unrolling included), plan, generate, load."""
    from polesynth.runtime import model_api
    from polesynth.compiler import compiling
    from polesynth.compiler.pipeline import DYNAMICS
    from polesynth.compiler.emit.emit import emit_module
    from polesynth.compiler.flat.flatten import flatten
    from polesynth.compiler.plan.planner import plan_dynamics
    from polesynth.compiler.front.resolve import load_program

    with compiling():
        t0 = time.perf_counter()
        program, _ = load_program(str(path))
        ctype = program.component(None)
        t1 = time.perf_counter()
        system = flatten(program, ctype)
        t2 = time.perf_counter()
        record = system.recorded()
        plan = plan_dynamics(system, record)
        t3 = time.perf_counter()
        source = emit_module(system, plan, record, system.simulate, None, DYNAMICS.inputs)
        t4 = time.perf_counter()
    name = str(path) + ".py"
    model_api.load(model_api.compile_source(source, name), "bench_model", name, source)
    t5 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4


def main(sizes):
    rows = []
    folder = Path(tempfile.mkdtemp(prefix="arrays-"))
    for n in sizes:
        for written_out in (False, True):
            path = folder / f"chain{n}{'_out' if written_out else ''}.spec"
            path.write_text(array_chain_spec(n, written_out))
            parse, flat, plan, emit, load = stages(path)
            total, _ = timed_cli("run", path)
            rows.append((n, "written out" if written_out else "`for`", f"{parse:.2f}",
                         f"{flat:.2f}", f"{plan:.2f}", f"{emit:.2f}", f"{load:.2f}",
                         f"{total:.1f}"))
            print(rows[-1], flush=True)
    print()
    print(table(rows, ("elements", "written", "parse s", "flatten s", "plan s", "generate s",
                       "compile s", "run end to end s")))


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [1000, 10000, 100000])
