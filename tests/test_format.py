"""`polesynth format` (compiler/front/format.py): the canonical layout, idempotent, meaning kept
(the same parse, the same plan) on every spec of the repository; and `polesynth lsp` without
its extra."""

from __future__ import annotations

import importlib.util
import re
import textwrap
from dataclasses import fields, is_dataclass

import pytest

from conftest import LIBRARY, ROOT, SPECS
from polesynth.compiler.diagnostics import SpecError, Span
from polesynth.compiler.front.format import FormatError, format_text
from polesynth.compiler.front.parser import parse

ALL_SPECS = sorted({*SPECS.rglob("*.spec"), *LIBRARY.rglob("*.spec"),
                    *(ROOT / "tests" / "specs").rglob("*.spec")})


def _meaning(node):
    """A parsed file without its places."""
    if is_dataclass(node):
        return (type(node).__name__,) + tuple(_meaning(getattr(node, f.name)) for f in fields(node)
                                              if not isinstance(getattr(node, f.name), Span))
    if isinstance(node, (tuple, list)):
        return tuple(_meaning(item) for item in node)
    return node


def test_every_spec_formats_idempotently_to_the_same_parse():
    """format_text itself refuses (FormatError) a layout that parses to another program."""
    formatted = 0
    for path in ALL_SPECS:
        try:
            once = format_text(path.read_text(), str(path))
        except SpecError:
            continue  # a spec that must not parse (the tests' hostile ones)
        assert format_text(once, str(path)) == once, path
        assert not any(line != line.rstrip() or "\t" in line for line in once.split("\n"))
        formatted += 1
    assert formatted > 90


def test_a_layout_that_would_change_the_meaning_is_refused(cli, tmp_path):
    # a `///` documents every declaration of the line below it: splitting the line would
    # take the documentation from the parameter
    text = "/// documented\ncomponent M { param k = 1; }\n"
    assert _meaning(parse(text, "m.spec")) != _meaning(parse(
        "/// documented\ncomponent M {\n    param k = 1;\n}\n", "m.spec"))
    with pytest.raises(FormatError):
        format_text(text, "m.spec")
    path = tmp_path / "m.spec"
    path.write_text(text)
    result = cli("format", path, "--in-place")
    assert result.code == 1 and "cannot be laid out without changing what it means" in result.err
    assert path.read_text() == text


_PLACE = re.compile(r"\S+\.spec:\d+")


def _plan(cli, *args) -> str:
    result = cli("plan", *args)
    assert result.code == 0, result.err
    return _PLACE.sub("PLACE", result.out)


def test_the_formatted_library_and_specs_plan_the_same(cli, tmp_path):
    library = tmp_path / "library"
    for path in LIBRARY.rglob("*.spec"):
        target = library / path.relative_to(LIBRARY)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(format_text(path.read_text(), str(path)))
    for spec in (SPECS / "servovalve" / "fig4_step.spec", ROOT / "tests" / "specs" / "v3" /
                 "counter.spec"):
        copy = tmp_path / spec.name
        copy.write_text(format_text(spec.read_text(), str(spec)))
        assert copy.read_text() != spec.read_text()  # there was something to lay out
        assert _plan(cli, copy, "--lib", library) == _plan(cli, spec)


def test_the_layout(tmp_path, cli):
    path = tmp_path / "m.spec"
    path.write_text(textwrap.dedent("""\
        import   "parts.spec" ;
        // A decay.
        component  M{param k=2 [m/s^2] "gain";   // why 2
        /// documented
          var x[3] [m],   y;



            der(x[1])=-k*x[1]+ -y ;   x[2]=x[1]^2;x[3] = f(x[1],y);
        /* a block
           comment */
        when x[1]<1 {y:=y+1;} elsewhen{x[2]>2, x[3]>3}{y := 0;}
        }
        """))
    (tmp_path / "parts.spec").write_text("")
    assert cli("format", path).out == textwrap.dedent("""\
        import "parts.spec";
        // A decay.
        component M {
            param k = 2 [m/s^2] "gain";  // why 2
            /// documented
            var x[3] [m], y;

            der(x[1]) = -k*x[1] + -y;
            x[2] = x[1]^2;
            x[3] = f(x[1], y);
            /* a block
           comment */
            when x[1] < 1 {
                y := y + 1;
            } elsewhen {x[2] > 2, x[3] > 3} {
                y := 0;
            }
        }
        """)


def test_doc_strings_and_trailing_comments_line_up(cli, tmp_path):
    path = tmp_path / "a.spec"
    path.write_text('component A {\n param a = 1 "first"; // one\n param bb = 22 [m] "second";'
                    '  // two\n\n param c = 3 "apart";\n}\n')
    assert cli("format", path).out == (
        'component A {\n    param a = 1       "first";   // one\n'
        '    param bb = 22 [m] "second";  // two\n\n    param c = 3 "apart";\n}\n')


def test_check_and_in_place(cli, tmp_path):
    path = tmp_path / "a.spec"
    path.write_text("component A{var x;x=1;}\n")
    result = cli("format", path, "--check")
    assert result.code == 1 and f"{path}: would be reformatted" in result.err
    assert cli("format", path, "--in-place").code == 0
    assert path.read_text() == "component A {\n    var x;\n    x = 1;\n}\n"
    assert cli("format", path, "--check").code == 0


def test_a_file_that_does_not_parse_is_refused_with_its_error(cli, tmp_path):
    path = tmp_path / "bad.spec"
    path.write_text("component A { var x\n}\n")
    result = cli("format", path, "--in-place")
    assert result.code == 1 and f"{path}:1:20: error: expected `;` after `x`" in result.err
    assert path.read_text() == "component A { var x\n}\n"
    assert cli("format", tmp_path).code == 1


def test_lsp_without_the_extra_says_how_to_install_it(cli, monkeypatch):
    found = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *rest: None if name == "pygls" else found(name, *rest))
    result = cli("lsp")
    assert result.code == 2 and "pip install 'polesynth[lsp]'" in result.err
