"""The planner through `polesynth compute` and `polesynth plan`: the examples of the contract,
checked against values worked out by hand, and its diagnostics."""

from __future__ import annotations

import json
import math

import pytest

from conftest import SPECS, values
from test_diagnostics import first


def compute(cli, path, *args):
    r = cli("compute", path, *args)
    assert r.code == 0, r.err
    return values(r.out)


def test_resistors_in_series_in_both_directions(cli):
    spec = SPECS / "examples" / "resistors.spec"
    # i = (u_in - u_out)/(R1 + R2)
    out = compute(cli, spec, "--goal", "u_in, u_out -> i", "--set", "u_in=10", "--set", "u_out=2")
    assert out["i"] == pytest.approx(8 / 400)
    # u_out = u_in - i*(R1 + R2), with R2 overridden
    out = compute(cli, spec, "--goal", "u_in, i -> u_out", "--set", "u_in=10", "--set", "i=0.01",
                  "--set", "R2=500")
    assert out["u_out"] == pytest.approx(10 - 0.01 * 600)


CHAIN = """
    component R {
        param R = 1;
        var u_in, u_out, i;
        pole a = (u_in, i);
        pole b = (u_out, i);
        u_in - u_out = R*i;
    }
    component Chain {
        R r1(R = 1); R r2(R = 2); R r3(R = 3); R r4(R = 4);
        var u0, u4, i;
        u0 = r1.u_in;
        i = r1.i;
        r1.b = r2.a;
        r2.b = r3.a;
        r3.b = r4.a;
        u4 = r4.u_out;
        goal u0, i -> u4;
        goal u0, u4 -> i;
    }
"""


def test_a_chain_of_components_connected_by_poles(cli, write):
    path = write("chain.spec", CHAIN)
    out = compute(cli, path, "--goal", "u0, i -> u4", "--set", "u0=100", "--set", "i=2")
    assert out["u4"] == pytest.approx(100 - 2 * 10)
    out = compute(cli, path, "--goal", "u0, u4 -> i", "--set", "u0=100", "--set", "u4=80")
    assert out["i"] == pytest.approx(2)


def test_the_chain_loop_is_torn_to_one_variable(cli, write):
    path = write("chain.spec", CHAIN)
    r = cli("plan", path, "--goal", "u0, u4 -> i", "--format", "json")
    plan = json.loads(r.out)
    blocks = [s for s in plan["steps"] if s["kind"] == "block"]
    assert len(blocks) == 1 and len(blocks[0]["tears"]) == 1


def test_linear_loop(cli, write):
    path = write("m.spec", "component L {\n var x, y;\n x + y = 3;\n x - y = 1;\n goal -> x, y;\n}\n")
    out = compute(cli, path)
    assert out["x"] == pytest.approx(2) and out["y"] == pytest.approx(1)


def test_nonlinear_loop_with_start_values(cli, write):
    path = write("m.spec", "component N {\n var x, y;\n init x = 2.5;\n init y = 1.5;\n"
                 " x^2 + y = 11;\n x + y^2 = 7;\n goal -> x, y;\n}\n")
    out = compute(cli, path)
    assert out["x"] == pytest.approx(3) and out["y"] == pytest.approx(2)


def test_a_single_nonlinear_equation_is_solved_numerically(cli, write):
    path = write("m.spec", "component N {\n param a = 2;\n var x;\n init x = 1;\n"
                 " x*abs(x) + x = a;\n goal -> x;\n}\n")
    assert compute(cli, path)["x"] == pytest.approx(1)


@pytest.mark.parametrize("law,check", [
    # min/max differentiate to steps, a real cube root (sign*abs) to a Dirac delta: the loop's
    # Jacobian takes them almost everywhere
    ("x = 3 - max(y, 1) - 0.1*x^3;", lambda x, y: x + max(y, 1) + 0.1 * x**3 - 3),
    ("x + y^3 = 2 + 0*min(x, y);", lambda x, y: x + y**3 - 2),
    ("x = 2 - ramp(y, 0, 4) - 0.1*x^3;", lambda x, y: x + min(max(y / 4, 0), 1) + 0.1 * x**3 - 2),
])
def test_loops_through_functions_with_kinks(cli, write, law, check):
    path = write("k.spec", f"component K {{\n var x, y;\n {law}\n y = 2*x - sin(y);\n"
                 " goal -> x, y;\n}\n")
    out = compute(cli, path)
    assert check(out["x"], out["y"]) == pytest.approx(0, abs=1e-9)
    assert out["y"] == pytest.approx(2 * out["x"] - math.sin(out["y"]))


