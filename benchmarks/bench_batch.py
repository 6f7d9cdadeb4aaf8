"""A batch of 1,000 members of a small model as one vectorized run, against 1,000 single runs.

The model: an oscillator whose acceleration comes out of an algebraic loop (two equations solved
together at every step), swept over its frequency.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from common import table

SPEC = """
component Oscillator {
    param w = 1 [rad/s];
    param members = 1000;
    var x, v, a, c;
    init x = 1;
    der(x) = v;
    der(v) = a;
    a + c = -w^2*x;
    a - c = -w^2*x;
    simulate { stop = 10; output = 0.1; method = %s; %s sweep w = linspace(0.5, 2, members); }
}
"""


def main():
    from polesynth import load

    rows = []
    for method, extra in (("rk4", "step = 1e-2;"), ("lsoda", "")):
        path = Path(tempfile.mkdtemp()) / "osc.spec"
        path.write_text(SPEC % (method, extra))
        model = load(str(path))
        began = time.perf_counter()
        batch = model.run()
        batched = time.perf_counter() - began
        ws = batch.members.values["w"]
        began = time.perf_counter()
        singles = [model.run({"w": float(w)})["x"][:, 0] for w in ws]
        single = time.perf_counter() - began
        difference = np.max(np.abs(np.column_stack(singles) - batch["x"]))
        rows.append((method, len(ws), f"{batched:.2f}", f"{single:.1f}", f"{difference:.1g}",
                     f"{single / batched:.0f}x"))
        print(rows[-1], flush=True)
    print(table(rows, ("method", "members", "one batched run, s", "single runs, s",
                       "max difference", "speed-up")))


if __name__ == "__main__":
    main()
