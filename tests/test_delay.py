"""`delay(expr, T)` (language v3) through the command line: the past of a run, read exactly at
the integrator's steps; closed forms by the method of steps."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import read_csv

DDE = """
/// der(x) = -x(t - tau), x held at its start value before the start.
component Lagged {
    param tau = 1 [s];
    var x, y, w;
    init x = 1;
    der(x) = -delay(x, tau);
    y = delay(cos(time), 0.5);
    w = delay(delay(cos(time), 0.25), 0.25);    // a delay of a delay: 0.5 in all
    simulate { stop = 3; output = 0.25; record = (x, y, w); }
}
"""


def dde(t):
    """The method of steps for der(x) = -x(t - 1), x = 1 up to t = 1."""
    if t <= 1:
        return 1 - t
    if t <= 2:
        return -(2 * (t - 1) - (t * t - 1) / 2)
    # x(t) = x(2) - integral from 1 to t - 1 of the piece above
    s = t - 1
    integral = -((s - 1) ** 2 - ((s ** 3 - 1) / 3 - (s - 1)) / 2)
    return -0.5 - integral


def columns(cli, path, *extra):
    out = path.with_suffix(".csv")
    r = cli("run", path, "--out", out, *extra)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    return dict(zip(header, data.T)), r


def test_a_delay_differential_equation_follows_the_method_of_steps(cli, write):
    c, r = columns(cli, write("lagged.spec", DDE))
    t = c["time"]
    assert c["x"] == pytest.approx([dde(s) for s in t], abs=2e-6)
    held = np.where(t < 0.5, 1.0, np.cos(np.maximum(t - 0.5, 0)))  # cos(0) before 0.5
    assert c["y"] == pytest.approx(held, abs=1e-6)
    assert c["w"] == pytest.approx(held, abs=1e-4)
    assert "`delay` reads the run's past" in r.err  # the native backend says it cannot


def test_each_member_of_a_sweep_keeps_its_own_past(cli, write):
    path = write("swept.spec", DDE.replace("record = (x, y, w);",
                                           "record = (x); sweep tau = [1, 2];"))
    out = path.with_suffix(".csv")
    r = cli("run", path, "--out", out, "--stop", "2")
    assert r.code == 0, r.err
    header, data = read_csv(out)
    c = dict(zip(header, data.T))
    t = c["time"]
    assert c["x[tau=1]"] == pytest.approx([dde(s) for s in t], abs=2e-6)
    assert c["x[tau=2]"] == pytest.approx(1 - t, abs=1e-9)  # x(t - 2) = 1 all along


def test_a_jump_reappears_a_delay_later(cli, write):
    path = write("jump.spec", """
component Jump {
    discrete u = 0;
    var x, z, y;
    init x = 0; init z = 0;
    der(x) = 1;
    when x > 1 { u := 1; }
    y = delay(u, 0.5);
    der(z) = y;
    simulate { stop = 3; output = 0.25; record = (u, y, z); }
}
""")
    for method in ([], ["--method", "rk4", "--step", "0.01"]):
        c, _ = columns(cli, path, *method)
        t = c["time"]
        assert list(c["y"]) == list(np.where(t > 1.5, 1.0, 0.0))
        assert c["z"] == pytest.approx(np.maximum(t - 1.5, 0), abs=1e-6)


def test_the_plan_lists_the_delays(cli, write):
    r = cli("plan", write("lagged.spec", DDE))
    assert r.code == 0, r.err
    assert "delays: 4 `delay`s, read from the run's history" in r.out
    assert "delay(x, tau)" in r.out
    assert "backend: python: `delay` reads the run's past" in r.out


@pytest.mark.parametrize("call, message, column", [
    ("delay(x, x)", "the delay time of `delay(...)` is known before the run (parameters and "
     "numbers), and `x` is not a parameter", 5),
    ("delay(x)", "`delay` takes 2 arguments, but 1 was given", 9),
])
def test_a_delay_time_must_be_known_before_the_run(cli, write, call, message, column):
    path = write("bad.spec", "component B {\n    var x, y;\n    init x = 1;\n    der(x) = -x;\n"
                 f"    y = {call};\n    simulate {{ stop = 1; }}\n}}\n")
    r = cli("check", path)
    assert r.code == 1
    assert f"bad.spec:5:{column}: error: {message}" in r.err


def test_a_negative_delay_time_is_an_error_at_the_run(cli, write):
    path = write("negative.spec", DDE.replace("param tau = 1 [s];", "param tau = 1 [s];\n"
                                              "    param late = -1 [s];")
                 .replace("delay(cos(time), 0.5)", "delay(cos(time), late)"))
    r = cli("run", path)
    assert r.code == 1
    assert "the delay time of `delay(...)` must not be negative, but it is -1" in r.err


def test_what_cannot_read_a_past_says_so(cli, write, tmp_path):
    path = write("lagged.spec", DDE)
    r = cli("linearize", path)
    assert r.code == 1 and "reads the past: a delay-differential equation has no finite" in r.err
    r = cli("export", path, "--fmi", "2.0", "-o", tmp_path / "m.fmu")
    assert r.code == 1 and "`delay` reads the run's past, which the FMU's C" in r.err
    goal = write("goal.spec", "component G {\n    param T = 1;\n    var x, y;\n    x = 2;\n"
                 "    y = delay(x, T);\n    goal -> y;\n}\n")
    r = cli("compute", goal)
    assert r.code == 1 and "goal.spec:5:5: error: a goal computes one instant" in r.err
