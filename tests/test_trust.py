"""The findings of the trust issue, each on every backend: discrete variables hold exactly what
their `when`s gave them, the native event loop gets past an event at the very start whatever
the CPU's round-off, chattering stops with an error that names the condition, and arithmetic
faults are the model's errors at their place. And those of the MSL models: a relation of
`time` is a time event, sample instants within round-off are one, an instant is one event,
the native event is as accurate as the Python one, and the native integration stops at a
`when` it could not integrate past."""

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
    out = subprocess.run([sys.executable, "-m", "polesynth.cli", "run",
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
    path = write("pi.spec", """
        import blocks;
        component PI {
            blocks.LimPID c(Td = 0);
            var x; init x = 0;
            c.u_s = 1; c.u_m = x;
            der(x) = c.y - x;
            simulate { stop = 1; }
        }
    """)
    r = cli("run", path)
    assert r.code == 1 and "internal error" not in r.err
    assert "blocks.spec:96:5: error: division by zero in the equation of `der(c.xd)`" in r.err
    assert "parameter `c.Td` = 0 makes it meaningless" in r.err
    with pytest.raises(ModelError, match="parameter `c.Td` = 0"):
        ps.load(str(path)).run()


TIME_AT_THE_START = """
    /// `time < t0` with t0 the start: a time event where nothing changes.
    component T {
        param t0 = 0 [s];
        var x, u;
        u = (if time < t0 then 0 else 1);
        der(x) = u;
        simulate { stop = 1; record = (x); }
    }
"""

TIME_RELATIONS = """
    /// Relations of `time` at t0: time events, hit exactly, right-continuous as the sources.
    component T {
        param t0 = 0.5 [s];
        var x, u;
        discrete after = 0, from = 0;
        u = (if time > t0 then 1 else 0);
        der(x) = u;
        when time > t0 { after := 1; }
        when time >= t0 { from := 1; }
        simulate { stop = 1; output = 0.1; record = (x, after, from); }
    }
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_relation_of_time_at_the_start_is_no_event(write, backend):
    r = run(write("t.spec", TIME_AT_THE_START), backend)
    assert r.fallback is None
    assert r.events == [[]]
    assert r["x"][-1, 0] == pytest.approx(1.0, rel=1e-9)


@pytest.mark.parametrize("backend", BACKENDS)
def test_relations_of_time_switch_exactly_at_their_time(write, backend):
    r = run(write("t.spec", TIME_RELATIONS), backend)
    assert r.fallback is None
    assert [(t, what) for t, what, _ in r.events[0]] == [
        (0.5, "a branch of an `if` changes: t0 < time"), (0.5, "when time > t0"),
        (0.5, "when time >= t0")]
    assert r["x"][-1, 0] == pytest.approx(0.5, rel=1e-9)
    assert list(r["after"][:, 0]) == list(r["from"][:, 0]) == [0] * 5 + [1] * 6


SAMPLES_IN_ROUND_OFF = """
    /// Two sampled `when`s whose instants coincide in exact arithmetic (k*0.001 and
    /// 0.001 + k*0.001), not in floating point (0.01 and 0.010000000000000002).
    component S {
        var x;
        discrete a = 0, b = 0;
        der(x) = 1;
        when sample(0, 0.001) { a := x; }
        when sample(0.001, 0.001) { b := x; }
        simulate { stop = 0.1; rtol = 1e-6; method = lsoda; record = (x, a, b); }
    }
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_sample_instants_within_round_off_are_one_instant(write, backend):
    r = run(write("s.spec", SAMPLES_IN_ROUND_OFF), backend)
    assert r.fallback is None
    times = [t for t, _, _ in r.events[0]]
    assert len(times) == 201 and len(set(times)) == 101  # each instant once, both `when`s
    later = r.times >= 0.001
    assert np.array_equal(r["a"][later], r["b"][later])


BRANCH_AND_WHEN = """
    /// At the time event t = 0.5 a branch (`f_n <= 0`) and a `when` on what it gives change
    /// at once: one event.
    component E {
        var x, f_n, free;
        discrete m = 0;
        f_n = step(time, 0.5);
        free = (if f_n <= 0 then 1 else 0);
        when free < 0.5 { m := 1; }
        der(x) = 1 - m;
        simulate { stop = 1; record = (x, m); }
    }
"""


def test_an_instant_where_several_things_happen_is_one_event_on_every_backend(cli, write):
    path = write("e.spec", BRANCH_AND_WHEN)
    logs = []
    for backend in BACKENDS:
        r = cli("run", path, "--backend", backend)
        assert r.code == 0 and ", 1 event," in r.out, (backend, r.out)
        logs.append([(t, what) for t, what, _ in run(path, backend).events[0]])
    assert logs[0] == logs[1] == [(0.5, "a branch of an `if` changes: f_n <= 0"),
                                  (0.5, "when free < 0.5")]


def test_the_native_event_is_as_accurate_as_the_python_one_at_the_same_settings():
    """The MSL SlewRateLimiter's last event (where the acceleration leaves its limit) reads
    (u - y)/Td of a lag of Td = 1e-4 s that has settled: the error of the native integrator's
    Newton iteration on that lag moved it 1.2e-6 s, the Python one's 2.7e-7 s."""
    path = HERE / "msl" / "SlewRateLimiter.spec"
    reference = simulate(ps.load(str(path)).module, {}, None, "python",
                         {"rtol": 1e-10, "atol": 1e-12})
    last = lambda r: r.events[0][-1][0]  # noqa: E731
    native, python = (abs(last(run(path, b)) - last(reference)) for b in BACKENDS)
    assert native <= python


STOPPED_AT_ITS_CROSSING = """
    /// i falls at 100 A/s from 1; a `when i <= 0.5` stops it (q := 1, der(i) = 0). Past the
    /// crossing, -100*sign(i) would chatter at i = 0.
    component R {
        var i;
        discrete q = 0;
        der(i) = (if q > 0.5 then 0 else -100*sign(i));
        when i <= 0.5 { q := 1; }
        init i = 1;
        simulate { stop = 0.1; output = 0.00025; record = (i, q); }
    }
"""


def test_the_native_integration_stops_at_a_when_it_cannot_integrate_past(write):
    path = write("r.spec", STOPPED_AT_ITS_CROSSING)
    native, python = (run(path, b) for b in BACKENDS)
    assert native.fallback is None and native.backend == "CVODES"
    assert [w for _, w, _ in native.events[0]] == ["when i <= 0.5"]
    assert native.events[0][0][0] == pytest.approx(python.events[0][0][0], abs=1e-12)
    assert np.max(np.abs(native["i"] - 0.5 - np.maximum(0.5 - 100 * native.times, 0)[:, None])
                  ) <= 1e-6


def test_the_native_backend_carries_the_msl_switch_with_arc():
    path = HERE / "msl" / "SwitchWithArc.spec"
    native, python = (run(path, b) for b in BACKENDS)
    assert native.fallback is None and native.backend == "IDAS"
    assert [w for _, w, _ in native.events[0]] == [w for _, w, _ in python.events[0]]
    for name in ("switch2.i", "switch2.v"):
        assert np.max(np.abs(native[name] - python[name])) <= 1e-3 * np.max(np.abs(python[name]))


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_relation_on_a_state_that_leaves_zero_turns_where_it_leaves(backend):
    r = run(HERE / "leaving_zero.spec", backend)
    assert r.fallback is None
    t = np.ravel(r.times)
    assert np.ravel(r["n"]).tolist() == [1.0 if s > 0.5 else 0.0 for s in t]


@pytest.mark.parametrize("backend", BACKENDS)
def test_no_crossing_against_a_sawtooth_is_lost(backend):
    r = run(HERE / "pwm_sawtooth.spec", backend)
    assert r.fallback is None
    t = np.ravel(r.times)
    # a.fire is on for the first 0.2 ms of every 1 ms: x is d*t at every whole period
    whole = np.isclose(t * 1000, np.round(t * 1000), atol=1e-6)
    assert np.ravel(r["x"])[whole] == pytest.approx(0.2 * t[whole], abs=1e-9)


def test_a_stretch_that_cannot_get_past_a_failure_ends_instead_of_halving_for_ever():
    from conftest import limited

    with limited(60):
        native = run(HERE / "stiff_switch.spec", "native")
    python = run(HERE / "stiff_switch.spec", "python")
    assert native.fallback is not None and "does not get past" in native.fallback
    assert np.ravel(native["p1"])[-1] == pytest.approx(np.ravel(python["p1"])[-1], rel=1e-6)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_tear_crossing_while_the_states_rest_is_located_in_time(backend):
    import math
    from scipy.optimize import brentq

    r = run(HERE / "tear_crossing_at_rest.spec", backend)
    assert r.fallback is None
    # z = 15 where 15 + 0.1*sin(15) = 25*sin(pi*t/2); on from there to the end
    t_on = brentq(lambda t: 25 * math.sin(math.pi * t / 2) - 15 - 0.1 * math.sin(15), 0.3, 0.5)
    assert np.ravel(r["x"])[-1] == pytest.approx(1 - t_on, abs=1e-6)


def test_a_state_reinit_onto_its_threshold_leaves_it_on_the_native_backend():
    native = run(HERE / "reinit_onto_threshold.spec", "native")
    python = run(HERE / "reinit_onto_threshold.spec", "python")
    assert native.fallback is None and native.backend == "CVODES"
    assert [len(e) for e in native.events] == [len(e) for e in python.events]
    assert np.ravel(native["stopped"])[-1] == 0
    assert np.ravel(native["s"])[-1] == pytest.approx(np.ravel(python["s"])[-1], rel=1e-4)
