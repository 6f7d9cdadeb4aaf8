"""Shared helpers: run the command line in-process, write specs into a temporary folder."""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

import pytest

from polesynth.cli import main

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
LIBRARY = ROOT / "api" / "library"  # the standard library, installed as polesynth/library


def tanks_spec(n: int, simulate: str) -> str:
    """Tanks in a row: an array parameter of their areas `A[N]`, their levels `h[N]` (states)
    and the flows `q[N + 1]` between them, a constant inflow into the first; `simulate` the
    simulate block's body."""
    return f"""
/// Tanks in a row, their levels an array.
component Tanks {{
    const N = {n};
    param A[N] = 2 [m^2] "the tanks' areas";
    param k = 0.5 [m^2/s] "the pipes' conductance";
    param Q = 0.2 [m^3/s] "the inflow";
    var h[N] [m] "the levels", q[N + 1] [m^3/s] "the flows";
    init h = 1;
    q[1] = Q;
    for i in 1:N - 1 {{ q[i + 1] = k*(h[i] - h[i + 1]); }}
    q[N + 1] = k*h[N];
    for i in 1:N {{ A[i]*der(h[i]) = q[i] - q[i + 1]; }}
    simulate {{ {simulate} }}
}}
"""


@contextlib.contextmanager
def limited(seconds: int = 20, memory: int = 3 << 30):
    """Run the body with an alarm after `seconds` and at most `memory` bytes more address space
    than the process has now; both restored after."""
    def expire(*_):
        raise TimeoutError(f"no answer within {seconds} s")

    with open("/proc/self/status") as f:
        size = next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmSize:"))
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    previous = signal.signal(signal.SIGALRM, expire)
    resource.setrlimit(resource.RLIMIT_AS, (size + memory, hard))
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


@pytest.fixture(autouse=True, scope="session")
def _private_cache(tmp_path_factory):
    os.environ["POLESYNTH_CACHE"] = str(tmp_path_factory.mktemp("cache"))


@dataclass
class Result:
    code: int
    out: str
    err: str


@pytest.fixture
def cli(capsys):
    """cli("check", path, ...) -> Result(code, out, err)."""

    def run(*args) -> Result:
        capsys.readouterr()
        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:  # argparse
            code = exc.code
        captured = capsys.readouterr()
        return Result(code, captured.out, captured.err)

    return run


@pytest.fixture
def write(tmp_path):
    """write("name.spec", text) -> path of the file, dedented."""

    def put(name: str, text: str) -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n"))
        return path

    return put


def read_csv(path):
    """(header, data) of a results file."""
    import csv

    import numpy as np

    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def values(out: str) -> dict[str, float]:
    """The `name = value [unit]` lines of `polesynth compute`."""
    result = {}
    for line in out.splitlines():
        if " = " in line:
            name, _, rest = line.partition(" = ")
            result[name.strip()] = float(rest.split()[0])
    return result


MSL = ROOT.parent / "shared" / "msl"


def assert_in_tube(columns: dict, reference_name: str, until: float | None = None):
    """The Modelica Association's tube test (shared/msl/README.md), as `make msl` applies it."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from msl import tube_errors

    reference = MSL / f"{reference_name}.csv"
    if not reference.exists():
        pytest.skip("the reference results of shared/msl are not beside the project")
    errors = tube_errors(columns, reference, until)
    assert all(e <= 1 for e in errors.values()), errors


def fmpy_simulate_logged(path, said: list, **kwargs):
    """fmpy.simulate_fmu with the FMU's log messages appended to `said`. FMPy's native log
    proxy keeps, for the whole process, the last Python logger it was given: this call's, gone
    when it returns, and an FMU that logs later through FMPy's default callbacks would call it
    (a crash). The proxy is given FMPy's own printing logger back, kept alive here."""
    import ctypes

    import fmpy
    from fmpy.fmi1 import printLogMessage
    from fmpy.fmi2 import defaultCallbacks, fmi2CallbackLoggerTYPE
    from fmpy.logging import addLoggerProxy

    try:
        return fmpy.simulate_fmu(str(path), logger=lambda *args: said.append(args[-1]),
                                 **kwargs)
    finally:
        _FMPY_PRINT.append(fmi2CallbackLoggerTYPE(printLogMessage))
        defaultCallbacks.logger = _FMPY_PRINT[-1]
        addLoggerProxy(ctypes.byref(defaultCallbacks))


_FMPY_PRINT: list = []  # the loggers given back to FMPy's proxy: alive as long as the tests
