"""High-index models and the start problem (language v2): the planner differentiates the
constraints among states, keeps as many states as the model has degrees of freedom, and solves
the start from `init`s and `initial` equations; each failure at its place."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import read_csv, values
from test_diagnostics import first

GEAR = """
/// Two inertias on an ideal gear, a constant torque on the first.
component Gear {{
    param Ja = 1;
    param Jb = 2;
    param ratio = 10;
    param T = 1;
    var phi_a, phi_b, w_a, w_b, tau_a, tau_b;
    der(phi_a) = w_a;
    der(phi_b) = w_b;
    Ja*der(w_a) = T + tau_a;
    Jb*der(w_b) = tau_b;
    phi_a = ratio*phi_b;
    ratio*tau_a + tau_b = 0;
    {extra}
    simulate {{ stop = 1; output = 0.1; record = (phi_a, phi_b, w_a); }}
}}
"""


def run(cli, path, tmp_path, *extra):
    out = tmp_path / "out.csv"
    r = cli("run", path, "--out", out, *extra)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    return {name: data[:, k] for k, name in enumerate(header)}


def test_a_gear_pair_against_its_closed_form(cli, write, tmp_path):
    c = run(cli, write("gear.spec", GEAR.format(extra="")), tmp_path)
    t = c["time"]
    accel = 1 / (1 + 2 / 10**2)  # the torque over the inertia seen at shaft a
    assert np.allclose(c["phi_a"], accel * t**2 / 2, rtol=1e-6, atol=1e-9)
    assert np.allclose(c["phi_b"], c["phi_a"] / 10, rtol=1e-9, atol=1e-12)
    assert np.allclose(c["w_a"], accel * t, rtol=1e-6, atol=1e-9)


def test_the_plan_says_what_was_differentiated(cli, write):
    path = write("gear.spec", GEAR.format(extra=""))
    r = cli("plan", path)
    assert r.code == 0
    assert "given: time, 2 states (phi_b, w_b)" in r.out
    assert "index reduction: 3 equations differentiated; states kept: phi_b, w_b; demoted to " \
           "algebraic: phi_a, w_a" in r.out
    assert "0 = phi_a - phi_b*ratio  twice" in r.out
    data = json.loads(cli("plan", path, "--format", "json").out)["index_reduction"]
    assert data["states"] == ["phi_b", "w_b"] and data["demoted"] == ["phi_a", "w_a"]
    assert {"equation": "0 = phi_a - phi_b*ratio", "times": 2,
            "place": {"file": str(path), "line": 12, "column": 5}} in data["differentiated"]


def test_a_state_hint_chooses_the_states(cli, write):
    r = cli("plan", write("gear.spec", GEAR.format(extra="state phi_a, w_a;")))
    assert "states kept: phi_a, w_a; demoted to algebraic: phi_b, w_b" in r.out


def test_inits_of_demoted_states_determine_the_start(cli, write, tmp_path):
    c = run(cli, write("gear.spec", GEAR.format(extra="init phi_a = 1;")), tmp_path)
    assert c["phi_a"][0] == pytest.approx(1) and c["phi_b"][0] == pytest.approx(0.1)
    consistent = GEAR.format(extra="init phi_a = 1; init phi_b = 0.1;")
    c = run(cli, write("gear.spec", consistent), tmp_path)
    assert c["phi_a"][0] == pytest.approx(1)


def test_inconsistent_inits_are_an_error_at_the_init(cli, write, tmp_path):
    path = write("gear.spec", GEAR.format(extra="init phi_a = 1; init phi_b = 0.2;"))
    out = tmp_path / "out.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 1 and not out.exists()
    line, column, message = first(r)
    assert (line, column) == (14, 5)
    assert message.startswith("the start is over-determined and inconsistent: `init phi_a` "
                              "(index reduction demoted it from the states) does not hold")


def test_two_capacitors_in_parallel(cli, write, tmp_path):
    """A loop of capacitors: one voltage for both, the charge shared by capacitance."""
    path = write("par.spec", """
        import electrical;
        component Parallel {
            electrical.Capacitor c1(C = 1);
            electrical.Capacitor c2(C = 3);
            electrical.Resistor r(R = 2);
            electrical.Ground g;
            connect(c1.p, c2.p, r.p);
            connect(c1.n, c2.n, r.n, g.p);
            init c1.v = 1;
            simulate { stop = 4; output = 0.5; record = (c1.v, c2.v, c2.i); }
        }
    """)
    c = run(cli, path, tmp_path)
    t = c["time"]
    assert np.allclose(c["c1.v"], np.exp(-t / 8), rtol=1e-5)  # RC = 2 * (1 + 3)
    assert np.allclose(c["c2.v"], c["c1.v"])
    assert np.allclose(c["c2.i"], -3 * np.exp(-t / 8) / 8, rtol=1e-4)


PENDULUM = """
/// A pendulum in Cartesian coordinates (index 3), let go at 30 degrees.
component Pendulum {{
    param L = 1 [m];
    param g = 9.81;
    var x [m], y [m], vx, vy, F, E;
    der(x) = vx;
    der(y) = vy;
    der(vx) = -F*x/L;
    der(vy) = -F*y/L - g;
    x^2 + y^2 = L^2;
    E = (vx^2 + vy^2)/2 + g*y;
    init x = 0.5;
    init y = -sqrt(0.75);
    {hint}
    simulate {{ stop = {stop}; output = 0.001; rtol = 1e-9; atol = 1e-11; record = (x, E); }}
}}
"""


def test_a_cartesian_pendulum_over_ten_periods(cli, write, tmp_path):
    c = run(cli, write("p.spec", PENDULUM.format(hint="state x, vx;", stop=20.5)), tmp_path)
    t, x = c["time"], c["x"]
    assert np.max(np.abs(c["E"] - c["E"][0])) < 1e-6 * abs(c["E"][0])
    down = np.nonzero((x[:-1] > 0) & (x[1:] <= 0))[0]
    crossings = t[down] + (t[down + 1] - t[down]) * x[down] / (x[down] - x[down + 1])
    assert len(crossings) >= 10
    theta = math.pi / 6  # the exact period of the amplitude, by the arithmetic-geometric mean
    period = 2 * math.pi * math.sqrt(1 / 9.81) / _agm(1, math.cos(theta / 2))
    assert np.allclose(np.diff(crossings), period, rtol=1e-5)


def _agm(a, b):
    for _ in range(30):
        a, b = (a + b) / 2, math.sqrt(a * b)
    return a


def test_states_that_stop_determining_the_others_are_an_error(cli, write, tmp_path):
    """With y and vy as states, x is no function of y at the bottom of the swing."""
    path = write("p.spec", PENDULUM.format(hint="state y, vy;", stop=4.5))
    out = tmp_path / "out.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 1 and not out.exists()
    assert "the states that index reduction chose (vy, y) stop determining the others here; " \
           "prefer other states with a hint (`state " in r.err
    assert first(r)[:2] == (10, 5)


def test_initial_equations(cli, write, tmp_path):
    path = write("o.spec", """
        component O {
            var x, v;
            der(x) = v;
            der(v) = 1 - x;
            init v = 2;
            initial { der(v) = 0; }
            simulate { stop = 1; output = 0.25; record = (x, v); }
        }
    """)
    c = run(cli, path, tmp_path)
    assert np.allclose(c["x"], 1 + 2 * np.sin(c["time"]), rtol=1e-5)


@pytest.mark.parametrize("body, place, message", [
    ("initial { a + b = 1; }", (4, 13), "the start equations do not say which states they "
                                        "determine: `a` or `b`; give one of them an `init`"),
    ("initial { der(c) = 0; }", (4, 13), "`der(c)` in an initial equation: `c` is no state"),
    ("initial { init a = 1; }", (4, 13), "`initial { ... }` holds equations"),
    ("for i in 1:2 { initial { a = 1; } }", (4, 18), "`initial` cannot stand inside `for`"),
])
def test_start_errors_at_their_place(cli, write, body, place, message):
    path = write("s.spec", "component S {\n  var a, b, c;\n  der(a) = -a; der(b) = -b; c = 1;\n"
                 f"  {body}\n  simulate {{ stop = 1; }}\n}}\n")
    for command in ("check", "run"):
        r = cli(command, path)
        assert r.code == 1
        line, column, text = first(r)
        assert (line, column) == place and text.startswith(message), r.err


def test_a_genuinely_singular_model_names_the_equations_that_over_determine(cli, write):
    """Two ideal voltage sources in parallel: no differentiation helps, and the error says
    which equations bind the node twice (it used to ask for a current as an extra input)."""
    path = write("par.spec", """
        import electrical;
        component Parallel {
            electrical.StepVoltage a(V = 1);
            electrical.StepVoltage b(V = 2);
            electrical.Capacitor c(C = 1);
            electrical.Ground g;
            connect(a.p, b.p, c.p);
            connect(a.n, b.n, c.n, g.p);
            simulate { stop = 1; }
        }
    """)
    r = cli("run", path)
    assert r.code == 1
    assert "cannot compute `der(c.v)`: the model is structurally singular" in r.err
    assert "computable given" not in r.err
    assert "par.spec:7:5: note: over-determining: connect(a.p, b.p, c.p)" in r.err
    assert "note: over-determining: 0 = a.v - a.offset - a.V*step(time, a.startTime)" in r.err


def test_a_loop_of_capacitors_and_a_cut_set_of_inductors_simply_work(cli, write, tmp_path):
    path = write("cut.spec", """
        import electrical;
        component CutSet {
            electrical.StepVoltage u(V = 1);
            electrical.Inductor l1(L = 1);
            electrical.Inductor l2(L = 3);
            electrical.Resistor r(R = 2);
            electrical.Ground g;
            connect(u.p, l1.p, l2.p);      // two inductors in parallel: a cut set
            connect(l1.n, l2.n, r.p);
            connect(r.n, u.n, g.p);
            simulate { stop = 2; output = 0.5; record = (l1.i, l2.i, r.i); }
        }
    """)
    c = run(cli, path, tmp_path)
    t = c["time"]
    total = (1 - np.exp(-2 * t / 0.75)) / 2  # L = 1*3/(1 + 3) in series with R = 2
    assert np.allclose(c["r.i"], total, atol=1e-6)
    assert np.allclose(c["l1.i"], 3 * c["l2.i"], atol=1e-6)  # shared as 1/L


def test_compute_solves_the_start_problem_first(cli, write):
    path = write("gear.spec", GEAR.format(extra="init phi_a = 1; goal -> phi_b, tau_b;"))
    r = cli("compute", path)
    assert r.code == 0, r.err
    out = values(r.out)
    assert out["phi_b"] == pytest.approx(0.1)
    assert out["tau_b"] == pytest.approx(2 * (1 / 1.02) / 10)  # Jb times the acceleration of b


def test_an_init_of_a_state_the_constraint_fixes_is_checked_without_states(cli, write):
    """`p = 5` fixes the would-be state p: with no state left, the start still checks its
    `init` against the constraint (it once met an internal error)."""
    body = "component Fixed {{ var p, q; der(p) = q; p = 5; init p = {}; " \
           "simulate {{ stop = 0.1; record = (p); }} }}\n"
    r = cli("run", write("bad.spec", body.format(1)))
    assert r.code == 1
    assert "the start is over-determined and inconsistent: `init p`" in r.err
    assert "internal error" not in r.err
    assert cli("run", write("good.spec", body.format(5))).code == 0


def test_an_enclosing_init_replaces_the_instance_s_own(cli, write, tmp_path):
    path = write("outer.spec", "component A { param x0 = 1; var x; der(x) = -x; init x = x0; }\n"
                 "component Top { A a; init a.x = 2; simulate { stop = 1; output = 1; "
                 "record = (a.x); } }\n")
    out = tmp_path / "r.csv"
    assert cli("run", path, "--out", out).code == 0
    assert float(out.read_text().splitlines()[1].split(",")[1]) == 2.0
