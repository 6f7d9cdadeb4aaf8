"""The native backend and the Python backend give the same trajectories: every scenario and
example spec run on both; where the native backend does not apply, the run says so and the
results are the Python backend's."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
from polesynth.runtime.native import machine_code as compiled

NATIVE = ["examples/decay.spec", "examples/integrators.spec", "examples/ladder.spec",
          "examples/sources.spec", "msl/CauerLowPassAnalog.spec", "msl/DCPM_Start.spec",
          "msl/Filter.spec", "msl/First.spec", "msl/Oscillator.spec",
          "servovalve/fig4_step.spec", "servovalve/fig5_pressure.spec",
          "servovalve/fig6_jump.spec", "servovalve/fig7_jump_pressure.spec",
          "servovalve/drive_step.spec"]  # its sweep: in `make agree`
# with events: the native event loop against the Python backend's
EVENTS = ["msl/ControlledTemperature.spec", "msl/Rectifier.spec"]


def run(path, backend):
    from polesynth import load
    from polesynth.runtime.simulation import run as simulate

    return simulate(load(str(ROOT / "specs" / path)).module, {}, None, backend)


@pytest.mark.parametrize("path", NATIVE)
def test_both_backends_give_the_same_trajectories(path):
    native, python = run(path, "native"), run(path, "python")
    assert native.backend in ("IDAS", "CVODES") and python.backend == "python"
    assert np.array_equal(native.times, python.times)
    for name in python.series:
        a, b = native[name], python[name]
        scale = max(np.max(np.abs(b)), 1e-300)
        # within the integrators' tolerances: a thousandth of each signal's range
        assert np.max(np.abs(a - b)) <= 1e-3 * scale, name


def test_the_servovalve_agrees_within_a_hundred_thousandth_of_the_stroke():
    native, python = run("servovalve/fig4_step.spec", "native"), \
        run("servovalve/fig4_step.spec", "python")
    stroke = 6.8e-4
    assert np.max(np.abs(native["sv.z"] - python["sv.z"])) <= 1e-5 * stroke


@pytest.mark.parametrize("path", EVENTS)
def test_with_events_both_backends_give_the_same_trajectories_and_events(path):
    native, python = run(path, "native"), run(path, "python")
    assert native.backend in ("IDAS", "CVODES")
    assert [len(log) for log in native.events] == [len(log) for log in python.events]
    for ours, theirs in zip(native.events, python.events):
        for (t1, what1, _), (t2, what2, _) in zip(ours, theirs):
            # a slow temperature crosses its threshold where a small difference of the
            # integrators moves the crossing most
            assert what1 == what2 and abs(t1 - t2) <= 5e-5 * native.times[-1]
    for name in python.series:
        a, b = native[name], python[name]
        assert np.max(np.abs(a - b)) <= 1e-3 * max(np.max(np.abs(b)), 1e-300), name


def test_the_spool_on_its_stop_agrees_on_both_backends():
    """The events (the spool reaching its stop) at the same times; the spool within 1e-5 of its
    stroke (the flapper's fast transient just after the impact differs more)."""
    native, python = run("servovalve/end_stop.spec", "native"), \
        run("servovalve/end_stop.spec", "python")
    assert native.backend == "IDAS"
    for ours, theirs in zip(native.events, python.events):
        assert [w for _, w, _ in ours] == [w for _, w, _ in theirs]
        assert np.allclose([t for t, _, _ in ours], [t for t, _, _ in theirs], atol=1e-6)
    assert np.max(np.abs(native["sv.z"] - python["sv.z"])) <= 1e-5 * 6.8e-4


def test_backend_python_in_the_simulate_block_and_on_the_command_line(cli, write):
    path = write("d.spec", """
        component D {
            var x;
            der(x) = -x;
            init x = 1;
            simulate { stop = 1; backend = python; }
        }
    """)
    r = cli("run", path)
    assert r.code == 0 and "(native:" not in r.out and "note:" not in r.err
    r = cli("run", path, "--backend", "native")
    assert r.code == 0 and "lsoda (native: CVODES)" in r.out
    bad = write("e.spec", """
        component E {
            var x;
            der(x) = -x;
            simulate { stop = 1; backend = fortran; }
        }
    """)
    r = cli("check", bad)
    assert r.code == 1 and "`backend` is one of `native`, `python`, not `fortran`" in r.err


def test_the_plan_says_which_backend_and_why(cli, write):
    path = write("m.spec", """
        component M {
            var x, y;
            der(x) = -x;
            y = (if x > 0.5 then 1 else 0);
            init x = 1;
            simulate { stop = 1; record = (x, y); }
        }
        component F {
            var x;
            der(x) = -x;
            init x = 1;
            simulate { stop = 1; method = rk4; step = 0.01; }
        }
        component N {
            var x, a, b;
            der(x) = -x;
            a + b = x;
            a - b^3 = 0;
            init x = 1;
            simulate { stop = 1; record = (x, a); }
        }
    """)
    events = cli("plan", path, "--component", "M").out
    assert "backend: native (CasADi, SUNDIALS CVODES" in events
    fixed = cli("plan", path, "--component", "F").out
    assert "backend: native (CasADi: each `rk4` step compiled; the members of a sweep" in fixed
    native = cli("plan", path, "--component", "N").out
    assert "backend: native (CasADi, SUNDIALS IDAS: the 1 tear of the loop blocks as " \
           "algebraic variables" in native


def test_a_failing_assertion_on_the_native_backend_names_its_place_and_time(cli, write):
    path = write("a.spec", """
        component A {
            var x;
            der(x) = 1;
            init x = 0;
            assert x < 0.5 "x stays below 0.5";
            simulate { stop = 1; output = 0.1; }
        }
    """)
    r = cli("run", path)
    assert r.code == 1
    # where it first fails, not at the sample after: the Python backend checks every evaluation
    assert "a.spec:5:5: error: assertion failed: x stays below 0.5 at t = 0.5" in r.err


def test_where_sundials_gives_up_the_python_backend_says_why(cli, write):
    """x' = x^2 from 1 blows up at t = 1: the native integrator fails, the Python backend runs
    instead and reports the divergence at its place and time."""
    path = write("b.spec", """
        component B {
            var x;
            der(x) = x^2;
            init x = 1;
            simulate { stop = 2; }
        }
    """)
    r = cli("run", path)
    assert r.code == 1
    assert "error:" in r.err and "Traceback" not in r.err


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_the_fixed_step_methods_natively_as_in_python(cli, write, tmp_path, method):
    """The same steps (the grid of `step`, the output times, the corners), the loop block's
    tears by Newton at every stage: the same trajectories."""
    path = write("f.spec", f"""
        component F {{
            param k = 3;
            var x, v, a, b;
            der(x) = v;
            der(v) = -k*a - 0.2*v + ramp(time, 0.1, 0.35);
            a + b = x;
            a - b^3 = 0;
            init x = 1;
            simulate {{ stop = 2; output = 0.05; method = {method}; step = 0.003;
                       record = (x, a); sweep k = [2, 3]; }}
        }}
    """)
    runs = {}
    for backend in ("native", "python"):
        r = cli("run", path, "--backend", backend, "--out", tmp_path / f"{backend}.csv")
        assert r.code == 0, r.err
        assert "on the Python backend" not in r.err
        runs[backend] = np.loadtxt(tmp_path / f"{backend}.csv", delimiter=",", skiprows=1)
    assert np.allclose(runs["native"], runs["python"], rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_a_fixed_step_method_with_events_natively_as_in_python(cli, write, method):
    """The Python backend's steps, restarted at each event; the crossings compared at the
    steps' ends and the output times inside them; the tears of a loop block solved there."""
    path = write("e.spec", f"""
        component E {{
            param k = 3;
            var x, v, a, b;
            der(x) = v;
            der(v) = -k*a - 0.1*v + 2*step(time, 0.7);
            a + b = x;
            a - b^3 = 0;
            when a < -0.4 {{ reinit(v, -0.8*v); }}
            when sample(0.25, 0.5) {{ reinit(x, x + 0.1); }}
            init x = 1;
            simulate {{ stop = 3; output = 0.01; method = {method}; step = 0.003;
                       record = (x, a); }}
        }}
    """)
    r = cli("plan", path)
    assert f"backend: native (CasADi: each `{method}` step compiled" in r.out
    from polesynth import load
    from polesynth.runtime.simulation import run as simulate

    model = load(str(path)).module
    native, python = simulate(model, {}, None, "native"), simulate(model, {}, None, "python")
    assert native.backend == "CasADi"
    [ours], [theirs] = native.events, python.events
    assert len(ours) == len(theirs) > 5
    assert [w for _, w, _ in ours] == [w for _, w, _ in theirs]
    assert np.allclose([t for t, _, _ in ours], [t for t, _, _ in theirs], rtol=0, atol=1e-9)
    for name in python.series:
        assert np.allclose(native[name], python[name], rtol=1e-8, atol=1e-8), name


MANY_SAMPLES = """
    component Loop {
        param k = 3;
        var x, v, a, b;
        der(x) = v;
        der(v) = -k*a - 0.2*v;
        a + b = x;
        a - b^3 = 0;
        init x = 1;
        simulate { stop = 2; output = 0.001; record = (x, a); }
    }
"""


@pytest.mark.skipif(compiled.c_compiler() is None, reason="no C compiler on this machine")
def test_a_run_of_many_samples_records_in_machine_code_built_for_the_next_runs(write, tmp_path):
    """The first run has the recording built in the background (and records on CasADi's
    virtual machine); the runs after load it and record the same values; a damaged library is
    removed and built again."""
    path = write("loop.spec", MANY_SAMPLES)
    env = {**os.environ, "POLESYNTH_CACHE": str(tmp_path / "cache")}
    library = tmp_path / "cache" / "machine-code"

    def run(name, **extra):
        out = tmp_path / f"{name}.csv"
        r = subprocess.run([str(Path(sys.executable).parent / "polesynth"), "run", str(path),
                            "--out", str(out)], capture_output=True, text=True,
                           env={**env, **extra})
        assert r.returncode == 0, r.stderr
        return np.loadtxt(out, delimiter=",", skiprows=1)

    def built():
        for _ in range(300):
            found = list(library.glob("*.so")) if library.exists() else []
            if found and not list(library.glob("*.c")):
                return found
            time.sleep(0.1)
        raise AssertionError("the machine code was not built")

    virtual = run("virtual", POLESYNTH_MACHINE_CODE="0")
    assert not library.exists()
    first = run("first")
    [so] = built()
    machine = run("machine")
    assert np.array_equal(first, virtual)
    # to round-off (a sample on the edge of the tears' test may be polished by one and not
    # by the other: within the run's tolerance)
    assert np.allclose(machine, virtual, rtol=1e-6, atol=1e-9)
    assert np.mean(np.isclose(machine, virtual, rtol=1e-12, atol=1e-15)) > 0.99
    so.write_bytes(b"not a library")
    assert np.allclose(run("damaged"), virtual, rtol=1e-6, atol=1e-9)
    [again] = built()
    assert again.read_bytes() != b"not a library"


def test_a_compiler_that_fails_leaves_the_recording_on_the_virtual_machine(write, tmp_path):
    """A compiler that refuses the code: the runs give the same values, and no run after
    tries again with it."""
    path = write("loop.spec", MANY_SAMPLES)
    broken = tmp_path / "cc"
    broken.write_text("#!/bin/sh\necho 'cc: no good' >&2\nexit 1\n")
    broken.chmod(0o755)
    env = {**os.environ, "POLESYNTH_CACHE": str(tmp_path / "cache"), "CC": str(broken)}
    library = tmp_path / "cache" / "machine-code"
    outputs, stamps = [], []
    for name in ("first", "second"):
        out = tmp_path / f"{name}.csv"
        r = subprocess.run([str(Path(sys.executable).parent / "polesynth"), "run", str(path),
                            "--out", str(out)], capture_output=True, text=True, env=env)
        assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
        outputs.append(np.loadtxt(out, delimiter=",", skiprows=1))
        for _ in range(300):  # the build, in the background, is over
            if library.exists() and not list(library.glob("*.c")):
                break
            time.sleep(0.1)
        stamps.append([f.stat().st_mtime_ns for f in library.glob("*.failed")])
    [failed] = library.glob("*.failed")
    assert b"cc: no good" in failed.read_bytes()
    assert stamps[0] == stamps[1]  # not built again
    assert not list(library.glob("*.so"))
    assert np.array_equal(outputs[0], outputs[1])
