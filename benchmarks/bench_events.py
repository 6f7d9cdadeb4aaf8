"""Events: a bouncing ball with 1,000 bounces, and the MSL Rectifier (six ideal diodes) over
0.1 s; `polesynth run` end to end (fresh process, empty cache), events per second."""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

from common import ROOT, table, timed_cli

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


def main():
    folder = Path(tempfile.mkdtemp(prefix="events-"))
    ball = folder / "ball.spec"
    ball.write_text(BALL)
    rows = []
    for name, path in (("bouncing ball, 1,000 bounces", ball),
                       ("MSL Rectifier, 0.1 s", ROOT / "specs" / "msl" / "Rectifier.spec")):
        seconds, out = timed_cli("run", path)
        events = int(re.search(r", (\d+) events?,", out).group(1))
        rows.append((name, events, f"{seconds:.1f}", f"{events / seconds:.0f}"))
        print(rows[-1], flush=True)
    print()
    print(table(rows, ("model", "events", "run end to end s", "events per second")))


if __name__ == "__main__":
    main()
