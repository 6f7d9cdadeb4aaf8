"""Imports by package name and the library path (spec-language-v3.md, "Imports by package name,
and the library path"): `--lib` directories in order, then POLESYNTH_PATH, then the standard
library; the file found must declare the package; what is not found lists where it was looked
for; `polesynth lib`; the API's `lib=`; the cache follows the library's files."""

from __future__ import annotations

import os

import pytest

from conftest import LIBRARY, values

# the standard library's packages, each with its file (a nested package in a folder)
STANDARD = {name: name.replace(".", "/") + ".spec" for name in (
    "blocks", "electrical", "heatflow", "hydraulics", "machines", "powerconverters",
    "powerconverters.ACDC", "powerconverters.DCAC", "powerconverters.DCDC",
    "powerconverters.DCDC.Control", "rotational", "servovalve", "thermal", "translational")}

RC = """\
import electrical;
import blocks;

component RC {
    electrical.StepVoltage source(V = 1);
    electrical.Resistor r(R = 1000);
    electrical.Capacitor c(C = 1e-3);
    electrical.Ground g;
    blocks.Gain k(k = 2);
    connect(source.p, r.p);
    connect(r.n, c.p);
    connect(c.n, source.n, g.p);
    k.u = c.v;
    init c.v = 0;
    simulate { stop = 1; record = (c.v, k.y); }
}
"""

USES_P = """\
import p;
component T {
    p.Value a;
    var y;
    y = a.y;
    goal -> y;
}
"""


def value_package(write, folder: str, v: float, name: str = "p") -> None:
    """A package `name` in `folder` whose `Value` gives y = v."""
    write(f"{folder}/{name.replace('.', '/')}.spec", f"""\
        package {name};
        component Value {{ param v = {v}; var y; y = v; }}
        """)


@pytest.fixture
def no_path(monkeypatch):
    monkeypatch.delenv("POLESYNTH_PATH", raising=False)


def test_a_spec_anywhere_imports_the_standard_library_by_name(cli, tmp_path, monkeypatch,
                                                              no_path):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "rc.spec").write_text(RC)
    r = cli("run", "rc.spec")
    assert r.code == 0, r.err
    assert "k.y = 1.26" in r.out  # 2*(1 - exp(-1))


@pytest.mark.parametrize("name", STANDARD)
def test_each_standard_package_imports_by_name(cli, write, name, no_path):
    path = write("m.spec", f"import {name};\ncomponent M {{ var x; x = 1; goal -> x; }}\n")
    r = cli("check", path)
    assert r.code == 0, r.err


def test_a_lib_directory_comes_before_the_standard_library(cli, write, tmp_path, no_path):
    write("mine/electrical.spec", """\
        package electrical;
        component Value { param v = 7; var y; y = v; }
        """)
    path = write("m.spec", USES_P.replace("import p;", "import electrical;")
                 .replace("p.Value", "electrical.Value"))
    assert cli("compute", path).code == 1  # the standard library's has no Value
    r = cli("compute", path, "--lib", tmp_path / "mine")
    assert r.code == 0, r.err
    assert values(r.out)["y"] == 7


def test_two_lib_directories_are_searched_in_order(cli, write, tmp_path, no_path):
    value_package(write, "one", 1)
    value_package(write, "two", 2)
    path = write("m.spec", USES_P)
    one, two = tmp_path / "one", tmp_path / "two"
    assert values(cli("compute", path, "--lib", one, "--lib", two).out)["y"] == 1
    assert values(cli("compute", path, "--lib", two, "--lib", one).out)["y"] == 2


def test_polesynth_path_after_lib_before_the_standard_library(cli, write, tmp_path, monkeypatch):
    value_package(write, "one", 1)
    value_package(write, "two", 2)
    value_package(write, "three", 3)
    path = write("m.spec", USES_P)
    monkeypatch.setenv("POLESYNTH_PATH", os.pathsep.join(
        [str(tmp_path / "two"), "", str(tmp_path / "three")]))
    assert values(cli("compute", path).out)["y"] == 2
    assert values(cli("compute", path, "--lib", tmp_path / "one").out)["y"] == 1


