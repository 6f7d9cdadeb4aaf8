"""`check` reports the balance of the component it checks: the line `C: N equations, M unknowns
(S states, A algebraic, D discrete)` before `checks out`, the variables no equation determines
and the equations beyond what the unknowns need as notes at their places, an error with
--strict where the counts differ; `plan --format json` has the same under "balance"."""

from __future__ import annotations

import json
import re

import pytest

from conftest import LIBRARY, ROOT, SPECS

LINE = re.compile(r"^(?P<component>\S+): (?P<equations>\d+) equations, (?P<unknowns>\d+) unknowns "
                  r"\((?P<states>\d+) states, (?P<algebraic>\d+) algebraic, "
                  r"(?P<discrete>\d+) discrete\)$", re.M)

PINS = """
component Resistor {
    param R = 1 [Ohm];
    var v_p [V], v_n [V], i [A], i_n [A];
    pole p = (v_p, flow i);
    pole n = (v_n, flow i_n);
    i + i_n = 0;
    v_p - v_n = R*i;
}

component Source {
    param U = 1 [V];
    var v_p [V], v_n [V], i [A], i_n [A];
    pole p = (v_p, flow i);
    pole n = (v_n, flow i_n);
    i + i_n = 0;
    v_p - v_n = U;
}

component Ground {
    var v [V], i [A];
    pole p = (v, flow i);
    v = 0;
}
"""


def counts(result) -> dict:
    m = LINE.search(result.out)
    assert m, result.out
    return {k: (v if k == "component" else int(v)) for k, v in m.groupdict().items()}


def balance_json(cli, path, *args) -> dict:
    r = cli("plan", path, "--format", "json", *args)
    assert r.code == 0, r.err
    return json.loads(r.out)["balance"]


def caret_under(err: str, source_line: str) -> int:
    """The column (1-based) of the caret under `source_line` in rendered diagnostics."""
    lines = err.splitlines()
    i = lines.index(source_line)
    return lines[i + 1].index("^") + 1


def test_a_balanced_component_prints_its_line_before_checks_out(cli, write):
    path = write("heater.spec", """
        component Heater {
            param C = 1000;
            param G = 10;
            var T, Q_loss, Q;
            discrete on = 1;
            init T = 290;
            C*der(T) = Q - Q_loss;
            Q_loss = G*(T - 280);
            Q = 500*on;
            when T > 300 { on := 0; }
            when T < 295 { on := 1; }
            assert T > 0 "above absolute zero";
            simulate { stop = 10; }
        }
    """)
    r = cli("check", path)
    assert r.code == 0, r.err
    lines = r.out.splitlines()
    assert lines == ["Heater: 4 equations, 4 unknowns (1 states, 2 algebraic, 1 discrete)",
                     f"{path}: component `Heater` checks out"]
    assert "balanced" not in r.err
    assert cli("check", path, "--strict").code == 0


def test_an_open_input_is_named_at_its_declaration(cli, write):
    path = write("lag.spec", """
        component Lag {
            param tau = 0.1;
            var u, y;
            tau*der(y) = u - y;
        }
    """)
    r = cli("check", path)
    assert r.code == 0
    assert counts(r) == {"component": "Lag", "equations": 1, "unknowns": 2, "states": 1,
                         "algebraic": 1, "discrete": 0}
    assert f"{path}:1:11: note: component `Lag` is not balanced: 1 equation for 2 unknowns" \
        in r.err
    assert f"{path}:3:9: note: `u` is determined by no equation: an input of the component" \
        in r.err
    assert caret_under(r.err, "    var u, y;") == 9
    assert r.out.splitlines()[-1].endswith("checks out")


def test_a_variable_in_no_equation_is_open(cli, write):
    path = write("m.spec", "component M {\n    var x, y;\n    x = 1;\n}\n")
    r = cli("check", path)
    assert counts(r)["equations"] == 1 and counts(r)["unknowns"] == 2
    assert f"{path}:2:12: note: `y` is in no equation" in r.err


def test_an_extra_equation_is_named_at_its_place(cli, write):
    path = write("twice.spec", """
        component Twice {
            var x, y;
            x = 1;
            y = 2*x;
            y = 3;
        }
    """)
    r = cli("check", path)
    assert r.code == 0
    assert counts(r)["equations"] == 3 and counts(r)["unknowns"] == 2
    assert f"{path}:5:5: note: `y = 3` is beyond what the unknowns need: the other equations " \
        "determine `y` already" in r.err
    lines = r.err.splitlines()
    i = lines.index("    y = 3;")
    assert lines[i + 1] == "    ^~~~~"


