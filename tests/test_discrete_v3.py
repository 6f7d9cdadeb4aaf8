"""The discrete part of language v3, end to end on both backends: Boolean and Integer types,
discrete equations, `pre`, `edge`, `change`, `initial()`, `elsewhen`, `when {...}` lists, the
event iteration's rule, typed parameters on the command line and in sweeps, and every error at
its place."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import read_csv
from test_diagnostics import first

BACKENDS = ["python", "native"]


def run_npz(cli, path, tmp_path, *flags):
    out = tmp_path / "r.npz"
    r = cli("run", path, "--out", out, *flags)
    assert r.code == 0, r.err
    return np.load(out), r


THERMOSTAT = """
component Thermostat {
    param T_set = 20;
    discrete Boolean on;
    discrete Integer starts = 0;
    var T;
    init T = 15;
    der(T) = (if on then 2 else 0) - 0.1*(T - 10);
    on = if pre(on) then T < T_set + 2 else T < T_set - 2;
    when edge(on) { starts := starts + 1; }
    simulate { stop = 30; output = 0.5; record = (T, on, starts); }
}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_thermostat_by_a_discrete_equation_with_hysteresis(cli, write, tmp_path, backend):
    data, r = run_npz(cli, write("t.spec", THERMOSTAT), tmp_path, "--backend", backend)
    T, on, starts = data["T"][:, 0], data["on"][:, 0], data["starts"][:, 0]
    assert on[0] == 1 and starts[0] == 0  # on from the start in the cold room, no `when`
    assert set(on) == {0.0, 1.0} and set(starts) == {0.0, 1.0, 2.0, 3.0}
    # closed form while heating from 15: T = 30 - 15 exp(-0.1 t) reaches 22 at t = 10 ln(15/8)
    t_off = 10 * math.log(15 / 8)
    times = data["time"]
    assert np.all(on[(times < t_off - 1e-3)] == 1) and on[np.searchsorted(times, t_off) + 1] == 0
    # the switching times: off at 22, on at 18, each within the tube
    assert np.all(T[on == 1] < 22 + 1e-6) and np.all(T[on == 0] > 18 - 1e-6)
    events = np.unique(data["events_time"])  # the instants (an instant logs all it did)
    assert len(events) == 6 and events[0] == pytest.approx(t_off, rel=1e-4)


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_integer_counter_counts_exactly(cli, write, tmp_path, backend):
    path = write("c.spec", """
        component Counter {
            discrete Integer ticks = 0, crossings = 0;
            var y;
            init y = 0;
            der(y) = cos(time);
            when sample(0, 0.1) { ticks := ticks + 1; }
            when y > 0.5 { crossings := crossings + 1; }
            simulate { stop = 13; output = 0.25; record = (y, ticks, crossings); }
        }
    """)
    out = tmp_path / "c.csv"
    r = cli("run", path, "--out", out, "--backend", backend)
    assert r.code == 0, r.err
    header, rows = read_csv(out)
    ticks, crossings = rows[:, header.index("ticks")], rows[:, header.index("crossings")]
    assert ticks[-1] == 131 and crossings[-1] == 2  # 0, 0.1, ..., 13; 2 of sin
    assert all(float(v).is_integer() for v in ticks)
    column = header.index("ticks")  # printed as whole numbers, never 130.99999
    assert all(line.split(",")[column].isdigit() for line in out.read_text().splitlines()[1:])
    assert "ticks = 131" in r.out


