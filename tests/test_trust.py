"""The findings of the trust issue, each on every backend: discrete variables hold exactly what
their `when`s gave them, the native event loop gets past an event at the very start whatever
the CPU's round-off, chattering stops with an error that names the condition, and arithmetic
faults are the model's errors at their place."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, SPECS

import polesynth as ps
from polesynth.runtime.errors import ModelError
from polesynth.runtime.simulation import run as simulate

HERE = ROOT / "tests" / "specs"
BACKENDS = ["native", "python"]


def run(path, backend, **given):
    return simulate(ps.load(str(path)).module, given, None, backend)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_discrete_variable_no_when_assigns_holds_exactly(backend):
    r = run(HERE / "discrete_drift.spec", backend)
    assert r.fallback is None
    for name in ("s", "v", "mode", "startForward", "startBackward"):
        assert np.all(r[name] == 0), (name, r[name].ravel())


def test_a_discrete_variable_a_when_assigns_holds_its_value_on_both_backends():
    native, python = (run(HERE / "discrete_drift.spec", b, F0=50.0) for b in BACKENDS)
    assert native.backend == "IDAS"
    for r in (native, python):
        assert set(np.unique(r["startForward"])) == {0.0, 1.0}
        assert np.all(r["startBackward"] == 0) and np.all(r["mode"] == 0)
    assert np.array_equal(native["startForward"], python["startForward"])
    assert [w for _, w, _ in native.events[0]] == [w for _, w, _ in python.events[0]]
    scale = np.max(np.abs(python["s"]))
    assert np.max(np.abs(native["s"] - python["s"])) <= 1e-3 * scale


@pytest.mark.parametrize("kernels", ["Haswell", "SkylakeX"])
def test_the_native_event_loop_gets_past_an_event_at_the_start_on_any_cpu(kernels):
    """OpenBLAS's kernels for other CPUs round the spool's balance of forces at rest the other
    way (as an AMD EPYC does): the net force crosses 0 at once, by round-off. The native loop
    gets past it and sees the events the Python backend sees."""
    script = (
        "import polesynth as ps\n"
        "from polesynth.runtime.simulation import run\n"
        f"m = ps.load({str(SPECS / 'servovalve' / 'end_stop.spec')!r}).module\n"
        "a, b = run(m, {}, None, 'native'), run(m, {}, None, 'python')\n"
        "print(a.backend, a.fallback is None)\n"
        "print([len(e) for e in a.events] == [len(e) for e in b.events])\n"
        "print(max(abs(x[0] - y[0]) for p, q in zip(a.events, b.events) "
        "for x, y in zip(p, q)) < 1e-6)\n"
        "print(abs(a['sv.z'] - b['sv.z']).max() <= 1e-5 * 6.8e-4)\n")
    env = {**os.environ, "OPENBLAS_CORETYPE": kernels}
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["IDAS", "True", "True", "True", "True"], out.stdout


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_chattering_branch_stops_within_seconds_naming_its_condition(backend):
    out = subprocess.run([sys.executable, "-m", "polesynth.compiler.cli", "run",
                          str(HERE / "chattering_branch.spec"), "--backend", backend],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 1
    assert "error: the model chatters" in out.stderr and "`x > 0` switched" in out.stderr
    assert "chattering_branch.spec:4:5" in out.stderr and "at t = 0.5 s" in out.stderr


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_tear_that_starts_at_zero_is_named_with_the_init_it_needs(cli, backend):
    r = cli("run", HERE / "tear_from_zero.spec", "--backend", backend)
    assert r.code == 1 and "internal error" not in r.err
    assert "tear_from_zero.spec:6:5: error: division by zero in loop block 1 (y = 0)" in r.err
    assert "give `y` an `init` near its solution" in r.err


def test_a_parameter_that_makes_a_component_meaningless_is_named(cli, write):
    lib = SPECS / "lib" / "blocks.spec"
    path = write("pi.spec", f"""
        import "{lib}";
        component PI {{
            blocks.LimPID c(Td = 0);
            var x; init x = 0;
            c.u_s = 1; c.u_m = x;
            der(x) = c.y - x;
            simulate {{ stop = 1; }}
        }}
    """)
    r = cli("run", path)
    assert r.code == 1 and "internal error" not in r.err
    assert "blocks.spec:96:5: error: division by zero in the equation of `der(c.xd)`" in r.err
    assert "parameter `c.Td` = 0 makes it meaningless" in r.err
    with pytest.raises(ModelError, match="parameter `c.Td` = 0"):
        ps.load(str(path)).run()
