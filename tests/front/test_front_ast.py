"""Every construct of the language parses into the AST it means."""

from __future__ import annotations

import pytest

from polesynth.compiler.front import syntax as ast
from polesynth.compiler.diagnostics import SpecError
from polesynth.compiler.front.parser import parse


def component(text: str) -> ast.Component:
    return parse(text, "t.spec").components[-1]


def body(text: str):
    return component("component C {\n" + text + "\n}").body


def expr(text: str):
    return body(f"x = {text};")[0].rhs


def test_file_items_in_any_order():
    f = parse('fn sq(a) = a*a;\nimport "a.spec";\ncomponent A { }\nimport "b.spec";\n'
              "component B extends A { }", "t.spec")
    assert [i.path for i in f.imports] == ["a.spec", "b.spec"]
    assert [c.name for c in f.components] == ["A", "B"]
    assert f.components[1].extends == "A"
    assert f.functions[0].name == "sq" and f.functions[0].params == ("a",)


def test_an_import_by_name_is_a_package_and_a_quoted_one_a_path():
    f = parse('package m;\nimport electrical;\nimport fluid.pipes;\nimport "parts.spec";', "t.spec")
    assert [(i.package, i.path) for i in f.imports] == [
        ("electrical", ""), ("fluid.pipes", ""), ("", "parts.spec")]
    span = f.imports[1].span
    assert (span.line, span.column, span.end_line, span.end_column) == (3, 1, 3, 19)


def test_param_with_default_unit_and_doc():
    (p,) = body('param d = 1e-3 [m] "diameter";')
    assert isinstance(p, ast.Param)
    assert (p.name, p.default.value, p.unit.text, p.doc) == ("d", 1e-3, "m", "diameter")
    assert (p.span.line, p.span.column) == (2, 7)


def test_param_without_default():
    (p,) = body("param n;")
    assert p.default is None and p.unit is None


def test_const_and_vars_with_units():
    k, a, b, c = body('const n = 3; var a [m^3/s] "flow", b [N*m/(rad*s)], c;')
    assert isinstance(k, ast.Const) and k.value.value == 3
    assert [v.name for v in (a, b, c)] == ["a", "b", "c"]
    assert a.unit.text == "m^3/s" and a.doc == "flow"
    assert b.unit.text == "N*m/(rad*s)"
    assert c.unit is None


def test_units_with_negative_exponents_and_one():
    a, b = body("var a [m*s^-2], b [1];")
    assert isinstance(a.unit.expr, ast.UnitBinary)
    assert a.unit.expr.right.exponent == -2
    assert isinstance(b.unit.expr, ast.UnitNumber)


def test_pole_and_instances():
    pole, plain, given = body("pole a = (p_in, q, x.y);\nOil oil;\nT t(n = 1, m.k = 2*x);")
    assert [m.dotted for m in pole.members] == ["p_in", "q", "x.y"]
    assert (plain.type_name, plain.name, plain.modifiers) == ("Oil", "oil", ())
    assert [m.target.dotted for m in given.modifiers] == ["n", "m.k"]


def test_equation_der_and_init():
    eq, init = body("m*der(v) = F - k*der(x);\ninit v = 2;")
    assert isinstance(eq, ast.Equation)
    ders = []
    stack = [eq.lhs, eq.rhs]
    while stack:
        e = stack.pop()
        if isinstance(e, ast.Der):
            ders.append(e.arg.dotted)
        elif isinstance(e, ast.Binary):
            stack += [e.left, e.right]
    assert sorted(ders) == ["v", "x"]
    assert init.target.dotted == "v" and init.value.value == 2


def test_relations_with_subtasks_and_scalar():
    plain, multi, sub, scalar, source = body(
        "a, b -> c {m.f};\n"
        "a -> c, d {pkg.m.f};\n"
        "[x -> y], [u, v -> w], a -> z {m.g};\n"
        "a -> z {m.h scalar};\n"
        "-> s {m.src};"
    )
    assert [p.dotted for p in plain.inputs] == ["a", "b"] and plain.module == "m"
    assert [p.dotted for p in multi.outputs] == ["c", "d"] and multi.module == "pkg.m"
    assert len(sub.subtasks) == 2 and [p.dotted for p in sub.subtasks[1].inputs] == ["u", "v"]
    assert [p.dotted for p in sub.inputs] == ["a"]
    assert scalar.scalar and not plain.scalar
    assert source.inputs == ()


