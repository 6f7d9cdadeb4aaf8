"""Two hybrid examples of the Modelica Standard Library written as their Modelica originals
(`specs/msl/Friction.spec`, `specs/msl/CoupledClutches.spec`: PartialFriction's state machine, an
Integer `mode` and the Booleans `startForward`, `startBackward`, `locked` from `pre(mode)`), each
run through the command line and held to the Modelica Association's reference result, thinned in
`tests/msl_reference/` (NAME.txt says where it comes from), by the tube test of
`../shared/msl/README.md`; the mode signals must be exact whole numbers of the MSL's.

The runs sample on the thinned reference's own grid (`--output`), so that the samples fall on its
rows; `events = true` of the specs adds a row on each side of every event."""

from __future__ import annotations

import contextlib
import io

import numpy as np
import pytest

from conftest import ROOT, read_csv
from polesynth.cli import main

REFERENCE = ROOT / "tests" / "msl_reference"
# the example and its reference's grid (every 25th, every 10th of Dymola's 0.0005 s)
EXAMPLES = {"Friction": 0.0125, "CoupledClutches": 0.005}
# Dymola's event iteration steps a relation just past zero (1e-10 m/s): stop2's start of sliding
# and its sliding forward are two instants 1.5e-12 s apart, each listed twice; rows of times
# listed twice that lie closer than this are one event
EVENT_GAP = 1e-6  # s
# the modes of PartialFriction: -1 backward, 0 stuck, 1 forward; 2 not active, 3 unknown where
# the reference has them
MODES = {-1.0, 0.0, 1.0}
OTHER_MODES = {2.0, 3.0}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """runs(name, backend) -> (exit code, stdout, stderr, columns): each once per module."""
    folder = tmp_path_factory.mktemp("msl_hybrid")
    done = {}

    def run(name: str, backend: str):
        if (name, backend) not in done:
            out = folder / f"{name}_{backend}.csv"
            stdout, stderr = io.StringIO(), io.StringIO()
            with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
                try:
                    code = main(["run", str(ROOT / "specs" / "msl" / f"{name}.spec"),
                                 "--backend", backend, "--output", str(EXAMPLES[name]),
                                 "--out", str(out)])
                except SystemExit as exc:  # argparse
                    code = exc.code
            columns = None
            if code == 0:
                header, data = read_csv(out)
                columns = {h: data[:, k] for k, h in enumerate(header)}
            done[name, backend] = (code, stdout.getvalue(), stderr.getvalue(), columns)
        return done[name, backend]

    return run


def reference(name: str) -> dict[str, np.ndarray]:
    header, data = read_csv(REFERENCE / f"{name}.csv")
    return {h: data[:, k] for k, h in enumerate(header)}


def _sides(t, y, at):
    """Ours at the times `at`: (the value before, the value after), linear between samples;
    where ours lists a time twice (an event), its two rows."""
    inner = np.interp(at, t, y)
    lo = np.searchsorted(t, at, "left")
    hi = np.searchsorted(t, at, "right")
    here = (lo < len(t)) & (hi > lo)
    before = np.where(here, y[np.minimum(lo, len(t) - 1)], inner)
    after = np.where(here, y[np.maximum(hi - 1, 0)], inner)
    return before, after


def _events(times) -> np.ndarray:
    """For each reference row, the first row of its event (rows of times listed twice, those
    closer than EVENT_GAP one event), else the row itself."""
    twice = np.zeros(len(times), bool)
    same = np.diff(times) == 0
    twice[1:] |= same
    twice[:-1] |= same
    group = np.arange(len(times))
    for i in range(1, len(times)):
        if twice[i] and twice[i - 1] and times[i] - times[i - 1] <= EVENT_GAP:
            group[i] = group[i - 1]
    return group


