"""Each class of error a user can make is reported at its place: FILE:LINE:COL, the source line,
a caret under the place, and a message in the user's words. Exit status 1, never a traceback."""

from __future__ import annotations

import re


HEAD = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):(?P<col>\d+): (?P<sev>error|warning): "
                  r"(?P<msg>.*)$", re.M)


def first(result, severity="error"):
    for m in HEAD.finditer(result.err):
        if m["sev"] == severity:
            return int(m["line"]), int(m["col"]), m["msg"]
    raise AssertionError(f"no {severity} in:\n{result.err}")


def assert_caret(result, line_text: str, column: int):
    lines = result.err.splitlines()
    i = lines.index(line_text)
    caret = lines[i + 1]
    assert caret.index("^") == column - 1, caret


def check(cli, write, text, *extra):
    path = write("m.spec", text)
    return cli("check", path, *extra)


# ---- lexical ------------------------------------------------------------------------------------

def test_unexpected_character(cli, write):
    r = check(cli, write, "component A {\n  var x;\n  x = 3 @ 4;\n}\n")
    assert r.code == 1
    assert first(r) == (3, 9, "unexpected character `@`")
    assert_caret(r, "  x = 3 @ 4;", 9)


def test_unterminated_block_comment(cli, write):
    r = check(cli, write, "component A {\n  /* never closed\n  var x;\n}\n")
    assert r.code == 1
    line, col, msg = first(r)
    assert (line, col) == (2, 3) and "unterminated block comment" in msg


def test_unterminated_string(cli, write):
    r = check(cli, write, 'component A {\n  param d = 1 "diameter;\n}\n')
    line, col, msg = first(r)
    assert (line, col) == (2, 15) and "unterminated string" in msg


def test_invalid_utf8(cli, tmp_path):
    path = tmp_path / "bad.spec"
    path.write_bytes(b"component A {\n  var \xff\xfe;\n}\n")
    r = cli("check", path)
    assert r.code == 1
    line, col, msg = first(r)
    assert (line, col) == (2, 7) and "UTF-8" in msg


