"""Packages (language v2): qualified and short names of component types and functions, the
ambiguity error, `--component` by either name."""

from __future__ import annotations

import pytest

from conftest import values
from test_diagnostics import first

ELECTRICAL = """
package lib.electrical;
fn sq(x) = x*x;
/// An electrical node.
component Node {
    var v;
    v = 1;
}
"""

HYDRAULIC = """
package hydraulic;
fn sq(x) = 2*x*x;
component Node {
    var v;
    v = 2;
}
"""


@pytest.fixture
def libraries(write):
    write("el.spec", ELECTRICAL)
    write("hy.spec", HYDRAULIC)


def test_two_libraries_may_both_have_a_node(cli, write, libraries):
    path = write("m.spec", """
        import "el.spec";
        import "hy.spec";
        component Top {
            lib.electrical.Node a;
            hydraulic.Node b;
            var s;
            s = a.v + b.v + lib.electrical.sq(3) + hydraulic.sq(1);
            goal -> s;
        }
    """)
    r = cli("compute", path)
    assert r.code == 0, r.err
    assert values(r.out) == {"s": 3 + 9 + 2}


def test_a_short_name_of_two_packages_is_ambiguous(cli, write, libraries):
    path = write("m.spec", """
        import "el.spec";
        import "hy.spec";
        component Top {
            Node a;
            var s;
            s = sq(2);
        }
    """)
    r = cli("check", path)
    assert r.code == 1
    assert first(r) == (4, 5, "`Node` is declared in 2 imported packages; write its qualified "
                              "name: `hydraulic.Node`, `lib.electrical.Node`")
    assert "m.spec:6:9: error: `sq` is declared in several imported packages; write one of " \
           "`hydraulic.sq`, `lib.electrical.sq`" in r.err


def test_a_short_name_that_is_unique_works_and_the_own_package_comes_first(cli, write, libraries):
    path = write("m.spec", """
        package hydraulic;
        import "el.spec";
        import "hy.spec";
        component Top {
            Node a;          // the file's own package: hydraulic.Node
            var s;
            s = a.v + sq(1);
            goal -> s;
        }
    """)
    r = cli("compute", path)
    assert r.code == 0, r.err
    assert values(r.out) == {"s": 4}


def test_component_by_short_or_qualified_name(cli, write, libraries):
    write("m.spec", 'import "el.spec";\nimport "hy.spec";\n')
    path = write("m.spec", 'import "el.spec";\nimport "hy.spec";\ncomponent Top { var x; x = 1; '
                 'goal -> x; }\n')
    assert cli("compute", path, "--component", "Top").code == 0
    r = cli("compute", path, "--component", "lib.electrical.Node", "--goal", "-> v")
    assert r.code == 0 and values(r.out) == {"v": 1}
    r = cli("compute", path, "--component", "Node", "--goal", "-> v")
    assert r.code == 1
    assert "`Node` is declared in several packages; write one of `hydraulic.Node`, " \
           "`lib.electrical.Node`" in r.err
    r = cli("check", path, "--component", "lib.electrical.Node")
    assert r.code == 0 and "component `lib.electrical.Node` checks out" in r.out


def test_two_components_of_one_name_in_one_package(cli, write):
    write("a.spec", "package p;\ncomponent A { }\n")
    path = write("b.spec", 'package p;\nimport "a.spec";\ncomponent A { }\n')
    r = cli("check", path)
    assert r.code == 1
    assert "component `A` is declared twice in package `p`" in r.err


def test_package_is_the_first_statement(cli, write):
    r = cli("check", write("m.spec", "component A { }\npackage p;\n"))
    assert r.code == 1
    assert first(r) == (2, 1, "`package` is the file's first statement, and there is only one")


def test_a_package_that_is_not_imported(cli, write, libraries):
    write("user.spec", "component User { lib.electrical.Node a; }\n")
    path = write("m.spec", 'import "el.spec";\nimport "user.spec";\ncomponent Top { User u; }\n')
    r = cli("check", path)
    assert r.code == 1
    assert first(r)[2].endswith("which this file does not import; add an `import` of it")
