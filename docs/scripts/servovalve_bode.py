"""The servovalve's frequency response (docs/servovalve.md): spool position against voltage at
7 and 21 MPa supply, from the linear model and by simulation at a small and a large amplitude,
around the null (U = 0). Writes docs/figures/servovalve_bode.png and prints the crossings.

    .venv/bin/python docs/scripts/servovalve_bode.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from polesynth import load
from polesynth.runtime.engine.plots import bode

ROOT = Path(__file__).resolve().parents[2]
SMALL, LARGE = 0.1, 8.0  # V: 1 % and 80 % of the rated 10 V


def main() -> None:
    model = load(str(ROOT / "specs" / "servovalve" / "valve.spec"), "Servovalve")
    dense = np.logspace(0, np.log10(300), 200)
    sparse = np.logspace(0, np.log10(300), 25)
    responses, labels = [], []
    print("| supply | how | -3 dB | -90 deg | time |")
    print("|---|---|---|---|---|")
    for p1 in (7e6, 21e6):
        for amplitude in (None, SMALL, LARGE):
            began = time.perf_counter()
            r = model.freqresp("U", "z", dense if amplitude is None else sparse, amplitude,
                               at={"p1": p1})
            seconds = time.perf_counter() - began
            how = "linear model" if amplitude is None else f"simulation, +-{amplitude:g} V"
            cut, lag = r.crossing("db"), r.crossing("phase")
            print(f"| {p1 / 1e6:g} MPa | {how} | {cut:.4g} Hz | {lag:.4g} Hz | {seconds:.1f} s |")
            responses.append(r)
            labels.append(f"{p1 / 1e6:g} MPa, {how}")
    bode(responses, str(ROOT / "docs" / "figures" / "servovalve_bode.png"),
         "Servovalve: spool position z / voltage U, around the null", labels)


if __name__ == "__main__":
    main()