def test_fn_assert_goal_tear():
    fn, a, g1, g2, tear = body(
        'fn area(x) = pi*x^2/4;\nassert d > 0 "positive";\ngoal a, b -> c, d;\ngoal -> x;\n'
        "tear a, b.c;"
    )
    assert fn.params == ("x",)
    assert a.message == "positive"
    assert [p.dotted for p in g1.inputs] == ["a", "b"] and [p.dotted for p in g1.outputs] == ["c", "d"]
    assert g2.inputs == ()
    assert [p.dotted for p in tear.names] == ["a", "b.c"]


def test_simulate_block_with_every_setting_and_sweep():
    (sim,) = body(
        "simulate {\n start = 0; stop = 0.06; method = rk4; step = 1e-5; rtol = 1e-6; atol = 1e-9;\n"
        " output = 1e-4; record = (sv.U, der(z)); init = steady; seed = 3;\n"
        " sweep Uamp = [2, 8]; sweep sv.p1 = linspace(7e6, 2.1e7, 3);\n"
        " sweep a = normal(1, 0.1, 100); sweep b = uniform(0, 1, 100);\n}"
    )
    names = [s.name for s in sim.settings]
    assert names == ["start", "stop", "method", "step", "rtol", "atol", "output", "record", "init",
                     "seed"]
    record = sim.settings[7].value
    assert isinstance(record, tuple) and isinstance(record[1], ast.Der)
    assert [(s.target.dotted, s.kind, len(s.args)) for s in sim.sweeps] == [
        ("Uamp", "list", 2), ("sv.p1", "linspace", 3), ("a", "normal", 3), ("b", "uniform", 3)]


def test_single_record_in_parentheses():
    (sim,) = body("simulate { stop = 1; record = (x); }")
    assert isinstance(sim.settings[1].value, ast.Path)


@pytest.mark.parametrize("text,shape", [
    ("1 + 2*3", ("+", 1, ("*", 2, 3))),
    ("2^3^2", ("^", 2, ("^", 3, 2))),
    ("-x^2", ("-", ("^", "x", 2))),
    ("2^-1", ("^", 2, ("-", 1))),
    ("a - b - c", ("-", ("-", "a", "b"), "c")),
    ("a/b*c", ("*", ("/", "a", "b"), "c")),
    ("a < b and not c or d", ("or", ("and", ("<", "a", "b"), ("not", "c")), "d")),
    ("1 + (if c then a else b)", ("+", 1, ("if", "c", "a", "b"))),
    ("if a >= b then 1 else if a == b then 2 else 3", ("if", (">=", "a", "b"), 1,
                                                       ("if", ("==", "a", "b"), 2, 3))),
    ("f(x, sv.y) + der(z) + time", ("+", ("+", ("f", "x", "sv.y"), ("der", "z")), "time")),
    (".5 + 2.1E11", ("+", 0.5, 2.1e11)),
    ("a != b", ("!=", "a", "b")),
])
def test_expression_forms(text, shape):
    assert _shape(expr(text)) == shape


def _shape(e):
    if isinstance(e, ast.Number):
        return e.value
    if isinstance(e, ast.Path):
        return e.dotted
    if isinstance(e, ast.Time):
        return "time"
    if isinstance(e, ast.Der):
        return ("der", _shape(e.arg))
    if isinstance(e, ast.Call):
        return (e.func, *[_shape(a) for a in e.args])
    if isinstance(e, ast.Unary):
        return (e.op, _shape(e.operand))
    if isinstance(e, ast.IfExpr):
        return ("if", _shape(e.cond), _shape(e.then), _shape(e.else_))
    return (e.op, _shape(e.left), _shape(e.right))


def test_comparisons_are_not_chained():
    with pytest.raises(SpecError):
        expr("a < b < c")


def test_if_as_operand_needs_parentheses():
    with pytest.raises(SpecError) as info:
        expr("1 + if c then a else b")
    assert "parentheses" in info.value.diagnostics[0].message


def test_documentation_comments_are_kept():
    c = component("/// A resistor.\n/// Two lines.\ncomponent R {\n  /// the diameter\n"
                  "  param d = 1;\n  // not documentation\n  param e = 2;\n}")
    assert c.doc == "A resistor.\nTwo lines."
    assert c.body[0].doc == "the diameter"
    assert c.body[1].doc == ""


def test_comments_are_ignored():
    (p,) = body("/* a block\n comment */ param d = 1; // trailing")
    assert p.name == "d"


@pytest.mark.parametrize("word", ["time", "der", "init", "goal", "sweep", "if", "not"])
def test_keywords_are_reserved(word):
    with pytest.raises(SpecError) as info:
        body(f"var {word};")
    assert "reserved keyword" in info.value.diagnostics[0].message
