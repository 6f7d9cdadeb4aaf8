"""Arrays and `for` (language v2): declarations per element, unrolled loops, reductions, and
indexed names everywhere a name is written; each error at its place."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import ROOT, read_csv, values
from test_diagnostics import assert_caret, first

EXAMPLES = ROOT / "specs" / "examples"


def test_a_chain_of_integrators_against_its_closed_form(cli, tmp_path):
    out = tmp_path / "x.csv"
    r = cli("run", EXAMPLES / "integrators.spec", "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header == ["time"] + [f"x[{k}]" for k in range(1, 7)]
    t = data[:, 0]
    for k in range(1, 7):
        assert np.max(np.abs(data[:, k] - t**k / math.factorial(k))) < 1e-5


def test_parameters_arrays_literals_and_reductions(cli, write):
    path = write("m.spec", """
        component M {
            const N = 4;
            param c[N] = [1, 2, 3, 4];
            param d[N] = 0.5;
            var s, p, lo, hi, w[N], k[3];
            s = sum(c[i]*d[i] for i in 1:N);
            p = prod(c[i] for i in 2:N);
            lo = min(c[i] - 2 for i in 1:N);
            hi = max(c[i]^2 for i in 1:N);
            for i in 1:N { w[i] = 10*i + c[N + 1 - i]; }
            for i in 1:3 { for j in 1:2 { } k[i] = sum(i*j for j in 1:i); }
            goal -> s, p, lo, hi, w[1], w[4], k[3];
        }
    """)
    r = cli("compute", path, "--json")
    assert r.code == 0, r.err
    assert json.loads(r.out) == {"s": 5.0, "p": 24.0, "lo": -1.0, "hi": 16.0, "w[1]": 14.0,
                                 "w[4]": 41.0, "k[3]": 18.0}
    r = cli("compute", path, "--set", "c[2]=10", "--set", "d[1]=2")
    assert r.code == 0, r.err
    assert values(r.out)["s"] == 2 + 5 + 1.5 + 2


INSTANCES = """
    component Cell {
        param k = 1;
        const n = 2;
        var x[n];
        for i in 1:n { der(x[i]) = -k*i*x[i]; init x[i] = 1; }
    }
    component Array {
        const M = 3;
        param ks[M] = [1, 2, 3];
        Cell a[M](k = ks);
        Cell b(k = 5, n = 3);
        var total;
        total = sum(a[i].x[1] for i in 1:M) + b.x[3];
        simulate { stop = 1; output = 0.5; record = (a[2].x, b.x, total); sweep a[1].k = [1, 4]; }
    }