BRANCHES = """
component Branches {
    discrete Integer which = 0, listed = 0, starts = 0, changes = 0, hits = 0;
    discrete Boolean up;
    var x;
    init x = 0;
    der(x) = 1;
    up = x > 0.5;
    when x > 0.3 { which := 1; } elsewhen x > 0.2 { which := 2; } elsewhen x > 0.7 { which := 3; }
    when {x > 0.25, x > 0.45, sample(0.6, 1)} { listed := listed + 1; }
    when initial() { starts := starts + 1; }
    when change(up) { changes := changes + 1; }
    when edge(up) { hits := hits + 10; }
    simulate { stop = 1; output = 0.05; record = (which, listed, starts, up, changes, hits); }
}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_elsewhen_lists_initial_change_and_edge(cli, write, tmp_path, backend):
    data, _ = run_npz(cli, write("b.spec", BRANCHES), tmp_path, "--backend", backend)
    t = data["time"]

    def at(name, time):
        return data[name][np.argmin(np.abs(t - time)), 0]

    # elsewhen: the first branch whose condition turned true
    assert [at("which", s) for s in (0.1, 0.25, 0.35, 0.65, 0.75)] == [0, 2, 1, 1, 3]
    # a list fires when any of its conditions turns true: 0.25, 0.45, the sample at 0.6
    assert [at("listed", s) for s in (0.2, 0.3, 0.5, 0.65)] == [0, 1, 2, 3]
    assert np.all(data["starts"][:, 0] == 1)  # initial(): once, at the start
    assert at("up", 0.45) == 0 and at("up", 0.55) == 1
    assert data["changes"][-1, 0] == 1 and data["hits"][-1, 0] == 10


@pytest.mark.parametrize("backend", BACKENDS)
def test_one_round_reads_pre_values_and_this_rounds_discrete_equations(cli, write, tmp_path,
                                                                       backend):
    path = write("r.spec", """
        component Rounds {
            discrete Integer n = 0, seen = 0, chain = 0;
            discrete Boolean big;
            var x;
            init x = 0;
            der(x) = 1;
            big = n >= 3;
            chain = if big then 100 else n;
            when x > 0.5 { n := n + 1; }
            when n == 1 { n := n + 1; }
            when n == 2 { n := n + 1; }
            when edge(big) { seen := pre(n); }
            simulate { stop = 1; output = 0.25; record = (n, seen, big, chain); }
        }
    """)
    data, _ = run_npz(cli, path, tmp_path, "--backend", backend)
    # at x = 0.5: n := 1, then 2, then 3 in later rounds; big follows in the round after
    assert data["n"][-1, 0] == 3 and data["big"][-1, 0] == 1 and data["chain"][-1, 0] == 100
    assert data["seen"][-1, 0] == 3
    assert len(np.unique(data["events_time"])) == 1  # one instant


@pytest.mark.parametrize("backend", BACKENDS)
def test_div_mod_and_integer(cli, write, tmp_path, backend):
    path = write("d.spec", """
        component D {
            param Integer a = -7;
            param Integer b = 2;
            discrete Integer q, m, f, g;
            var x;
            init x = 0;
            der(x) = 1;
            q = div(a, b);
            m = mod(a, b + 1);
            f = integer(-2.5);
            g = integer(x*10);
            simulate { stop = 1; output = 0.5; record = (q, m, f, g); }
        }
    """)
    data, _ = run_npz(cli, path, tmp_path, "--backend", backend)
    assert data["q"][0, 0] == -3  # truncated toward zero
    assert data["m"][0, 0] == 2  # -7 - floor(-7/3)*3
    assert data["f"][0, 0] == -3
    assert data["g"][0, 0] == 0  # evaluated at events only: none here after the start


TYPED = """
component S {
    param Boolean useSupport = false;
    param Integer n = 3;
    var x;
    init x = 1;
    der(x) = if useSupport then -n*x else -x;
    simulate { stop = 1; output = 0.5; record = (x); {sweep} }
}
"""


@pytest.mark.parametrize("value, rate", [("true", 4), ("1", 4), ("false", 1), ("0", 1)])
def test_set_of_a_boolean_and_an_integer(cli, write, tmp_path, value, rate):
    data, _ = run_npz(cli, write("s.spec", TYPED.replace("{sweep}", "")), tmp_path,
                      "--set", f"useSupport={value}", "--set", "n=4")
    assert data["x"][-1, 0] == pytest.approx(math.exp(-rate), rel=1e-4)


def test_a_real_value_for_an_integer_parameter_is_an_error(cli, write):
    path = write("s.spec", TYPED.replace("{sweep}", ""))
    r = cli("run", path, "--set", "n=4.5")
    assert r.code == 1 and "`n` is an Integer, and `4.5` is a Real" in r.err
    r = cli("run", path, "--set", "useSupport=2")
    assert r.code == 1 and "`useSupport` is a Boolean" in r.err


def test_a_sweep_of_a_boolean_is_labelled_true_and_false(cli, write, tmp_path):
    path = write("s.spec", TYPED.replace("{sweep}", "sweep useSupport = [false, true];"))
    out = tmp_path / "s.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header = out.read_text().splitlines()[0]
    assert header == "time,x[useSupport=false],x[useSupport=true]"


# ---- errors at their places ------------------------------------------------------------------


@pytest.mark.parametrize("body, line, col, message", [
    ("param Boolean b = 1;", 2, 23, "a number where a Boolean is expected"),
    ("param Integer n = 2.5;", 2, 23, "`n` is an Integer, and `2.5` is a Real"),
    ("var x;\n    der(x) = if x then 1 else 0;", 3, 17,
     "a number where a Boolean is expected: the condition of an `if` takes a Boolean"),
    ("discrete Boolean on;\n    var y;\n    y = on + 1;", 4, 9,
     "a Boolean where a number is expected: `on` is a Boolean"),
    ("discrete Integer m;\n    var x;\n    der(x) = 1;\n    m = x;", 5, 9,
     "`m` is an Integer, and `x` is a Real: convert it with `integer(x)`"),
    ("discrete Integer m;\n    when time > 1 { m := 1.5; }", 3, 26, "`m` is an Integer"),
    ("discrete Boolean on;\n    var x;\n    der(x) = 1;\n    on = pre(x) > 1;", 5, 14,
     "`x` is a continuous variable; `pre` takes a `discrete` variable"),
    ("var x;\n    der(x) = 1;\n    assert initial() \"no\";", 4, 12,
     "`initial()` stands in `when` conditions and bodies and in discrete equations"),
    ("discrete Boolean b;\n    var x;\n    der(x) = 1;\n    when x > 1 and 2 { b := true; }", 5, 20,
     "a number where a Boolean is expected: `and` takes a Boolean"),
    ("discrete Boolean b;\n    when time > 1 { b := 3; }", 3, 26,
     "a number where a Boolean is expected: `b` is a Boolean"),
])
def test_type_errors_at_their_places(cli, write, body, line, col, message):
    r = cli("check", write("e.spec", "component E {\n    " + body + "\n}\n"))
    assert r.code == 1, r.err
    got = first(r)
    assert got[:2] == (line, col) and message in got[2], got


def test_two_definitions_are_an_error_naming_both(cli, write):
    path = write("e.spec", """
        component E {
            discrete Boolean on;
            var x;
            der(x) = 1;
            on = x > 1;
            when x > 2 { on := false; }
            simulate { stop = 1; }
        }
    """)
    r = cli("check", path)
    assert r.code == 1
    assert first(r)[:2] == (6, 18) and "defined by a discrete equation" in first(r)[2]
    assert "e.spec:5:5: note: its discrete equation is here" in r.err


def test_discrete_equations_in_a_loop_are_an_error(cli, write):
    path = write("e.spec", """
        component E {
            discrete Integer a, b;
            a = b + 1;
            b = a + 1;
            simulate { stop = 1; }
        }
    """)
    r = cli("check", path)
    assert r.code == 1 and "read one another's new values in a loop" in r.err


def test_an_event_iteration_that_does_not_settle_names_the_variables(cli, write):
    path = write("e.spec", """
        component E {
            discrete Boolean b;
            var x;
            init x = 0;
            der(x) = 1;
            b = not pre(b);
            simulate { stop = 1; }
        }
    """)
    for backend in BACKENDS:
        r = cli("run", path, "--backend", backend)
        assert r.code == 1
        assert first(r)[:2] == (6, 5)
        assert "does not settle in 100 rounds: `b` keep changing" in first(r)[2]


def test_new_reserved_words(cli, write):
    r = cli("check", write("e.spec", "component E {\n    var Integer;\n}\n"))
    assert r.code == 1 and first(r)[:2] == (2, 9)
    assert "reserved word since version 3" in first(r)[2]


ROOM = """
import blocks;
component Room {
    param Tref = 293;
    blocks.OnOffController c(bandwidth = 2);
    var T;
    init T = 280;
    c.u = T;
    c.reference = Tref;
    der(T) = (if c.y then 1 else 0) - 0.01*(T - 270);
    simulate { stop = 400; output = 0.5; record = (T, c.y); }
}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_library_on_off_controller_heats_a_cold_room_from_the_start(cli, write, tmp_path,
                                                                        backend):
    # MSL's OnOffController: a discrete equation with pre(y), here inside an instance
    data, r = run_npz(cli, write("room.spec", ROOM), tmp_path, "--backend", backend)
    T, on, t = data["T"][:, 0], data["c.y"][:, 0], data["time"]
    assert on[0] == 1 and T[1] > T[0]  # on at t = 0: heated from the start
    settled = t > 100
    assert np.all((T[settled] > 292 - 0.05) & (T[settled] < 294 + 0.05))  # within the band
    assert set(on[settled]) == {0.0, 1.0}
