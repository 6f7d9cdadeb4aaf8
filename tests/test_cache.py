"""The cache of generated modules, through the Python API and the command line: reused while
nothing changed, rebuilt when any spec it came from changes, and never trusted when damaged."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from polesynth.compiler.build import compile_model

LIBRARY = """
    component Leak {
        param k = 2;
        var x;
        init x = 1;
        der(x) = -k*x;
    }
"""

MAIN = """
    import "library.spec";
    component Main {
        Leak leak;
        var y [m], z [s];
        y = 2*time;
        z = y;
        simulate { stop = 1; output = 0.5; }
    }
"""


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("POLESYNTH_CACHE", str(folder))
    return folder


def final_x(compiled) -> float:
    module = compiled.module
    return module.bind(module.parameters({}))(0.0, [1.0])[0]


def test_a_second_compile_comes_from_the_cache_with_its_warnings(write, cache):
    write("library.spec", LIBRARY)
    main = write("main.spec", MAIN)

    first = compile_model(str(main), None, "run")
    second = compile_model(str(main), None, "run")

    assert not first.from_cache and second.from_cache
    assert final_x(first) == final_x(second) == -2.0
    assert [w.message for w in second.warnings] == [w.message for w in first.warnings]
    assert any("dimension" in w.message for w in second.warnings)


def test_a_change_in_an_imported_spec_rebuilds(write, cache):
    library = write("library.spec", LIBRARY)
    main = write("main.spec", MAIN)
    compile_model(str(main), None, "run")

    library.write_text(library.read_text().replace("k = 2", "k = 3"))
    again = compile_model(str(main), None, "run")

    assert not again.from_cache and final_x(again) == -3.0


@pytest.mark.parametrize("damage", ["code", "both", "json"])
def test_a_damaged_entry_is_rebuilt_or_recompiled(write, cache, damage):
    write("library.spec", LIBRARY)
    main = write("main.spec", MAIN)
    compile_model(str(main), None, "run")
    (entry,) = {p.stem for p in cache.iterdir()}
    if damage in ("code", "both"):
        (cache / f"{entry}.code").write_bytes(b"not marshal data")
    if damage == "both":
        (cache / f"{entry}.py").write_text("def broken(:\n")
    if damage == "json":
        (cache / f"{entry}.json").write_text("{")

    again = compile_model(str(main), None, "run")

    assert final_x(again) == -2.0
    assert again.from_cache == (damage == "code")  # the source alone is enough


def test_run_and_compute_from_the_cache_agree_with_a_fresh_build(cli, write, cache):
    path = write("ohm.spec", """
        component Ohm {
            param R = 4;
            var u, i;
            u = R*i;
            goal u -> i;
        }
    """)
    first = cli("compute", path, "--set", "u=2")
    second = cli("compute", path, "--set", "u=2")
    assert first.code == second.code == 0
    assert first.out == second.out and "i = 0.5" in first.out
    assert len([p for p in os.listdir(cache) if p.endswith(".code")]) == 1