"""


def test_instances_arrays_and_constants_per_instance(cli, write, tmp_path):
    path = write("a.spec", INSTANCES)
    out = tmp_path / "a.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header == ["time"] + [f"{n}[a[1].k={v}]" for n in
                                 ("a[2].x[1]", "a[2].x[2]", "b.x[1]", "b.x[2]", "b.x[3]", "total")
                                 for v in (1, 4)]
    end = dict(zip(header, data[-1]))
    assert end["a[2].x[2][a[1].k=1]"] == pytest.approx(math.exp(-4), rel=1e-5)
    assert end["b.x[3][a[1].k=4]"] == pytest.approx(math.exp(-15), rel=1e-3, abs=1e-8)
    total = math.exp(-1) + math.exp(-2) + math.exp(-3) + math.exp(-15)
    assert end["total[a[1].k=1]"] == pytest.approx(total, rel=1e-5)
    npz = tmp_path / "a.npz"
    assert cli("run", path, "--out", npz, "--set", "a[1].k=2").code == 0
    assert "b.x[3]" in np.load(npz).files


def test_indexed_names_in_plan_explain_and_sets(cli, write):
    path = write("a.spec", INSTANCES)
    plan = cli("plan", path)
    assert plan.code == 0 and "der(a[3].x[2]) := -2*a[3].k*a[3].x[2]" in plan.out
    r = cli("plan", path, "--explain", "total")
    assert r.code == 0 and "total := a[1].x[1] + a[2].x[1] + a[3].x[1] + b.x[3]" in r.out
    r = cli("plan", path, "--format", "json")
    assert "der(b.x[3])" in json.loads(r.out)["targets"]
    r = cli("run", path, "--set", "a[4].k=1")
    assert r.code == 1 and "no parameter named `a[4].k`" in r.err


def test_the_code_of_a_long_loop_has_a_line_per_element(cli, write):
    path = write("c.spec", """
        component Chain {
            const N = 100;
            var x[N];
            der(x[1]) = -x[1];
            for i in 2:N { der(x[i]) = x[i - 1] - x[i]; }
            init x[1] = 1;
        }
    """)
    r = cli("compile", path)
    assert r.code == 0, r.err
    assert "der_x_100 = -x_100 + x_99" in r.out


@pytest.mark.parametrize("text, place, message", [
    ("param n = 3;\n  var x[n];", (3, 9),
     "array sizes must be const: `n` is a parameter, known only at the run; declare it with "
     "`const`"),
    ("const n = 0;\n  var x[n];", (3, 9), "an array size is at least 1, but `n` is 0"),
    ("var x[3];\n  x[4] = 1;", (3, 5), "index 4 is out of range: `x` has indices 1 to 3"),
    ("var x[3];\n  for i in 1:3 { x[i + 1] = 1; }", (3, 20),
     "index 4 is out of range: `x` has indices 1 to 3 (at i = 3)"),
    ("var x[3], y;\n  y = x;", (3, 7),
     "`x` is an array of 3; give an index (`x[1]`) or use a reduction (`sum(x[i] for i in 1:3)`)"),
    ("var x, y;\n  y = x[1];", (3, 9), "`x` is not an array; it takes no index"),
    ("var q[m^3/s];", (2, 9),
     "`q[m^3/s]`: a unit is written after a space: `q [m^3/s]` (a `[` right after a name is an "
     "array size)"),
    ("var x[2], y;\n  y = x [1];", (3, 9),
     "unexpected `[` after a space: an index attaches to its name with no space (`x[i]`); a unit "
     "stands only after a declaration (`var x [m];`)"),
    ("var x[2];\n  for i in 1:2 { var z; }", (3, 22),
     "a `var` cannot stand inside `for`: declare it before the loop (arrays are declared with a "
     "size: `var x[N];`)"),
    ("param c[3] = [1, 2];", (2, 17), "`c` has 3 elements, but 2 values are given"),
    ("var x[2];\n  x[1.5] = 1;", (3, 5), "an index is a whole number, but `1.5` is 1.5"),
    ("var x[2];\n  for i in 1:2 { for i in 1:2 { x[i] = 1; } }", (3, 22),
     "`i` is already the index of an enclosing `for`; choose another name"),
    ("var x[2];\n  x[1] = [1, 2];", (3, 10),
     "an array literal `[...]` stands only as the value of an array parameter or as an argument "
     "of `interp`"),
])
def test_array_errors_at_their_place(cli, write, text, place, message):
    path = write("m.spec", f"component A {{\n  {text}\n}}\n")
    r = cli("check", path)
    assert r.code == 1
    assert first(r) == (*place, message), r.err
    assert "Traceback" not in r.err


def test_a_reserved_word_of_version_2_used_as_a_name(cli, write):
    for word in ("when", "flow", "connect", "sample"):
        r = cli("check", write("m.spec", f"component A {{\n  var {word};\n}}\n"))
        assert r.code == 1
        assert first(r) == (2, 7, f"`{word}` is a reserved word since version 2 of the language "
                                  "and cannot be used as a name; rename it")
        assert_caret(r, f"  var {word};", 7)


def test_a_default_list_that_misfits_its_size_counts_only_where_it_is_used(cli, write):
    """A table component's default points for its default size: an instance of another size
    that gives its own points is fine; one that does not is told where."""
    write("table.spec", """
        component Table {
            const n = 2;
            param xs[n] = [0, 1];
            param ys[n] = [0, 1];
            var y;
            y = interp(time, xs, ys);
        }
    """)
    good = write("good.spec", """
        import "table.spec";
        component G { Table t(n = 3, xs = [0, 1, 2], ys = [1, 2, 3]); }
    """)
    assert cli("check", good).code == 0
    bad = write("bad.spec", """
        import "table.spec";
        component B { Table t(n = 3, xs = [0, 1, 2]); }
    """)
    r = cli("check", bad)
    assert r.code == 1
    assert "table.spec:4:20: error: `ys` has 3 elements, but 2 values are given" in r.err
    assert "bad.spec:2:21: note: the instance `t` gives `ys` no value of its own" in r.err


def test_an_init_of_a_whole_array_of_one_element(cli, write):
    """`init x = x0;` for arrays of size 1 (a const size that happens to be 1) takes x0[1]."""
    path = write("one.spec", "component A { const n = 1; param x0[n] = 0.5; var x[n]; "
                 "der(x[1]) = -x[1]; init x = x0; simulate { stop = 1; output = 1; } }\n")
    r = cli("run", path)
    assert r.code == 0, r.err
    assert "x[1] = 0.18394" in r.out  # 0.5*exp(-1)