def test_tearing_prefers_a_plain_solution_to_a_root(cli, write):
    # after tearing x and y, z could come from the first equation (a real cube root, with a
    # kink at 0) or from the last (linear in z): the last is used, the first is a residual
    path = write("m.spec", "component M {\n var x, y, z;\n x + sin(y) + z^3 = 1;\n"
                 " exp(x) + y^3 + sin(z) = 2;\n x^3 + cos(y) + z = 1.5;\n goal -> x, y, z;\n}\n")
    r = cli("plan", path)
    assert r.code == 0 and "z := 1.5 - x^3 - cos(y)" in r.out
    out = compute(cli, path)
    assert out["x"] + math.sin(out["y"]) + out["z"] ** 3 == pytest.approx(1)
    assert out["x"] ** 3 + math.cos(out["y"]) + out["z"] == pytest.approx(1.5)


def test_a_goal_may_name_a_state_as_input(cli, write):
    path = write("g.spec", "component G {\n param k = 3;\n var z, y;\n init z = 1;\n"
                 " der(z) = -y;\n y = k*z;\n goal z -> y;\n}\n")
    assert compute(cli, path, "--set", "z=2")["y"] == pytest.approx(6)
    assert compute(cli, path)["y"] == pytest.approx(3)  # not given: its init value


def test_spec_names_that_look_like_generated_ones(cli, write):
    # the loop's code names partial derivatives d_<var>_<k> and p_<var>_<var>; spec variables
    # of those names keep their own values
    path = write("c.spec", "component C {\n var x, y, d_y_0, p_y_x, z;\n x + y^3 = 2;\n"
                 " y = x^2 + 0.1*d_y_0;\n d_y_0 = 3;\n p_y_x = 1;\n z = x*p_y_x;\n"
                 " goal -> z, x, y;\n}\n")
    out = compute(cli, path)
    assert out["x"] + out["y"] ** 3 == pytest.approx(2)
    assert out["y"] == pytest.approx(out["x"] ** 2 + 0.3) and out["z"] == out["x"]


def test_inheritance_with_overrides_and_precedence(cli, write):
    path = write("m.spec", """
        component A {
            param k = 1;
            param m = 2*k;
            var y;
            y = m;
        }
        component B extends A {
            param k = 5;
        }
        component Top {
            B b;
            B c(k = 7);
            var yb, yc;
            yb = b.y;
            yc = c.y;
            goal -> yb, yc;
        }
    """)
    out = compute(cli, path)
    assert out == {"yb": 10, "yc": 14}  # m follows k: default, redeclared in B, per instance
    out = compute(cli, path, "--set", "c.k=9", "--set", "b.m=1")
    assert out == {"yb": 1, "yc": 18}


def test_functions_file_level_and_in_components(cli, write):
    path = write("m.spec", """
        fn sq(a) = a*a;
        component F {
            param d = 2;
            fn area(x) = pi*sq(x)/4;
            var A;
            A = area(d) + sq(3);
            goal -> A;
        }
    """)
    assert compute(cli, path)["A"] == pytest.approx(math.pi + 9)


def test_host_relation_with_several_outputs(cli, write):
    write("geometry.py", "import numpy as np\n\ndef polar(x, y):\n"
                         "    return np.hypot(x, y), np.arctan2(y, x)\n")
    path = write("m.spec", "component P {\n var x, y, r, phi;\n x, y -> r, phi {geometry.polar};\n"
                 " goal x, y -> r, phi;\n}\n")
    out = compute(cli, path, "--set", "x=3", "--set", "y=4")
    assert out["r"] == pytest.approx(5) and out["phi"] == pytest.approx(math.atan2(4, 3))