def test_strict_makes_an_unbalanced_component_an_error(cli, write):
    under = write("under.spec", "component U {\n    var u, y;\n    der(y) = u;\n}\n")
    over = write("over.spec", "component O {\n    var x;\n    x = 1;\n    x = 2;\n}\n")
    for path, component in ((under, "U"), (over, "O")):
        r = cli("check", path, "--strict")
        assert r.code == 1, r.err
        assert f"error: component `{component}` is not balanced" in r.err
        assert "checks out" not in r.out
        assert cli("check", path).code == 0


def test_plan_json_has_the_balance(cli, write):
    gain = write("gain.spec", """
        component Gain {
            param k = 2;
            var u, y;
            y = k*u;
            goal u -> y;
        }
    """)
    assert balance_json(cli, gain) == {"equations": 1, "unknowns": 2, "states": 0,
                                        "algebraic": 2, "discrete": 0, "open": ["u"],
                                        "extra": []}
    twice = write("twice.spec", "component T {\n    var x, y;\n    x = 1;\n    y = 2*x;\n"
                  "    y = 3;\n    goal -> x;\n}\n")
    b = balance_json(cli, twice)
    assert (b["equations"], b["unknowns"], b["open"], b["extra"]) == (3, 2, [], ["y = 3"])


def test_discrete_variables_count_one_equation_each(cli, write):
    # `n` by its `when` bodies (two of them), `kept` by its start value alone
    path = write("d.spec", """
        component D {
            var x;
            discrete n = 0, kept = 3;
            init x = 1;
            der(x) = -x;
            when x < 0.5 { n := n + 1; }
            when x < 0.2 { n := n + 10; }
            simulate { stop = 1; }
        }
    """)
    r = cli("check", path)
    assert r.code == 0, r.err
    assert counts(r) == {"component": "D", "equations": 3, "unknowns": 3, "states": 1,
                         "algebraic": 0, "discrete": 2}
    b = balance_json(cli, path)
    assert (b["discrete"], b["states"], b["open"], b["extra"]) == (2, 1, [], [])


def test_a_for_counts_per_element(cli, write):
    path = write("f.spec", """
        component F {
            const N = 4;
            var x[N], total;
            for i in 1:N { der(x[i]) = -i*x[i]; }
            total = sum(x[i] for i in 1:N);
            simulate { stop = 1; }
        }
    """)
    r = cli("check", path, "--strict")
    assert r.code == 0, r.err
    assert counts(r) == {"component": "F", "equations": 5, "unknowns": 5, "states": 4,
                         "algebraic": 1, "discrete": 0}
    extra = write("g.spec", "component G {\n    const N = 3;\n    var x[N];\n"
                  "    for i in 1:N { x[i] = i; }\n    x[2] = 5;\n}\n")
    r = cli("check", extra)
    assert counts(r)["equations"] == 4 and counts(r)["unknowns"] == 3
    assert f"{extra}:5:5: note: `x[2] = 5` is beyond what the unknowns need" in r.err


def test_connection_equations_count(cli, write):
    write("pins.spec", PINS)
    path = write("circuit.spec", """
        import "pins.spec";
        component Circuit {
            Source s(U = 10);
            Resistor r(R = 5);
            Ground g;
            var i [A];
            i = r.i;
            connect(s.p, r.p);           // 1 equality, 1 flow sum
            connect(r.n, s.n, g.p);      // 2 equalities, 1 flow sum
        }
    """)
    r = cli("check", path, "--strict")
    assert r.code == 0, r.err
    # 11 unknowns: 4 + 4 + 2 of the instances, i; 11 equations: 2 + 2 + 1 of the instances,
    # i = r.i, 2 + 3 of the connections
    assert counts(r) == {"component": "Circuit", "equations": 11, "unknowns": 11, "states": 0,
                         "algebraic": 11, "discrete": 0}