def tube_errors(ours: dict, ref: dict) -> dict[str, float]:
    """Each reference signal's worst deviation as a fraction of its tube (shared/msl/README.md):
    `|y - y_ref| <= max(1e-3*max|y_ref|, 2e-3*|y_ref|)` at every reference time, ours linearly
    interpolated there. At an event either side may match: any row of the reference's event,
    ours before or after it. A signal that is 0 throughout has a tube of 0: ours must be 0."""
    times = ref["time"]
    group = _events(times)
    errors = {}
    for name, y_ref in ref.items():
        if name == "time":
            continue
        tube = np.maximum(1e-3 * np.max(np.abs(y_ref)), 2e-3 * np.abs(y_ref))
        before, after = _sides(ours["time"], ours[name], times)
        worst = 0.0
        for i in range(len(times)):
            rows = np.flatnonzero(group == group[i])
            off = np.minimum(np.abs(before[i] - y_ref[rows]), np.abs(after[i] - y_ref[rows]))
            with np.errstate(divide="ignore", invalid="ignore"):
                fraction = np.where(tube[rows] > 0, off / tube[rows],
                                    np.where(off == 0, 0.0, np.inf))
            worst = max(worst, float(np.min(fraction)))
        errors[name] = worst
    return errors


def assert_modes(ours: dict, ref: dict):
    """The modes exactly -1, 0 or 1 (2 and 3 where the reference has them), the flags 0 or 1."""
    for name in ref:
        if name.endswith(".mode"):
            allowed = MODES | (set(np.unique(ref[name])) & OTHER_MODES)
            assert set(np.unique(ours[name])) <= allowed, (name, np.unique(ours[name]))
            assert set(np.unique(ours[name])) == set(np.unique(ref[name])), name
        elif name.endswith((".startForward", ".startBackward")):
            assert set(np.unique(ours[name])) <= {0.0, 1.0}, (name, np.unique(ours[name]))


def assert_in_tube(ours: dict, name: str):
    errors = tube_errors(ours, reference(name))
    assert all(e <= 1 for e in errors.values()), {k: e for k, e in errors.items() if e > 1}


@pytest.mark.parametrize("name", EXAMPLES)
def test_native_run_passes_the_tube_with_exact_modes(runs, name):
    code, out, err, ours = runs(name, "native")
    assert code == 0, err
    assert_in_tube(ours, name)
    assert_modes(ours, reference(name))
    assert "on the Python backend" not in err, err
    assert "(native: " in out


def _instants(times) -> list[float]:
    """The event instants of a results file: its times listed twice, those closer than
    EVENT_GAP one."""
    listed = times[1:][np.diff(times) == 0]
    instants: list[float] = []
    for t in listed:
        if not instants or t - instants[-1] > EVENT_GAP:
            instants.append(float(t))
    return instants


def _samples(columns: dict) -> dict:
    """The rows of a results file at times listed once (the output grid off the events)."""
    t = columns["time"]
    once = np.r_[True, np.diff(t) != 0] & np.r_[np.diff(t) != 0, True]
    return {k: v[once] for k, v in columns.items()}


@pytest.mark.parametrize("name", EXAMPLES)
def test_python_backend_passes_the_tube_and_agrees_with_native(runs, name):
    code, out, err, ours = runs(name, "python")
    assert code == 0, err
    assert_in_tube(ours, name)
    assert_modes(ours, reference(name))
    code, _, err, native = runs(name, "native")
    assert code == 0, err
    # the same events, at the same instants within the solvers' tolerances (rtol 1e-6: over
    # the run, a velocity's zero crossing drifts by some 1e-5 s)
    a, b = _instants(native["time"]), _instants(ours["time"])
    assert len(a) == len(b), (a, b)
    assert np.max(np.abs(np.subtract(a, b))) < 3e-5, (a, b)
    # the same modes and flags on the output grid, the signals within 1e-4 of their range
    a, b = _samples(native), _samples(ours)
    common, ia, ib = np.intersect1d(a["time"], b["time"], return_indices=True)
    assert len(common) > 0.9 * len(b["time"])
    for signal in ours:
        if signal == "time":
            continue
        x, y = a[signal][ia], b[signal][ib]
        if signal.endswith((".mode", ".startForward", ".startBackward")):
            assert np.array_equal(x, y), signal
        else:
            assert np.max(np.abs(x - y)) <= 1e-4 * np.max(np.abs(y)), signal