def test_number_that_overflows(cli, write):
    r = check(cli, write, "component A {\n  param big = 1e999;\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (2, 15) and "too large" in msg and "1e999" in msg


def test_expression_nested_too_deeply(cli, write):
    r = check(cli, write, "component A {\n  var x;\n  x = " + "(" * 3000 + "1" + "+1)" * 3000
              + ";\n}\n")
    assert r.code == 1
    assert "nested too deeply" in first(r)[2]
    assert "Traceback" not in r.err


# ---- syntax -------------------------------------------------------------------------------------

def test_missing_semicolon_points_after_the_statement(cli, write):
    r = check(cli, write, "component A {\n  var x\n  var y;\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (2, 8) and msg == "expected `;` after `x`"


def test_reserved_keyword_as_a_name(cli, write):
    r = check(cli, write, "component A {\n  var time;\n}\n")
    assert first(r) == (2, 7, "`time` is a reserved keyword and cannot be used as a name")


def test_unexpected_end_of_file(cli, write):
    r = check(cli, write, "component A {\n  var x;\n")
    line, col, msg = first(r)
    assert line == 2 and "unexpected end of file" in msg


# ---- names --------------------------------------------------------------------------------------

def test_unknown_name_with_suggestion(cli, write):
    r = check(cli, write, "component A {\n  var pressure;\n  presure = 1;\n}\n")
    assert first(r) == (3, 3, "unknown name `presure`; did you mean `pressure`?")
    assert_caret(r, "  presure = 1;", 3)


def test_several_errors_in_one_run(cli, write):
    r = check(cli, write, "component A {\n  var x;\n  y = 1;\n  z = 2;\n}\n")
    msgs = [m["msg"] for m in HEAD.finditer(r.err)]
    assert "unknown name `y`" in msgs and "unknown name `z`" in msgs


def test_duplicate_declaration(cli, write):
    r = check(cli, write, "component A {\n  var x;\n  param x = 1;\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (3, 9) and "`x` is declared twice" in msg
    assert "note: first declared here" in r.err


def test_unknown_component_type_with_suggestion(cli, write):
    r = check(cli, write, "component Resistor { }\ncomponent B {\n  Resistr r1;\n}\n")
    assert first(r) == (3, 3, "unknown component type `Resistr`; did you mean `Resistor`?")


def test_extends_unknown_and_cycle(cli, write):
    r = check(cli, write, "component A extends Bse { }\ncomponent Base { }\n")
    assert first(r) == (1, 21, "unknown component type `Bse` after `extends`; did you mean `Base`?")
    r = check(cli, write, "component A extends B { }\ncomponent B extends A { }\n")
    line, col, msg = first(r)
    assert "`extends` cycle" in msg and "`A`" in msg and "`B`" in msg


def test_member_through_an_instance(cli, write):
    r = check(cli, write, "component Oil { var rho; }\ncomponent A {\n  Oil oil;\n  var x;\n"
              "  x = oil.rhoo;\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (5, 7)
    assert msg == "component `Oil` (the type of `oil`) has no member `rhoo`; did you mean `rho`?"


def test_unknown_parameter_of_an_instance(cli, write):
    r = check(cli, write, "component Oil { param rho0 = 1; }\ncomponent A {\n  Oil oil(rh0 = 2);\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (3, 11) and "has no parameter `rh0`" in msg and "`rho0`" in msg


def test_pole_lengths_must_match(cli, write):
    r = check(cli, write, "component P { var a, b, c; pole two = (a, b); pole three = (a, b, c); }\n"
              "component A {\n  P x;\n  P y;\n  x.two = y.three;\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (5, 3) and "different lengths" in msg and "2 variables" in msg


def test_der_only_of_variables(cli, write):
    r = check(cli, write, "component A {\n  param k = 1;\n  var x;\n  der(k) = x;\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (4, 7) and "`k` is a parameter" in msg
    r = check(cli, write, "component A {\n  var x;\n  der(2*x) = x;\n}\n")
    assert "`der` takes a variable" in first(r)[2]


def test_calls_of_known_functions_with_the_right_arity(cli, write):
    r = check(cli, write, "component A {\n  var x;\n  x = sinn(1);\n}\n")
    assert first(r) == (3, 7, "unknown function `sinn`; did you mean `sin`?")
    r = check(cli, write, "component A {\n  var x;\n  x = ramp(time, 1);\n}\n")
    assert first(r) == (3, 7, "`ramp` takes 3 arguments, but 2 were given")
    r = check(cli, write, "fn sq(a) = a*a;\ncomponent A {\n  var x;\n  x = sq(1, 2);\n}\n")
    assert first(r) == (4, 7, "`sq` takes 1 argument, but 2 were given")


def test_parameter_without_value_is_a_warning_in_check(cli, write):
    r = check(cli, write, "component A {\n  param n;\n  var x;\n  x = n;\n}\n")
    assert r.code == 0
    line, col, msg = first(r, "warning")
    assert (line, col) == (2, 9) and "parameter `n` has no default and no value" in msg


def test_parameter_without_value_is_an_error_in_a_run(cli, write):
    path = write("m.spec", "component A {\n  param n;\n  var x;\n  der(x) = n;\n"
                 "  simulate { stop = 1; }\n}\n")
    r = cli("run", path)
    assert r.code == 1 and "`n` has no default and no value" in r.err
    assert first(r) == (2, 9, "parameter `n` has no default and no value; give it one with "
                              "--set n=VALUE")
    assert_caret(r, "  param n;", 9)
    assert cli("run", path, "--set", "n=1").code == 0


def test_instance_parameter_without_value_points_at_the_instance_too(cli, write):
    path = write("m.spec", """\
        component Inner {
          param k;
          var x;
          der(x) = -k*x;
        }
        component Top {
          Inner a;
          simulate { stop = 1; }
        }
        """)
    for command in (["run"], ["compute", "--goal", "a.x -> a.k"]):
        r = cli(*command[:1], path, *command[1:])
        assert r.code == 1
        assert first(r)[:2] == (2, 9) and "`a.k` has no default" in first(r)[2]
        assert "m.spec:7:9: note: the instance `a` gives it none: write `(k = ...)`" in r.err
        assert_caret(r, "  Inner a;", 9)


# ---- imports ------------------------------------------------------------------------------------

def test_missing_import(cli, write):
    r = check(cli, write, 'import "nowhere.spec";\ncomponent A { }\n')
    line, col, msg = first(r)
    assert (line, col) == (1, 1) and "cannot import `nowhere.spec`" in msg


def test_import_cycle_names_the_cycle(cli, write):
    write("a.spec", 'import "b.spec";\ncomponent A { }\n')
    write("b.spec", 'import "a.spec";\ncomponent B { }\n')
    r = cli("check", write("main.spec", 'import "a.spec";\ncomponent M { }\n'))
    assert r.code == 1
    line, col, msg = first(r)
    assert "import cycle" in msg and "a.spec" in msg and "b.spec" in msg


def test_imports_are_relative_and_read_once(cli, write):
    write("lib/oil.spec", "component Oil { var rho; rho = 1; }\n")
    write("lib/pipe.spec", 'import "oil.spec";\ncomponent Pipe { Oil oil; }\n')
    path = write("main.spec", 'import "lib/pipe.spec";\nimport "lib/oil.spec";\n'
                 "component M { Pipe p; Oil o; }\n")
    assert cli("check", path).code == 0


def test_a_type_needs_its_import(cli, write):
    write("oil.spec", "component Oil { }\n")
    write("pipe.spec", "component Pipe { Oil oil; }\n")
    r = cli("check", write("main.spec", 'import "oil.spec";\nimport "pipe.spec";\ncomponent M { }\n'))
    line, col, msg = first(r)
    assert "does not import" in msg and "oil.spec" in msg


# ---- units --------------------------------------------------------------------------------------

def test_prefixed_unit_says_what_to_write(cli, write):
    r = check(cli, write, "component A {\n  param d = 1 [mm];\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (2, 16)
    assert "prefixed unit `mm`" in msg and "write `m`" in msg and "1e-3" in msg


def test_foreign_and_unknown_units(cli, write):
    r = check(cli, write, "component A {\n  param p = 1 [bar];\n}\n")
    assert "write `Pa`" in first(r)[2]
    r = check(cli, write, "component A {\n  param p = 1 [furlong];\n}\n")
    assert "unknown unit `furlong`" in first(r)[2]


def test_dimension_mismatch_is_a_warning_and_an_error_when_strict(cli, write):
    text = "component A {\n  var p [Pa], q [m^3/s];\n  p = q;\n}\n"
    r = check(cli, write, text)
    assert r.code == 0
    line, col, msg = first(r, "warning")
    assert (line, col) == (3, 3) and "`Pa` on the left" in msg and "on the right" in msg
    r = check(cli, write, text, "--strict")
    assert r.code == 1 and first(r)[2].startswith("the two sides")


def test_consistent_units_give_no_warning(cli, write):
    r = check(cli, write, "component A {\n  param R = 1 [Ohm];\n  var u [V], i [A], P [W];\n"
              "  u = R*i;\n  P = u*i;\n}\n")
    assert r.code == 0 and "warning" not in r.err


# ---- command line -------------------------------------------------------------------------------

def test_unknown_component(cli, write):
    path = write("m.spec", "component Alpha { }\n")
    r = cli("check", path, "--component", "Alpah")
    assert r.code == 1 and "no component named `Alpah`" in r.err and "`Alpha`" in r.err


def test_unreadable_file(cli, tmp_path):
    r = cli("check", tmp_path / "missing.spec")
    assert r.code == 1 and "cannot read" in r.err


def test_command_line_that_does_not_parse_exits_2(cli, write):
    assert cli("check").code == 2
    assert cli("frobnicate", "x.spec").code == 2
    assert cli("plan", write("m.spec", "component A { }"), "--format", "xml").code == 2


def test_set_of_a_constant_is_an_error(cli, write):
    path = write("m.spec", "component A {\n  const n = 2;\n  var x;\n  der(x) = -n*x;\n"
                 "  simulate { stop = 1; }\n}\n")
    r = cli("run", path, "--set", "n=3")
    assert r.code == 1 and "`n` is a constant" in r.err


def test_sweep_of_a_constant_is_an_error(cli, write):
    r = check(cli, write, "component A {\n  const n = 2;\n  simulate { stop = 1; sweep n = [1, 2]; }\n}\n")
    line, col, msg = first(r)
    assert (line, col) == (3, 30) and "constant" in msg and "cannot be swept" in msg


def test_unknown_setting_and_method(cli, write):
    r = check(cli, write, "component A {\n  simulate { stop = 1; mehtod = rk4; }\n}\n")
    assert first(r)[2] == "unknown setting `mehtod`; did you mean `method`?"
    r = check(cli, write, "component A {\n  simulate { stop = 1; method = rk5; }\n}\n")
    assert "`method` is one of" in first(r)[2]
    r = check(cli, write, "component A {\n  simulate { method = rk4; step = 1; }\n}\n")
    assert "needs a `stop`" in first(r)[2]