def test_relations_determine_their_outputs_and_subtask_inputs(cli, write):
    write("solvers.py", "def bisect(f, lo, hi):\n    return lo\n")
    write("geometry.py", "def polar(x, y):\n    return x, y\n")
    root = write("root.spec", """
        component Root {
            param a = 2;
            param lo = 0;
            param hi = 10;
            var x, fx, root;
            fx = x^2 - a;
            [x -> fx], lo, hi -> root {solvers.bisect scalar};
            goal -> root;
        }
    """)
    r = cli("check", root, "--strict")
    assert r.code == 0, r.err
    assert counts(r)["equations"] == 3 and counts(r)["unknowns"] == 3
    polar = write("polar.spec", """
        component Polar {
            var x, y, r, phi;
            x, y -> r, phi {geometry.polar};
            x = 1;
            y = 1;
            r = 2;
        }
    """)
    r = cli("check", polar)
    assert counts(r)["equations"] == 5 and counts(r)["unknowns"] == 4
    assert f"{polar}:6:5: note: `r = 2` is beyond what the unknowns need" in r.err


def test_inits_initial_equations_and_asserts_are_no_equations(cli, write):
    path = write("b.spec", """
        component Balance {
            param k = 100;
            param m = 1;
            param F = 5;
            var x, v;
            der(x) = v;
            m*der(v) = F - k*x;
            init v = 0;
            initial { der(v) = 0; }
            assert x < 1 "in range";
            simulate { stop = 1; }
        }
    """)
    r = cli("check", path, "--strict")
    assert r.code == 0, r.err
    assert counts(r) == {"component": "Balance", "equations": 2, "unknowns": 2, "states": 2,
                         "algebraic": 0, "discrete": 0}


def test_equations_that_index_reduction_differentiates_count_once(cli, write):
    path = write("gear.spec", """
        component Gear {
            param ratio = 10;
            var phi_a, phi_b, w_a, w_b, tau_a, tau_b;
            der(phi_a) = w_a;
            der(phi_b) = w_b;
            der(w_a) = 1 + tau_a;
            2*der(w_b) = tau_b;
            phi_a = ratio*phi_b;
            ratio*tau_a + tau_b = 0;
            init phi_a = 1;
            simulate { stop = 1; }
        }
    """)
    r = cli("check", path, "--strict")
    assert r.code == 0, r.err
    assert counts(r) == {"component": "Gear", "equations": 6, "unknowns": 6, "states": 4,
                         "algebraic": 2, "discrete": 0}
    data = json.loads(cli("plan", path, "--format", "json").out)
    assert data["index_reduction"]["differentiated"]  # the plan differentiates, the count not
    assert (data["balance"]["equations"], data["balance"]["unknowns"]) == (6, 6)


def test_a_test_bench_component_names_its_input(cli):
    r = cli("check", LIBRARY / "servovalve" / "servovalve.spec")
    assert r.code == 0, r.err
    assert "note: `U` is determined by no equation: an input of the component" in r.err


MSL = sorted((SPECS / "msl").glob("*.spec")) + sorted((ROOT / "tests" / "specs" / "msl")
                                                      .glob("*.spec"))


@pytest.mark.parametrize("path", MSL, ids=lambda p: p.stem)
def test_the_msl_examples_are_balanced(cli, path):
    r = cli("check", path, "--strict")
    assert r.code == 0, r.err
    c = counts(r)
    assert c["equations"] == c["unknowns"]
    assert "determined by no equation" not in r.err and "beyond what" not in r.err


def test_the_servovalve_is_balanced(cli):
    r = cli("check", SPECS / "servovalve" / "fig4_step.spec", "--strict")
    assert r.code == 0, r.err
    c = counts(r)
    assert c["equations"] == c["unknowns"] == 157


def test_an_option_takes_an_equation_away(cli, write):
    # `0 = if useInput then 0 else u - u0`: with the option the equation is gone (not an
    # extra `0 = 0`) and `u` is an input the user gives, as a Modelica conditional input
    path = write("option.spec", """
    component Src {
        const Boolean useInput = false "the value from an input";
        param u0 = 2;
        var u "the input (with useInput)", y;
        0 = if useInput then 0 else u - u0;
        y = 3*u;
    }
    component Top {
        Src a;
        Src b(useInput = true);
        b.u = time;
        simulate { stop = 1; output = 0.5; record = (a.y, b.y); }
    }
    """)
    r = cli("check", path)
    assert r.code == 0 and "Top: 4 equations, 4 unknowns" in r.out, r.out + r.err
    assert "not balanced" not in r.err
    r = cli("check", path, "--component", "Src")
    assert "Src: 2 equations, 2 unknowns" in r.out
    r = cli("run", path)
    assert r.code == 0 and "a.y = 6" in r.out and "b.y = 3" in r.out
