"""`make msl`: each Modelica Standard Library example of `specs/msl/` run through the command line
and compared with its reference result in `../shared/msl/` by the tube test of that folder's
README: a line per example (PASS/FAIL, the worst error as a fraction of the tube, the time)."""

from __future__ import annotations

import csv
import sys
import tempfile
from pathlib import Path

import numpy as np

from common import ROOT, fresh_cache, timed_cli

REFERENCES = ROOT.parent / "shared" / "msl"
EXAMPLES = ("First", "Oscillator", "CauerLowPassAnalog", "Rectifier", "Filter",
            "ControlledTemperature", "DCPM_Start")


def read_columns(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    return {name: data[:, k] for k, name in enumerate(rows[0])}


def tube_errors(columns: dict[str, np.ndarray], reference: Path,
                until: float | None = None) -> dict[str, float]:
    """Each reference signal's worst deviation as a fraction of its tube,
    `max(1e-3 max|y_ref|, 2e-3 |y_ref|)`, ours interpolated to the reference times (up to the
    time `until`, where given). A signal passes where its fraction is at most 1."""
    ref = read_columns(reference)
    keep = slice(None) if until is None else ref["time"] <= until
    times = ref["time"][keep]
    errors = {}
    for name, y_ref in ref.items():
        if name == "time":
            continue
        y_ref = y_ref[keep]
        ours = np.interp(times, columns["time"], columns[name])
        tube = np.maximum(1e-3 * np.max(np.abs(y_ref)), 2e-3 * np.abs(y_ref))
        errors[name] = float(np.max(np.abs(ours - y_ref) / tube))
    return errors


def main() -> int:
    if not REFERENCES.exists():
        print(f"the reference results are not at {REFERENCES}")
        return 1
    failed = 0
    env = fresh_cache()
    for name in EXAMPLES:
        out = Path(tempfile.mkdtemp()) / f"{name}.csv"
        seconds, _ = timed_cli("run", ROOT / "specs" / "msl" / f"{name}.spec", "--out", out,
                               env=env)
        errors = tube_errors(read_columns(out), REFERENCES / f"{name}.csv")
        signal, worst = max(errors.items(), key=lambda item: item[1])
        verdict = "PASS" if worst <= 1 else "FAIL"
        failed += verdict == "FAIL"
        print(f"{verdict}  {name:<22} worst {worst:5.3f} of the tube ({signal})  {seconds:5.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
