"""Connections that sum flows (language v2): `flow` members, `connect`, merged sets, the sign
rule for a component's own poles, unconnected flow poles, and the errors of each."""

from __future__ import annotations

import json

import pytest

from conftest import ROOT, values
from test_diagnostics import first

EXAMPLES = ROOT / "specs" / "examples"


def test_a_resistor_network_solved_by_hand(cli):
    r = cli("compute", EXAMPLES / "bridge.spec")
    assert r.code == 0, r.err
    assert values(r.out) == {"i": 5.0, "v_mid": 5.0}
    r = cli("compute", EXAMPLES / "bridge.spec", "--set", "r2.R=1e9", "--set", "r3.R=1e9")
    assert values(r.out)["i"] == pytest.approx(10 / (1 + 5e8))


def test_the_plan_shows_connection_sets_by_their_poles(cli):
    r = cli("plan", EXAMPLES / "bridge.spec")
    assert r.code == 0
    assert "connections: 3 sets" in r.out
    assert "connect(r1.n, r2.p, r3.p)" in r.out
    assert "connect(r2.n, r3.n, source.n, ground.p)" in r.out  # two connects that share r3.n
    data = json.loads(cli("plan", EXAMPLES / "bridge.spec", "--format", "json").out)
    assert {"poles": ["source.p", "r1.p"],
            "place": {"file": str(EXAMPLES / "bridge.spec"), "line": 14, "column": 5}} \
        in data["connections"]


def test_own_poles_connected_inside_take_the_opposite_sign(cli, tmp_path):
    """The ladder's sections connect their own poles to their resistor and capacitor: at the
    end, with the last section open, no current flows and every capacitor is at the source."""
    r = cli("run", EXAMPLES / "ladder.spec", "--set", "U=2")
    assert r.code == 0, r.err
    assert values(r.out)["total"] == pytest.approx(8.0, rel=1e-2)


def test_a_subcircuit_passes_its_current_through(cli, write):
    path = write("sub.spec", f"""
        import "{EXAMPLES / 'pins.spec'}";
        component Twice {{
            var v_p [V], v_n [V], i [A], i_n [A];
            pole p = (v_p, flow i);
            pole n = (v_n, flow i_n);
            pins.Resistor a(R = 1);
            pins.Resistor b(R = 2);
            connect(p, a.p);
            connect(a.n, b.p);
            connect(b.n, n);
        }}
        component Top {{
            pins.VoltageSource s(U = 6);
            Twice t;
            pins.Ground g;
            connect(s.p, t.p);
            connect(t.n, s.n, g.p);
            goal -> t.i, t.a.i, t.b.v_n, s.i;
        }}
    """)
    r = cli("compute", path)
    assert r.code == 0, r.err
    assert values(r.out) == {"t.i": 2.0, "t.a.i": 2.0, "t.b.v_n": 0.0, "s.i": -2.0}


def test_check_lists_the_unconnected_flow_poles(cli, write):
    path = write("open.spec", f"""
        import "{EXAMPLES / 'pins.spec'}";
        component Open {{
            pins.Resistor r;
            pins.Ground g;
            connect(r.p, g.p);
        }}
    """)
    r = cli("check", path)
    assert r.code == 0
    assert "open.spec:3:19: note: flow pole `r.n` is connected to nothing: its flows are 0" in r.err


PINS = """
component Pin {
    var v [V], i [A];
    pole p = (v, flow i);
}
component Hydraulic {
    var p [Pa], q [m^3/s];
    pole port = (p, flow q);
}
component Plain {
    var a, b;
    pole x = (a, b);
}
component Trio {
    var a, b, c;
    pole t = (a, flow b, c);
}
"""


@pytest.mark.parametrize("body, place, message", [
    ("Pin a; Pin b;\n  a.p = b.p;", (12, 3),
     "`a.p` has `flow` members, which sum at a node rather than being equal: join the poles with "
     "`connect(a.p, b.p);`"),
    ("Pin a; Plain b;\n  connect(a.p, b.x);", (12, 16),
     "the poles of this `connect` differ at member 2: it is a `flow` in `a.p` but not in `b.x`"),
    ("Pin a; Trio b;\n  connect(a.p, b.t);", (12, 16),
     "the poles of this `connect` have different lengths: `a.p` has 2 members, `b.t` has 3"),
    ("Pin a; Hydraulic b;\n  connect(a.p, b.port);", (12, 3),
     "`a.p` and `b.port` cannot be connected: member 1 is `V` in one and `Pa` in the other"),
    ("Pin a;\n  connect(a.p);", (12, 3), "`connect` joins two or more poles: `connect(a, b, ...)`"),
    ("Pin a; var z;\n  connect(a.p, z);", (12, 16), "`z` is a variable; `connect` joins poles"),
    ("Pin a; Nest n;\n  connect(a.p, n.inner.p);", (12, 16),
     "`n.inner.p` is a pole inside `n`; `connect` joins the poles of this component and of its "
     "direct instances: give the type of `n` a pole for it"),
])
def test_connection_errors_at_their_place(cli, write, body, place, message):
    path = write("c.spec", PINS + "component Nest { Pin inner; }\ncomponent Top {\n  "
                 + body + "\n}\n")
    r = cli("check", path)
    assert r.code == 1
    line = PINS.count("\n") + 3 + place[0] - 12  # the line of the statement after `body`'s first
    assert first(r) == (line, place[1], message), r.err


def test_v1_poles_join_with_connect_as_equalities(cli, write):
    path = write("v1.spec", """
        component End {
            var p, q;
            pole a = (p, q);
        }
        component Line {
            End left;
            End right;
            left.p = 3;
            left.q = 4;
            connect(left.a, right.a);
            goal -> right.p, right.q;
        }
    """)
    r = cli("compute", path)
    assert r.code == 0, r.err
    assert values(r.out) == {"right.p": 3.0, "right.q": 4.0}