def test_relation_with_a_subtask_finds_a_root(cli, write):
    write("solvers.py", """
def bisect(f, lo, hi):
    for _ in range(200):
        mid = (lo + hi) / 2
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return (lo + hi) / 2
""")
    path = write("m.spec", """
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
    assert compute(cli, path)["root"] == pytest.approx(math.sqrt(2))
    assert compute(cli, path, "--set", "a=9")["root"] == pytest.approx(3)
    r = cli("plan", path)
    assert "subtask 1: [x -> fx]" in r.out


def test_a_missing_host_function_is_an_error_at_the_relation(cli, write):
    write("geometry.py", "def polar(x, y):\n    return x, y\n")
    path = write("m.spec", "component P {\n var x, y, r;\n x, y -> r {geometry.polr};\n"
                 " goal x, y -> r;\n}\n")
    r = cli("compute", path, "--set", "x=1", "--set", "y=1")
    assert first(r) == (3, 2, "host module `geometry` has no function `polr`; did you mean `polar`?")
    path = write("n.spec", "component P {\n var x, r;\n x -> r {nosuchmodule.f};\n goal x -> r;\n}\n")
    r = cli("compute", path, "--set", "x=1")
    assert r.code == 1 and "host module `nosuchmodule` not found" in first(r)[2]


def test_unreachable_goal_names_a_minimal_set_of_extra_inputs(cli, write):
    path = write("m.spec", """
        component U {
            var a, b, c, d;
            a = b + c;
            b = 2*d;
            goal c -> a;
        }
    """)
    r = cli("compute", path, "--set", "c=1")
    assert r.code == 1
    line, col, msg = first(r)
    assert (line, col) == (5, 5)
    assert msg.startswith("cannot compute `a`; it would be computable given ")
    extra = [n.strip("`") for n in msg.split("given ")[1].split(", ")]
    assert extra in (["b"], ["d"])


def test_minimal_inputs_cannot_be_dropped(cli, write):
    path = write("m.spec", "component U {\n var x, y, z;\n z = x*y;\n goal -> z;\n}\n")
    r = cli("plan", path)
    msg = first(r)[2]
    assert msg == "cannot compute `z`; it would be computable given `x`, `y`"


def test_leftover_equation_is_a_warning_at_its_place(cli, write):
    path = write("m.spec", "component O {\n var x, y;\n x = 1;\n y = 2;\n x + y = 3;\n"
                 " goal -> x, y;\n}\n")
    r = cli("compute", path)
    assert r.code == 0
    line, col, msg = first(r, "warning")
    assert (line, col) == (5, 2) and msg.startswith("equation left over")
    assert cli("compute", path, "--strict").code == 1


def test_structurally_singular_block_with_too_many_equations(cli, write):
    path = write("m.spec", "component S {\n var x, y, z;\n x + y = 1;\n x - y = 0;\n"
                 " 2*x + y = 3;\n z = x + y;\n goal -> z;\n}\n")
    r = cli("plan", path)
    assert r.code == 1
    line, col, msg = first(r)
    assert "structurally singular block: 3 equations for 2 unknowns" in msg
    assert r.err.count("note: equation of the block") == 2


def test_too_few_equations_lists_the_singular_part(cli, write):
    path = write("m.spec", "component S {\n var x, y, z;\n x + y = z;\n x - y = 1;\n goal -> z;\n}\n")
    r = cli("plan", path)
    assert r.code == 1
    assert "cannot compute `z`" in first(r)[2]
    assert "structurally singular: 2 equations for 3 unknowns" in r.err


def test_goal_selection(cli, write):
    path = SPECS / "examples" / "resistors.spec"
    r = cli("compute", path, "--set", "u_in=1")
    assert r.code == 1 and "choose one with --goal" in r.err
    r = cli("compute", path, "--goal", "u_in -> ")
    assert r.code == 1 and "malformed goal" in r.err
    r = cli("compute", path, "--goal", "u_inn, u_out -> i")
    assert r.code == 1 and "did you mean `u_in`?" in r.err
    r = cli("compute", path, "--goal", "u_in, u_out -> i", "--set", "u_in=1", "--set", "R9=2")
    assert r.code == 1 and "no parameter or goal input named `R9`" in r.err
    r = cli("compute", path, "--goal", "u_in, u_out -> i", "--set", "u_in=1")
    assert r.code == 1 and "goal input `u_out` needs a value" in r.err


def test_compute_without_goal_is_an_error(cli, write):
    path = write("m.spec", "component D {\n var x;\n der(x) = -x;\n}\n")
    r = cli("compute", path)
    assert r.code == 1 and "has no `goal`" in r.err


def test_the_same_spec_gives_the_same_plan_byte_for_byte(cli):
    spec = SPECS / "servovalve" / "fig4_step.spec"
    texts = {cli("plan", spec, "--format", fmt).out for fmt in ("text",) * 3}
    assert len(texts) == 1
    jsons = {cli("plan", spec, "--format", "json").out for _ in range(2)}
    assert len(jsons) == 1


def test_plan_formats_carry_the_same_plan(cli):
    spec = SPECS / "examples" / "resistors.spec"
    goal = ("--goal", "u_in, u_out -> i")
    text = cli("plan", spec, *goal).out
    data = json.loads(cli("plan", spec, *goal, "--format", "json").out)
    dot = cli("plan", spec, *goal, "--format", "dot").out
    assert len(data["steps"]) == 4 and "4 steps, 1 loop block" in text
    assert dot.startswith("digraph") and dot.count("\"step ") >= 4
    assert data["steps"][2]["tears"] == ["r1.i"] and "iterate  r1.i" in text


def test_explain_and_why_not(cli, write):
    spec = SPECS / "examples" / "resistors.spec"
    r = cli("plan", spec, "--goal", "u_in, i -> u_out", "--explain", "r2.u_in")
    assert r.code == 0 and "how `r2.u_in` is computed" in r.out and "r1.u_out :=" in r.out
    path = write("m.spec", "component W {\n var a, b, c;\n a = 1;\n c = a + b;\n goal -> a;\n}\n")
    r = cli("plan", path, "--why-not", "c")
    assert r.code == 0 and "`c` is not computed: cannot compute `c`" in r.out and "`b`" in r.out
    r = cli("plan", path, "--why-not", "a")
    assert "is computed by this plan" in r.out
