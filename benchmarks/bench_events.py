"""Events: a bouncing ball with 1,000 bounces, an Integer counter of 1,000 events (language v3:
`discrete Integer`, a discrete equation, `pre` and `edge`), the MSL Rectifier (six ideal
diodes) over 0.1 s, and a 3-D heat block of 1,000 cells kept whole whose hottest cell is set
back whenever it passes 300 K (an event reading and setting an element of an array); `polesynth
run` end to end (fresh process, empty cache), events per second, on both backends."""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

from common import ROOT, table, timed_cli
from heat_spec import heat_block_spec

BALL = """
/// A ball bouncing 1,000 times.
component Ball {
    param r = 0.999;
    param g = 9.81 [m/s^2];
    discrete bounces = 0;
    var h [m], v [m/s];
    init h = 1;
    der(h) = v;
    der(v) = -g;
    when h <= 0 and v < 0 { reinit(v, -r*v); bounces := bounces + 1; }
    when bounces >= 1000 { terminate("1000 bounces"); }
    simulate { stop = 1000; output = 0.1; record = (h, bounces); }
}
"""

COUNTER = """
/// 1,000 events counted by an Integer: a sine's crossings of a threshold, a discrete equation
/// and its edges.
component Counter {
    param w = 6.283185307179586 [rad/s];
    discrete Integer count = 0;
    discrete Boolean high;
    var y;
    init y = 0;
    der(y) = w*cos(w*time);
    high = y > 0.5;
    when edge(high) { count := pre(count) + 1; }
    when count >= 500 { terminate("1000 events"); }
    simulate { stop = 1000; output = 0.1; record = (y, count); }
}
"""


def main():
    folder = Path(tempfile.mkdtemp(prefix="events-"))
    ball, counter = folder / "ball.spec", folder / "counter.spec"
    ball.write_text(BALL)
    counter.write_text(COUNTER)
    heat = folder / "heat.spec"
    heat.write_text(heat_block_spec(10, stop="20").replace(
        "    init T = T0;", "    init T = T0;\n    when T[N*N*N] > 300 { reinit(T[N*N*N], 250); }"))
    rows = []
    for name, path in (("bouncing ball, 1,000 bounces", ball),
                       ("Integer counter, 1,000 events (v3)", counter),
                       ("MSL Rectifier, 0.1 s", ROOT / "specs" / "msl" / "Rectifier.spec"),
                       ("heat block of 10^3 cells, reinit of a cell", heat)):
        for backend in ("native", "python"):
            seconds, out = timed_cli("run", path, "--backend", backend)
            events = int(re.search(r", (\d+) events?,", out).group(1))
            rows.append((name, backend, events, f"{seconds:.1f}", f"{events / seconds:.0f}"))
            print(rows[-1], flush=True)
    print()
    print(table(rows, ("model", "backend", "events", "run end to end s", "events per second")))


if __name__ == "__main__":
    main()