def test_a_dotted_name_is_a_file_in_a_folder(cli, write, tmp_path, no_path):
    value_package(write, "lib", 5, "fluid.pipes")
    path = write("m.spec", USES_P.replace("import p;", "import fluid.pipes;")
                 .replace("p.Value", "fluid.pipes.Value"))
    r = cli("compute", path, "--lib", tmp_path / "lib")
    assert r.code == 0, r.err
    assert values(r.out)["y"] == 5


def test_a_package_file_that_declares_another_package_is_an_error_at_the_import(cli, write,
                                                                                 tmp_path,
                                                                                 no_path):
    write("lib/fluid/pipes.spec", "package fluid;\ncomponent Pipe { var q; q = 0; }\n")
    write("lib/plain.spec", "component Pipe { var q; q = 0; }\n")
    path = write("m.spec", "// pipes\nimport fluid.pipes;\nimport plain;\n"
                           "component M { var x; x = 1; goal -> x; }\n")
    r = cli("check", path, "--lib", tmp_path / "lib")
    assert r.code == 1
    file = os.path.join(str(tmp_path / "lib"), "fluid", "pipes.spec")
    assert f"{path}:2:1: error: cannot import `fluid.pipes`: its file `{file}` declares " \
           "`package fluid;`, not `package fluid.pipes;`" in r.err
    assert "import fluid.pipes;\n^~~~~~~~~~~~~~~~~~" in r.err
    assert f"{path}:3:1: error: cannot import `plain`: its file" in r.err
    assert "declares no package (it is in the root package), not `package plain;`" in r.err


def test_a_part_of_a_package_says_which_package_to_import(cli, write, no_path):
    path = write("m.spec", "import hydraulics.circuit;\ncomponent M { var x; x = 1; }\n")
    r = cli("check", path)
    assert r.code == 1
    assert "declares `package hydraulics;`, not `package hydraulics.circuit;`" in r.err
    assert "import its package: `import hydraulics;`" in r.err


def test_a_package_not_found_lists_the_directories_searched_in_order(cli, write, tmp_path,
                                                                     monkeypatch):
    monkeypatch.setenv("POLESYNTH_PATH", str(tmp_path / "env"))
    (tmp_path / "one").mkdir()
    (tmp_path / "env").mkdir()
    path = write("m.spec", "import electrical;\n  import fluid.pipes;\ncomponent M { var x; }\n")
    r = cli("check", path, "--lib", tmp_path / "one", "--lib", tmp_path / "two")
    assert r.code == 1
    first = r.err.splitlines()[0]
    assert first.startswith(f"{path}:2:3: error: cannot import `fluid.pipes`: no package "
                            "`fluid.pipes` on the library path; searched for "
                            f"`{os.path.join('fluid', 'pipes.spec')}` in ")
    places = [first.index(f"`{d}`") for d in (tmp_path / "one", tmp_path / "two",
                                              tmp_path / "env", LIBRARY)]
    assert places == sorted(places)
    assert f"`{tmp_path / 'two'}` (no such directory)" in first
    assert "  import fluid.pipes;\n  ^~~~~~~~~~~~~~~~~~" in r.err


def test_a_package_name_has_no_index_and_a_package_cycle_is_named(cli, write, tmp_path,
                                                                  no_path):
    path = write("m.spec", "import fluid[1];\ncomponent M { var x; }\n")
    r = cli("check", path)
    assert r.code == 1 and f"{path}:1:8: error: a package name has no index" in r.err
    write("lib/a.spec", "package a;\nimport b;\ncomponent A { var x; }\n")
    write("lib/b.spec", "package b;\nimport a;\ncomponent B { var x; }\n")
    path = write("m.spec", "import a;\ncomponent M { var x; }\n")
    r = cli("check", path, "--lib", tmp_path / "lib")
    assert r.code == 1 and "error: import cycle: " in r.err


