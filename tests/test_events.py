"""Hybrid models (language v2): state events located within eventtol, `when` bodies with `:=`,
`reinit` and `terminate`, `sample`, event iteration, and the errors of each."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import read_csv, values
from test_diagnostics import first

BALL = """
/// A ball bouncing on the floor.
component Ball {{
    param r = 0.8 "coefficient of restitution";
    param g = 9.81 [m/s^2];
    discrete bounces = 0;
    var h [m], v [m/s];
    init h = 1;
    der(h) = v;
    der(v) = -g;
    when h <= 0 and v < 0 {{ reinit(v, -r*v); bounces := bounces + 1; }}
    {extra}
    simulate {{ stop = 3; output = 0.01; rtol = 1e-10; atol = 1e-12; {settings}
               record = (h, v, bounces); }}
}}
"""


def impacts(count, g=9.81, r=0.8):
    t, v, out = math.sqrt(2 / g), math.sqrt(2 * g), []
    for _ in range(count):
        out.append((t, v))
        v *= r
        t += 2 * v / g
    return out


@pytest.mark.parametrize("settings", ["", "method = rk4; step = 1e-3;"])
def test_a_bouncing_ball_against_the_closed_form(cli, write, tmp_path, settings):
    path = write("ball.spec", BALL.format(extra="", settings=settings))
    npz = tmp_path / "b.npz"
    r = cli("run", path, "--out", npz)
    assert r.code == 0, r.err
    assert ", 6 events," in r.out
    data = np.load(npz)
    expected = [t for t, _ in impacts(6)]
    assert np.allclose(data["events_time"], expected, atol=1e-9)
    assert all(w.startswith("when h <= 0 and v < 0 (") for w in data["events_what"])
    assert data["bounces"][-1, 0] == 6
    column = data["v"][:, 0]
    after = np.searchsorted(data["time"], expected[0], side="right")
    assert column[after] > 0  # going up again, with r times the speed of impact
    assert column[after] == pytest.approx(0.8 * math.sqrt(2 * 9.81) - 9.81 * (
        data["time"][after] - expected[0]), rel=1e-6)


def test_terminate_ends_the_run_at_its_event(cli, write, tmp_path):
    path = write("ball.spec", BALL.format(
        extra='when bounces >= 3 { terminate("three bounces"); }', settings=""))
    out = tmp_path / "b.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    third = impacts(3)[-1][0]
    assert data[-1, 0] == pytest.approx(third, abs=1e-9)  # the run ends there, with a row
    assert data[-1, 3] == 3 and data[-2, 3] == 2
    npz = tmp_path / "b.npz"
    cli("run", path, "--out", npz)
    events = np.load(npz)
    assert events["events_what"][-1] == "terminate: three bounces"
    assert events["events_time"][-1] == pytest.approx(third, abs=1e-9)


THERMOSTAT = """
component Thermostat {
    param C = 10 [J/K];
    param G = 1 [W/K];
    param Tamb = 20 [K];
    param Pmax = 20 [W];
    discrete on = 1 "heater on (1) or off (0)";
    var T [K], P [W];
    init T = 20;
    C*der(T) = P - G*(T - Tamb);
    P = on*Pmax;
    when T > 25.5 { on := 0; }
    when T < 24.5 { on := 1; }
    simulate { stop = 30; output = 0.1; rtol = 1e-10; atol = 1e-12; record = (T, on); }
}
"""


def test_a_thermostat_switches_at_the_closed_form_times(cli, write, tmp_path):
    npz = tmp_path / "t.npz"
    r = cli("run", write("t.spec", THERMOSTAT), "--out", npz)
    assert r.code == 0, r.err
    t = np.load(npz)["events_time"]
    heat = lambda a, b: 10 * math.log((40 - a) / (40 - b))  # noqa: E731
    cool = lambda a, b: 10 * math.log((a - 20) / (b - 20))  # noqa: E731
    expected = [heat(20, 25.5)]
    while len(expected) < len(t):
        expected.append(expected[-1] + (cool(25.5, 24.5) if len(expected) % 2 else
                                        heat(24.5, 25.5)))
    assert np.allclose(t, expected, atol=1e-7)


def test_a_sampled_controller_holds_its_value_between_samples(cli, write, tmp_path):
    path = write("s.spec", """
        component Sampled {
            param Kp = 2;
            discrete u = 0;
            var y;
            der(y) = u;
            when sample(0, 0.1) { u := Kp*(1 - y); }
            simulate { stop = 0.5; output = 0.05; rtol = 1e-10; atol = 1e-12;
                       record = (y, u); }
        }
    """)
    out = tmp_path / "s.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    y, u = 0.0, 0.0
    for k in range(5):  # by hand: y grows by u*0.1 in each period, u set at its start
        u = 2 * (1 - y)
        rows = (data[:, 0] >= 0.1 * k - 1e-12) & (data[:, 0] < 0.1 * (k + 1) - 1e-12)
        assert np.allclose(data[rows, 2], u)
        y += u * 0.1


def test_an_if_in_an_equation_switches_at_an_event(cli, write, tmp_path):
    path = write("tank.spec", """
        component Tank {
            var h;
            der(h) = if h < 1 then 1 else 0;
            simulate { stop = 3; output = 0.5; rtol = 1e-10; atol = 1e-12; record = (h); }
        }
    """)
    npz = tmp_path / "t.npz"
    r = cli("run", path, "--out", npz)
    assert r.code == 0 and ", 1 event," in r.out
    data = np.load(npz)
    assert data["events_time"][0] == pytest.approx(1.0, abs=1e-9)
    assert np.allclose(data["h"][:, 0], np.minimum(data["time"], 1.0), atol=1e-9)


def test_a_pulse_integrated_over_a_hundred_periods(cli, write):
    path = write("p.spec", """
        component Count {
            var q;
            der(q) = pulse(time, 0.003, 0.01, 0);
            simulate { stop = 1; output = 0.5; }
        }
    """)
    r = cli("run", path)
    assert r.code == 0
    assert values(r.out)["q"] == pytest.approx(100 * 0.003, abs=1e-12)


@pytest.mark.parametrize("body, place, message", [
    ("when x > 1 { y := 1; }", (4, 16), "`y` is no `discrete` variable: `:=` changes only those"),
    ("when x > 1 { reinit(d, 1); }", (4, 23), "`d` is a `discrete` variable: change it with"),
    ("when x > 1 { reinit(y, 1); }", (4, 16), "`reinit` changes a state, and `y` is none"),
    ("y = sample(0, 1);", (4, 7), "`sample(t0, dt)` is true at its instants only"),
])
def test_event_errors_at_their_place(cli, write, body, place, message):
    path = write("e.spec", "component E {\n  var x, y; discrete d = 0;\n  der(x) = 1;\n"
                 f"  {body}\n  simulate {{ stop = 1; }}\n}}\n")
    r = cli("check", path)
    assert r.code == 1
    line, column, text = first(r)
    assert (line, column) == place and text.startswith(message), r.err


def test_two_bodies_assigning_one_variable_at_an_instant(cli, write, tmp_path):
    path = write("e.spec", """
        component Twice {
            discrete d = 0;
            var x;
            der(x) = 1;
            when x > 0.5 { d := 1; }
            when x > 0.5 { d := 2; }
            simulate { stop = 1; }
        }
    """)
    out = tmp_path / "e.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 1 and not out.exists()
    assert "`d` is assigned by two `when`s at the same instant" in r.err


def test_chattering_beyond_maxevents(cli, write):
    path = write("e.spec", """
        component Chatter {
            discrete d = 0;
            var x;
            der(x) = if d > 0.5 then -1 else 1;
            when x > 0 { d := 1; }
            when x < 0 { d := 0; }
            init x = -1e-3;
            simulate { stop = 1; maxevents = 50; }
        }
    """)
    r = cli("run", path)
    assert r.code == 1
    assert "the model chatters: more than 50 events" in r.err


def test_events_true_writes_the_rows_on_both_sides(cli, write, tmp_path):
    path = write("ball.spec", BALL.format(extra="", settings="events = true;"))
    out = tmp_path / "b.csv"
    assert cli("run", path, "--out", out).code == 0
    header, data = read_csv(out)
    first_impact = impacts(1)[0][0]
    rows = data[np.isclose(data[:, 0], first_impact, atol=1e-9)]
    assert len(rows) == 2  # the time twice
    assert rows[0, 2] < 0 < rows[1, 2] and rows[0, 3] == 0 and rows[1, 3] == 1


def test_an_equation_that_keeps_its_own_value_in_a_branch(cli, write):
    path = write("k.spec", """
        component Thermostat {
            var u, y;
            u = time;
            y = (if u < 0.4 then 1 else if u >= 0.6 then 0 else y);
        }
    """)
    r = cli("check", path)
    assert r.code == 1
    line, column, message = first(r)
    assert (line, column) == (4, 57)
    assert message.startswith("in one branch this equation says only `y = y`, which leaves it "
                              "undetermined: a value kept between switchings is a `discrete` "
                              "variable changed by `when`s")


def test_the_plan_says_how_a_sweep_with_events_runs(cli, write):
    r = cli("plan", write("t.spec", THERMOSTAT))
    assert "events: 2 `when`s, 0 relations of `if`s watched; a sweep with events runs member " \
           "by member" in r.out


def test_a_crossing_between_the_ends_of_a_long_step_is_not_missed(cli, write, tmp_path):
    """Nothing but time moves here: the integrator's steps are long, and the crossings are
    compared at every output time inside them."""
    path = write("s.spec", """
        component Count {
            discrete n = 0;
            var y;
            y = sin(time);
            when y > 0.5 { n := n + 1; }
            simulate { stop = 10; record = (y, n); }
        }
    """)
    npz = tmp_path / "s.npz"
    r = cli("run", path, "--out", npz)
    assert r.code == 0, r.err
    expected = [math.asin(0.5), 2 * math.pi + math.asin(0.5)]
    assert np.allclose(np.load(npz)["events_time"], expected, atol=1e-6)


def test_true_and_false_are_no_numbers(cli, write):
    # language v3: `true` is a Boolean literal, and a Boolean is no number
    r = cli("check", write("t.spec", "component A {\n  var x;\n  x = true;\n}\n"))
    assert r.code == 1
    assert first(r) == (3, 7, "a Boolean where a number is expected: `true` is a Boolean; "
                              "write `(if true then 1 else 0)` for a number")


def test_a_relation_of_time_and_parameters_is_a_time_event(cli, write, tmp_path):
    path = write("t.spec", """
        component Late {
            param t0 = 0.3;
            var x;
            der(x) = if time >= t0 + 0.2 then 1 else 0;
            simulate { stop = 1; output = 0.25; record = (x); }
        }
    """)
    npz = tmp_path / "t.npz"
    assert cli("run", path, "--out", npz).code == 0
    data = np.load(npz)
    assert data["events_time"] == pytest.approx([0.5], abs=1e-9)  # the step ends there
    assert np.allclose(data["x"][:, 0], [0, 0, 0, 0.25, 0.5], atol=1e-12)