def test_lib_lists_the_path_and_the_packages(cli, write, tmp_path, monkeypatch):
    value_package(write, "one", 1, "fluid.pipes")
    value_package(write, "one", 1, "electrical")  # hides the standard library's
    write("one/fluid/part.spec", "package fluid.pipes;\ncomponent Part { var x; }\n")  # a part
    write("one/notes.spec", "component Notes { var x; }\n")  # no package: none listed
    write("one/bad-name.spec", "package bad;\n")  # no dotted name can name it
    write("one/.hidden/h.spec", "package h;\n")
    value_package(write, "env", 2)
    value_package(write, "env", 2, "fluid.pipes")  # hidden by one's
    monkeypatch.setenv("POLESYNTH_PATH", str(tmp_path / "env"))
    one, env = str(tmp_path / "one"), str(tmp_path / "env")
    r = cli("lib", "--lib", one)
    assert r.code == 0, r.err
    packages = {name: os.path.join(str(LIBRARY), file) for name, file in STANDARD.items()}
    packages.update({"electrical": os.path.join(one, "electrical.spec"),
                     "fluid.pipes": os.path.join(one, "fluid", "pipes.spec"),
                     "p": os.path.join(env, "p.spec")})
    assert r.out == "".join(
        ["library path:\n", f"{one}\n", f"{env}\n", f"{LIBRARY}\n", "packages:\n"]
        + [f"{name}  {file}\n" for name, file in sorted(packages.items())])


def test_lib_without_directories_lists_the_standard_library(cli, no_path):
    r = cli("lib")
    assert r.code == 0, r.err
    assert r.out == "".join(["library path:\n", f"{LIBRARY}\n", "packages:\n"] + [
        f"{name}  {LIBRARY / file}\n" for name, file in STANDARD.items()])


@pytest.mark.parametrize("command", ["check", "plan", "compile", "compute", "run", "linearize",
                                     "freqresp", "steady", "fit", "export", "lib"])
def test_every_command_that_reads_a_spec_takes_lib(cli, command):
    r = cli(command, "--help")
    assert r.code == 0 and "--lib DIR" in r.out


def test_the_analyses_and_the_planning_commands_read_the_lib(cli, write, tmp_path, no_path):
    write("lib/decay.spec", """\
        package decay;
        component Decay { param a = 2; var x, u; der(x) = -a*x + u; init x = 0;
                          simulate { stop = 1; record = (x); } }
        """)
    path = write("m.spec", "import decay;\ncomponent M { decay.Decay d; var y; y = d.x; d.u = 1;\n"
                           "simulate { stop = 1; record = (y); } }\n")
    lib = ("--lib", tmp_path / "lib")
    assert cli("check", path).code == 1
    for command in (["check"], ["plan"], ["compile"], ["run"], ["linearize", "--input", "d.u"]):
        r = cli(command[0], path, *command[1:], *lib)
        assert r.code == 0, (command, r.err)
    assert "-2" in cli("linearize", path, "--input", "d.u", *lib).out


def test_the_api_takes_lib(write, tmp_path, no_path):
    import polesynth as ps

    value_package(write, "one", 4)
    path = write("m.spec", USES_P)
    assert ps.load(path, lib=[tmp_path / "one"]).compute()["y"] == 4
    assert ps.load(path, lib=str(tmp_path / "one")).compute()["y"] == 4
    with pytest.raises(ps.SpecError, match="no package `p` on the library path"):
        ps.load(path).compute()


def test_a_cached_model_is_built_again_when_a_library_file_changes(cli, write, tmp_path,
                                                                   no_path):
    from polesynth.compiler.build import compile_model

    value_package(write, "one", 1)
    path = write("m.spec", USES_P)
    one, two = tmp_path / "one", tmp_path / "two"
    assert values(cli("compute", path, "--lib", one).out)["y"] == 1
    assert compile_model(str(path), None, "compute", lib=[one]).from_cache
    value_package(write, "one", 3)  # the library's file changed: built again
    assert not compile_model(str(path), None, "compute", lib=[one]).from_cache
    assert values(cli("compute", path, "--lib", one).out)["y"] == 3
    # another directory's list is another model
    value_package(write, "two", 2)
    assert values(cli("compute", path, "--lib", two, "--lib", one).out)["y"] == 2
    assert values(cli("compute", path, "--lib", one).out)["y"] == 3


def test_a_new_file_that_hides_the_package_builds_again(cli, write, tmp_path, monkeypatch):
    value_package(write, "env", 1)
    monkeypatch.setenv("POLESYNTH_PATH", os.pathsep.join([str(tmp_path / "first"),
                                                          str(tmp_path / "env")]))
    path = write("m.spec", USES_P)
    assert values(cli("compute", path).out)["y"] == 1
    value_package(write, "first", 9)  # now found before the one the cached model was built from
    assert values(cli("compute", path).out)["y"] == 9
